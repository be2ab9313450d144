"""Route 1 (the induction) against its own definition and against route 2.

Route 2 (``derivations.expansion``) uses no recurrence and no characteristic
function: index patterns with SymPy-integrated one-sample moments, and brute-force
N-fold integration for N <= 3.
"""

import mpmath
import pytest
import sympy as sp

from whitenoise_verify.derivations.expansion import brute_force, omega_nonzero, pattern_partial
from whitenoise_verify.derivations.identities import vanishes_off_zero
from whitenoise_verify.derivations.induction import (document_step, moment_step, moments_of_sum, partial_moment,
    step_residual, sum_moments, term_moment)
from whitenoise_verify.derivations.model import N, n, omega

BASES = ["complex", "real"]
MOMENTS = ["R", "S"]


def _route1(basis, moment, samples=N):
    """E[P] or E[P^2] for ``samples`` samples: n = N = samples."""
    return partial_moment(basis, moment).subs(n, N).subs(N, samples).subs(omega, omega_nonzero)


@pytest.mark.parametrize("basis", BASES)
def test_solved_moments_satisfy_the_step_and_the_base_case(basis):
    solved = sum_moments(basis)
    mu = term_moment(basis)
    for order, closed in solved.items():
        base = closed.subs(n, 0)
        assert base == (1 if sum(order) == 0 else 0)
        if sum(order) == 0:
            continue
        step = moment_step(order, mu, lambda j: solved[j].subs(n, n - 1))
        assert sp.expand(closed - closed.subs(n, n - 1) - step) == 0


def test_engine_on_rademacher_terms():
    """Sum of m i.i.d. +-1: E G^2 = m, E G^4 = 3 m^2 - 2 m (a textbook reference)."""
    m = sp.Symbol("m", integer=True, nonnegative=True)
    rademacher = lambda idx: sp.Integer(1 if idx[0] % 2 == 0 else 0)  # noqa: E731
    solved = moments_of_sum((4,), rademacher, count=m)
    assert sp.expand(solved[(2,)] - m) == 0
    assert sp.expand(solved[(4,)] - (3 * m**2 - 2 * m)) == 0
    assert solved[(3,)] == 0


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", MOMENTS)
def test_route1_equals_index_patterns_symbolically(basis, moment):
    assert vanishes_off_zero(_route1(basis, moment) - pattern_partial(basis, moment))


@pytest.mark.slow
@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", MOMENTS)
@pytest.mark.parametrize("samples", [1, 2, 3])
def test_route1_equals_brute_force_integration(basis, moment, samples):
    assert vanishes_off_zero(_route1(basis, moment, samples) - brute_force(basis, moment, samples))


@pytest.mark.parametrize("basis,moment,expected", [
    # omega = 0: every f(x_j) is 1 (complex) or sqrt 2 (real), so P = N or 2N exactly.
    ("complex", "R", lambda s: s), ("complex", "S", lambda s: s**2),
    ("real", "R", lambda s: 2 * s), ("real", "S", lambda s: 4 * s**2),
])
@pytest.mark.parametrize("samples", [1, 2, 3])
def test_omega_zero_seam_against_brute_force(basis, moment, expected, samples):
    ours = partial_moment(basis, moment).subs(n, N).subs({N: samples, omega: 0})
    assert ours == brute_force(basis, moment, samples, frequency=sp.Integer(0)) == expected(samples)


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", MOMENTS)
@pytest.mark.parametrize("point", [(1, "0.3"), (4, "0.5"), (7, "1"), (64, "2.7"), (1024, "1000.5"), (3, "-1.5"),
                                   (10**6, "40.25"), (2, "1e-7")])
def test_routes_agree_at_30_digits(basis, moment, point):
    samples, frequency = point
    with mpmath.workdps(120):  # route 2's 1/omega^4 terms cancel at small omega
        values = []
        for expr in (_route1(basis, moment), pattern_partial(basis, moment)):
            f = sp.lambdify((N, omega_nonzero), expr, modules="mpmath")
            values.append(f(mpmath.mpf(samples), mpmath.mpf(frequency)))
        a, b = values
        assert abs(a - b) <= mpmath.mpf(10) ** -30 * max(1, abs(a))


def test_complex_R_residual_is_eq6_off_zero():
    """The document's Eq. 6 as an independent reference for the derived residual."""
    eq6 = 2 * (N - 1) * sp.sin(sp.pi * omega) ** 2 / (N * (sp.pi * omega) ** 2)
    assert vanishes_off_zero(step_residual("complex", "R") - eq6)
    assert sp.expand(step_residual("complex", "R").subs(omega, 0) - 2 * (N - 1) / N) == 0


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", MOMENTS)
def test_residual_is_what_the_printed_terms_leave(basis, moment):
    step = document_step(basis, moment)
    exact = partial_moment(basis, moment)
    r_prev = partial_moment(basis, "R").subs(n, n - 1)
    scale = N if moment == "R" else N**2
    printed = step.constant / scale + step.r_coefficient / N * r_prev
    assert sp.expand(exact - exact.subs(n, n - 1) - printed - step.residual) == 0


@pytest.mark.parametrize("basis,moment,constant,coefficient", [
    ("complex", "R", 1, 0), ("complex", "S", 1, 4), ("real", "R", 1, 0), ("real", "S", sp.Rational(3, 2), 6),
])
def test_printed_coefficients_come_out_of_the_step(basis, moment, constant, coefficient):
    """Eq. 5, 10, 16, 17 print 1/N, 1/N^2 + 4/N R, 1/N, 3/(2N^2) + 6/N R."""
    step = document_step(basis, moment)
    assert (step.constant, step.r_coefficient) == (constant, coefficient)


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", MOMENTS)
def test_residual_vanishes_at_integer_omega_and_not_at_03(basis, moment):
    residual = step_residual(basis, moment)
    k = sp.Symbol("k", integer=True, nonzero=True)
    assert sp.expand(residual.subs(omega, k)) == 0
    assert abs(float(residual.subs({omega: sp.Rational(3, 10), N: 4}))) > 1e-3


def test_N_equals_1_step_residual_of_R_is_zero_for_complex_only():
    """With one sample there is no cross term: the complex residual is 0, the real one is not."""
    assert step_residual("complex", "R").subs(N, 1) == 0
    assert sp.expand(step_residual("real", "R").subs(N, 1) - sp.sinc(4 * sp.pi * omega)) == 0
