"""The general theorem, the sphere's harmonics, and their Monte Carlo checks."""

import numpy as np
import pytest
import sympy as sp

from whitenoise_verify.derivations import N
from whitenoise_verify.derivations.expansion import pattern_partial
from whitenoise_verify.derivations.general import (cross, general_covariance, general_mean_power,
    general_second_moment, general_variance, kappa, rho)
from whitenoise_verify.derivations.sphere import (check_degree_order, cross_fourth_moment, harmonic, kappa_lm,
    phi, sphere_expect, t)
from whitenoise_verify.numeric.pointsets.sphere import (degree_rings, exact_variance, expected_ring_variance,
    harmonic_values, simulate_modes)


def test_general_theorem_forms():
    """Against the textbook values: E f^4 = kappa enters once, as N kappa in E F^4."""
    assert general_mean_power("real") == 1 and general_mean_power("complex") == 1
    assert sp.expand(general_second_moment("real") - (3 - (3 - kappa) / N)) == 0
    assert sp.expand(general_variance("real") - (2 - (3 - kappa) / N)) == 0
    assert sp.expand(general_second_moment("complex") - (2 - (2 - kappa) / N)) == 0
    assert not general_second_moment("real").has(sp.Symbol("gamma", real=True))


@pytest.mark.parametrize("basis,value", [("real", sp.Rational(3, 2)), ("complex", 1)])
def test_document_bases_are_special_cases_at_integer_omega(basis, value):
    """Route 2 (index patterns, SymPy-integrated moments) at integer omega against the theorem."""
    k = sp.Symbol("k", integer=True, positive=True)
    route2 = pattern_partial(basis, "S").subs(sp.Symbol("omega", real=True, nonzero=True), k)
    assert sp.expand(route2 - general_second_moment(basis).subs(kappa, value)) == 0


def test_covariance_of_two_modes():
    cov = general_covariance()
    assert sp.expand(cov.subs(rho, 0) - (cross - 1) / N) == 0
    # a mode with itself: the covariance is the variance
    assert sp.expand(cov.subs({rho: 1, cross: kappa}) - general_variance("real")) == 0


@pytest.mark.parametrize("l,m", [(1, 0), (1, 1), (2, -1), (3, 2), (4, -4)])
def test_harmonics_are_sqrt_4pi_times_sympy_Znm(l, m):
    """Up to one overall sign (the Condon-Shortley phase differs for m < 0); P squares it away."""
    theta = sp.Symbol("theta", real=True)
    reference = sp.sqrt(4 * sp.pi) * sp.expand_func(sp.Znm(l, m, theta, phi))
    ours = harmonic(l, m).subs(t, sp.cos(theta))
    values = [(complex(sp.N(ours.subs({theta: th, phi: ph}), 20)), complex(sp.N(reference.subs({theta: th, phi: ph}), 20)))
              for th, ph in ((0.3, 1.1), (2.0, -0.7), (1.2, 4.0))]
    sign = 1 if abs(values[0][0] - values[0][1]) < abs(values[0][0] + values[0][1]) else -1
    assert all(abs(a - sign * b) < 1e-12 for a, b in values)
    assert all(abs(a) > 1e-3 for a, _ in values)


@pytest.mark.parametrize("a,b", [((1, 0), (1, 0)), ((2, 1), (2, 1)), ((1, 1), (2, 1)), ((2, -2), (2, 2)),
                                 ((3, 0), (1, 0))])
def test_harmonics_are_orthonormal_under_uniform_sampling(a, b):
    value = sphere_expect(harmonic(*a) * harmonic(*b))
    assert sp.nsimplify(value) == (1 if a == b else 0)


def test_kappa_values():
    # Y_10 = sqrt 3 t, so E Y^4 = 9 E t^4 = 9/5; Y_22 = sqrt(15)/2 sin^2 cos 2phi / ... : 15/7
    assert kappa_lm(1, 0) == sp.Rational(9, 5)
    assert kappa_lm(2, 2) == sp.Rational(15, 7)
    assert all(kappa_lm(l, m) == sp.nsimplify(sphere_expect(harmonic(l, m) ** 4))
               for l, m in ((3, 1), (4, -2)))
    assert all(kappa_lm(l, m).is_Rational and kappa_lm(l, m) > 1 for l in range(1, 9) for m in (-l, 0, l))
    assert cross_fourth_moment(2, -1, 1) == cross_fourth_moment(2, 1, -1)


@pytest.mark.parametrize("l,m,message", [(0, 0, "l=0 must be an integer >= 1"), (2, 3, r"m=3 must be an integer with \|m\| <= l = 2"),
                                         (1.5, 0, "l=1.5"), (2, -3, "m=-3")])
def test_bad_degree_and_order(l, m, message):
    with pytest.raises(ValueError, match=message):
        check_degree_order(l, m)


def test_numeric_harmonics_match_symbolic():
    cos_theta, azimuth = np.array([0.3, -0.8]), np.array([1.0, 5.5])
    for l, m in ((1, 1), (5, -3), (8, 0)):
        ours = harmonic_values(l, m, cos_theta, azimuth)
        exact = [float(harmonic(l, m).subs({t: a, phi: b})) for a, b in zip(cos_theta, azimuth)]
        assert np.allclose(ours, exact, rtol=1e-12)


def test_sphere_monte_carlo_confirms_the_theorem_and_rejects_a_wrong_kappa():
    modes = [(1, 0), (8, 8)]
    moments = simulate_modes(modes, 2, 60000, seed=5)
    for i, (l, m) in enumerate(modes):
        assert abs(moments.mean[2 * i] - 1) < 6 * moments.mean_se[2 * i]
        assert abs(moments.variance[2 * i] - exact_variance(l, m, 2)) < 6 * moments.variance_se[2 * i]
    wrong = exact_variance(1, 0, 2, kappa_value=3)
    assert abs(moments.variance[0] - wrong) > 20 * moments.variance_se[0]


def test_degree_ring_variance_includes_the_modes_covariances():
    ring = degree_rings([1], 16, 10, 800, seed=3)[0]
    expected = expected_ring_variance(1, 16, 10)
    assert abs(ring.ring_variance - expected) < 6 * ring.ring_variance_se
    naive = exact_variance(1, 0, 16) / 10  # Var / K, as if the three modes were uncorrelated
    assert abs(expected - naive) > 1e-3
