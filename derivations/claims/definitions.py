"""The document's defining equations (2, 3, 4, 9, 14, 15) as claims.

Each is an identity between sums over the samples; the sums are kept symbolic in N
and split by linearity, so the check holds for every N, not for a sampled few.
Eq. 4, the expectation as an N-fold integral, is checked by doing the integral for
N = 1, 2 (the tests take route 2 to N = 3): that is how it is checked, not a condition.
Eq. 2 is stated for the Fourier basis at every omega: it fails there (the sign of i).
"""

from __future__ import annotations

import sympy as sp
from sympy import Eq, Integral, Sum, cos, exp, pi, sin, sqrt

from whitenoise_verify.derivations.expansion import brute_force, omega_nonzero
from whitenoise_verify.derivations.model import N, omega
from whitenoise_verify.derivations.quantities import mean_power
from whitenoise_verify.derivations.sets import ANY
from whitenoise_verify.derivations.claims.notation import EVERY_OMEGA
from whitenoise_verify.derivations.verdicts import Case, Claim
from whitenoise_verify.derivations.claims.notation import COMPLEX, E_P, exact_forms

j = sp.Symbol("j", integer=True, positive=True)
x = sp.IndexedBase("x", real=True)
_theta = 2 * pi * omega * x[j]
_limits = (j, 1, N)

F_COMPLEX = Sum(exp(-sp.I * _theta), _limits)
F_REAL = Sum(sqrt(2) * cos(_theta), _limits)
SUM_COS, SUM_SIN = Sum(cos(_theta), _limits), Sum(sin(_theta), _limits)


def split_sums(expr: sp.Expr) -> sp.Expr:
    """Each sum over j written by linearity as a combination of sums of cos and sin."""

    def split(body, *limits):
        terms = sp.Add.make_args(sp.expand(sp.expand_complex(body)))
        total = sp.Integer(0)
        for term in terms:
            coeff, rest = term.as_independent(j, as_Add=False)
            total += coeff * Sum(rest, *limits)
        return total

    return sp.expand(sp.sympify(expr).replace(Sum, split))


def _integral_cases(d: sp.Expr) -> list[sp.Expr]:
    """Closed form minus the full N-fold integral, for omega != 0 and at omega = 0."""
    cases = []
    for k in (1, 2):
        closed = mean_power("complex").subs(N, k)
        cases.append(closed.subs(omega, omega_nonzero) - brute_force("complex", "R", k))
        cases.append(closed.subs(omega, 0) - brute_force("complex", "R", k, frequency=sp.Integer(0)))
    return cases


_P = sp.Function("P")(omega)
_x1, _x2, _xN = sp.symbols("x_1 x_2 x_N", real=True)

CLAIMS = (
    Claim(
        id="eq2",
        equation="2",
        section="1",
        statement=Eq(F_COMPLEX, SUM_COS + sp.I * SUM_SIN),
        conditions="",
        stated_domain=EVERY_OMEGA,
        exact=split_sums,
        rebuilt=lambda: Eq(F_COMPLEX, split_sums(F_COMPLEX)),
    ),
    Claim(
        id="eq3",
        equation="3",
        section="1",
        statement=Eq(sp.Abs(F_COMPLEX) ** 2 / N, (SUM_COS**2 + SUM_SIN**2) / N),
        conditions="the power spectrum, normalized by N",
        exact=split_sums,
        rebuilt=lambda: Eq(sp.Abs(F_COMPLEX) ** 2 / N, split_sums(sp.Abs(F_COMPLEX) ** 2 / N)),
    ),
    Claim(
        id="eq4",
        equation="4",
        section="1",
        statement=Eq(E_P(COMPLEX), Integral(_P, (_x1, 0, 1), (_x2, 0, 1), (_xN, 0, 1))),
        conditions="the expectation over N independent uniform samples",
        exact=exact_forms("complex"),
        rebuilt=lambda: Eq(E_P(COMPLEX), mean_power("complex")),
        cases=(Case((ANY,), _integral_cases),),
        checked_by="by integrating P over x_1, ..., x_N in full for N = 1, 2 (the tests take route 2 to N = 3)",
        probes=(),
    ),
    Claim(
        id="eq9",
        equation="9",
        section="1",
        statement=Eq((sp.Abs(F_COMPLEX) ** 2 / N) ** 2, (SUM_COS**2 + SUM_SIN**2) ** 2 / N**2),
        conditions="the square of Eq. 3",
        exact=split_sums,
        rebuilt=lambda: Eq((sp.Abs(F_COMPLEX) ** 2 / N) ** 2, split_sums((sp.Abs(F_COMPLEX) ** 2 / N) ** 2)),
    ),
    Claim(
        id="eq14",
        equation="14",
        section="2",
        statement=Eq(F_REAL, Sum(sqrt(2) * cos(_theta), _limits), evaluate=False),
        conditions="F with the real basis of Eq. 13",
        exact=split_sums,
        rebuilt=lambda: Eq(F_REAL, split_sums(F_REAL)),
    ),
    Claim(
        id="eq15",
        equation="15",
        section="2",
        statement=Eq(F_REAL**2 / N, 2 * SUM_COS**2 / N),
        conditions="P = |F|^2 / N with the real basis",
        exact=split_sums,
        rebuilt=lambda: Eq(F_REAL**2 / N, split_sums(F_REAL**2 / N)),
    ),
)
