"""The abstract's "the proof can be straightforwardly extended to the 2D case", on the torus, as claims."""

from __future__ import annotations

import sympy as sp
from sympy import Eq

from whitenoise_verify.derivations.general import general_variance, kappa
from whitenoise_verify.derivations.model import N
from whitenoise_verify.derivations.torus import (expect_torus, omega1, omega2, torus_function, torus_mean_power,
    torus_variance)
from whitenoise_verify.derivations.verdicts import Claim
from whitenoise_verify.derivations.claims.notation import E_P, Var_P, difference

TORUS_COMPLEX, TORUS_COS_COS = sp.Symbol("torus complex"), sp.Symbol("torus cos-cos")
_BASIS = {TORUS_COMPLEX: "complex", TORUS_COS_COS: "cos-cos"}

def _exact(expr: sp.Expr) -> sp.Expr:
    e = sp.sympify(expr)
    e = e.replace(lambda f: isinstance(f, E_P) and f.args[0] in _BASIS, lambda f: torus_mean_power(_BASIS[f.args[0]]))
    return e.replace(lambda f: isinstance(f, Var_P) and f.args[0] in _BASIS, lambda f: torus_variance(_BASIS[f.args[0]]))


_K1, _K2 = sp.symbols("k1 k2", integer=True, nonzero=True)  # the rebuilt variances shown at integer vectors
_PROBES = ({omega1: sp.Rational(3, 10), omega2: sp.Rational(1, 2), N: 4}, {omega1: 1, omega2: 2, N: 4})


def _kappa_cos_cos() -> sp.Expr:
    return expect_torus(torus_function("cos-cos") ** 4)


def _claim(id: str, statement: sp.Eq, conditions: str, rebuilt) -> Claim:
    return Claim(id=id, equation="2D", section="beyond", statement=statement, conditions=conditions, exact=_exact,
                 rebuilt=rebuilt, components=(omega1, omega2), names=("omega_1", "omega_2"),
                 probes=_PROBES)


CLAIMS = (
    _claim("torus_mean", Eq(E_P(TORUS_COMPLEX), 1), '"can be straightforwardly extended to the 2D case": Eq. 8',
           lambda: Eq(E_P(TORUS_COMPLEX), torus_mean_power("complex"))),
    _claim("torus_variance_complex", Eq(Var_P(TORUS_COMPLEX), 1), "Eq. 12 on the torus",
           lambda: Eq(Var_P(TORUS_COMPLEX), sp.factor(torus_variance("complex").subs({omega1: _K1, omega2: _K2})))),
    _claim("torus_variance_cos_cos", Eq(Var_P(TORUS_COS_COS), 2), "Eq. 19 with the product basis (sqrt 2 cos)^2",
           lambda: Eq(Var_P(TORUS_COS_COS), sp.factor(torus_variance("cos-cos").subs({omega1: _K1, omega2: _K2})))),
    _claim("torus_cos_cos_is_the_theorem",
           Eq(Var_P(TORUS_COS_COS), general_variance("real").subs(kappa, _kappa_cos_cos())),
           "the general theorem with kappa = E f^4 of the product basis (9/4 at integer vectors)",
           lambda: difference(Eq(Var_P(TORUS_COS_COS), general_variance("real").subs(kappa, _kappa_cos_cos())),
                              _exact)),
)
