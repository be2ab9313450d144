"""The answer to "is the derivation right?": the verdicts counted, and what the document misses.

Everything here is computed from the rows (``report.rows``) and the claims: the
counts from the verdicts, the false statements split by whether their error reaches
the power spectrum, the exact sets and limits grouped as the verdicts give them.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from whitenoise_verify.derivations import identities
from whitenoise_verify.derivations.claims import claims
from whitenoise_verify.derivations.verdicts import (ASYMPTOTIC, EXACT, EXACT_UNDER_CONDITION, FALSE, ROUNDED, VERDICTS,
    witness)

ORDER = (EXACT, EXACT_UNDER_CONDITION, ASYMPTOTIC, FALSE, ROUNDED)
"""The verdicts from the best to the worst news, rounded last (it is about digits, not the derivation)."""

DOCUMENT_SECTIONS = ("1", "2", "2.1", "abstract")
"""The sections whose claims are the document's own statements (the rest go beyond it)."""


def document_rows(rows: list) -> list:
    return [r for r in rows if r.section in DOCUMENT_SECTIONS]


def counts(rows: list) -> dict[str, int]:
    """How many rows have each verdict, in the vocabulary's order."""
    return {v: sum(r.verdict == v for r in rows) for v in VERDICTS}


def _claim(claim_id: str):
    return next(c for c in claims() if c.id == claim_id)


def conjugation_only(claim_id: str) -> bool:
    """The printed statement is the complex conjugate of the true one: lhs = conj(rhs) identically.

    Such an error cannot reach P = |F|^2 / N, which is the same for F and its conjugate.
    """
    lhs, rhs = _claim(claim_id).sides()
    d = sp.expand(sp.sympify(lhs - sp.conjugate(rhs)).doit())
    return d == 0 or (identities.vanishes_off_zero(d) and identities.value_at_zero(d) == 0)


@dataclass(frozen=True)
class FalseStatements:
    matter: tuple  # rows whose error reaches the power spectrum
    conjugated: tuple  # rows false only by a complex conjugation


def false_statements(rows: list) -> FalseStatements:
    false = [r for r in document_rows(rows) if r.verdict == FALSE]
    conjugated = tuple(r for r in false if conjugation_only(r.id))
    return FalseStatements(tuple(r for r in false if r not in conjugated), conjugated)


def label(row) -> str:
    """How a reader names a claim: "Eq. 13"; "Eq. 19 (eq19_twice)" or "Sec. 2.1 (runs_K10_real)" where several share a place."""
    number = row.equation.strip("()")
    if row.section in ("1", "2") and number.isdigit():
        return f"Eq. {number}" if row.id == f"eq{number}" else f"Eq. {number} ({row.id})"
    return {"2.1": f"Sec. 2.1 ({row.id})", "abstract": f"the abstract ({row.id})"}.get(row.section, row.id)


def _listed(names: list[str]) -> str:
    """'A', 'A and B', 'A, B and C'."""
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def _failure(row) -> str:
    shown = witness(_claim(row.id))
    return f", {shown}" if shown else ""


def count_line(rows: list) -> str:
    """'The document's 37 statements: 10 exact, 16 exact under condition, ...'."""
    mine, beyond = document_rows(rows), len(rows) - len(document_rows(rows))
    counted = counts(mine)
    parts = ", ".join(f"{counted[v]} {v}" for v in ORDER if counted[v])
    more = f" ({beyond} more claims go beyond the document)" if beyond else ""
    return f"The document's {len(mine)} statements: {parts}{more}."


def false_line(rows: list) -> str:
    """'1 false statement that matters: Eq. 13, at ...', and the ones off only by a conjugation."""
    found = false_statements(rows)
    if not found.matter and not found.conjugated:
        return "No statement of the document is false as written."
    if found.matter:
        n = len(found.matter)
        items = "; ".join(f"{label(r)}{_failure(r)}" for r in found.matter)
        line = f"{n} false statement{'s' if n != 1 else ''} that matter{'s' if n == 1 else ''}: {items}"
    else:
        line = "No false statement that matters"
    if found.conjugated:
        names = _listed([label(r) for r in found.conjugated])
        verb = "is" if len(found.conjugated) == 1 else "are"
        line += (f" ({names} {verb} false too, but only by a complex conjugation, "
                 "which P = |F|^2 / N does not see)")
    return line + "."


def scientific_verdict(rows: list) -> list[str]:
    """The two lines that answer "is the derivation right?"."""
    return [count_line(rows), false_line(rows)]


def grouped(rows: list, verdict: str, key) -> list[tuple[str, list]]:
    """The document's rows with this verdict, grouped by ``key(row)`` in the order first met."""
    groups: dict[str, list] = {}
    for r in document_rows(rows):
        if r.verdict == verdict:
            groups.setdefault(key(r), []).append(r)
    return list(groups.items())


def unstated_sets(rows: list) -> list[tuple[str, list]]:
    """Exact under condition: the rows grouped by the set where they hold exactly (its LaTeX)."""
    return grouped(rows, EXACT_UNDER_CONDITION, lambda r: r.holds_on_latex)


def asymptotic_limits(rows: list) -> list[tuple[str, list]]:
    """Asymptotic only: the rows grouped by the limits in which they hold (in words)."""
    return grouped(rows, ASYMPTOTIC, lambda r: " and ".join(r.holds_under))


def rounded(rows: list) -> list:
    return [r for r in document_rows(rows) if r.verdict == ROUNDED]
