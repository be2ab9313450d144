"""The one generic checker: a claim goes in, a verdict with its reason comes out.

A claim's printed statement lhs = rhs becomes d = lhs - rhs once its placeholders
(R_m^n, S_m^n, E[P], ...) are replaced by the exact closed forms.  The checker then
asks, broadest first, under which condition d vanishes identically, and in which
limit it tends to zero; the first answer that holds is the verdict.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable

import mpmath
import sympy as sp

from . import identities
from .model import K, N, omega, x

EXACT = "exact"
EXACT_UNDER_CONDITION = "exact under condition"
ASYMPTOTIC = "asymptotic only"
ROUNDED = "rounded"
FALSE = "false as written"
VERDICTS = (EXACT, EXACT_UNDER_CONDITION, ASYMPTOTIC, ROUNDED, FALSE)


@dataclass(frozen=True)
class Regime:
    """A condition or limit under which a difference d may vanish.

    ``reduce`` returns the expressions that must all vanish (exact regimes), or the
    limit value of d, None when it does not exist (limit regimes).
    """

    condition: str
    kind: str  # "exact" or "limit"
    reduce: Callable[[sp.Expr], object]
    generic: bool = False  # an exact regime that includes non-integer omega: no limit is news then
    implied_by: tuple[str, ...] = ()  # exact regimes that make this limit regime no news


_k = sp.Symbol("k", integer=True, nonzero=True)
_j = sp.Symbol("j", integer=True)


def _at_residues(denominator: int) -> Callable[[sp.Expr], list[sp.Expr]]:
    """d at omega = j + r/denominator for every residue r, and at omega = k != 0 for r = 0.

    Each residue class is substituted on its own: SymPy 1.14 evaluates sinc(pi k/2) for
    an integer k as if k were odd, so omega = k/2 in one piece would give wrong zeros.
    """

    def reduce(d: sp.Expr) -> list[sp.Expr]:
        cases = [d.subs(omega, _k)]
        cases += [d.subs(omega, _j + sp.Rational(r, denominator)) for r in range(1, denominator)]
        return cases

    return reduce


def _large_N_at(substitute: Callable[[sp.Expr], list[sp.Expr]]) -> Callable[[sp.Expr], object]:
    """The common limit N -> oo of d over every case of ``substitute``, None if there is none."""

    def reduce(d: sp.Expr) -> object:
        cases = substitute(d)
        # Cheap screen: cases whose values at N = 10^12 differ by more than 1e-6 cannot
        # share a limit (our expressions converge like a power of 1/N).
        far = [identities.sample_value(case, {N: sp.Integer(10) ** 12}) for case in cases]
        if any(v is None for v in far) or max(far) - min(far) > 1e-6:
            return None
        values = []
        for case in cases:
            values.append(identities.large_N_value(case))
            if values[-1] is None or values[-1] != values[0]:
                return None
        return values[0]

    return reduce


OMEGA_REGIMES: tuple[Regime, ...] = (
    Regime("every real omega", "exact", lambda d: [d, identities.value_at_zero(d)], generic=True),
    Regime("omega != 0", "exact", lambda d: [d], generic=True),
    Regime("4 omega a nonzero integer", "exact", _at_residues(4)),
    Regime("2 omega a nonzero integer", "exact", _at_residues(2)),
    Regime("omega a nonzero integer", "exact", _at_residues(1)),
    Regime("omega -> oo", "limit", identities.large_omega_value),
    # Only for statements free of omega: at a fixed non-integer omega every anisotropy tends
    # to 0 with N, so "N -> oo" alone would make any comparison of anisotropies hold there.
    Regime("N -> oo", "limit", lambda d: None if d.has(omega) else identities.large_N_value(d)),
    Regime("N -> oo at 2 omega a nonzero integer", "limit", _large_N_at(_at_residues(2)),
           implied_by=("4 omega a nonzero integer", "2 omega a nonzero integer", "N -> oo")),
    Regime("N -> oo at nonzero integer omega", "limit", _large_N_at(_at_residues(1)),
           implied_by=("4 omega a nonzero integer", "2 omega a nonzero integer", "omega a nonzero integer",
                       "N -> oo", "N -> oo at 2 omega a nonzero integer")),
)

# Points at which a failing statement is shown failing (the first where d != 0).
PROBES = (
    {omega: sp.Rational(3, 10), N: 4},
    {omega: sp.Rational(1, 2), N: 4},
    {omega: sp.Integer(1), N: 4},
    {omega: sp.Integer(0), N: 4},
)
_PROBE_DEFAULTS = {x: sp.Rational(1, 4), K: 10}


@dataclass(frozen=True)
class Claim:
    """One statement of the document, held as data.

    ``statement`` is the document's equation as printed (typed in: it is what is under
    test); ``given`` holds what the document says its auxiliary symbols are (Delta_rem
    by Eq. 6, or 0 where it is "ignored"); ``exact`` replaces the remaining
    placeholders with the rebuilt closed forms; ``rebuilt`` is the exact statement.
    """

    id: str
    equation: str
    section: str
    statement: sp.Eq
    conditions: str
    exact: Callable[[sp.Expr], sp.Expr]
    rebuilt: Callable[[], sp.Eq]
    given: dict = field(default_factory=dict)
    precision: float | None = None  # half a unit of the last printed digit, for rounded numbers
    regimes: tuple[Regime, ...] = OMEGA_REGIMES
    probes: tuple[dict, ...] = PROBES
    drops: tuple[str, str] | None = None  # (basis, moment) whose residual the statement drops

    @cached_property
    def _exact_sides(self) -> tuple[sp.Expr, sp.Expr]:
        return tuple(self.exact(side.subs(self.given)) for side in (self.statement.lhs, self.statement.rhs))

    def sides(self) -> tuple[sp.Expr, sp.Expr]:
        """Both sides of the printed statement with its placeholders made exact."""
        return self._exact_sides

    def difference(self) -> sp.Expr:
        lhs, rhs = self.sides()
        return lhs - rhs


@dataclass(frozen=True)
class Verdict:
    claim_id: str
    verdict: str
    reason: str
    holds_under: tuple[str, ...]


def _vanishes(regime: Regime, d: sp.Expr) -> tuple[bool, object]:
    reduced = regime.reduce(d)
    if regime.kind == "exact":
        return all(identities.vanishes_off_zero(case) for case in reduced), None
    return reduced is not None and not identities.numerically_nonzero(reduced) and sp.simplify(reduced) == 0, reduced


def _numeric(value: sp.Expr) -> str:
    v = sp.N(value, 6)
    if v.has(sp.nan) or v.has(sp.zoo) or not v.is_number:
        return "undefined (0/0)" if v.has(sp.nan) else str(v)
    return mpmath.nstr(mpmath.mpmathify(complex(v) if v.has(sp.I) else float(v)), 6)


def witness(claim: Claim) -> str | None:
    """The first probe point where the printed statement and the exact one differ."""
    lhs, rhs = claim.sides()
    for probe in claim.probes:
        point = {**_PROBE_DEFAULTS, **probe}
        d = sp.N((lhs - rhs).subs(point), 30)
        if d.has(sp.Sum, sp.Indexed):
            continue  # sums over unspecified samples have no value at a point
        if d.has(sp.nan) or (d.is_number and abs(complex(d)) > 1e-20):
            where = ", ".join(f"{k} = {v}" for k, v in probe.items() if (lhs - rhs).has(k)) or "every point"
            return f"at {where}: left side {_numeric(lhs.subs(point))}, right side {_numeric(rhs.subs(point))}"
    return None


def check(claim: Claim) -> Verdict:
    """Decide the claim: the broadest exact regime in which it holds, else its limits."""
    d = sp.expand(claim.difference())
    exact = [r for r in claim.regimes if r.kind == "exact"]
    broadest = next((r for r in exact if _vanishes(r, d)[0]), None)
    if broadest is not None and broadest is exact[0]:
        return Verdict(claim.id, EXACT, f"holds for {broadest.condition}", (broadest.condition,))
    limits = [(r, *_vanishes(r, d)) for r in claim.regimes if r.kind == "limit"]
    holding = {r.condition for r, ok, _ in limits if ok} | ({broadest.condition} if broadest else set())
    in_limit = [
        r.condition for r, ok, _ in limits
        if ok and not (broadest is not None and broadest.generic) and not holding & set(r.implied_by)
    ]
    shown = witness(claim)
    fails = f"; fails {shown}" if shown else ""
    if broadest is not None:
        also = f", otherwise only as {' and as '.join(in_limit)}" if in_limit else ""
        reason = f"holds exactly for {broadest.condition}{also}{fails}"
        return Verdict(claim.id, EXACT_UNDER_CONDITION, reason, (broadest.condition, *in_limit))
    if in_limit:
        return Verdict(claim.id, ASYMPTOTIC, f"holds only as {' and as '.join(in_limit)}{fails}", tuple(in_limit))
    if claim.precision is not None:
        candidates = [(r.condition, v) for r, ok, v in limits if v is not None and not v.free_symbols]
        if not d.free_symbols:
            candidates.append(("every point", d))
        for where, value in candidates:
            if abs(float(sp.N(value))) <= claim.precision:
                reason = f"off by {_numeric(value)} ({where}), within the printed precision +-{claim.precision}"
                return Verdict(claim.id, ROUNDED, reason, (where,))
    return Verdict(claim.id, FALSE, f"holds under none of the conditions tried{fails}", ())
