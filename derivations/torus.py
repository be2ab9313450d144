"""The 2D torus [0, 1]^2: closed forms for every real frequency vector, and ring moments.

A sample is (x1, x2), uniform and independent; the sampling measure is a product,
so every one-sample moment is a product of the 1D ones of ``model``, and the same
engine as the document's induction gives E[P] and E[P^2].  Bases: the complex
exp(-2 pi i (omega . x)) and the real products (sqrt 2 cos)(sqrt 2 cos), and the mixed
(sqrt 2 cos)(sqrt 2 sin), (sqrt 2 sin)(sqrt 2 cos), (sqrt 2 sin)(sqrt 2 sin).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.induction import moments_of_sum
from whitenoise_verify.derivations.model import N, expect_one_sample, n, x

omega1, omega2 = sp.symbols("omega_1 omega_2", real=True)
x1, x2 = sp.symbols("x_1 x_2", real=True)
TORUS_BASES = ("complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin")
_TRIG = {"cos": sp.cos, "sin": sp.sin}


def check_torus_basis(basis: object) -> str:
    if basis not in TORUS_BASES:
        raise InvalidArgument(f"basis={basis!r} is not a torus basis; allowed: {', '.join(map(repr, TORUS_BASES))}")
    return basis  # type: ignore[return-value]


def check_frequency_vector(vector: object) -> tuple:
    try:
        items = tuple(vector)  # type: ignore[arg-type]
    except TypeError:
        raise InvalidArgument(f"frequency vector {vector!r} must have 2 components") from None
    if len(items) != 2:
        shown = "(" + ", ".join(map(str, items)) + ")"
        noun = "component" if len(items) == 1 else "components"
        raise InvalidArgument(f"frequency vector {shown} has {len(items)} {noun}; the torus needs 2")
    return items


def torus_function(basis: str, w1: sp.Expr = omega1, w2: sp.Expr = omega2) -> sp.Expr:
    """The basis function at frequency (w1, w2), in x1, x2."""
    if check_torus_basis(basis) == "complex":
        return sp.exp(-2 * sp.pi * sp.I * (w1 * x1 + w2 * x2))
    first, second = basis.split("-")
    return 2 * _TRIG[first](2 * sp.pi * w1 * x1) * _TRIG[second](2 * sp.pi * w2 * x2)


def expect_torus(expr: sp.Expr) -> sp.Expr:
    """E over one uniform sample of the torus: integrate x1 out, then x2 (the measure is a product)."""
    over_x1 = expect_one_sample(sp.expand(expr).subs(x1, x))
    return sp.expand(expect_one_sample(sp.expand(over_x1.subs(x2, x))))


@cache
def torus_moments(basis: str) -> tuple[sp.Expr, sp.Expr]:
    """(E[P], E[P^2]) for every real frequency vector (omega_1, omega_2) and every N."""
    f = torus_function(basis)
    if basis == "complex":
        mu = lambda idx: expect_torus(f ** idx[0] * sp.conjugate(f) ** idx[1])  # noqa: E731
        solved = moments_of_sum((2, 2), mu)
        second, fourth = solved[(1, 1)], solved[(2, 2)]
    else:
        mu = lambda idx: expect_torus(f ** idx[0])  # noqa: E731
        solved = moments_of_sum((4,), mu)
        second, fourth = solved[(2,)], solved[(4,)]
    return sp.expand(second.subs(n, N) / N), sp.expand(fourth.subs(n, N) / N**2)


def torus_mean_power(basis: str) -> sp.Expr:
    return torus_moments(basis)[0]


def torus_variance(basis: str) -> sp.Expr:
    mean, second = torus_moments(basis)
    return sp.expand(second - mean**2)


def _factor(trig: str, k: int, var: sp.Symbol) -> sp.Expr:
    """One coordinate's factor at integer frequency k, normalized: 1 for cos at k = 0."""
    if trig == "cos" and k == 0:
        return sp.Integer(1)
    return sp.sqrt(2) * _TRIG[trig](2 * sp.pi * k * var)


def lattice_function(basis: str, k: tuple[int, int]) -> sp.Expr:
    """The normalized basis function at an integer vector (a sin factor at 0 makes it 0: excluded)."""
    check_torus_basis(basis)
    if basis == "complex":
        return torus_function(basis, *k)
    first, second = basis.split("-")
    return _factor(first, k[0], x1) * _factor(second, k[1], x2)


@cache
def _factor_moments(trig: str, k: int, l: int) -> tuple[sp.Expr, sp.Expr]:
    a, b = _factor(trig, k, x), _factor(trig, l, x)
    return expect_one_sample(a * b), expect_one_sample(a**2 * b**2)


def pair_moments(basis: str, a: tuple[int, int], b: tuple[int, int]) -> tuple[sp.Expr, sp.Expr]:
    """(E A B, E A^2 B^2) of two real lattice functions, exactly: products of 1D moments."""
    first, second = check_torus_basis(basis).split("-")
    (r1, c1), (r2, c2) = _factor_moments(first, a[0], b[0]), _factor_moments(second, a[1], b[1])
    return r1 * r2, c1 * c2


@cache
def complex_pair_covariance(relation: str) -> sp.Expr:
    """Cov(P_a, P_b) for complex lattice modes a, b != 0: 'same' (a = b), 'opposite' (a = -b), 'other'.

    By the engine on the four variables (f_a, conj f_a, f_b, conj f_b): only whether a
    signed sum of a and b vanishes matters, so three representatives cover every pair.
    """
    b = {"same": (1, 0), "opposite": (-1, 0), "other": (0, 1)}[relation]
    fa, fb = torus_function("complex", 1, 0), torus_function("complex", *b)
    mu = lambda idx: expect_torus(fa ** idx[0] * sp.conjugate(fa) ** idx[1] * fb ** idx[2]  # noqa: E731
                                  * sp.conjugate(fb) ** idx[3])
    joint = moments_of_sum((1, 1, 1, 1), mu)[(1, 1, 1, 1)].subs(n, N) / N**2
    return sp.factor(sp.expand(joint - 1))
