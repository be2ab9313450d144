"""Every claim checked and compared with its recorded expectation, as plain rows.

The expected verdicts live in ``claims/expected_verdicts.json``, reviewed by hand
against the document; a verdict or condition that changes makes its row fail.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from importlib import resources

import sympy as sp

from .claims import claims
from .quantities import residual_threshold
from .verdicts import Claim, check


@dataclass(frozen=True)
class Row:
    id: str
    equation: str
    section: str
    statement: str
    rebuilt: str
    conditions: str
    verdict: str
    reason: str
    holds_under: tuple[str, ...]
    expected_verdict: str | None
    expected_condition: str | None
    statement_latex: str
    rebuilt_latex: str
    threshold: str | None  # how large omega must be for a dropped residual to stay below epsilon

    @property
    def matches(self) -> bool:
        condition = self.holds_under[0] if self.holds_under else None
        return self.verdict == self.expected_verdict and condition == self.expected_condition

    def as_json(self) -> dict:
        return {**asdict(self), "holds_under": list(self.holds_under), "matches": self.matches}


def expected_verdicts() -> dict[str, dict]:
    text = resources.files("derivations.claims").joinpath("expected_verdicts.json").read_text()
    return json.loads(text)


def _equation_text(eq: sp.Eq) -> str:
    return f"{sp.sstr(eq.lhs)} = {sp.sstr(eq.rhs)}"


def _equation_latex(eq: sp.Eq) -> str:
    return f"{sp.latex(eq.lhs)} = {sp.latex(eq.rhs)}"


def _threshold(claim: Claim) -> str | None:
    if claim.drops is None:
        return None
    bound = residual_threshold(*claim.drops)
    return f"|accumulated residual| <= epsilon for every |omega| >= {sp.sstr(bound)}"


def row(claim: Claim, expected: dict[str, dict]) -> Row:
    verdict = check(claim)
    rebuilt = claim.rebuilt()
    record = expected.get(claim.id, {})
    return Row(
        id=claim.id,
        equation=claim.equation,
        section=claim.section,
        statement=_equation_text(claim.statement),
        rebuilt=_equation_text(rebuilt),
        conditions=claim.conditions,
        verdict=verdict.verdict,
        reason=verdict.reason,
        holds_under=verdict.holds_under,
        expected_verdict=record.get("verdict"),
        expected_condition=record.get("condition"),
        statement_latex=_equation_latex(claim.statement),
        rebuilt_latex=_equation_latex(rebuilt),
        threshold=_threshold(claim),
    )


def rows() -> list[Row]:
    expected = expected_verdicts()
    return [row(c, expected) for c in claims()]
