"""The symbolic half as text: a summary table of verdicts, the per-claim details, the verdict line."""

from __future__ import annotations

import textwrap

from whitenoise_verify.derivations.report import Row

NOWHERE = "—"


def holds_for(row: Row) -> str:
    """The "holds for" column: the one place that says what it shows, the exact set where the claim holds."""
    return row.holds_on if row.holds_exactly_on else NOWHERE


def _mark(row: Row) -> str:
    if row.matches:
        return "ok"
    return f"DIFFERS (recorded: {row.expected_verdict}, {row.expected_condition})"


def summary_table(rows: list[Row]) -> str:
    """One line per claim: id, equation, verdict, where it holds, ok or DIFFERS from the record."""
    columns = [("id", [r.id for r in rows]), ("eq.", [r.equation for r in rows]),
               ("verdict", [r.verdict for r in rows]), ("holds for", [holds_for(r) for r in rows])]
    widths = [max(len(head), *map(len, cells)) for head, cells in columns]
    head = "  ".join(f"{name:<{w}}" for (name, _), w in zip(columns, widths)) + "  as recorded"
    lines = [head, "-" * len(head)]
    for i, row in enumerate(rows):
        cells = "  ".join(f"{cells[i]:<{w}}" for (_, cells), w in zip(columns, widths))
        lines.append(f"{cells}  {_mark(row)}")
    return "\n".join(lines)


def _wrap(label: str, text: str) -> str:
    return textwrap.fill(text, width=100, initial_indent=f"  {label:<11}", subsequent_indent=" " * 13,
                         break_long_words=False)


def details(rows: list[Row]) -> str:
    """For each claim: the document's statement, its conditions, the rebuilt statement, the reason."""
    lines = []
    for r in rows:
        lines.append(f"{r.id}  (Eq. {r.equation}, section {r.section}): {r.verdict}")
        lines.append(_wrap("document", r.statement))
        if r.conditions:
            lines.append(_wrap("as said", r.conditions))
        lines.append(_wrap("rebuilt", r.rebuilt))
        if r.threshold:
            lines.append(_wrap("threshold", r.threshold))
        lines.append(_wrap("holds on", holds_for(r)))
        lines.append(_wrap("reason", r.reason))
        lines.append("")
    return "\n".join(lines)


def verdict_line(rows: list[Row]) -> str:
    bad = [r.id for r in rows if not r.matches]
    line = f"{len(rows) - len(bad)} of {len(rows)} verdicts as recorded"
    return line + (f"; differ: {', '.join(bad)}" if bad else "")


def text(rows: list[Row], verbose: bool = False) -> str:
    """The summary table and the verdict line; with ``verbose`` every claim's details between them."""
    parts = [summary_table(rows), ""]
    if verbose:
        parts.append(details(rows))
    parts.append(verdict_line(rows))
    return "\n".join(parts)


def markdown(rows: list[Row]) -> str:
    """The verdict table as the README shows it (the README's table is this output)."""
    escape = lambda text: text.replace("|", "\\|")  # noqa: E731
    lines = ["| id | Eq. | verdict | holds exactly for | reason |", "|---|---|---|---|---|"]
    lines += [f"| `{r.id}` | {r.equation} | {r.verdict} | {escape(holds_for(r))} | {escape(r.reason)} |" for r in rows]
    return "\n".join(lines) + "\n"
