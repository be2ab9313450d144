"""LaTeX of the document's equations and of their rebuilt forms, from the checked expressions.

Every formula goes through ``sympy.latex`` (a ``LatexPrinter`` that prints the
document's placeholders in its notation); only the prose around them is text.
Long right-hand sides are broken between terms into a ``multline``.
"""

from __future__ import annotations

import re

import sympy as sp
from sympy.printing.latex import LatexPrinter

from whitenoise_verify.derivations.claims.notation import A_r, Delta_rem, E_avg, E_P, E_P2, R_m, S_m, Var_P
from whitenoise_verify.derivations.model import omega
from whitenoise_verify.derivations.quantities import residual_threshold
from whitenoise_verify.derivations.report import Row, rows

_WIDTH = 120  # characters of LaTeX source per displayed line: about a line of A4 in 10 pt
_SYMBOLS = {Delta_rem: r"\Delta_{\mathrm{rem}}", sp.Symbol("epsilon", positive=True): r"\varepsilon"}


class DocumentPrinter(LatexPrinter):
    """sympy's LaTeX printer, with the document's notation for its placeholders."""

    def _print_Function(self, expr, exp=None):
        head = expr.func
        args = [self._print(a) for a in expr.args]
        basis = lambda b: r"^{\mathrm{" + str(b)[0] + "}}"  # noqa: E731  c or r
        if head == R_m:
            out = rf"R_m^{{{args[0]}}}"
        elif head == S_m:
            out = rf"S_m^{{{args[0]}}}"
        elif head == E_P:
            out = r"\mathbb{E}\left[P(\omega)\right]" + basis(expr.args[0])
        elif head == E_P2:
            out = r"\mathbb{E}\left[P^2(\omega)\right]" + basis(expr.args[0])
        elif head == Var_P:
            out = r"\operatorname{Var}P(\omega)" + basis(expr.args[0])
        elif head == A_r:
            out = rf"A_r{basis(expr.args[0])}(K={args[1]})"
        elif head == E_avg:
            out = rf"\mathbb{{E}}\left[\bar P_{{K}}\right]{basis(expr.args[0])}"
        else:
            return super()._print_Function(expr, exp)
        return rf"\left({out}\right)^{{{exp}}}" if exp else out


def latex(expr: sp.Expr) -> str:
    return DocumentPrinter({"symbol_names": _SYMBOLS}).doprint(abbreviate(expr))


def abbreviate(expr: sp.Expr) -> sp.Expr:
    """sinc(k pi omega) -> s_k (and sinc(k pi omega_i) -> s_k^(i) on the torus)."""
    from whitenoise_verify.derivations.torus import omega1, omega2

    def short(arg):
        for frequency, mark in ((omega, ""), (omega1, "^{(1)}"), (omega2, "^{(2)}")):
            k = sp.cancel(arg / (sp.pi * frequency))
            if k.is_Integer and k > 0:
                return sp.Symbol(f"s_{{{k}}}{mark}")
        return sp.sinc(arg)

    return sp.sympify(expr).replace(sp.sinc, short)


def _terms(expr: sp.Expr) -> list[sp.Expr]:
    """Top-level terms, long ones opened into their monomials so lines can break between them."""
    out = []
    for term in sp.Add.make_args(expr):
        if len(latex(term)) > _WIDTH:
            out.extend(sp.Add.make_args(sp.expand(term)))
        else:
            out.append(term)
    return out


def _broken(lhs: str, rhs: sp.Expr, tag_text: str) -> str:
    """lhs = rhs over several lines, broken between terms."""
    lines, current = [], f"{lhs} = "
    for i, term in enumerate(_terms(rhs)):
        negative = term.could_extract_minus_sign()
        piece = ("- " if negative else ("" if i == 0 else "+ ")) + latex(-term if negative else term)
        if len(current) + len(piece) > _WIDTH and current != f"{lhs} = ":
            lines.append(current)
            current = ""
        current += piece + " "
    lines.append(current)
    env = "multline" if tag_text else "multline*"
    return f"\\begin{{{env}}}\n" + " \\\\\n".join(lines) + f"{tag_text}\n\\end{{{env}}}"


_NUMERATOR, _DENOMINATOR = sp.Symbol(r"\mathcal{N}"), sp.Symbol(r"\mathcal{D}")


def display(eq: sp.Eq, tag: str | None = None) -> str:
    """A displayed equation, numbered with ``tag`` (as in the document) or unnumbered.

    A long right side is broken between its terms; a long fraction is shown as N / D
    with its numerator and denominator broken on their own.
    """
    lhs, rhs = latex(eq.lhs), latex(eq.rhs)
    tag_text = rf" \tag{{{tag}}}" if tag else ""
    if len(lhs) + len(rhs) <= 2 * _WIDTH and len(rhs) <= 2 * _WIDTH:
        env = "equation" if tag else "equation*"
        return f"\\begin{{{env}}}\n{lhs} = {rhs}{tag_text}\n\\end{{{env}}}"
    numerator, denominator = sp.fraction(eq.rhs)
    if denominator != 1 and len(latex(denominator)) > _WIDTH // 4:
        head = display(sp.Eq(eq.lhs, _NUMERATOR / _DENOMINATOR, evaluate=False), tag)
        return "\n".join([head, _broken(latex(_NUMERATOR), numerator, ""), _broken(latex(_DENOMINATOR), denominator, "")])
    return _broken(lhs, eq.rhs, tag_text)


_TEXT = {
    "->": r"$\to$", "!=": r"$\neq$", ">=": r"$\geq$", "<=": r"$\leq$", "+-": r"$\pm$", "^": r"\^{}",
    "|": r"$|$", "<": r"$<$", ">": r"$>$", "\\": r"\textbackslash{}", "~": r"\~{}",
    "oo": r"$\infty$", "omega": r"$\omega$", "epsilon": r"$\varepsilon$",
    **{c: "\\" + c for c in "#$%&_{}"},
}
_TEXT_TOKENS = re.compile("|".join(
    rf"\b{re.escape(k)}\b" if k.isalpha() else re.escape(k) for k in sorted(_TEXT, key=len, reverse=True)))


def text(value: str) -> str:
    """Plain words for LaTeX: special characters escaped; omega, epsilon, oo and relations as math."""
    return _TEXT_TOKENS.sub(lambda m: _TEXT[m.group(0)], value)


def snippet(row: Row, claim) -> str:
    """One claim for inclusion in a paper: the printed equation, the rebuilt one, the verdict."""
    tag = claim.equation if claim.equation.replace(".", "").isdigit() and claim.section != "2.1" else None
    parts = [f"% {row.id}: Eq. {row.equation} of the supplement to Bowers et al. 2010, as checked by whitenoise-verify",
             r"\noindent\textit{As printed" + (f" ({text(row.conditions)})" if row.conditions else "") + r":}",
             display(claim.statement, tag if row.id == f"eq{claim.equation}" else None),
             r"\noindent\textit{Rebuilt, exact:}",
             display(claim.rebuilt())]
    if claim.drops is not None:
        parts.append(r"\noindent\textit{How large $\omega$ must be:} the accumulated residual stays within "
                     r"$\varepsilon$ for every $|\omega| \geq \omega^*$, where")
        parts.append(display(sp.Eq(sp.Symbol(r"\omega^*"), residual_threshold(*claim.drops), evaluate=False)))
    parts.append(rf"\noindent\textbf{{Verdict: {text(row.verdict)}.}} {text(row.reason)}.")
    parts.append(rf"\noindent\textit{{Holds exactly for}} ${row.holds_on_latex}$.")
    return "\n\n".join(parts) + "\n"


def verdict_table(table: list[Row]) -> str:
    lines = [r"\begin{longtable}{p{0.2\linewidth}p{0.08\linewidth}p{0.2\linewidth}p{0.42\linewidth}}",
             r"\textbf{claim} & \textbf{Eq.} & \textbf{verdict} & \textbf{holds for} \\ \hline \endhead"]
    for r in table:
        holds = text(r.holds_on) if r.holds_exactly_on else "---"
        lines.append(rf"\texttt{{{text(r.id)}}} & {text(r.equation)} & {text(r.verdict)} & {holds} \\")
    lines.append(r"\end{longtable}")
    return "\n".join(lines) + "\n"


_PREAMBLE = r"""\documentclass[10pt]{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage{amsmath,amssymb}
\usepackage{longtable}
\allowdisplaybreaks
\title{White noise: radial mean and anisotropy, the derivation checked}
\author{whitenoise-verify}
\date{}
\begin{document}
\maketitle
This document walks through the supplement to Bowers, Wang, Wei and Maletz,
\emph{Parallel Poisson Disk Sampling with Spectrum Analysis on Surfaces} (SIGGRAPH Asia 2010),
in its own order. Each equation is shown as printed, numbered as in the document, then rebuilt
exactly by SymPy (residual terms included, valid for every real $\omega$ and every $N \geq 1$),
with the verdict of the check and its reason. Every formula is typeset by \texttt{sympy.latex}
from the expressions the checks use. We write $s_k = \operatorname{sinc}(k\pi\omega)
= \sin(k\pi\omega)/(k\pi\omega)$, with $s_k = 1$ at $\omega = 0$ (on the torus
$s_k^{(i)} = \operatorname{sinc}(k\pi\omega_i)$); $R_m^n$ and $S_m^n$ are the
document's expectations with the sum over $n$ samples and the prefactors $1/N$ and $1/N^2$ kept.
"""

_SECTIONS = {"1": "Using the 1D complex Fourier basis", "2": "Using the 1D real Fourier basis",
             "2.1": "Multiple experimental runs", "abstract": "The abstract's comparisons",
             "beyond": "Beyond the document: any orthonormal basis"}


def _provenance() -> str:
    """Which versions produced the document, from the installed packages' metadata."""
    from importlib import metadata

    def version(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    names = ("whitenoise-verify", "sympy", "mpmath", "numpy")
    listed = ", ".join(f"{name} {version(name)}" for name in names)
    return (f"% produced by {listed}\n\\noindent\\textit{{Produced by}} "
            + text(listed) + ".\n")


def document() -> tuple[str, dict[str, str]]:
    """derivation.tex, and one snippet per claim keyed by its file name (eq05.tex, ...)."""
    from whitenoise_verify.derivations.claims import claims

    table = rows()
    by_id = {c.id: c for c in claims()}
    body, snippets, section = [_PREAMBLE, _provenance()], {}, None
    for r in table:
        claim = by_id[r.id]
        if claim.section != section:
            section = claim.section
            body.append(f"\\section*{{{_SECTIONS[section]}}}")
        piece = snippet(r, claim)
        body.append(f"\\subsection*{{\\texttt{{{text(r.id)}}} (Eq.~{text(r.equation)})}}\n" + piece)
        snippets[snippet_name(r.id)] = piece
    body.append("\\section*{All verdicts}\n" + verdict_table(table))
    snippets["verdicts.tex"] = verdict_table(table)
    body.append("\\end{document}\n")
    return "\n".join(body), snippets


def snippet_name(claim_id: str) -> str:
    """eq5 -> eq05.tex, eq11_sum -> eq11_sum.tex, runs_K10_real -> runs_K10_real.tex."""
    match = re.fullmatch(r"eq(\d+)(.*)", claim_id)
    return f"eq{int(match.group(1)):02d}{match.group(2)}.tex" if match else f"{claim_id}.tex"
