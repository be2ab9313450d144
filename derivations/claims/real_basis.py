"""Section 2 of the document: the real Fourier basis, Eq. 13-19, as claims."""

from __future__ import annotations

import sympy as sp
from sympy import Eq, Integral, KroneckerDelta, Rational, Sum, cos, pi, sqrt

from whitenoise_verify.derivations.induction import partial_moment, step_residual
from whitenoise_verify.derivations.model import N, expect_one_sample, n, x
from whitenoise_verify.derivations.quantities import mean_power, power_variance
from whitenoise_verify.derivations.sets import NONNEGATIVE, Classes
from whitenoise_verify.derivations.verdicts import OMEGA_TO_INFINITY, Case, Claim
from whitenoise_verify.derivations.claims.complex_basis import EQ6_RESIDUAL
from whitenoise_verify.derivations.claims.notation import (split_at_large_omega, COMPLEX, E_P, REAL, R_m, S_m,
    Var_P, Delta_rem, exact_forms)

_j = sp.Symbol("j", integer=True, positive=True)
m_index = sp.Symbol("m", integer=True, nonnegative=True)
n_index = sp.Symbol("n", integer=True, nonnegative=True)


def _s(at: sp.Expr) -> sp.Expr:
    return partial_moment("real", "S").subs(n, at)


def _gram_entry(integral: sp.Expr) -> sp.Expr:
    """Each Integral over one sample by ``expect_one_sample``: sinc keeps the m = n seam right.

    (SymPy's own integrate of exp(2 pi i (m - n) x) for integer m, n returns 0, wrong at m = n.)
    """
    return integral.replace(Integral, lambda body, limits: expect_one_sample(body))


_p = sp.Symbol("p", integer=True, positive=True)
_q = sp.Symbol("q", integer=True, nonnegative=True)


def _diagonal_and_off(low: sp.Expr):
    """m, n >= low: the diagonal m = n and both off-diagonal orders, each with symbolic indices."""

    def reduce(d: sp.Expr) -> list[sp.Expr]:
        start = _q + low
        return [d.subs({m_index: _p + low - 1, n_index: _p + low - 1}),
                d.subs({m_index: start, n_index: start + _p}), d.subs({m_index: start + _p, n_index: start})]

    return reduce


_NONZERO_INDEX, _ZERO_INDEX = Classes(1, (0,), sign=NONNEGATIVE), Classes(1, (), True)
INDEX_DOMAIN = ((Classes(1, (0,), True, sign=NONNEGATIVE), Classes(1, (0,), True, sign=NONNEGATIVE)),)
"""Eq. 13's own domain: integer omega = 0, 1, 2, ... for both indices (nonnegative, as m and n are)."""

INDEX_CASES = (
    Case((_NONZERO_INDEX, _NONZERO_INDEX), _diagonal_and_off(1)),
    Case((_ZERO_INDEX, _NONZERO_INDEX), lambda d: [d.subs({m_index: 0, n_index: _p})]),
    Case((_NONZERO_INDEX, _ZERO_INDEX), lambda d: [d.subs({m_index: _p, n_index: 0})]),
    Case((_ZERO_INDEX, _ZERO_INDEX), lambda d: [d.subs({m_index: 0, n_index: 0})]),
)

_basis = lambda index: sqrt(2) * cos(2 * pi * index * x)  # noqa: E731  (Eq. 13 as printed)

CLAIMS = (
    Claim(
        id="eq13",
        equation="13",
        section="2",
        statement=Eq(Integral(_basis(m_index) * _basis(n_index), (x, 0, 1)), KroneckerDelta(m_index, n_index)),
        conditions="integer omega = 0, 1, 2, ...; sqrt 2 keeps the basis orthonormal",
        exact=_gram_entry,
        rebuilt=lambda: Eq(
            Integral(_basis(m_index) * _basis(n_index), (x, 0, 1)),
            _gram_entry(Integral(_basis(m_index) * _basis(n_index), (x, 0, 1))),
        ),
        components=(m_index, n_index),
        names=("m", "n"),
        stated_domain=INDEX_DOMAIN,
        cases=INDEX_CASES,
        checked_by="the diagonal, both off-diagonal orders and the zero indices, each with symbolic indices",
        probes=({m_index: 0, n_index: 0}, {m_index: 1, n_index: 1}),
    ),
    Claim(
        id="base_R1_real",
        equation="(16)",
        section="2",
        statement=Eq(R_m(1), 1 / N),
        conditions="the same induction as section 1, so the same base case",
        exact=exact_forms("real"),
        rebuilt=lambda: Eq(R_m(1), partial_moment("real", "R").subs(n, 1)),
    ),
    Claim(
        id="eq16",
        equation="16",
        section="2",
        statement=Eq(R_m(N), 1 / N + R_m(N - 1) + Delta_rem),
        given={Delta_rem: EQ6_RESIDUAL},
        conditions='"the same with Eq. 5": Delta_rem as in Eq. 6',
        exact=exact_forms("real", "R"),
        rebuilt=lambda: Eq(R_m(N), 1 / N + R_m(N - 1) + step_residual("real", "R")),
    ),
    Claim(
        id="eq16_mean",
        equation="16",
        section="2",
        statement=Eq(E_P(REAL), 1),
        conditions='"thus the radial mean remains the same"',
        exact=exact_forms("real"),
        rebuilt=lambda: Eq(E_P(REAL), split_at_large_omega(mean_power("real"))),
        drops=("real", "R"),
    ),
    Claim(
        id="eq17",
        equation="17",
        section="2",
        statement=Eq(S_m(N), Rational(3, 2) / N**2 + S_m(N - 1) + 6 / N * R_m(N - 1) + Delta_rem),
        given={Delta_rem: 0},
        conditions="Delta_rem ignored, as for Eq. 10",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("real", "S"),
        rebuilt=lambda: Eq(
            S_m(N), Rational(3, 2) / N**2 + S_m(N - 1) + 6 / N * R_m(N - 1) + step_residual("real", "S")
        ),
        drops=("real", "S"),
    ),
    Claim(
        id="eq18",
        equation="18",
        section="2",
        statement=Eq(S_m(N), 3 - Rational(3, 2) / N),
        conditions="by induction from Eq. 17, residual ignored",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("real"),
        rebuilt=lambda: Eq(S_m(N), split_at_large_omega(_s(N))),
        drops=("real", "S"),
    ),
    Claim(
        id="eq18_sum",
        equation="18",
        section="2",
        statement=Eq(3 * N / (2 * N**2) + 6 / N * Sum((N - _j) / N, (_j, 1, N - 1)), 3 - Rational(3, 2) / N),
        conditions="the arithmetic of the induction",
        exact=lambda e: e,
        rebuilt=lambda: Eq(
            3 * N / (2 * N**2) + 6 / N * Sum((N - _j) / N, (_j, 1, N - 1)),
            sp.simplify((3 * N / (2 * N**2) + 6 / N * Sum((N - _j) / N, (_j, 1, N - 1))).doit()),
        ),
    ),
    Claim(
        id="eq18_limit",
        equation="18",
        section="2",
        statement=Eq(S_m(N), 3),
        conditions="for a sufficiently large N",
        exact=exact_forms("real"),
        rebuilt=lambda: Eq(S_m(N), split_at_large_omega(_s(N))),
    ),
    Claim(
        id="eq19",
        equation="19",
        section="2",
        statement=Eq(Var_P(REAL), 3 - 1**2),
        conditions="S_m ~ 3 and R_m = 1",
        exact=exact_forms("real"),
        rebuilt=lambda: Eq(Var_P(REAL), split_at_large_omega(power_variance("real"))),
    ),
    Claim(
        id="eq19_twice",
        equation="19",
        section="2",
        statement=Eq(Var_P(REAL), 2 * Var_P(COMPLEX)),
        conditions='"twice as much as the anisotropy when using the complex 1D Fourier basis"',
        exact=exact_forms(None),
        rebuilt=lambda: Eq(Var_P(REAL) - 2 * Var_P(COMPLEX), sp.factor(power_variance("real") - 2 * power_variance("complex"))),
    ),
)
