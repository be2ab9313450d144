"""Text that fits a terminal: tables whose long columns wrap, and prose lines wrapped with a hanging indent.

Every report prints at most ``WIDTH`` columns by default; ``--wide`` (width None) prints each
row and sentence on one line, as a log or a wide terminal may want.
"""

from __future__ import annotations

import textwrap

WIDTH = 100
"""Columns of every text report unless --wide."""

_NARROWEST = 12  # a wrapping column is never made narrower than this
_GAP = "  "
_KEPT = "\u00a0=\u00a0"  # a no-break space is not whitespace to textwrap


def wrapped(line: str, width: int | None = WIDTH, indent: str = "    ") -> str:
    """One line of prose within ``width`` columns, continued with its own indent plus ``indent``."""
    if width is None or len(line) <= width:
        return line
    lead = line[: len(line) - len(line.lstrip())]
    kept = line.strip().replace(" = ", _KEPT)  # "N = 1024" stays on one line
    # a word longer than a line (a long monomial of an expression) is cut: the line must fit
    filled = textwrap.fill(kept, width=width, initial_indent=lead, subsequent_indent=lead + indent,
                           break_long_words=True, break_on_hyphens=False)
    return filled.replace(_KEPT, " = ")


def paragraph(lines: list[str], width: int | None = WIDTH) -> str:
    return "\n".join(wrapped(line, width) for line in lines)


def _widths(header: list[str], rows: list[list[str]], width: int | None, wrap: tuple[int, ...]) -> list[int]:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    if width is None:
        return widths
    while sum(widths) + len(_GAP) * (len(widths) - 1) > width:
        shrinkable = [i for i in wrap if widths[i] > max(_NARROWEST, len(header[i]))]
        if not shrinkable:
            break  # as narrow as the columns go: the table stays wider than asked
        widest = max(shrinkable, key=lambda i: widths[i])
        widths[widest] -= 1
    return widths


def table(header: list[str], rows: list[list[str]], width: int | None = WIDTH, wrap: tuple[int, ...] = ()) -> list[str]:
    """A header, a rule and the rows; the columns in ``wrap`` wrap onto further lines to fit ``width``."""
    widths = _widths(header, rows, width, wrap)

    def lines_of(cells: list[str]) -> list[str]:
        parts = [textwrap.wrap(c, w, break_long_words=False, break_on_hyphens=False) or [""] if i in wrap else [c]
                 for i, (c, w) in enumerate(zip(cells, widths))]
        height = max(len(p) for p in parts)
        out = []
        for k in range(height):
            row = [(p[k] if k < len(p) else "") for p in parts]
            out.append(_GAP.join(f"{c:<{w}}" for c, w in zip(row, widths)).rstrip())
        return out

    head = lines_of(header)
    rule = "-" * (sum(widths) + len(_GAP) * (len(widths) - 1))
    return [*head, rule, *(line for r in rows for line in lines_of(r))]
