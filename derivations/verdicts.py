"""The one generic checker: a claim goes in, a verdict with its reason and exact set comes out.

A claim's printed statement lhs = rhs becomes d = lhs - rhs once its placeholders
(R_m^n, S_m^n, E[P], ...) are replaced by the exact closed forms.  The checker then
computes, from d itself, the set of frequencies where d vanishes identically in N
(``zeros.zero_set``), the set where it tends to 0 as N -> oo, and whether it tends to
0 as omega -> oo; the verdict follows from those sets and from the domain the document
states for the claim, if it states one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable

import mpmath
import sympy as sp

from whitenoise_verify.derivations import identities, sets, zeros
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.sets import procedure, rounding
from whitenoise_verify.derivations.model import K, N, n, omega, x

EXACT = "exact"
EXACT_UNDER_CONDITION = "exact under condition"
ASYMPTOTIC = "asymptotic only"
ROUNDED = "rounded"
FALSE = "false as written"
VERDICTS = (EXACT, EXACT_UNDER_CONDITION, ASYMPTOTIC, ROUNDED, FALSE)

OMEGA_TO_INFINITY = "omega -> oo"
"""A stated domain: the document's "for a sufficiently large omega"."""


@dataclass(frozen=True)
class Case:
    """A claim-specific alternative and the expressions that must all vanish for it to hold.

    For statements whose variables are not frequencies (Eq. 13's indices m, n) or that
    are checked by a computation of their own (Eq. 4's N-fold integral).
    """

    alternative: sets.Alternative
    reduce: Callable[[sp.Expr], list[sp.Expr]]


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
    ``stated_domain`` is where the document says the statement holds: None when it
    says nothing, ``OMEGA_TO_INFINITY``, or a set (union of alternatives).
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
    components: tuple[sp.Symbol, ...] = (omega,)
    names: tuple[str, ...] = ("omega",)
    stated_domain: object = None
    cases: tuple[Case, ...] | None = None
    checked_by: str = ""  # how a claim with its own cases is checked, for the reason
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

    def case_expressions(self, d: sp.Expr) -> list[list[sp.Expr]]:
        """For a claim with its own cases: the expressions each case needs to vanish (derived once)."""
        if "_case_expressions" not in self.__dict__:
            self.__dict__["_case_expressions"] = [case.reduce(d) for case in self.cases]
        return self.__dict__["_case_expressions"]

    def adopt(self, sides: tuple[sp.Expr, sp.Expr], case_expressions: list | None = None) -> None:
        """Take derived forms computed before (``forms_cache``) instead of deriving them again."""
        self.__dict__.setdefault("_exact_sides", tuple(sides))
        if case_expressions is not None:
            self.__dict__.setdefault("_case_expressions", case_expressions)


@dataclass(frozen=True)
class Verdict:
    claim_id: str
    verdict: str
    reason: str
    holds_under: tuple[str, ...]  # the exact set in words first (or the limit), then the limits
    holds_exactly_on: tuple[sets.Alternative, ...] = ()
    holds_on: str = "nowhere"
    holds_on_latex: str = r"\emptyset"
    limits: tuple[dict, ...] = ()
    witnesses: tuple[dict, ...] = ()
    classes_tried: int = 0  # 0: the complete procedure; else the bound of a bounded search (2D)
    unproved: tuple[str, ...] = ()
    names: tuple[str, ...] = ("omega",)  # the frequency components the set is over
    exact_set: sets.ExactSet | None = None
    within_precision: sets.ExactSet | None = None  # a rounded claim: where |lhs - rhs| <= its precision

    @property
    def set(self) -> sets.ExactSet:
        """Where the statement holds exactly: ``.words``, ``.latex``, ``.json``, ``.contains(omega, N)``."""
        return self.exact_set if self.exact_set is not None else sets.ExactSet.of(self.holds_exactly_on)


def _shown(value: object, width: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= width else text[: width - 4] + "...'"


# --- numbers for reasons -------------------------------------------------------------


def _digits6(x) -> str:
    return f"{x:.6g}" if isinstance(x, float) else mpmath.nstr(x, 6)


def _short(value) -> str:
    """A complex value (or an mpmath one beyond float64's range) with 6 digits."""
    if value != value:  # NaN: the printed form is 0/0 there
        return "undefined (0/0)"
    if abs(value.imag) > 1e-12 * max(1.0, abs(value.real)):
        return f"({_digits6(value.real)} {'+' if value.imag >= 0 else '-'} {_digits6(abs(value.imag))}j)"
    return _digits6(value.real)


def _evaluate(expr: sp.Expr, point: dict) -> complex | None:
    e = sp.sympify(expr).subs(point)
    if e.has(sp.nan, sp.zoo):
        return complex("nan")
    if e.free_symbols:
        return None
    euler = sp.Dummy("e")  # the cmath printer knows no e: it is passed in as a number
    f = sp.lambdify((euler,), e.subs(sp.E, euler), modules=zeros._MODULES)
    try:
        return complex(f(math.e))
    except (ZeroDivisionError, ValueError):
        return complex("nan")
    except OverflowError:  # beyond float64 (exp(710)): the value at 30 digits, not "undefined"
        value = sp.N(e, 30)
        return complex("nan") if value.has(sp.nan, sp.zoo, sp.oo, -sp.oo) else mpmath.mpc(*value.as_real_imag())


def witness(claim: Claim) -> str | None:
    """The first probe point where the printed statement and the exact one differ."""
    lhs, rhs = claim.sides()
    if (lhs - rhs).has(sp.Sum, sp.Indexed, sp.Integral):
        return None  # sums over unspecified samples have no value at a point
    for probe in claim.probes:
        point = {**_PROBE_DEFAULTS, **probe}
        left, right = _evaluate(lhs, point), _evaluate(rhs, point)
        if left is None or right is None:
            continue  # symbols other than the probe's (kappa, ...): no value to show
        if left != left or right != right or abs(left - right) > 1e-12 * (1 + abs(left) + abs(right)):
            shown = ", ".join(f"{k} = {v}" for k, v in probe.items() if (lhs - rhs).has(k)) or "every point"
            return f"at {shown}: left side {_short(left)}, right side {_short(right)}"
    return None


def _failure_points(claim: Claim, found: zeros.ZeroSet, limit: int = 6) -> tuple[dict, ...]:
    """A few of the points where the screen saw d != 0, for the JSON record."""
    out = []
    for values, n in found.failures[:limit]:
        out.append({**{name: v for name, v in zip(claim.names, values)}, "N": n})
    return tuple(out)


# --- the sets ------------------------------------------------------------------------


def _log_free(d: sp.Expr) -> sp.Expr:
    """c log(u) + b (b free of logs and symbols) vanishes exactly where u - exp(-b / c) does."""
    logs = [f for f in d.atoms(sp.log) if f.free_symbols]
    if len(logs) != 1:
        return d
    (log_term,) = logs
    c = d.coeff(log_term)
    rest = sp.expand(d - c * log_term)
    if rest.free_symbols or c.free_symbols:
        return d
    return log_term.args[0] - sp.exp(-rest / c)


def _case_set(claim: Claim, d: sp.Expr) -> sets.ExactSet:
    holding = [case.alternative for case, cases in zip(claim.cases, claim.case_expressions(d))
               if all(identities.vanishes_off_zero(e) for e in cases)]
    return sets.ExactSet.of(holding, claim.names)


@dataclass(frozen=True)
class _Findings:
    exact: sets.ExactSet
    bounded: zeros.ZeroSet | None  # the bounded search, where the complete procedure does not apply (2D)
    large_N: zeros.ZeroSet | None  # None: no N in d, or not computed
    large_omega: bool
    N_alone: bool  # omega-free d with lim_{N -> oo} d = 0


_FREE_N_TERMS = ("N where the statement holds only for the sample counts n <= N that exist (at N = 1 only n = 1): "
                 "the set takes n free")


def exact_set(d: sp.Expr, components: tuple[sp.Symbol, ...], names: tuple[str, ...]):
    """The set where d vanishes (and what it leaves out), with what a free sample count n leaves undecided."""
    found, bounded = _exact_set(d, components, names)
    if n in d.free_symbols and n not in components:  # R(n), S(n): n runs over 1..N, the procedure over every n
        found = sets.ExactSet.of(found.alternatives, names, (*found.leaves_out, _FREE_N_TERMS))
    return found, bounded


def _exact_set(d: sp.Expr, components: tuple[sp.Symbol, ...], names: tuple[str, ...]):
    """The set where d vanishes: the complete procedure in 1D, else the bounded search (and what it leaves out)."""
    if len(components) == 1:
        try:
            return procedure.exact_set(d, components[0], N, names), None
        except zeros.Unsupported:
            scaled = _through_a_product(d, components[0], names)
            if scaled is not None:
                return scaled, None
    found = zeros.zero_set(d, components, N)
    if sets.everywhere(found.alternatives):
        return sets.ExactSet.of(found.alternatives, names), found
    note = (f"classes r/q + Z with q > {found.max_q} and the other irrational points (the statement is outside the "
            f"complete procedure, e.g. a rate that is irrational or depends on N: only q <= {found.max_q} and some "
            f"irrational points were tried)")
    if len(components) == 2:
        slices = _torus_slices(d, components, names)
        if slices is not None:
            note = (f"points where both frequencies are special: classes r/q + Z with q <= {found.max_q} tried in "
                    "each, others not decided; curves tying omega_1 to omega_2 or to N not solved")
            return sets.ExactSet.of(slices + [a for a in found.alternatives], names, (note,)), found
    return sets.ExactSet.of(found.alternatives, names, (note,)), found


def _through_a_product(d: sp.Expr, component: sp.Symbol, names) -> sets.ExactSet | None:
    """When d depends on omega and a real x only through u = omega x (Eq. 1's exp(-2 pi i omega x)).

    For omega != 0, u runs over every real as x does, so d = 0 for every x exactly when g(u) = d
    vanishes identically (decided by the complete procedure in u); omega = 0 is the seam.
    """
    u = sp.Dummy("u", real=True)
    for x in sorted(d.free_symbols - {component, N}, key=sp.default_sort_key):
        if not x.is_real:
            continue
        g = sp.expand(sp.expand(d).subs(x, u / component))
        if g.has(component):
            continue
        try:
            everywhere = sets.everywhere(procedure.exact_set(g, u, N).alternatives)
        except zeros.Unsupported:
            return None
        at_zero = sp.sympify(d).subs(component, 0).doit()
        zero = not at_zero.has(sp.nan, sp.zoo) and sp.simplify(at_zero) == 0
        alternatives = [(sets.ANY if zero else sets.NONZERO,)] if everywhere else ([(sets.ZERO,)] if zero else [])
        return sets.ExactSet.of(alternatives, names)
    return None


def _torus_slices(d: sp.Expr, components, names):
    """Every set omega_1 in S x (omega_2 any), and the mirror: the complete procedure with the other free."""
    out = []
    for k, c in enumerate(components):
        other = components[1 - k]
        try:
            free = procedure.exact_set(d, c, N, (names[k],), components)
            d0 = sp.sympify(d).subs(other, 0).doit()
            at_zero = None if d0.has(sp.nan, sp.zoo) else procedure.exact_set(d0, c, N, (names[k],), components)
        except zeros.Unsupported:
            return None
        for piece, fill in ((free, sets.NONZERO), (at_zero, sets.ZERO)):
            for a in (piece.alternatives if piece is not None else ()):
                if a.complete:
                    elements = (a.elements[0], fill) if k == 0 else (fill, a.elements[0])
                    out.append(sets.Alternative(elements, a.n))
    return out


def _findings(claim: Claim, d: sp.Expr) -> _Findings:
    if claim.cases is not None:
        return _Findings(_case_set(claim, d), None, None, False, False)
    target = _log_free(d)
    exact, bounded = exact_set(target, claim.components, claim.names)
    if sets.everywhere(exact.alternatives):
        return _Findings(exact, bounded, None, False, False)
    frequency_free = not (d.free_symbols & set(claim.components))
    large_omega = (len(claim.components) == 1 and not frequency_free
                   and _is_zero(identities.large_omega_value(d)))
    if frequency_free:
        return _Findings(exact, bounded, None, large_omega, _is_zero(identities.large_N_value(d)))
    large_N = None
    if target.has(N) and not target.has(sp.log):
        large_N = zeros.large_N_set(target, claim.components, N)
    return _Findings(exact, bounded, large_N, large_omega, False)


def _is_zero(value) -> bool:
    return value is not None and not identities.numerically_nonzero(value) and sp.simplify(value) == 0


# --- the verdict -----------------------------------------------------------------------


def _tried(claim: Claim, found: _Findings) -> str:
    if claim.cases is not None:
        return claim.checked_by
    if found.bounded is not None:
        return (f"every other class r/q + Z with q <= {found.bounded.max_q} and the irrational points tried fail"
                if found.bounded.max_q else "")
    if found.exact.complete:
        return "every other omega and N proved to fail"
    return "every other rational and irrational class proved to fail"


def _holding(exact: sets.ExactSet) -> tuple:
    """The alternatives that are conditions (a relation between omega and N is not one)."""
    return tuple(a for a in exact.alternatives if not any(isinstance(e, sets.Relation) for e in a.elements))


def check(claim: Claim) -> Verdict:
    """Decide the claim from the sets where it holds exactly and in the limits.

    ``claim`` is a ``Claim``: one of ``claims()``, or a user's statement made one by
    ``derivations.statements.user_claim(text, basis)``.  A statement as text goes to
    ``whitenoise_verify.check(text, basis)``, which reads it and calls this.
    """
    if not isinstance(claim, Claim):
        hint = (" (a statement as text: whitenoise_verify.check(text, basis='complex'), or "
                "derivations.statements.user_claim(text, basis) for its Claim)" if isinstance(claim, str) else "")
        raise InvalidArgument(f"claim={_shown(claim)} is not a Claim; check takes one of claims(){hint}")
    d = sp.expand(claim.difference().doit(), log=False)
    found = _findings(claim, d)
    names = claim.names
    exact = found.exact
    exact_set = exact.alternatives
    words, latex = exact.words, exact.latex
    bounded = found.bounded
    record = dict(holds_exactly_on=exact_set, holds_on=words, holds_on_latex=latex, names=tuple(names),
                  witnesses=_failure_points(claim, bounded) if bounded else (),
                  classes_tried=bounded.max_q if bounded else 0,
                  unproved=bounded.unproved if bounded else (), exact_set=exact)
    if sets.everywhere(exact_set):
        how = f" ({claim.checked_by})" if claim.checked_by else ""
        return Verdict(claim.id, EXACT, f"holds for {words}{how}", (words,), **record)
    within = _within_precision(claim, d)
    record["within_precision"] = within
    shown = witness(claim)
    fails = f"; fails {shown}" if shown else ""
    if bounded is not None and bounded.unproved:
        fails += f"; looks 0 but is not proved at: {'; '.join(bounded.unproved)}"
    if exact.leaves_out:
        fails += f"; not decided: {'; '.join(exact.leaves_out)}"
    limits = _limit_records(claim, found, exact_set)
    limit_words = [entry["in words"] for entry in limits]
    record["limits"] = tuple(limits)
    tried = _tried(claim, found)
    holding = _holding(exact)
    # "nowhere" is a theorem only where the set leaves nothing undecided (the bounded search, a free n,
    # a statement outside the procedure all leave something out); else it is what was not found
    proved = not exact.leaves_out
    nowhere = "exactly nowhere" if proved else "exactly at no point found"
    domain = claim.stated_domain
    if domain is not None and domain != OMEGA_TO_INFINITY and not sets.within(domain, exact_set):
        where = sets.words(domain, names)
        holds = f"holds exactly for {words}" if exact_set else f"holds {nowhere}"
        reason = f"false as written: fails inside its stated domain ({where}){fails}; {holds}"
        return Verdict(claim.id, FALSE, reason, (words,) if exact_set else (), **record)
    if domain == OMEGA_TO_INFINITY and not found.large_omega and not holding:
        reason = f"false as written: does not hold even as omega -> oo{fails}"
        return Verdict(claim.id, FALSE, reason, (words,) if exact_set else (), **record)
    if holding:
        also = f", and {' and '.join(limit_words)}" if limit_words else ""
        note = f" ({tried})" if tried else ""
        reason = f"holds exactly for {words}{note}{also}{fails}"
        return Verdict(claim.id, EXACT_UNDER_CONDITION, reason, (words, *limit_words), **record)
    exactly = f"exactly: {words}" if exact_set else nowhere
    if within is not None and within.alternatives:
        fails += f"; within the printed precision +-{claim.precision} exactly for {within.words}"
    if limit_words:
        note = f" ({tried})" if tried else ""
        reason = f"holds {' and '.join(limit_words)}; {exactly}{note}{fails}"
        return Verdict(claim.id, ASYMPTOTIC, reason, tuple(limit_words), **record)
    if claim.precision is not None:
        for where, value in _rounding_candidates(d):
            if abs(float(sp.N(value))) <= claim.precision:
                reason = f"off by {_short(complex(sp.N(value)))} ({where}), within the printed precision +-{claim.precision}"
                if within is not None and within.alternatives:
                    reason += f"; within it exactly for {within.words} (elsewhere a region, not described)"
                return Verdict(claim.id, ROUNDED, reason, (where,), **record)
    # A relation between omega and N is not a condition, but its points are not "nowhere".
    where = (f"under no condition and in no limit; exactly: {words}" if exact_set else
             "nowhere, exactly or in a limit" if proved else "in no limit, and exactly at no point found")
    return Verdict(claim.id, FALSE, f"holds {where} ({tried}){fails}", (), **record)


def _within_precision(claim: Claim, d: sp.Expr) -> sets.ExactSet | None:
    """Where a claim with a printed precision is within it (1D: decided exactly on classes, in N)."""
    if claim.precision is None or len(claim.components) != 1:
        return None
    try:
        return rounding.within_precision(d, claim.components[0], N, claim.precision, claim.names)
    except (zeros.Unsupported, ValueError):
        return None


def _limit_records(claim: Claim, found: _Findings, exact_set) -> list[dict]:
    """The limits in which d -> 0 that say more than the exact set does."""
    out = []
    generic = any(all(e in (sets.ANY, sets.NONZERO) for e in a.elements) and a.n.kind == "all" for a in exact_set)
    if found.large_omega and not generic:
        out.append({"limit": "omega -> oo", "in words": "elsewhere in the limit omega -> oo" if exact_set
                    else "in the limit omega -> oo", "holds_on": [["any"]]})
    if found.N_alone:
        out.append({"limit": "N -> oo", "in words": "as N -> oo", "holds_on": [["any"] * len(claim.names)]})
    limit = found.large_N
    if limit is not None and limit.alternatives and not sets.within(limit.alternatives, exact_set):
        where = sets.words(limit.alternatives, claim.names)
        if limit.exceptions:
            where += f", except {sets.words(limit.exceptions, claim.names)}"
        out.append({"limit": "N -> oo", "in words": f"as N -> oo for {where}",
                    "holds_on": sets.as_json(limit.alternatives), "except": sets.as_json(limit.exceptions)})
    return out


_j = sp.Symbol("j", integer=True)
_k = sp.Symbol("k", integer=True, nonzero=True)


def _rounding_candidates(d: sp.Expr):
    """Limit values of d as N -> oo at nonzero integer and at half-integer omega (and N alone)."""
    if not d.has(omega):
        value = identities.large_N_value(d)
        if value is not None and not value.free_symbols:
            yield "N -> oo", value
        return
    for where, at in (("N -> oo for 2 omega a nonzero integer", [_k, _j + sp.Rational(1, 2)]),
                      ("N -> oo for omega a nonzero integer", [_k]),
                      ("N -> oo for 2 omega an odd integer", [_j + sp.Rational(1, 2)])):
        values = [identities.large_N_value(d.subs(omega, w)) for w in at]
        if all(v is not None and not v.free_symbols for v in values) and len(set(values)) == 1:
            yield where, values[0]


__all__ = ["ASYMPTOTIC", "Case", "Claim", "EXACT", "EXACT_UNDER_CONDITION", "FALSE", "OMEGA_TO_INFINITY",
           "PROBES", "ROUNDED", "VERDICTS", "Verdict", "check", "witness"]
