"""Estimators, seeding and the Monte Carlo API."""

import numpy as np
import pytest

from whitenoise_verify.numeric import Moments, monte_carlo
from whitenoise_verify.numeric.montecarlo.campaign import Check, holm
from whitenoise_verify.numeric.exact import exact_value
from whitenoise_verify.numeric.montecarlo.simulation import simulate


def test_merged_moments_equal_the_moments_of_all_rows():
    rng = np.random.default_rng(3)
    values = rng.exponential(size=(1000, 3)) ** 2
    parts = [Moments.of(values[a:b]) for a, b in ((0, 1), (1, 250), (250, 251), (251, 1000))]
    merged = parts[0]
    for p in parts[1:]:
        merged = merged.merge(p)
    whole = Moments.of(values)
    for field in ("mean", "m2", "m3", "m4"):
        assert np.allclose(getattr(merged, field), getattr(whole, field), rtol=1e-12)
    assert np.allclose(merged.variance, values.var(axis=0, ddof=1), rtol=1e-12)


def test_variance_standard_error_matches_theory_and_spread():
    """Exponential(1): mu4 = 9, sigma = 1, so SE(s^2) = sqrt((9 - (n-3)/(n-1)) / n) exactly."""
    n = 2000
    theory = np.sqrt((9 - (n - 3) / (n - 1)) / n)
    reps = np.random.default_rng(11).exponential(size=(400, n))
    estimated = np.mean([Moments.of(r[:, None]).variance_se[0] for r in reps])
    assert abs(estimated / theory - 1) < 0.05
    spread = reps.var(axis=1, ddof=1).std(ddof=1)
    assert abs(spread / theory - 1) < 0.15  # 400 repetitions: the spread itself is known to ~4%


@pytest.mark.parametrize("chunk_blocks,workers", [(1, 1), (3, 1), (1, 2)])
def test_result_does_not_depend_on_chunking_or_workers(chunk_blocks, workers):
    omegas = np.array([0.3, 7.0])
    reference = monte_carlo("real", 3, omegas, 5000, seed=9, chunk_blocks=4, workers=1)
    other = monte_carlo("real", 3, omegas, 5000, seed=9, chunk_blocks=chunk_blocks, workers=workers)
    for field in ("mean", "mean_se", "second_moment", "variance", "variance_se", "residual_S"):
        assert np.array_equal(getattr(reference, field), getattr(other, field))


def test_different_seeds_give_different_estimates():
    a = monte_carlo("complex", 4, [0.3], 3000, seed=1)
    b = monte_carlo("complex", 4, [0.3], 3000, seed=2)
    assert a.mean[0] != b.mean[0]


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_estimates_are_near_the_exact_values(basis):
    omegas = np.array([0.3, 1.5, 7.0])
    r = monte_carlo(basis, 8, omegas, 40000, seed=4)
    for quantity, est, se in (("mean", r.mean, r.mean_se), ("variance", r.variance, r.variance_se),
                              ("residual_R", r.residual_R, r.residual_R_se),
                              ("residual_S", r.residual_S, r.residual_S_se)):
        exact = np.array([float(exact_value(quantity, basis, 8, w)) for w in omegas])
        assert np.all(np.abs(est - exact) <= 6 * se + 1e-12), quantity


def test_holm_rejects_step_down():
    def check(p_value_z):
        return Check("exact", "x", "mean", "complex", 1, 0.0, 0.0, 0.0, p_value_z, 1.0)

    checks = [check(z) for z in (10.0, 5.6, 0.1)]  # p ~ 1.5e-23, 2.1e-8, 0.92
    marked = holm(checks, alpha=1e-6)
    assert [c.rejected for c in marked] == [True, True, False]
    # p(4.9) = 9.6e-7 > 1e-6 / 2: the first step already stops
    assert [c.rejected for c in holm([check(4.9), check(0.1)], alpha=1e-6)] == [False, False]


BAD = [
    (lambda: monte_carlo("complex", 0, [1.0], 10), "N=0 must be an integer >= 1"),
    (lambda: monte_carlo("complex", 2.5, [1.0], 10), "N=2.5 must be an integer >= 1"),
    (lambda: monte_carlo("complex", 3, [1.0], 0), "runs=0 must be an integer >= 1"),
    (lambda: monte_carlo("complex", 3, [1.0], 1), "runs=1 must be at least 2"),
    (lambda: monte_carlo("complex", 3, [float("nan")], 10), "omega=nan"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, seed=-1), "seed=-1 must be an integer from 0"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, seed=2**64), "seed=18446744073709551616"),
    (lambda: monte_carlo("complex", 10**9, [1.0] * 50, 10), "over the 1 GiB limit"),
    (lambda: monte_carlo("imag", 3, [1.0], 10), "basis='imag'"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, workers=0), "workers=0 must be an integer >= 1"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, workers="2"), "workers='2' must be an integer"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, chunk_blocks=0), "chunk_blocks=0 must be an integer >= 1"),
    (lambda: monte_carlo("complex", 3, [1.0], 10, scheduler="no address"), "must be a Dask scheduler address"),
]


@pytest.mark.parametrize("call,message", BAD)
def test_bad_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_simulate_returns_moments_for_each_basis():
    out = simulate(("complex", "real"), 2, [0.5], 100, seed=0)
    assert set(out) == {"complex", "real"} and out["real"].count == 100


def test_monte_carlo_at_huge_omega_is_finite_and_exact_for_float_samples():
    """Once NaN above ~1.35e300 (the phase splitter overflowed).  At 1e23 omega x keeps ~29 fractional
    bits, so the continuous values hold (complex, integer omega: E[P] = 1, Var P = 1 - 1/N); beyond
    2^106 every product of omega with a float sample in [2^-53, 1] is an integer, so P = N exactly:
    what float samples give there (the continuous expectation is out of their reach)."""
    r = monte_carlo("complex", 4, [1e23, -1e23], 20000, seed=3)
    assert np.all(np.abs(r.mean - 1) <= 6 * r.mean_se)
    assert np.all(np.abs(r.variance - 0.75) <= 6 * r.variance_se)
    huge = monte_carlo("complex", 4, [1e301, 1.7e308, -1e300], 200, seed=3)
    assert np.all(np.isfinite(huge.mean)) and np.all(huge.mean == 4) and np.all(huge.variance == 0)
