"""The symbolic half as text: a summary table of verdicts, the per-claim details, the verdict lines.

The report ends with the scientific verdict (the document's statements counted by verdict,
the false ones that matter; ``derivations.summary``) and then the regression line (every
verdict as recorded, or which differ).  Everything fits ``columns.WIDTH`` columns unless
``width`` is None (``--wide``).
"""

from __future__ import annotations

from whitenoise_verify.commands import columns
from whitenoise_verify.derivations.report import Row

NOWHERE = "—"


def holds_for(row: Row) -> str:
    """The "holds for" column: the one place that says what it shows, the exact set where the claim holds."""
    return row.holds_on if row.holds_exactly_on else NOWHERE


def _mark(row: Row) -> str:
    if row.matches:
        return "ok"
    return f"DIFFERS (recorded: {row.expected_verdict}, {row.expected_condition})"


def summary_table(rows: list[Row], width: int | None = columns.WIDTH) -> str:
    """One line per claim (more where a cell wraps): id, equation, verdict, where it holds, ok or DIFFERS."""
    header = ["id", "eq.", "verdict", "holds for", "as recorded"]
    cells = [[r.id, r.equation, r.verdict, holds_for(r), _mark(r)] for r in rows]
    return "\n".join(columns.table(header, cells, width, wrap=(3, 4)))


def details(rows: list[Row], width: int | None = columns.WIDTH) -> str:
    """For each claim: the document's statement, its conditions, the rebuilt statement, the reason."""
    lines = []
    for r in rows:
        lines.append(f"{r.id}  (Eq. {r.equation}, section {r.section}): {r.verdict}")
        fields = [("document", r.statement), ("as said", r.conditions), ("rebuilt", r.rebuilt),
                  ("threshold", r.threshold), ("holds on", holds_for(r)), ("reason", r.reason)]
        lines += [columns.wrapped(f"  {label:<11}{value}", width, indent=" " * 11) for label, value in fields if value]
        lines.append("")
    return "\n".join(lines)


def verdict_line(rows: list[Row]) -> str:
    """The regression line: every verdict as recorded, or which differ."""
    bad = [r.id for r in rows if not r.matches]
    line = f"{len(rows) - len(bad)} of {len(rows)} verdicts as recorded"
    return line + (f"; differ: {', '.join(bad)}" if bad else "")


def science_lines(rows: list[Row], width: int | None = columns.WIDTH) -> str:
    """The scientific verdict: the document's statements counted by verdict, and the false ones that matter."""
    from whitenoise_verify.derivations.summary import scientific_verdict

    return columns.paragraph(scientific_verdict(rows), width)


def text(rows: list[Row], verbose: bool = False, width: int | None = columns.WIDTH) -> str:
    """The summary table, the details with ``verbose``, the scientific verdict, the regression line."""
    parts = [summary_table(rows, width), ""]
    if verbose:
        parts.append(details(rows, width))
    parts += [science_lines(rows, width), verdict_line(rows)]
    return "\n".join(parts)


def markdown(rows: list[Row]) -> str:
    """The verdict table as the README shows it (the README's table is this output)."""
    escape = lambda text: text.replace("|", "\\|")  # noqa: E731
    lines = ["| id | Eq. | verdict | holds exactly for | reason |", "|---|---|---|---|---|"]
    lines += [f"| `{r.id}` | {r.equation} | {r.verdict} | {escape(holds_for(r))} | {escape(r.reason)} |" for r in rows]
    return "\n".join(lines) + "\n"
