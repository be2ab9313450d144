"""Where a rounded statement is within its printed precision, decided exactly as inequalities in N.

A rounded statement lhs = rhs with precision p holds where |lhs - rhs| <= p.  On the
classes where d = lhs - rhs does not depend on omega (where d equals its large-omega
value L(N) identically: found by the complete procedure, so no class is missed) the
inequality is one in N alone.  For a difference c log(u) + b (a statement in dB,
c > 0) it reads exp((-p - b) / c) <= u <= exp((p - b) / c); with u(N) > 0 rational in
N and bounds 10^(s/t), it is u^t >= 10^s, a polynomial inequality decided exactly
(``nsets.at_most``).  Elsewhere the set of (omega, N) within the precision is a region,
not a union of classes: the result says so.
"""

from __future__ import annotations

import sympy as sp

from whitenoise_verify.derivations import identities
from whitenoise_verify.derivations.sets import nsets, procedure
from whitenoise_verify.derivations.sets.elements import Classes
from whitenoise_verify.derivations.sets.exact_set import EVERY_N, Alternative, ExactSet, NSet


def _log_parts(d: sp.Expr):
    """(c, u, b) with d = c log(u) + b, c and b numbers, or None."""
    logs = [f for f in d.atoms(sp.log) if f.free_symbols]
    if len(logs) != 1:
        return None
    (log_term,) = logs
    c = sp.expand(d).coeff(log_term)
    b = sp.expand(d - c * log_term)
    if b.free_symbols or c.free_symbols or not c.is_positive:
        return None
    return c, log_term.args[0], b


def _powers(bound: sp.Expr) -> tuple[sp.Expr, int]:
    """(bound^t, t) with bound^t rational, t as small as found (1 when bound is already rational)."""
    bound = sp.nsimplify(sp.simplify(bound))
    for t in range(1, 121):
        value = sp.simplify(bound**t)
        if value.is_Rational:
            return value, t
    raise ValueError(f"bound {bound} is not a rational power")


def _intersect(a: NSet | None, b: NSet | None, limit: int = 10**6) -> NSet | None:
    if a is None or b is None:
        return None
    if a.kind == "all":
        return b
    if b.kind == "all":
        return a
    if a.kind == "min" and b.kind == "min":
        return NSet("min", (max(a.values[0], b.values[0]),))
    start = max([v for s in (a, b) for v in s.values] + [1]) + 1
    finite = [n for n in range(1, start) if a.holds(n) and b.holds(n)]
    tail = a.holds(start) and b.holds(start) and a.kind != "only" and b.kind != "only"
    if not tail:
        return NSet("only", tuple(finite)) if finite else None
    missing = [n for n in range(1, start) if n not in finite]
    return NSet("except", tuple(missing)) if missing else EVERY_N


def _n_range(f: sp.Expr, low, high, n_symbol) -> NSet | None:
    """{N >= 1 : low <= f(N) <= high} for f rational in N, bounds rational or rational powers (f > 0 then)."""
    (low_t, t_low), (high_t, t_high) = _powers(low), _powers(high)
    above = nsets.at_most(low_t - f**t_low, n_symbol) if t_low > 1 else nsets.at_most(low - f, n_symbol)
    below = nsets.at_most(f**t_high - high_t, n_symbol) if t_high > 1 else nsets.at_most(f - high, n_symbol)
    return _intersect(above, below)


def within_precision(d: sp.Expr, omega: sp.Symbol, n_symbol: sp.Symbol, precision: float,
                     names=("omega",)) -> ExactSet:
    """Where |d| <= precision on the classes where d does not depend on omega, with N exact."""
    p = sp.nsimplify(precision)
    parts = _log_parts(d)
    if parts is not None:
        c, u, b = parts
        low, high = sp.exp((-p - b) / c), sp.exp((p - b) / c)
    else:
        u, low, high = d, -p, p
    limit = identities.large_omega_value(u)
    note = ("elsewhere |lhs - rhs| <= precision holds on a region of (omega, N) that is not a union of classes "
            "(not described)",)
    if limit is None or limit.has(omega):
        return ExactSet.of((), names, note)
    flat = procedure.exact_set(sp.expand(u - limit), omega, n_symbol, names)
    alternatives = []
    for a in flat.alternatives:
        if a.n.kind != "all" or not isinstance(a.elements[0], Classes) and a.elements[0] != "nonzero":
            continue
        n = _n_range(sp.cancel(limit), low, high, n_symbol) if limit.has(n_symbol) else (
            EVERY_N if sp.simplify(low - limit) <= 0 <= sp.simplify(high - limit) else None)
        if n is not None:
            alternatives.append(Alternative(a.elements, n))
    return ExactSet.of(alternatives, names, note)
