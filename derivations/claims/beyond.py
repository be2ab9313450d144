"""Beyond the document: the general theorem for any orthonormal basis, as claims.

Statements here are the theorem's (typed in, as the thing under test); the rebuilt
forms come from ``derivations.general``, the same engine as the document's induction.
"""

from __future__ import annotations

import sympy as sp
from sympy import Eq, Rational

from whitenoise_verify.derivations.general import (general_mean_power, general_second_moment, general_variance,
    kappa)
from whitenoise_verify.derivations.model import N, one_sample_moment
from whitenoise_verify.derivations.verdicts import Claim
from whitenoise_verify.derivations.claims.notation import (A_r, COMPLEX, E_P, E_P2, REAL, Var_P, difference,
    exact_forms)

GENERAL_REAL, GENERAL_COMPLEX = sp.Symbol("general real"), sp.Symbol("general complex")
_KIND = {GENERAL_REAL: "real", GENERAL_COMPLEX: "complex"}
_document = exact_forms(None)


def _general(expr: sp.Expr) -> sp.Expr:
    """Placeholders of a general basis by the theorem's closed forms; the document's bases as usual."""
    e = sp.sympify(expr)
    e = e.replace(lambda f: isinstance(f, E_P) and f.args[0] in _KIND, lambda f: general_mean_power(_KIND[f.args[0]]))
    e = e.replace(lambda f: isinstance(f, E_P2) and f.args[0] in _KIND,
                  lambda f: general_second_moment(_KIND[f.args[0]]))
    e = e.replace(lambda f: isinstance(f, Var_P) and f.args[0] in _KIND, lambda f: general_variance(_KIND[f.args[0]]))
    e = e.replace(lambda f: isinstance(f, A_r) and f.args[0] in _KIND,
                  lambda f: general_variance(_KIND[f.args[0]]) / (f.args[1] * general_mean_power(_KIND[f.args[0]]) ** 2))
    return _document(e)


def _as_case(kind: str, value: sp.Expr) -> sp.Expr:
    """The theorem's variance with kappa set to a basis' own fourth moment."""
    return general_variance(kind).subs(kappa, value)


def _kappa(basis: str) -> sp.Expr:
    return one_sample_moment(basis, 4, 0) if basis == "real" else one_sample_moment(basis, 2, 2)


def _claim(id: str, statement: sp.Eq, conditions: str, rebuilt) -> Claim:
    return Claim(id=id, equation="beyond", section="beyond", statement=statement, conditions=conditions,
                 exact=_general, rebuilt=rebuilt)


_REAL_HYPOTHESES = "real f with E f = 0, E f^2 = 1, E f^4 = kappa under the sampling measure"
_COMPLEX_HYPOTHESES = "complex f with E f = 0, E |f|^2 = 1, E f^2 = 0, E |f|^4 = kappa"

CLAIMS = (
    _claim("general_real_mean", Eq(E_P(GENERAL_REAL), 1), _REAL_HYPOTHESES,
           lambda: Eq(E_P(GENERAL_REAL), general_mean_power("real"))),
    _claim("general_real_variance", Eq(Var_P(GENERAL_REAL), 2 - (3 - kappa) / N), _REAL_HYPOTHESES,
           lambda: Eq(Var_P(GENERAL_REAL), general_variance("real"))),
    _claim("general_complex_second", Eq(E_P2(GENERAL_COMPLEX), 2 - (2 - kappa) / N), _COMPLEX_HYPOTHESES,
           lambda: Eq(E_P2(GENERAL_COMPLEX), general_second_moment("complex"))),
    _claim("general_real_K10", Eq(A_r(GENERAL_REAL, 10), Rational(1, 5)),
           "K = 10 runs: the -7 dB line of every real orthonormal eigenbasis",
           lambda: Eq(A_r(GENERAL_REAL, 10), sp.factor(_general(A_r(GENERAL_REAL, 10))))),
    _claim("general_case_real", Eq(_as_case("real", _kappa("real")), Var_P(REAL)),
           "the document's real basis is the case kappa = E (sqrt 2 cos 2 pi omega x)^4",
           lambda: difference(Eq(_as_case("real", _kappa("real")), Var_P(REAL)), _general)),
    _claim("general_case_complex", Eq(_as_case("complex", _kappa("complex")), Var_P(COMPLEX)),
           "the document's complex basis is the case kappa = E |exp(-2 pi i omega x)|^4 = 1",
           lambda: difference(Eq(_as_case("complex", _kappa("complex")), Var_P(COMPLEX)), _general)),
)

