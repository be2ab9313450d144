"""The abstract's "the proof can be straightforwardly extended to the 2D case", on the torus, as claims."""

from __future__ import annotations

import sympy as sp
from sympy import Eq

from .. import identities
from ..general import general_variance, kappa
from ..model import N
from ..torus import expect_torus, omega1, omega2, torus_function, torus_mean_power, torus_variance
from ..verdicts import Claim, Regime
from .notation import E_P, Var_P, difference

TORUS_COMPLEX, TORUS_COS_COS = sp.Symbol("torus complex"), sp.Symbol("torus cos-cos")
_BASIS = {TORUS_COMPLEX: "complex", TORUS_COS_COS: "cos-cos"}

_k1, _k2 = sp.symbols("k1 k2", integer=True, nonzero=True)
_j = sp.Symbol("j", integer=True)


def _exact(expr: sp.Expr) -> sp.Expr:
    e = sp.sympify(expr)
    e = e.replace(lambda f: isinstance(f, E_P) and f.args[0] in _BASIS, lambda f: torus_mean_power(_BASIS[f.args[0]]))
    return e.replace(lambda f: isinstance(f, Var_P) and f.args[0] in _BASIS, lambda f: torus_variance(_BASIS[f.args[0]]))


def _nonzero_integer_vectors(d: sp.Expr) -> list[sp.Expr]:
    return [d.subs({omega1: _k1, omega2: _j}), d.subs({omega1: 0, omega2: _k2})]


def _both_nonzero(d: sp.Expr) -> list[sp.Expr]:
    return [d.subs({omega1: _k1, omega2: _k2})]


def _large_N(cases):
    def reduce(d: sp.Expr):
        values = [identities.large_N_value(c) for c in cases(d)]
        return values[0] if values and all(v is not None and v == values[0] for v in values) else None

    return reduce


TORUS_REGIMES = (
    Regime("every real frequency vector", "exact", lambda d: [d], generic=True),
    Regime("every nonzero integer vector", "exact", _nonzero_integer_vectors),
    Regime("integer vectors with both components nonzero", "exact", _both_nonzero),
    Regime("N -> oo at every nonzero integer vector", "limit", _large_N(_nonzero_integer_vectors),
           implied_by=("every nonzero integer vector",)),
    Regime("N -> oo at integer vectors with both components nonzero", "limit", _large_N(_both_nonzero),
           implied_by=("every nonzero integer vector", "integer vectors with both components nonzero",
                       "N -> oo at every nonzero integer vector")),
)
_PROBES = ({omega1: sp.Rational(3, 10), omega2: sp.Rational(1, 2), N: 4}, {omega1: 1, omega2: 2, N: 4})


def _kappa_cos_cos() -> sp.Expr:
    return expect_torus(torus_function("cos-cos") ** 4)


def _claim(id: str, statement: sp.Eq, conditions: str, rebuilt) -> Claim:
    return Claim(id=id, equation="2D", section="beyond", statement=statement, conditions=conditions, exact=_exact,
                 rebuilt=rebuilt, regimes=TORUS_REGIMES, probes=_PROBES)


CLAIMS = (
    _claim("torus_mean", Eq(E_P(TORUS_COMPLEX), 1), '"can be straightforwardly extended to the 2D case": Eq. 8',
           lambda: Eq(E_P(TORUS_COMPLEX), torus_mean_power("complex"))),
    _claim("torus_variance_complex", Eq(Var_P(TORUS_COMPLEX), 1), "Eq. 12 on the torus",
           lambda: Eq(Var_P(TORUS_COMPLEX), sp.factor(torus_variance("complex").subs({omega1: _k1, omega2: _k2})))),
    _claim("torus_variance_cos_cos", Eq(Var_P(TORUS_COS_COS), 2), "Eq. 19 with the product basis (sqrt 2 cos)^2",
           lambda: Eq(Var_P(TORUS_COS_COS), sp.factor(torus_variance("cos-cos").subs({omega1: _k1, omega2: _k2})))),
    _claim("torus_cos_cos_is_the_theorem",
           Eq(Var_P(TORUS_COS_COS), general_variance("real").subs(kappa, _kappa_cos_cos())),
           "the general theorem with kappa = E f^4 of the product basis (9/4 at integer vectors)",
           lambda: difference(Eq(Var_P(TORUS_COS_COS), general_variance("real").subs(kappa, _kappa_cos_cos())),
                              _exact)),
)
