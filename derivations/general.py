"""Beyond the document: any orthonormal basis function, described by its moments alone.

The document's induction needs of f only a few moments under the sampling
measure.  For a real f with E f = 0, E f^2 = 1, E f^3 = gamma, E f^4 = kappa, and
for a complex f with E f = 0, E |f|^2 = 1, E f^2 = 0, E f^2 conj(f) = beta,
E |f|^4 = kappa, the same engine as ``induction`` (``moments_of_sum``) gives E[P]
and E[P^2] for every N.  gamma and beta are kept as symbols to show that they drop
out.  The document's bases are the cases kappa = E (sqrt 2 cos)^4 and kappa = 1.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.induction import moments_of_sum
from whitenoise_verify.derivations.model import N, n

kappa = sp.Symbol("kappa", positive=True)
"""E f^4 (real f) or E |f|^4 (complex f) under the sampling measure."""
gamma = sp.Symbol("gamma", real=True)
beta = sp.Symbol("beta")

KINDS = ("real", "complex")


def _real_moment(idx: tuple[int, ...]) -> sp.Expr:
    return (sp.Integer(1), sp.Integer(0), sp.Integer(1), gamma, kappa)[idx[0]]


_COMPLEX = {(0, 0): 1, (1, 0): 0, (0, 1): 0, (1, 1): 1, (2, 0): 0, (0, 2): 0,
            (2, 1): beta, (1, 2): sp.conjugate(beta), (2, 2): kappa}


def _complex_moment(idx: tuple[int, ...]) -> sp.Expr:
    return sp.sympify(_COMPLEX[idx])


def _check_kind(kind: str) -> str:
    if kind not in KINDS:
        from whitenoise_verify.derivations.errors import InvalidArgument

        raise InvalidArgument(f"kind={kind!r} is not known; allowed: 'real', 'complex'")
    return kind


@cache
def general_moments(kind: str) -> tuple[sp.Expr, sp.Expr]:
    """(E[P], E[P^2]) for N samples of a basis function with the moments above."""
    if _check_kind(kind) == "real":
        solved = moments_of_sum((4,), _real_moment)
        second, fourth = solved[(2,)], solved[(4,)]
    else:
        solved = moments_of_sum((2, 2), _complex_moment)
        second, fourth = solved[(1, 1)], solved[(2, 2)]
    return sp.expand(second.subs(n, N) / N), sp.expand(fourth.subs(n, N) / N**2)


def general_mean_power(kind: str) -> sp.Expr:
    return general_moments(kind)[0]


def general_second_moment(kind: str) -> sp.Expr:
    return general_moments(kind)[1]


def general_variance(kind: str) -> sp.Expr:
    mean, second = general_moments(kind)
    return sp.expand(second - mean**2)


rho = sp.Symbol("rho", real=True)
"""E A B of two real basis functions (0 when orthogonal, +-1 when they are +-each other)."""
cross = sp.Symbol("c", positive=True)
"""E A^2 B^2 of two real basis functions."""
_third = sp.symbols("a21 a12", real=True)


def _pair_moment(idx: tuple[int, ...]) -> sp.Expr:
    table = {(0, 0): 1, (1, 0): 0, (0, 1): 0, (2, 0): 1, (0, 2): 1, (1, 1): rho,
             (2, 1): _third[0], (1, 2): _third[1], (2, 2): cross}
    return sp.sympify(table[idx])


@cache
def general_covariance() -> sp.Expr:
    """Cov(P_A, P_B) for real A, B with zero means, unit variances, E AB = rho, E A^2 B^2 = c.

    The same engine, run on the pair (A, B) instead of (f, conj f): E[F_A^2 F_B^2].
    """
    joint = moments_of_sum((2, 2), _pair_moment)[(2, 2)].subs(n, N) / N**2
    mean_a = moments_of_sum((2, 0), _pair_moment)[(2, 0)].subs(n, N) / N
    return sp.factor(sp.expand(joint - mean_a**2))
