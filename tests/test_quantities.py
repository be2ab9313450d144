"""Properties of E[P], E[P^2], Var P and the anisotropy, and the public API's errors."""

from functools import cache

import mpmath
import pytest
import sympy as sp
from hypothesis import given, strategies as st

from whitenoise_verify import derivations
from whitenoise_verify.derivations import K, N, omega
from whitenoise_verify.derivations.expansion import omega_nonzero, pattern_partial
from whitenoise_verify.numeric import exact_value

BASES = ["complex", "real"]

samples = st.integers(min_value=1, max_value=10**6)
frequencies = st.one_of(
    st.integers(min_value=-10**8, max_value=10**8).map(float),                      # integers, 0 included
    st.integers(min_value=-10**6, max_value=10**6).map(lambda k: k + 0.5),          # half-integers
    st.floats(min_value=-1e-6, max_value=1e-6, allow_nan=False),                    # near 0
    st.floats(min_value=-1e8, max_value=1e8, allow_nan=False, allow_infinity=False),  # any real
)


@cache
def _route2(basis, moment):
    return sp.lambdify((N, omega_nonzero), pattern_partial(basis, moment), modules="mpmath")


def _route2_value(basis, moment, n_samples, frequency):
    # Route 2's terms go like 1/omega^4 and cancel to O(N^2): 4 |log10 omega| digits are
    # lost to the cancellation, so carry that many more than the 30 we compare.
    lost = 4 * max(0, -int(mpmath.floor(mpmath.log10(abs(mpmath.mpf(frequency)))))) + 4 * 7
    with mpmath.workdps(60 + lost):
        return _route2(basis, moment)(mpmath.mpf(n_samples), mpmath.mpf(frequency))


@pytest.mark.parametrize("basis", BASES)
@given(n_samples=samples, frequency=frequencies)
def test_closed_forms_agree_with_route2_at_30_digits(basis, n_samples, frequency):
    for quantity, moment in (("mean", "R"), ("second_moment", "S")):
        ours = exact_value(quantity, basis, n_samples, frequency, digits=40)
        if frequency == 0:
            reference = {"complex": n_samples, "real": 2 * n_samples}[basis] ** (1 if moment == "R" else 2)
        else:
            reference = _route2_value(basis, moment, n_samples, frequency)
        assert abs(ours - reference) <= mpmath.mpf(10) ** -30 * max(1, abs(reference))


@pytest.mark.parametrize("basis", BASES)
@given(n_samples=samples, frequency=frequencies)
def test_second_moment_at_least_mean_squared(basis, n_samples, frequency):
    with mpmath.workdps(40):
        mean = exact_value("mean", basis, n_samples, frequency)
        second = exact_value("second_moment", basis, n_samples, frequency)
        variance = exact_value("variance", basis, n_samples, frequency)
        tolerance = mpmath.mpf(10) ** -35 * second
        assert second - mean**2 >= -tolerance
        assert abs(variance - (second - mean**2)) <= tolerance


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("quantity", [derivations.mean_power, derivations.second_moment, derivations.power_variance])
def test_symmetric_in_omega(basis, quantity):
    expr = quantity(basis)
    assert sp.expand(expr.subs(omega, -omega) - expr) == 0


@pytest.mark.parametrize("basis", BASES)
@given(n_samples=samples, frequency=frequencies)
def test_symmetric_in_omega_numerically(basis, n_samples, frequency):
    a = exact_value("second_moment", basis, n_samples, frequency)
    b = exact_value("second_moment", basis, n_samples, -frequency)
    assert abs(a - b) <= mpmath.mpf(10) ** -30 * abs(a)


def test_complex_N1_has_no_variance():
    """One sample, complex basis: P = |e^{-i theta}|^2 = 1 whatever omega."""
    assert sp.expand(derivations.mean_power("complex").subs(N, 1)) == 1
    assert sp.expand(derivations.power_variance("complex").subs(N, 1)) == 0


def test_real_N1_is_two_cos_squared():
    """One sample, real basis: P = 2 cos^2(2 pi omega x); 4 cos^4 = 3/2 + 2 cos 2t + cos 4t / 2."""
    s = lambda c: sp.sinc(c * sp.pi * omega)  # noqa: E731
    assert sp.expand(derivations.mean_power("real").subs(N, 1) - (1 + s(4))) == 0
    assert sp.expand(derivations.second_moment("real").subs(N, 1) - (sp.Rational(3, 2) + 2 * s(4) + s(8) / 2)) == 0


@pytest.mark.parametrize("basis,second,variance", [
    # The document's Eq. 11, 12, 18, 19 before their large-N step, as independent references.
    ("complex", 2 - 1 / N, 1 - 1 / N),
    ("real", 3 - sp.Rational(3, 2) / N, 2 - sp.Rational(3, 2) / N),
])
def test_values_at_every_nonzero_integer_omega(basis, second, variance):
    assert derivations.at_integer_omega(derivations.mean_power(basis)) == 1
    assert sp.expand(derivations.at_integer_omega(derivations.second_moment(basis)) - second) == 0
    assert sp.expand(derivations.at_integer_omega(derivations.power_variance(basis)) - variance) == 0


def test_real_basis_values_at_half_integer_omega_equal_the_integer_ones():
    for quantity in (derivations.mean_power, derivations.second_moment):
        expr = quantity("real")
        assert sp.expand(derivations.at_half_integer_omega(expr) - derivations.at_integer_omega(expr)) == 0
    assert sp.expand(derivations.at_half_integer_omega(derivations.mean_power("complex")) - 1) != 0


@pytest.mark.parametrize("basis,level", [("complex", 1), ("real", 2)])
def test_limits(basis, level):
    assert derivations.large_omega_limit(derivations.mean_power(basis)) == 1
    var_limit = derivations.large_N_limit(derivations.at_integer_omega(derivations.power_variance(basis)))
    assert var_limit == level
    # The same limit by SymPy's own limit on the non-integer form, omega -> oo then N -> oo.
    omega_inf = sp.limit(derivations.power_variance(basis).replace(sp.sinc, lambda a: sp.sin(a) / a), omega, sp.oo)
    assert sp.limit(omega_inf, N, sp.oo) == level


@pytest.mark.parametrize("basis", BASES)
def test_anisotropy_is_variance_over_K_mean_squared(basis):
    a = derivations.anisotropy(basis, K)
    reference = derivations.power_variance(basis) / (K * derivations.mean_power(basis) ** 2)
    point = {N: 7, omega: sp.Rational(3, 10), K: 10}
    assert abs(float((a - reference).subs(point))) < 1e-14
    assert sp.simplify(derivations.at_integer_omega(a - reference)) == 0
    assert sp.simplify(derivations.anisotropy(basis, 10) - a.subs(K, 10)) == 0


@pytest.mark.parametrize("basis,runs,db", [("complex", 10, -10.0), ("real", 10, 10 * mpmath.log10(0.2))])
def test_anisotropy_db_large_N(basis, runs, db):
    value = derivations.large_N_limit(derivations.at_integer_omega(derivations.anisotropy_db(basis, runs)))
    assert abs(float(value) - float(db)) < 1e-12


@pytest.mark.parametrize("basis", BASES)
@pytest.mark.parametrize("moment", ["R", "S"])
@given(n_samples=st.integers(min_value=1, max_value=10**4), eps=st.floats(min_value=1e-6, max_value=1e-1),
       excess=st.floats(min_value=1.0, max_value=50.0))
def test_threshold_bounds_the_accumulated_residual(basis, moment, n_samples, eps, excess):
    threshold = derivations.residual_threshold(basis, moment)
    w_star = float(threshold.subs({N: n_samples, derivations.epsilon: eps}))
    residual = sp.lambdify((N, omega), derivations.accumulated_residual(basis, moment), modules="mpmath")
    with mpmath.workdps(30):
        for frequency in (w_star * excess, w_star * excess + 0.37, -(w_star * excess + 0.5)):
            assert abs(residual(n_samples, frequency)) <= eps


def test_complex_R_threshold_is_tight():
    """With one envelope term the threshold is exact: just below it the residual passes eps."""
    threshold = derivations.residual_threshold("complex", "R")
    n_samples, eps = 1001, 1e-4
    w_star = float(threshold.subs({N: n_samples, derivations.epsilon: eps}))
    below = int(0.95 * w_star) + 0.5  # a half-integer: sin^2(pi omega) = 1
    assert 0.9 * w_star < below < w_star
    residual = sp.lambdify((N, omega), derivations.accumulated_residual("complex", "R"), modules="mpmath")
    assert residual(n_samples, below) > eps


BAD_CALLS = [
    (lambda: derivations.mean_power("imaginary"), r"basis='imaginary' .*'complex', 'real'"),
    (lambda: derivations.second_moment(None), r"basis=None"),
    (lambda: derivations.anisotropy("complex", runs=0), r"runs=0 must be an integer >= 1"),
    (lambda: derivations.anisotropy("real", runs=2.5), r"runs=2.5 must be an integer >= 1"),
    (lambda: derivations.anisotropy("real", runs=True), r"runs=True"),
    (lambda: derivations.anisotropy("real", runs=N), r"runs=N"),
    (lambda: derivations.step_residual("complex", "T"), r"moment='T' .*'R', 'S'"),
    (lambda: derivations.step_residual("cosine", "R"), r"basis='cosine'"),
    (lambda: exact_value("median", "real", 3, 0.5), r"quantity='median'"),
]


@pytest.mark.parametrize("call,message", BAD_CALLS)
def test_bad_arguments_raise_value_error_naming_them(call, message):
    with pytest.raises(ValueError, match=message):
        call()


GOOD_CALLS = [
    lambda: derivations.anisotropy("complex", runs=1),
    lambda: derivations.anisotropy("real", runs=K),
    lambda: derivations.anisotropy("real", runs=sp.Integer(3)),
    lambda: derivations.step_residual("real", "S"),
    lambda: derivations.power_variance("complex"),
]


@pytest.mark.parametrize("call", GOOD_CALLS)
def test_good_arguments_return_expressions_in_N_and_omega(call):
    expr = call()
    assert isinstance(expr, sp.Expr)
    assert expr.free_symbols <= {N, omega, K}
