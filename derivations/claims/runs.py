"""Section 2.1 (K averaged runs) and the abstract's comparisons, as claims."""

from __future__ import annotations

import sympy as sp
from sympy import Eq, Rational, log

from whitenoise_verify.derivations.model import K
from whitenoise_verify.derivations.quantities import anisotropy, at_integer_omega, averaged_mean
from whitenoise_verify.derivations.verdicts import Claim
from whitenoise_verify.derivations.claims.notation import (difference, split_at_large_omega, COMPLEX, E_P, E_avg,
    REAL, A_r, exact_forms)

_exact = exact_forms(None)


def _comparison(id: str, equation: str, section: str, statement: sp.Eq, conditions: str, **kw) -> Claim:
    return Claim(id=id, equation=equation, section=section, statement=statement, conditions=conditions,
                 exact=_exact, rebuilt=lambda: difference(statement, _exact), **kw)


def _db(value: sp.Expr) -> sp.Expr:
    return 10 * log(value, 10)


CLAIMS = (
    Claim(
        id="runs_mean_complex",
        equation="2.1",
        section="2.1",
        statement=Eq(E_avg(COMPLEX, K), 1),
        conditions="since the expected value of each run is 1.0",
        exact=_exact,
        rebuilt=lambda: Eq(E_avg(COMPLEX, K), split_at_large_omega(averaged_mean("complex", K))),
    ),
    Claim(
        id="runs_mean_real",
        equation="2.1",
        section="2.1",
        statement=Eq(E_avg(REAL, K), 1),
        conditions="since the expected value of each run is 1.0",
        exact=_exact,
        rebuilt=lambda: Eq(E_avg(REAL, K), split_at_large_omega(averaged_mean("real", K))),
    ),
    _comparison("runs_inverse_K_complex", "2.1", "2.1", Eq(A_r(COMPLEX, K), A_r(COMPLEX, 1) / K),
                "the variance of the average of K i.i.d. variables is 1/K of each one's"),
    _comparison("runs_inverse_K_real", "2.1", "2.1", Eq(A_r(REAL, K), A_r(REAL, 1) / K),
                "the variance of the average of K i.i.d. variables is 1/K of each one's"),
    Claim(
        id="runs_K10_real",
        equation="2.1",
        section="2.1",
        statement=Eq(A_r(REAL, 10), Rational(2, 10)),
        conditions="K = 10 runs, real basis: centred around the 0.2 line",
        exact=_exact,
        rebuilt=lambda: Eq(A_r(REAL, 10), anisotropy("real", 10)),
    ),
    Claim(
        id="runs_K10_real_dB",
        equation="2.1",
        section="2.1",
        statement=Eq(_db(A_r(REAL, 10)), -7),
        conditions='"0.2 (or -7dB)"; rebuilt at nonzero integer omega (all omega: runs_K10_real)',
        exact=_exact,
        rebuilt=lambda: Eq(_db(A_r(REAL, 10)), _db(sp.factor(at_integer_omega(anisotropy("real", 10))))),
        precision=0.5,
    ),
    Claim(
        id="runs_K10_complex",
        equation="2.1",
        section="2.1",
        statement=Eq(A_r(COMPLEX, 10), Rational(1, 10)),
        conditions="K = 10 runs, complex basis: centred around the 0.1 line",
        exact=_exact,
        rebuilt=lambda: Eq(A_r(COMPLEX, 10), anisotropy("complex", 10)),
    ),
    Claim(
        id="runs_K10_complex_dB",
        equation="2.1",
        section="2.1",
        statement=Eq(_db(A_r(COMPLEX, 10)), -10),
        conditions='"0.1 (or -10dB)"; rebuilt at nonzero integer omega (all omega: runs_K10_complex)',
        exact=_exact,
        rebuilt=lambda: Eq(_db(A_r(COMPLEX, 10)), _db(sp.factor(at_integer_omega(anisotropy("complex", 10))))),
        precision=0.5,
    ),
    _comparison("abstract_same_mean", "abstract", "abstract", Eq(E_P(REAL), E_P(COMPLEX)),
                "the real basis' radial mean is the same as the complex basis'"),
    _comparison("abstract_twice", "abstract", "abstract", Eq(A_r(REAL, K), 2 * A_r(COMPLEX, K)),
                "the real basis' anisotropy is twice the complex basis'"),
)

