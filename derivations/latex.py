"""LaTeX of the document's equations and of their rebuilt forms, from the checked expressions.

Every formula goes through ``sympy.latex``: ``DocumentPrinter`` prints the document's
placeholders in plain LaTeX (what ``check --latex`` reads back), ``SnippetPrinter``
the same with the macros of ``whitenoise-verify.sty`` (``latex_notation``).  A rebuilt
statement is printed as people write it (``forms.written``: the document's terms,
then the residual grouped by powers of N), broken between terms into the lines of a
``split``.  Each claim gives two snippets: ``eqNN.formula.tex``, one ``equation`` with
``\\label{wv:eqNN}`` and nothing else, and ``eqNN.tex``, the annotated one (as printed,
the exact form, the verdict).  ``latex_document`` builds derivation.tex from them.
"""

from __future__ import annotations

import re

import sympy as sp
from sympy.printing.latex import LatexPrinter

from whitenoise_verify.derivations import forms
from whitenoise_verify.derivations.claims.notation import A_r, Delta_rem, E_avg, E_P, E_P2, R_m, S_m, Var_P
from whitenoise_verify.derivations.model import omega
from whitenoise_verify.derivations.prose import latex_prose
from whitenoise_verify.derivations.quantities import residual_threshold

WIDTH = 56  # visible symbols per displayed line (``visible``): a line of a default 10 pt article, 345 pt
TAGS = ("document", "none")
"""``document``: the printed equations carry the source's numbers (\\tag{19}); ``none``: the paper's own."""
_SYMBOLS = {Delta_rem: r"\Delta_{\mathrm{rem}}", sp.Symbol("epsilon", positive=True): r"\varepsilon"}
_MARKS = {"complex": "c", "real": "r", "general real": "f", "general complex": "f", "torus complex": "c",
          "torus cos-cos": "cc"}
"""The basis mark of a quantity: ^c complex, ^r real, ^f any orthonormal f, ^cc the torus' cos-cos product."""


class DocumentPrinter(LatexPrinter):
    """sympy's LaTeX printer, with the document's notation for its placeholders, in plain LaTeX."""

    expectation, variance = r"\mathbb{E}", r"\operatorname{Var}"

    def basis(self, name) -> str:
        """^c, ^r; ^t on the torus, ^g for any orthonormal basis (the marks ``check --latex`` reads back)."""
        return r"^{\mathrm{" + str(name)[0] + "}}"

    def _frequency(self, name) -> str:
        return r"(\omega_1, \omega_2)" if str(name).startswith("torus") else r"(\omega)"

    def _print_Function(self, expr, exp=None):
        head = expr.func
        args = [self._print(a) for a in expr.args]
        if head == R_m:
            out = rf"R_m^{{{args[0]}}}"
        elif head == S_m:
            out = rf"S_m^{{{args[0]}}}"
        elif head in (E_P, E_P2, Var_P):
            power = "^2" if head == E_P2 else ""
            what = rf"P{power}{self._frequency(expr.args[0])}"
            out = (rf"{self.variance}{what}" if head == Var_P else rf"{self.expectation}\left[{what}\right]") \
                + self.basis(expr.args[0])
        elif head == A_r:
            out = rf"A_r{self.basis(expr.args[0])}(K={args[1]})"
        elif head == E_avg:
            out = rf"{self.expectation}\left[\bar P_{{K}}\right]{self.basis(expr.args[0])}"
        else:
            return super()._print_Function(expr, exp)
        return rf"\left({out}\right)^{{{exp}}}" if exp else out


_S = re.compile(r"s_\{(\d+)\}(?:\^\{\((\d)\)\})?$")


class SnippetPrinter(DocumentPrinter):
    """The printer of the snippets: the same notation through whitenoise-verify.sty's macros."""

    expectation, variance = r"\E", r"\Var "

    def basis(self, name) -> str:
        return r"\wvbasis{" + _MARKS.get(str(name), str(name)[0]) + "}"

    def _print_Symbol(self, expr, style="plain"):
        found = _S.match(expr.name)
        if found:
            k, component = found.groups()
            return rf"\wvs[{component}]{{{k}}}" if component else rf"\wvs{{{k}}}"
        return super()._print_Symbol(expr, style)

    def _print_Pow(self, expr):
        found = expr.base.is_Symbol and _S.match(expr.base.name)
        if found and found.group(2) and expr.exp.is_Integer:  # s_k^(i) squared: no double superscript
            return rf"\left({self._print(expr.base)}\right)^{{{self._print(expr.exp)}}}"
        return super()._print_Pow(expr)

    def _print_sinc(self, expr, exp=None):
        out = rf"\sinc\left({self._print(expr.args[0])}\right)"
        return rf"{out}^{{{exp}}}" if exp else out


def latex(expr: sp.Expr) -> str:
    """Plain LaTeX of an expression, s_k for sinc(k pi omega) (what ``check --latex`` reads back)."""
    return DocumentPrinter({"symbol_names": _SYMBOLS}).doprint(abbreviate(expr))


def snippet_latex(expr: sp.Expr) -> str:
    """LaTeX of an expression with whitenoise-verify.sty's macros."""
    return SnippetPrinter({"symbol_names": _SYMBOLS}).doprint(abbreviate(expr))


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


# --- pieces of a printed form, and lines ------------------------------------------------


_LAYOUT = re.compile(r"\\(?:left|right|Bigl|Bigr|quad|frac|tfrac|wvbasis|mathrm|operatorname)\b|[{}^_&]")
_S_MACRO = re.compile(r"\\wvs(\[\d\])?\{(\d+)\}")


def visible(tex: str) -> int:
    """About how many symbols wide ``tex`` is: s_k two, s_k^(i) four, any other macro one, layout nothing."""
    tex = _S_MACRO.sub(lambda m: "sk(i)" if m.group(1) else "sk", tex)
    return len(re.sub(r"\\[A-Za-z]+", "x", _LAYOUT.sub("", tex)).replace(" ", ""))


def _signed(tex: str, first: bool) -> str:
    if tex.startswith("-"):
        return tex if first else "- " + tex[1:].lstrip()
    return tex if first else "+ " + tex


def _opened(prefix: str, inner_terms, suffix: str = r"\Bigr)") -> list[str]:
    body = [_signed(snippet_latex(t), i == 0) for i, t in enumerate(inner_terms)]
    return [f"{prefix}\\Bigl(".replace("  ", " "), *body, suffix]


def _leaf_pieces(term: sp.Expr, first: bool, group: bool = False, width: int = WIDTH) -> list[str]:
    """One term; opened into prefactor, Bigl(, its inner terms, Bigr) when it is too long for a line.

    ``group``: the term is itself a sum (a coefficient of N^0 in a grouped residual), shown in brackets.
    """
    sign = "" if first else "+ "
    if group:
        if visible(snippet_latex(term)) + 2 <= width:
            return [rf"{sign}\left({snippet_latex(term)}\right)"]
        return _opened(sign, term.as_ordered_terms())
    tex = snippet_latex(term)
    if visible(tex) <= width:
        return [_signed(tex, first)]
    if isinstance(term, (sp.Max, sp.Min)):
        name = r"\max" if isinstance(term, sp.Max) else r"\min"
        args = [snippet_latex(a) + "," for a in term.args]
        args[-1] = args[-1][:-1]
        return [f"{sign}{name}\\Bigl(", *args, r"\Bigr)"]
    factors = sp.Mul.make_args(term)
    sums = [f for f in factors if f.is_Add]
    if len(sums) != 1:
        return [_signed(tex, first)]
    inner = sums[0]
    rest = sp.Mul(*[f for f in factors if f is not inner])
    negative = rest.could_extract_minus_sign()
    rest = -rest if negative else rest
    numerator, denominator = sp.fraction(rest)
    prefix = "" if rest == 1 else (snippet_latex(numerator) if denominator == 1
                                   else rf"\frac{{{snippet_latex(numerator)}}}{{{snippet_latex(denominator)}}}")
    lead = "- " if negative else sign
    return _opened(f"{lead}{prefix} ", inner.as_ordered_terms())


def _factor_latex(factor: sp.Expr) -> str:
    """A factor in front of a bracket: a sum in brackets of its own."""
    tex = snippet_latex(factor)
    return rf"\left({tex}\right)" if factor.is_Add else tex


def form_pieces(item, first: bool = True, width: int = WIDTH) -> list[str]:
    """The printed form as pieces a line may break between (a sum's terms, a long product's inner terms).

    A term wider than ``width`` is opened, so that no piece is wider than a line.
    """
    if isinstance(item, forms.Terms):
        pieces = []
        for i, t in enumerate(item):
            if isinstance(t, forms.NODES):
                pieces += form_pieces(t, first and i == 0, width)
            else:
                pieces += _leaf_pieces(t, first and i == 0, group=t.is_Add, width=width)
        return pieces
    if isinstance(item, forms.Scaled):
        factor, inner = item
        negative = factor.could_extract_minus_sign()
        factor = -factor if negative else factor
        sign = "- " if negative else ("" if first else "+ ")
        prefix = "" if factor == 1 else _factor_latex(factor) + " "
        if isinstance(inner, forms.Terms):
            whole = f"{sign}{prefix}\\left({form_latex(inner)}\\right)"
            if visible(whole) <= width:
                return [whole]
            return [f"{sign}{prefix}\\Bigl(", *form_pieces(inner, True, width), r"\Bigr)"]
        return [f"{sign}{prefix}{form_latex(inner)}"]
    if isinstance(item, (forms.Ratio, forms.Power, forms.Product)):
        return [_signed(form_latex(item), first)]
    return [p for i, t in enumerate(forms.top_terms(item)) for p in _leaf_pieces(t, first and i == 0, width=width)]


def form_latex(item) -> str:
    """The printed form on one line."""
    if isinstance(item, forms.Ratio):
        return rf"\frac{{{form_latex(item[0])}}}{{{form_latex(item[1])}}}"
    if isinstance(item, forms.Power):
        return rf"\left({form_latex(item[0])}\right)^{{{snippet_latex(item[1])}}}"
    if isinstance(item, forms.Product):
        return " ".join(form_latex(f) if isinstance(f, forms.Power) else rf"\left({form_latex(f)}\right)"
                        for f in item)
    if isinstance(item, forms.Scaled) and not isinstance(item[1], forms.Terms):
        prefix = "" if item[0] == 1 else _factor_latex(item[0]) + " "
        return prefix + form_latex(item[1])
    return " ".join(form_pieces(item)).replace(r"\Bigl(", r"\left(").replace(r"\Bigr)", r"\right)")


def _lines(pieces: list[str], width: int = WIDTH) -> list[str]:
    lines, current = [], ""
    for piece in pieces:
        if current and visible(current) + visible(piece) > width and piece != r"\Bigr)":
            lines.append(current)
            current = ""
        current += ("" if not current else " ") + piece
    return lines + [current] if current else lines


def _aligned(lhs, rhs) -> list[str]:
    """lhs = rhs as lines: one if it fits, else aligned at = (at the left when the lhs is long)."""
    lhs_pieces = form_pieces(lhs)
    lhs_tex = " ".join(lhs_pieces)
    if visible(lhs_tex) + visible(form_latex(rhs)) + 1 <= WIDTH:
        return [f"{lhs_tex} = {' '.join(form_pieces(rhs))}"]
    if visible(lhs_tex) <= WIDTH // 3:  # aligned at =: every line starts after the lhs
        room = WIDTH - visible(lhs_tex) - 2
        rhs_lines = _lines(form_pieces(rhs, width=room), room)
        return [f"{lhs_tex} &= {rhs_lines[0]}"] + [rf"&\quad {line}" for line in rhs_lines[1:]]
    rhs_lines = _lines(form_pieces(rhs, width=WIDTH - 3), WIDTH - 3)
    return ([f"&{line}" for line in _lines(lhs_pieces)] + [rf"&\quad = {rhs_lines[0]}"]
            + [rf"&\quad {line}" for line in rhs_lines[1:]])


_NUMERATOR, _DENOMINATOR = r"\mathcal{N}", r"\mathcal{D}"


def _display_lines(lhs, rhs_form) -> list[str]:
    """lhs = the printed form as lines; a long fraction shown as N/D with N and D on lines of their own."""
    if isinstance(rhs_form, forms.Ratio) and visible(form_latex(rhs_form)) > WIDTH:
        lines = [rf"&{form_latex(lhs)} = \frac{{{_NUMERATOR}}}{{{_DENOMINATOR}}}, \quad\text{{where}}"]
        for name, item in ((_NUMERATOR, rhs_form[0]), (_DENOMINATOR, rhs_form[1])):
            broken = _lines(form_pieces(item, width=WIDTH - 3), WIDTH - 3)
            lines.append(f"{name} &= {broken[0]}")
            lines += [rf"&\quad {line}" for line in broken[1:]]
        return lines
    return _aligned(lhs, rhs_form)


def display(lhs, rhs, *, label: str | None = None, tag: str | None = None, numbered: bool = True,
            breakable: bool = False) -> str:
    """One displayed equation: ``equation`` (numbered, optionally tagged and labelled) or ``equation*``.

    Several lines go in a ``split``; with ``breakable`` an unnumbered one is an ``align*``
    instead, which may break across pages (a split may not).
    """
    lines = _display_lines(lhs, rhs)
    if breakable and not (numbered or tag) and (len(lines) > 1 or "&" in lines[0]):
        return "\\begin{align*}\n" + " \\\\\n".join(lines) + "\n\\end{align*}"
    env = "equation" if numbered or tag else "equation*"
    marks = (rf"\label{{{label}}}" if label else "") + (rf"\tag{{{tag}}}" if tag else "")
    body = lines[0] if len(lines) == 1 and "&" not in lines[0] else "\\begin{split}\n" + " \\\\\n".join(lines) + "\n\\end{split}"
    return f"\\begin{{{env}}}{marks}\n{body}\n\\end{{{env}}}"


# --- the snippets ----------------------------------------------------------------------


def label_of(claim_id: str) -> str:
    return f"wv:{claim_id}"


def rebuilt_form(claim) -> tuple:
    """(lhs, rhs) of the claim's rebuilt statement as people write them (``forms.written``)."""
    rebuilt = claim.rebuilt()
    return forms.written(rebuilt.lhs, claim.components), forms.written(rebuilt.rhs, claim.components)


def formula_snippet(claim, written) -> str:
    """eqNN.formula.tex: the exact statement as one equation labelled wv:<id>, no tag, no prose."""
    lhs, rhs = written
    return (f"% {claim.id}: the exact form of Eq. {claim.equation} of the supplement to Bowers et al. 2010 "
            "(whitenoise-verify); needs \\usepackage{whitenoise-verify}\n"
            + display(lhs, rhs, label=label_of(claim.id)) + "\n")


def _printed_tag(claim) -> str | None:
    """The document's own number, where this claim is the equation itself (eq19, not eq19_twice)."""
    number = claim.equation
    return number if number.isdigit() and claim.id == f"eq{number}" else None


_OR = r" \;\text{ or }\; "  # how a set's LaTeX joins its alternatives (``sets.ExactSet.latex``)


def _top_level_text(tex: str) -> list[tuple[bool, str]]:
    """tex as (is_text, piece): the \\text{...} groups outside braces and \\left...\\right, and the math between."""
    pieces, depth, k, start = [], 0, 0, 0
    while k < len(tex):
        if tex.startswith(r"\left", k) and not tex[k + 5:k + 6].isalpha():
            depth += 1
        elif tex.startswith(r"\right", k) and not tex[k + 6:k + 7].isalpha():
            depth -= 1
        elif tex[k] == "{":
            depth += 1
        elif tex[k] == "}":
            depth -= 1
        elif depth == 0 and tex.startswith(r"\text{", k):
            end, level = k + 6, 1
            while level:
                end += 1
                level += {"{": 1, "}": -1}.get(tex[end], 0)
            pieces += [(False, tex[start:k]), (True, tex[k + 6:end])]
            k = start = end + 1
            continue
        k += 1
    return pieces + [(False, tex[start:])]


def inline_set(tex: str) -> str:
    """A set's LaTeX for running text and table cells: each alternative its own math, "or" and the words
    (\\text{...}) set as text, so that TeX may break a line between them (one long math run cannot)."""
    def alternative(part: str) -> str:
        out = []
        for is_text, piece in _top_level_text(part):
            math = piece.strip().removesuffix("\\").strip()  # a trailing "\ " is a space before words
            out.append(piece if is_text else (f" ${math}$ " if math else " "))
        return " ".join("".join(out).split())
    return " or ".join(alternative(part) for part in tex.split(_OR))


def verdict_prose(row) -> str:
    """The verdict in words and math: the reason without a repeated verdict, its set in the set's LaTeX."""
    reason = row.reason
    if reason.startswith(row.verdict + ": "):
        reason = reason[len(row.verdict) + 2:]
    words = row.holds_on
    if row.holds_exactly_on and words and words in reason:
        shown = inline_set(row.holds_on_latex).join(latex_prose(p) for p in reason.split(words))
    else:
        shown = latex_prose(reason)
    return shown[:1].upper() + shown[1:]


def _verdict_words(verdict: str) -> str:
    return verdict[0].upper() + verdict[1:]


def annotated_snippet(row, claim, written, tags: str = "document") -> str:
    """eqNN.tex: the equation as printed, its exact form, the verdict and its reason."""
    tag = _printed_tag(claim) if tags == "document" else None
    numbered = _printed_tag(claim) is not None
    lhs, rhs = written
    said = f" ({latex_prose(row.conditions)})" if row.conditions else ""
    parts = [f"% {row.id}: Eq. {row.equation} of the supplement to Bowers et al. 2010, as checked by "
             "whitenoise-verify; needs \\usepackage{whitenoise-verify}",
             r"\noindent\textit{As printed}" + said + ":",
             display(claim.statement.lhs, claim.statement.rhs, label=f"{label_of(claim.id)}:printed" if numbered
                     else None, tag=tag, numbered=numbered),
             r"\noindent\textit{Exact:}",
             display(lhs, rhs, numbered=False, breakable=True)]
    if claim.drops is not None:
        parts.append(r"\noindent\textit{How large $\omega$ must be:} the accumulated residual stays within "
                     r"$\varepsilon$ for every $|\omega| \geq \omega^*$, where")
        parts.append(display(sp.Symbol(r"\omega^*"), residual_threshold(*claim.drops), numbered=False,
                             breakable=True))
    parts.append(rf"\noindent\textbf{{{_verdict_words(row.verdict)}.}} {verdict_prose(row)}.")
    return "\n\n".join(parts) + "\n"


def snippet_name(claim_id: str, kind: str = "") -> str:
    """eq5 -> eq05.tex (eq05.formula.tex with kind 'formula'), eq11_sum -> eq11_sum.tex, runs_K10_real.tex."""
    match = re.fullmatch(r"eq(\d+)(.*)", claim_id)
    stem = f"eq{int(match.group(1)):02d}{match.group(2)}" if match else claim_id
    return f"{stem}.{kind}.tex" if kind else f"{stem}.tex"
