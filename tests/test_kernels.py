"""The periodogram kernels against a 40-digit mpmath reference and against each other."""

import mpmath
import numpy as np
import pytest

from numeric.kernels import fractional_turns, grid_periodogram, naive_periodogram, periodogram, GRID_EPS

OMEGAS = np.array([0.0, 1e-7, 0.3, 1.5, 7.0, 40.25, 1000.5, 12345678.9, 1e8 - 0.25, 1e8, 1e8 + 0.37])


def _reference(basis, row, omega):
    with mpmath.workdps(40):
        w = mpmath.mpf(float(omega))
        if basis == "complex":
            f = sum(mpmath.exp(-2j * mpmath.pi * w * mpmath.mpf(float(x))) for x in row)
            return abs(f) ** 2 / len(row)
        f = sum(mpmath.sqrt(2) * mpmath.cos(2 * mpmath.pi * w * mpmath.mpf(float(x))) for x in row)
        return f**2 / len(row)


@pytest.mark.parametrize("basis", ["complex", "real"])
@pytest.mark.parametrize("n_samples", [1, 7, 200])
def test_direct_kernel_within_1e_9_of_40_digit_reference_up_to_1e8(basis, n_samples):
    samples = np.random.default_rng(n_samples).random((2, n_samples))
    ours = periodogram(basis, samples, OMEGAS)
    for r in range(2):
        for i, omega in enumerate(OMEGAS):
            ref = _reference(basis, samples[r], omega)
            assert abs(ours[r, i] - float(ref)) <= 1e-9 * float(ref), (omega, ours[r, i], ref)


def test_naive_kernel_would_fail_that_accuracy_at_1e8():
    """The reason for the exact phase: the plain float64 product is off by ~1e-8 in P."""
    samples = np.random.default_rng(5).random((1, 200))
    naive = naive_periodogram("complex", samples, np.array([1e8 + 0.37]))[0, 0]
    ref = float(_reference("complex", samples[0], 1e8 + 0.37))
    assert abs(naive - ref) > 1e-9 * ref


def test_fractional_turns_is_exact_for_products_with_known_fractions():
    x = np.array([0.5, 0.25, 0.125, 0.75])
    omega = np.full(4, 1e8 + 0.5)
    # (1e8 + 0.5) * x has fractional parts 0.25, 0.125, 0.0625, 0.375 (up to the nearest integer)
    assert np.array_equal(fractional_turns(omega, x), np.array([0.25, 0.125, 0.0625, 0.375]))


@pytest.mark.parametrize("basis", ["complex", "real"])
@pytest.mark.parametrize("n_samples", [1, 50, 1000])
def test_grid_kernel_matches_direct_kernel(basis, n_samples):
    samples = np.random.default_rng(7).random((3, n_samples))
    k_max = 300
    fast = grid_periodogram(basis, samples, k_max)
    slow = periodogram(basis, samples, np.arange(k_max + 1, dtype=float))
    # finufft's error on F is about eps * sum |c_j| = eps * N per mode; P = |F|^2 / N then
    # errs by about 2 |F| eps; a factor 10 covers its eps being a target, not a bound.
    bound = 10 * GRID_EPS * 2 * np.sqrt(slow * n_samples) + 10 * GRID_EPS
    assert np.all(np.abs(fast - slow) <= bound)


def test_integer_omega_zero_is_N():
    samples = np.random.default_rng(1).random((2, 9))
    assert np.allclose(periodogram("complex", samples, [0.0]), 9)
    assert np.allclose(periodogram("real", samples, [0.0]), 18)


BAD = [
    (lambda: periodogram("cosine", np.zeros((1, 2)), [1.0]), "basis='cosine'"),
    (lambda: periodogram("real", np.zeros(5), [1.0]), r"shape \(runs, N\)"),
    (lambda: periodogram("real", np.zeros((2, 0)), [1.0]), r"shape \(runs, N\)"),
    (lambda: periodogram("real", np.full((1, 2), 1.5), [1.0]), r"\[0, 1\]"),
    (lambda: periodogram("real", np.zeros((1, 2)), [np.nan]), "omega=nan must be a finite"),
    (lambda: periodogram("real", np.zeros((1, 2)), [1.0, np.inf]), "omega=inf must be a finite"),
    (lambda: periodogram("real", np.zeros((1, 2)), []), "non-empty"),
    (lambda: grid_periodogram("real", np.zeros((1, 2)), 0), "k_max=0 must be an integer >= 1"),
]


@pytest.mark.parametrize("call,message", BAD)
def test_bad_kernel_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()
