"""Section 1 of the document: the complex Fourier basis, Eq. 1-12, as claims."""

from __future__ import annotations

import sympy as sp
from sympy import Eq, Sum, cos, exp, pi, sin

from whitenoise_verify.derivations.induction import partial_moment, step_residual
from whitenoise_verify.derivations.model import N, basis_function, n, omega, x
from whitenoise_verify.derivations.quantities import mean_power, power_variance
from whitenoise_verify.derivations.verdicts import OMEGA_TO_INFINITY, Claim
from whitenoise_verify.derivations.claims.notation import (EVERY_OMEGA, split_at_large_omega, COMPLEX, E_P, R_m,
    S_m, Var_P, Delta_rem, exact_forms)

_j = sp.Symbol("j", integer=True, positive=True)
_theta = 2 * pi * omega * x

# Eq. 6 as printed; Eq. 5 and Eq. 16 use it too.
EQ6_RESIDUAL = 2 * (N - 1) * sin(pi * omega) ** 2 / (N * (pi * omega) ** 2)


def _r(at: sp.Expr) -> sp.Expr:
    return partial_moment("complex", "R").subs(n, at)


def _s(at: sp.Expr) -> sp.Expr:
    return partial_moment("complex", "S").subs(n, at)


CLAIMS = (
    Claim(
        id="eq1",
        equation="1",
        section="1",
        statement=Eq(exp(-sp.I * _theta), cos(_theta) + sp.I * sin(_theta)),
        conditions="the Fourier basis, at every omega",
        stated_domain=EVERY_OMEGA,
        exact=lambda e: e,
        rebuilt=lambda: Eq(basis_function("complex"), sp.expand_complex(basis_function("complex"))),
    ),
    Claim(
        id="base_R1",
        equation="(after 7)",
        section="1",
        statement=Eq(R_m(1), 1 / N),
        conditions="the induction's base case",
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(R_m(1), _r(1)),
    ),
    Claim(
        id="eq5",
        equation="5",
        section="1",
        statement=Eq(R_m(N), 1 / N + R_m(N - 1) + Delta_rem),
        given={Delta_rem: EQ6_RESIDUAL},
        conditions="Delta_rem as in Eq. 6",
        exact=exact_forms("complex", "R"),
        rebuilt=lambda: Eq(R_m(N), 1 / N + R_m(N - 1) + step_residual("complex", "R")),
    ),
    Claim(
        id="eq6",
        equation="6",
        section="1",
        statement=Eq(Delta_rem, EQ6_RESIDUAL),
        conditions="",
        exact=exact_forms("complex", "R"),
        rebuilt=lambda: Eq(Delta_rem, step_residual("complex", "R")),
    ),
    Claim(
        id="eq7",
        equation="7",
        section="1",
        statement=Eq(R_m(N), 1 / N + R_m(N - 1)),
        conditions="for a sufficiently large omega",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(R_m(N), 1 / N + R_m(N - 1) + step_residual("complex", "R")),
        drops=("complex", "R"),
    ),
    Claim(
        id="eq8",
        equation="8",
        section="1",
        statement=Eq(E_P(COMPLEX), 1),
        conditions="by induction from Eq. 7",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(E_P(COMPLEX), split_at_large_omega(mean_power("complex"))),
        drops=("complex", "R"),
    ),
    Claim(
        id="eq10",
        equation="10",
        section="1",
        statement=Eq(S_m(N), 1 / N**2 + S_m(N - 1) + 4 / N * R_m(N - 1) + Delta_rem),
        given={Delta_rem: 0},
        conditions="Delta_rem can be ignored for a sufficiently large omega",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("complex", "S"),
        rebuilt=lambda: Eq(S_m(N), 1 / N**2 + S_m(N - 1) + 4 / N * R_m(N - 1) + step_residual("complex", "S")),
        drops=("complex", "S"),
    ),
    Claim(
        id="eq11",
        equation="11",
        section="1",
        statement=Eq(S_m(N), 2 - 1 / N),
        conditions="by induction from Eq. 10, residual ignored",
        stated_domain=OMEGA_TO_INFINITY,
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(S_m(N), split_at_large_omega(_s(N))),
        drops=("complex", "S"),
    ),
    Claim(
        id="eq11_sum",
        equation="11",
        section="1",
        statement=Eq(N / N**2 + 4 / N * Sum((N - _j) / N, (_j, 1, N - 1)), 2 - 1 / N),
        conditions="the arithmetic of the induction",
        exact=lambda e: e,
        rebuilt=lambda: Eq(N / N**2 + 4 / N * Sum((N - _j) / N, (_j, 1, N - 1)), sp.simplify(
            (N / N**2 + 4 / N * Sum((N - _j) / N, (_j, 1, N - 1))).doit())),
    ),
    Claim(
        id="eq11_limit",
        equation="11",
        section="1",
        statement=Eq(S_m(N), 2),
        conditions="for a large enough N",
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(S_m(N), split_at_large_omega(_s(N))),
    ),
    Claim(
        id="eq12",
        equation="12",
        section="1",
        statement=Eq(Var_P(COMPLEX), 2 - 1**2),
        conditions="S_m ~ 2 and R_m = 1",
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(Var_P(COMPLEX), split_at_large_omega(power_variance("complex"))),
    ),
)

