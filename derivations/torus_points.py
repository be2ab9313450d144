"""Distances between N uniform points on the unit torus: the exact references of psa's spatial statistics.

The torus distance of x and y is the Euclidean distance to the nearest image of y, so
the points within r of x form the disc of radius r clipped to the unit square centred
at x.  Its area A(r) is the probability that one uniform point lies within r of a given
one, and everything below follows from it:

* nearest neighbour: the other N - 1 points are independent, so P(d_NN > r) = (1 - A(r))^(N-1)
  and E d_NN = int_0^(sqrt 2 / 2) (1 - A(r))^(N-1) dr; the part r <= 1/2, where
  A = pi r^2, is an incomplete beta function; the corner part r in (1/2, sqrt 2 / 2),
  weighed by (1 - pi/4)^(N-1) or less, has no closed form and is left as an integral.
* pair correlation: the number of pairs at a distance in [r0, r1) has mean M p and
  variance M p (1 - p), M = N(N-1)/2, p = A(r1) - A(r0): two pairs sharing a point are
  independent (the triple integral over the torus factors, by translation invariance),
  two disjoint pairs are too.

SymPy only; ``numeric.pointsets.psa_reference`` evaluates these.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.model import N

r = sp.Symbol("r", positive=True)
"""A distance on the torus."""
_u = sp.Symbol("u", positive=True)
_t = sp.Symbol("t", positive=True)
HALF = sp.Rational(1, 2)
CORNER = sp.sqrt(2) / 2
"""The largest torus distance (half the diagonal)."""


@cache
def disc_area() -> sp.Piecewise:
    """A(r): the area of the points within torus distance r of a point, for every r > 0.

    A(r) = 4 int_0^(1/2) min(sqrt(r^2 - u^2), 1/2) du over the positive part (the quarter
    disc clipped to the quarter square), split where sqrt(r^2 - u^2) crosses 1/2.
    """
    inner = 4 * sp.integrate(sp.sqrt(r**2 - _u**2), (_u, 0, r))  # r <= 1/2: the whole disc
    antiderivative = sp.integrate(sp.sqrt(r**2 - _u**2), _u)
    crossing = sp.sqrt(r**2 - HALF**2)  # where the circle leaves the square's side
    clipped = 4 * (crossing * HALF + antiderivative.subs(_u, HALF) - antiderivative.subs(_u, crossing))
    return sp.Piecewise((sp.simplify(inner), r <= HALF), (sp.simplify(clipped), r <= CORNER), (sp.Integer(1), True))


def disc_area_geometric() -> sp.Expr:
    """The second route for 1/2 < r < sqrt 2 / 2: the disc minus four circular segments beyond the square."""
    segment = r**2 * sp.acos(1 / (2 * r)) - HALF * sp.sqrt(r**2 - HALF**2)
    return sp.pi * r**2 - 4 * segment


def nearest_neighbour_survival() -> sp.Expr:
    """P(d_NN > r) for one of N independent uniform points: the other N - 1 all farther than r."""
    return (1 - disc_area()) ** (N - 1)


@cache
def nearest_neighbour_mean_inner() -> sp.Expr:
    """int_0^(1/2) (1 - pi r^2)^(N-1) dr, as an incomplete beta function.

    t = pi r^2 turns it into (1 / (2 sqrt pi)) int_0^(pi/4) t^(-1/2) (1 - t)^(N-1) dt; the
    substitution is carried out (and checked) here rather than asserted.
    """
    integrand = (1 - sp.pi * r**2) ** (N - 1)
    radius = sp.sqrt(_t / sp.pi)
    substituted = sp.simplify(integrand.subs(r, radius) * sp.diff(radius, _t))
    expected = _t ** (-HALF) * (1 - _t) ** (N - 1) / (2 * sp.sqrt(sp.pi))
    assert sp.simplify(substituted - expected) == 0, substituted
    return sp.betainc(HALF, N, 0, sp.pi / 4) / (2 * sp.sqrt(sp.pi))


def nearest_neighbour_corner_integrand() -> sp.Expr:
    """(1 - A(r))^(N-1) on 1/2 < r < sqrt 2 / 2: the rest of E d_NN, integrated numerically."""
    return (1 - disc_area().args[1][0]) ** (N - 1)


# ---- the pair correlation function: counts of pairs per distance bin ----

pairs = sp.Symbol("M", positive=True)
"""N (N - 1) / 2, the number of pairs."""
p = sp.Symbol("p", positive=True)
"""The probability A(r1) - A(r0) that one pair's distance falls in the bin."""
_pair_share = sp.Symbol("t2", positive=True)  # E of the product of two pairs' indicators, one point shared


def shared_point_moment() -> sp.Expr:
    """E[1(d(x1, x2) in bin) 1(d(x1, x3) in bin)] = int dx1 [int 1 dx2] [int 1 dx3].

    Given x1 the two inner integrals are each the area of the bin's annulus around x1,
    which does not depend on x1 (the torus is homogeneous), so the triple integral is
    p * p; written as the product of the inner integrals over the outer, unit-area torus.
    """
    around = p  # int 1(d(x1, y) in bin) dy, the same for every x1
    return sp.integrate(around * around, (_u, 0, 1))  # the outer integral over x1 (unit area)


@cache
def pair_count_moments() -> tuple[sp.Expr, sp.Expr]:
    """(E C, Var C) of the number C of the N points' pairs whose distance falls in one bin.

    E C^2 = sum over ordered pairs of pairs: the same pair (M of them, E = p), two sharing
    one point (N (N-1) (N-2), E = ``shared_point_moment``), two disjoint (the rest,
    independent, E = p^2).
    """
    m = N * (N - 1) / 2
    same, shared = m, N * (N - 1) * (N - 2)
    disjoint = m * (m - 1) - shared
    second = same * p + shared * shared_point_moment() + disjoint * p**2
    mean = m * p
    return sp.factor(mean), sp.factor(sp.expand(second - mean**2))


def pair_correlation_moments(annulus: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """(E g, Var g) of psa's RDF value in one bin: g = C / (M * annulus), annulus = pi dx^2 (2i + 1)."""
    mean, variance = pair_count_moments()
    m = N * (N - 1) / 2
    return sp.simplify(mean / (m * annulus)), sp.simplify(variance / (m * annulus) ** 2)
