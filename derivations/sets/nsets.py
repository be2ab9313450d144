"""The N where a statement holds: positive integer roots of a polynomial in N, and inequalities in N.

A statement is an identity in N >= 1 too.  Where a factor h(N) divides the difference
for every omega, the statement holds at the positive integer roots of h (found over Q:
FLINT's integer roots of the polynomial with denominators cleared).  A rounded
statement |f(N)| <= p is decided exactly as two polynomial inequalities: beyond the
largest real root of each, its sign is its leading coefficient's, and below, each
integer N is evaluated exactly, so the answer is N >= N0 (N0 stated exactly), a
finite set, or every N but a finite set.
"""

from __future__ import annotations

import math

import flint
import sympy as sp

from whitenoise_verify.derivations.sets.exact_set import EVERY_N, NSet, only


def positive_integer_roots(p: sp.Poly) -> tuple[int, ...]:
    """The roots N >= 1 of a univariate polynomial over Q or Q(i) (its rational part for Q(i))."""
    if p.is_zero:
        raise ValueError("the zero polynomial vanishes at every N")
    if p.degree() <= 0:
        return ()
    K = p.get_domain()
    parts = [p]
    if not K.is_QQ:
        coeffs = [K.to_sympy(c) for c in p.rep.to_list()]
        parts = [sp.Poly([sp.re(c) for c in coeffs], p.gen, domain=sp.QQ),
                 sp.Poly([sp.im(c) for c in coeffs], p.gen, domain=sp.QQ)]
        if any(not sp.sympify(c).is_real and not (sp.re(c).is_Rational and sp.im(c).is_Rational) for c in coeffs):
            return _numeric_candidates(p)
    common = None
    for part in parts:
        if part.is_zero:
            continue
        common = part if common is None else common.gcd(part)
    if common is None or common.degree() <= 0:
        return ()
    integer = common.clear_denoms()[1]
    poly = flint.fmpz_poly([int(c) for c in reversed(integer.all_coeffs())])
    return tuple(sorted(int(r) for r, _ in poly.roots() if r >= 1))


def _numeric_candidates(p: sp.Poly) -> tuple[int, ...]:
    """Positive integers N with p(N) = 0 exactly, for coefficients in an algebraic field."""
    K = p.get_domain()
    bound = 1 + max((abs(complex(sp.N(K.to_sympy(c) / K.to_sympy(p.LC())))) for c in p.rep.to_list()[1:]),
                    default=0)
    return tuple(n for n in range(1, int(bound) + 2) if not p.eval(n))


def n_set(polys_in_N: list[sp.Poly]) -> NSet | None:
    """Where every polynomial of the list vanishes, over N >= 1: EVERY_N, only(...), or None (nowhere)."""
    live = [p for p in polys_in_N if not p.is_zero]
    if not live:
        return EVERY_N
    common = live[0]
    for p in live[1:]:
        common = common.gcd(p)
    roots = positive_integer_roots(common)
    return only(*roots) if roots else None


def at_most(f: sp.Expr, n_symbol: sp.Symbol) -> NSet | None:
    """The N >= 1 with f(N) <= 0, for f rational in N; None where there is none.

    f = u / v: f <= 0 exactly where u v <= 0 (v != 0).  Beyond the largest real root of
    u v the sign is that of its leading coefficient; below, every integer is evaluated.
    """
    u, v = sp.fraction(sp.cancel(sp.together(f)))
    product = sp.Poly(sp.expand(u * v), n_symbol)
    if product.is_zero:
        return EVERY_N
    top = max((float(hi) for (lo, hi), _ in product.intervals()), default=0.0)
    limit = max(1, math.ceil(top) + 1)
    good = [n for n in range(1, limit + 1) if product.eval(n) <= 0 and sp.Poly(v, n_symbol).eval(n) != 0]
    beyond = product.LC() < 0 or product.degree() == 0 and product.LC() <= 0
    if beyond:
        # every N > limit holds; the smallest N0 with every N >= N0 holding:
        n0 = limit + 1
        while n0 - 1 in good:
            n0 -= 1
        rest = [n for n in good if n < n0]
        return NSet("min", (n0,)) if not rest else _min_and(n0, rest)
    return only(*good) if good else None


def _min_and(n0: int, rest: list[int]) -> NSet:
    missing = [n for n in range(1, n0) if n not in rest]
    return NSet("except", tuple(missing)) if missing else EVERY_N
