"""derivation.tex: the verdicts summed up first, their table, then the walk through the document.

Also every snippet the ``latex`` command writes: per claim ``eqNN.formula.tex`` and
``eqNN.tex``, the table ``verdicts.tex`` and the style file ``whitenoise-verify.sty``.
The printed forms (``forms.written``) are derived once per derivation version and kept
in ``forms_cache`` beside the claims' forms.
"""

from __future__ import annotations

from whitenoise_verify.derivations import forms_cache, latex_notation, summary
from whitenoise_verify.derivations.claims import claims
from whitenoise_verify.derivations.latex import (TAGS, annotated_snippet, formula_snippet, inline_set,
    rebuilt_form, snippet_name)
from whitenoise_verify.derivations.prose import latex_prose
from whitenoise_verify.derivations.report import Row, in_workers, rows

_SECTIONS = {"1": "Using the 1D complex Fourier basis", "2": "Using the 1D real Fourier basis",
             "2.1": "Multiple experimental runs", "abstract": "The abstract's comparisons",
             "beyond": "Beyond the document: any orthonormal basis, and the torus"}
_MEANING = {
    "exact": r"for every real $\omega$ and every $N \geq 1$",
    "exact under condition": "exactly, but only on a set of frequencies the document does not name",
    "asymptotic only": r"nowhere exactly; only as $\omega \to \infty$ or as $N \to \infty$",
    "false as written": "fails inside the domain the document states for it",
    "rounded": "a number right to the digits printed",
}


def _written_one(index: int):
    claim = claims()[index]
    return claim.id, rebuilt_form(claim)


def written_forms(workers: int | None = None, tick=None) -> dict:
    """Every claim's rebuilt statement as (lhs, printed rhs): from the cache of this derivation, else derived.

    ``tick()`` is called once per claim (at once for cached ones).
    """
    cached = forms_cache.load("written")
    if cached is not None and set(cached) == {c.id for c in claims()}:
        for _ in cached:
            (tick or (lambda: None))()
        return cached
    found = dict(in_workers(_written_one, range(len(claims())), workers, tick))
    forms_cache.store(found, "written")
    return found


def term_count_table(written: dict | None = None) -> str:
    """For every claim, the rebuilt right side's terms: SymPy's expansion, and the printed form's.

    A Markdown table (docs/latex.md shows it; a test keeps the two equal): the expanded sum's
    terms, the printed form's terms at the top level, and all its terms with those inside
    brackets (``forms.form_size``).
    """
    from whitenoise_verify.derivations import forms

    written = written_forms() if written is None else written
    lines = ["| claim | expanded | printed, top level | printed, all terms |", "|---|---|---|---|"]
    for claim in claims():
        rhs = written[claim.id][1]
        expanded = forms.expanded_terms(claim.rebuilt().rhs)
        lines.append(f"| `{claim.id}` | {expanded} | {len(forms.form_terms(rhs))} | {forms.form_size(rhs)} |")
    return "\n".join(lines) + "\n"


def _breakable(identifier: str) -> str:
    """A claim id in typewriter type that may break after each underscore."""
    return r"\texttt{" + identifier.replace("_", r"\_\allowbreak{}") + "}"


def _limits(row: Row) -> str:
    if row.verdict == "rounded":
        return latex_prose(row.reason)
    words = [entry["in words"] for entry in row.limits]
    return latex_prose("; ".join(words)) if words else "---"


def verdict_table(table: list[Row]) -> str:
    """Every claim: id, equation, verdict, the exact set (math) and the limits; columns wrap, ids break."""
    column = r">{\raggedright\arraybackslash}p{%s\linewidth}"
    spec = "".join(column % w for w in ("0.17", "0.08", "0.12", "0.29", "0.20"))  # + 10 \tabcolsep: the line
    lines = [r"{\small", rf"\begin{{longtable}}{{{spec}}}",
             r"\textbf{claim} & \textbf{Eq.} & \textbf{verdict} & \textbf{holds exactly for} & "
             r"\textbf{otherwise, in the limit} \\ \hline \endhead"]
    for r in table:
        holds = inline_set(r.holds_on_latex) if r.holds_exactly_on else r"$\emptyset$"
        lines.append(rf"{_breakable(r.id)} & {latex_prose(r.equation)} & {r.verdict} & {holds} & {_limits(r)} \\")
    lines.append(r"\end{longtable}}")
    return "\n".join(lines) + "\n"


def _label(row: Row) -> str:
    """summary.label in LaTeX, the claim id in typewriter type."""
    text = latex_prose(summary.label(row))
    return text.replace(latex_prose(row.id), _breakable(row.id)) if row.id in summary.label(row) else text


def _labels(group: list[Row]) -> str:
    return ", ".join(_label(r) for r in group)


def _itemized(title: str, groups: list, shown) -> list[str]:
    """A paragraph with one item per group: its key (as ``shown`` prints it) and the claims in it."""
    if not groups:
        return []
    items = [rf"\item {shown(key)}: {_labels(group)}" for key, group in groups]
    return [rf"\paragraph{{{title}}}", r"\begin{itemize}", *items, r"\end{itemize}"]


def summary_section(table: list[Row]) -> str:
    """The verdicts counted, the false statements, and the sets and limits the document does not name."""
    mine = summary.document_rows(table)
    counted = summary.counts(mine)
    out = [r"\section*{Summary: is the derivation right?}",
           f"The document makes {len(mine)} statements that this suite checks (the table below has "
           f"{len(table) - len(mine)} more, beyond the document).",
           r"\begin{center}\begin{tabular}{rlp{0.55\linewidth}}",
           r"\textbf{statements} & \textbf{verdict} & \textbf{meaning} \\ \hline"]
    out += [rf"{counted[v]} & {v} & {_MEANING[v]} \\" for v in summary.ORDER if counted.get(v)]
    out.append(r"\end{tabular}\end{center}")
    out.append(r"\paragraph{False as written.} " + latex_prose(summary.false_line(table)))
    out += _itemized("Exact, but only on a set the document does not name.", summary.unstated_sets(table),
                     inline_set)
    out += _itemized("Only asymptotic: nowhere exact.", summary.asymptotic_limits(table), latex_prose)
    for r in summary.rounded(table):
        out.append(r"\paragraph{Rounded.} " + f"{_label(r)}: {latex_prose(r.reason)}.")
    return "\n".join(out) + "\n"


_PREAMBLE = r"""\documentclass[10pt]{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage{amsmath,amssymb}
\usepackage{longtable,array}
\allowdisplaybreaks
\renewcommand{\labelitemi}{$\bullet$}  %% the text bullet would need a bitmap font in a base TeX install
%(macros)s
\title{White noise: radial mean and anisotropy, the derivation checked}
\author{whitenoise-verify}
\date{}
\begin{document}
\maketitle
This document checks the supplement to Bowers, Wang, Wei and Maletz,
\emph{Parallel Poisson Disk Sampling with Spectrum Analysis on Surfaces} (SIGGRAPH Asia 2010).
The summary and the table of verdicts come first; then the walk through the document in its own
order: each equation as printed (numbered as in the document), its exact form (residual terms
included, valid for every real $\omega$ and every $N \geq 1$, grouped by powers of $N$), and the
verdict with its reason. Every formula is typeset by \texttt{sympy.latex} from the expressions the
checks use, \wvnotation; $R_m^n$ and $S_m^n$ are the document's expectations with the sum over $n$
samples and the prefactors $1/N$ and $1/N^2$ kept.
"""


def _place(row: Row) -> str:
    """Where in the document a claim sits: Eq.~7, Eq.~(16), Sec.~2.1, the abstract, 2D."""
    if row.section in ("1", "2"):
        words = row.equation.strip("()").split()  # "7", "16" or "after 7"
        return " ".join(words[:-1] + [f"Eq.~{words[-1]}"])
    return {"2.1": "Sec.~2.1", "abstract": "the abstract", "beyond": latex_prose(row.equation)}[row.section]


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
    return f"% produced by {listed}\n\\noindent\\textit{{Produced by}} {latex_prose(listed)}.\n"


def _package_version() -> str:
    from importlib import metadata

    try:
        return metadata.version("whitenoise-verify")
    except metadata.PackageNotFoundError:
        return "0"


def document(tags: str = "document", tick=None) -> tuple[str, dict[str, str]]:
    """derivation.tex, and the other files keyed by name (snippets, verdicts.tex, whitenoise-verify.sty).

    ``tick()`` is called twice per claim: as its verdict and as its printed form is done.
    """
    if tags not in TAGS:
        from whitenoise_verify.derivations.errors import InvalidArgument

        raise InvalidArgument(f"tags={tags!r} is not allowed; allowed: {', '.join(map(repr, TAGS))}")
    table = rows(tick=tick)
    written = written_forms(tick=tick)
    by_id = {c.id: c for c in claims()}
    table_tex = verdict_table(table)
    body = [_PREAMBLE % {"macros": latex_notation.definitions().rstrip()}, _provenance(), summary_section(table),
            "\\clearpage\n\\section*{All verdicts}\n" + table_tex, "\\section*{The derivation, step by step}"]
    files, section = {}, None
    for r in table:
        claim = by_id[r.id]
        if claim.section != section:
            section = claim.section
            body.append(f"\\subsection*{{{_SECTIONS[section]}}}")
        piece = annotated_snippet(r, claim, written[r.id], tags)
        body.append(f"\\subsubsection*{{{_breakable(r.id)} ({_place(r)})}}\n" + piece)
        files[snippet_name(r.id)] = piece
        files[snippet_name(r.id, "formula")] = formula_snippet(claim, written[r.id])
    files["verdicts.tex"] = table_tex
    files[f"{latex_notation.STYLE_NAME}.sty"] = latex_notation.style_file(_package_version())
    body.append("\\end{document}\n")
    return "\n".join(body), files
