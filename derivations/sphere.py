"""The sphere: real spherical harmonics under uniform sampling, their fourth moments.

A point is (t, phi) with t = cos(theta) uniform on [-1, 1] and phi uniform on
[0, 2 pi), independent.  Y_lm is built from sympy's associated Legendre polynomial
and cos(m phi) (m > 0), 1 (m = 0) or sin(|m| phi) (m < 0), and normalized by its
own computed second moment so that E Y_lm^2 = 1 under the uniform probability
measure (the tests compare it with sqrt(4 pi) times sympy's ``Znm``).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.errors import InvalidArgument

t = sp.Symbol("t", real=True)
phi = sp.Symbol("phi", real=True)


def check_degree_order(l: object, m: object) -> tuple[int, int]:
    if isinstance(l, bool) or not isinstance(l, int) or not l >= 1:
        raise InvalidArgument(f"l={l!r} must be an integer >= 1 (l = 0 is the constant, excluded like DC)")
    if isinstance(m, bool) or not isinstance(m, int) or not abs(m) <= l:
        raise InvalidArgument(f"m={m!r} must be an integer with |m| <= l = {l}")
    return l, m


def expect_t(polynomial: sp.Expr) -> sp.Expr:
    """E over t uniform on [-1, 1] of a polynomial in t, by exact antiderivative."""
    antiderivative = sp.Poly(sp.expand(polynomial), t).integrate()
    return (antiderivative.eval(1) - antiderivative.eval(-1)) / 2


@cache
def expect_phi(expr: sp.Expr) -> sp.Expr:
    """E over phi uniform on [0, 2 pi) of a polynomial in cos and sin of integer multiples of phi.

    Written as a sum of exp(i k phi), only k = 0 survives the average (k is a concrete
    integer here, never a symbol, so the m = n trap of SymPy's integrate cannot arise).
    """
    terms = sp.Add.make_args(sp.expand(sp.powsimp(sp.expand(sp.sympify(expr).rewrite(sp.exp)))))
    return sp.nsimplify(sum((term for term in terms if not term.has(phi)), sp.Integer(0)))


def sphere_expect(expr: sp.Expr) -> sp.Expr:
    """E over a uniform point of S^2 of an expression in t = cos(theta) and phi (any form)."""
    over_phi = sp.integrate(sp.expand(expr), (phi, 0, 2 * sp.pi)) / (2 * sp.pi)
    return sp.integrate(sp.expand(over_phi), (t, -1, 1)) / 2


def _factors(l: int, m: int) -> tuple[sp.Expr, sp.Expr]:
    """Y_lm before normalization as (its t part, its phi part): the sampling measure is a product."""
    legendre = sp.assoc_legendre(l, abs(m), t)
    angular = sp.cos(m * phi) if m > 0 else (sp.Integer(1) if m == 0 else sp.sin(-m * phi))
    return legendre, angular


@cache
def _scale(l: int, m: int) -> sp.Expr:
    legendre, angular = _factors(l, m)
    return 1 / sp.sqrt(expect_t(legendre**2) * expect_phi(angular**2))


@cache
def harmonic(l: int, m: int) -> sp.Expr:
    """Y_lm(t, phi) with E Y_lm = 0 and E Y_lm^2 = 1 under uniform sampling of the sphere."""
    l, m = check_degree_order(l, m)
    legendre, angular = _factors(l, m)
    return _scale(l, m) * legendre * angular


def _fourth(l: int, a: int, b: int) -> sp.Expr:
    (pa, ta), (pb, tb) = _factors(l, a), _factors(l, b)
    moment = (_scale(l, a) * _scale(l, b)) ** 2 * expect_t(pa**2 * pb**2) * expect_phi(ta**2 * tb**2)
    # the squared scales cancel their square roots, so expanding gives the rational exactly; nsimplify
    # did the same by PSLQ on floats (a guess, and 90 % of a plot's time)
    exact = sp.expand(moment)
    return exact if exact.is_Rational else sp.simplify(moment)


@cache
def kappa_lm(l: int, m: int) -> sp.Expr:
    """E Y_lm^4, exactly: the one number the general theorem needs."""
    check_degree_order(l, m)
    return _fourth(l, m, m)


@cache
def cross_fourth_moment(l: int, m1: int, m2: int) -> sp.Expr:
    """E Y_lm1^2 Y_lm2^2, for the covariance of two periodogram values of one degree."""
    check_degree_order(l, m1)
    check_degree_order(l, m2)
    a, b = sorted((m1, m2))
    return _fourth(l, a, b)
