"""The periodogram kernels against a 40-digit mpmath reference, an exact rational one, and each other."""

import tracemalloc
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from whitenoise_verify.numeric.spectra.grid import GRID_EPS, grid_periodogram
from whitenoise_verify.numeric.spectra.direct import direct_periodogram, naive_periodogram
from whitenoise_verify.numeric.spectra.phase import fractional_turns
from whitenoise_verify.numeric.spectra.periodogram import periodogram
from whitenoise_verify.numeric.spectra.lattice import LATTICE_EPS, plan_lattices
from whitenoise_verify.numeric.spectra.plans import achievable_eps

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
    ours = direct_periodogram(basis, samples, OMEGAS)
    assert np.allclose(periodogram(basis, samples, OMEGAS), ours, rtol=1e-9)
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


HUGE = [1e21, 1e23, 1e30, 1e100, 1e300, 1.7e308, np.finfo(float).max, -1e23, -1e300, -1.7e308, 2.0**60 + 2**8,
        1e16 + 2, 123456789.123, 1e-300, 5e-324, -0.3, -1000.5, -1e8 - 0.37]


def _exact_turns(omega: float, x: float) -> Fraction:
    """omega x mod 1 as an exact rational (both are dyadic rationals)."""
    t = Fraction(omega) * Fraction(x)
    return t - (t.numerator // t.denominator)


def _rational_reference(basis, row, omega):
    with mpmath.workdps(40):
        angles = [2 * mpmath.pi * mpmath.mpf(_exact_turns(omega, float(x)).numerator)
                  / _exact_turns(omega, float(x)).denominator for x in row]
        if basis == "complex":
            f = mpmath.fsum(mpmath.cos(a) for a in angles) ** 2 + mpmath.fsum(mpmath.sin(a) for a in angles) ** 2
            return f / len(row)
        return 2 * mpmath.fsum(mpmath.cos(a) for a in angles) ** 2 / len(row)


def test_fractional_turns_is_exact_against_rationals_at_every_magnitude():
    x = np.random.default_rng(3).random(64)
    x[:4] = (0.0, 1.0, 0.5, 5e-324)
    for omega in HUGE:
        ours = fractional_turns(np.full(x.size, omega), x)
        for value, xi in zip(ours, x):
            exact = _exact_turns(omega, float(xi))
            # ours is congruent to the exact fraction mod 1, within one rounding (2^-53 turns)
            gap = Fraction(float(value)) - exact
            assert abs(gap - round(gap)) <= Fraction(1, 2**52), (omega, xi, value)


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_periodogram_within_1e_9_of_rational_reference_at_huge_omega(basis):
    samples = np.random.default_rng(16).random((2, 16))
    for ours in (periodogram(basis, samples, HUGE), direct_periodogram(basis, samples, HUGE)):
        assert np.all(np.isfinite(ours))
        for r in range(2):
            for i, omega in enumerate(HUGE):
                ref = float(_rational_reference(basis, samples[r], omega))
                assert abs(ours[r, i] - ref) <= 1e-9 * ref, (omega, ours[r, i], ref)


def test_phase_of_huge_omega_is_not_trivial():
    """At 1e23 the products are not integers, so the reference itself is not just P = N."""
    samples = np.random.default_rng(16).random((1, 16))
    assert abs(float(_rational_reference("complex", samples[0], 1e23)) - 16) > 1


FAST_CASES = {
    "integers": np.arange(1000, dtype=float),
    "progression": 3 + 0.37 * np.arange(800),
    "half-integers": 0.5 + np.arange(600),
    "arbitrary": np.random.default_rng(2).random(700) * 500,
    "far progression": 1e12 + 0.25 * np.arange(500),
    "huge integers": 2.0**70 + 2.0**18 * np.arange(300),
    "two clusters": np.concatenate([np.arange(300) + 0.3, 1e6 + np.arange(300) * 0.5]),
}


@pytest.mark.parametrize("basis", ["complex", "real"])
@pytest.mark.parametrize("case", sorted(FAST_CASES))
def test_fast_periodogram_matches_its_direct_twin(basis, case):
    omegas = FAST_CASES[case]
    lattices, rest = plan_lattices(omegas, 400)
    assert lattices and rest.size < omegas.size  # the case really takes a fast path
    samples = np.random.default_rng(9).random((2, 400))
    fast = periodogram(basis, samples, omegas)
    slow = direct_periodogram(basis, samples, omegas)
    # finufft's error on F is about eps * sum |c_j| = eps N, eps what the longest lattice's plan asked for;
    # the Taylor coefficients sum to at most e^(pi/2) < 5, and P = |F|^2 / N then errs by about
    # 2 |F| (5 eps N) / N; 10 covers eps being a target.
    eps = max(achievable_eps(LATTICE_EPS, (2 * int(np.max(np.abs(k))) + 1,)) for _, _, _, k, _ in lattices)
    bound = 10 * 5 * eps * 2 * np.sqrt(slow * 400) * np.sqrt(2) + 1e-12
    assert np.all(np.abs(fast - slow) <= bound)


@pytest.mark.parametrize("basis", ["complex", "real"])
@pytest.mark.parametrize("omegas", [3 + 0.37 * np.arange(2000), np.random.default_rng(5).uniform(0.1, 5000, 2000)],
                         ids=["progression", "arbitrary"])
def test_the_public_periodogram_equals_the_direct_sum_at_2000_frequencies(basis, omegas):
    """finufft 2.6 refused the lattice's 1e-13 on 2001 modes; every allowed version must give these."""
    samples = np.random.default_rng(4).random((3, 300))
    fast = periodogram(basis, samples, omegas)
    slow = direct_periodogram(basis, samples, omegas)
    lattices, _ = plan_lattices(omegas, 300)
    eps = max([achievable_eps(LATTICE_EPS, (2 * int(np.max(np.abs(k))) + 1,)) for _, _, _, k, _ in lattices],
              default=0.0)
    bound = 10 * 5 * eps * 2 * np.sqrt(slow * 300) * np.sqrt(2) + 1e-12  # as in the test above
    assert np.all(np.abs(fast - slow) <= bound)


@pytest.mark.parametrize("modes", [(11,), (2001,), (4097,), (131073,), (2003, 2003)])
def test_every_plan_size_the_suite_makes_is_accepted_and_delivers_the_tolerance_it_asks_for(modes):
    """The longest plans: the lattice, the pooled checks (4 K + 1), the control variates (2 k + 1, k <= 65536),
    torus rings at --rings 1000; each against the direct sum of its modes, error within eps x sum |c_j|."""
    from whitenoise_verify.numeric.spectra.plans import type1_plan

    rng = np.random.default_rng(len(modes) * 7 + modes[0])
    points = rng.uniform(-np.pi, np.pi, (len(modes), 40))
    strengths = rng.standard_normal(40) + 1j * rng.standard_normal(40)
    eps = achievable_eps(1e-13, modes)
    plan = type1_plan(modes, 1e-13)
    plan.setpts(*points)
    fast = plan.execute(strengths)
    # a sample of the modes by the direct sum exp(-i k . x): the corners, the centre, and random ones
    index = [tuple(rng.integers(0, m, 60)) for m in modes]
    index = tuple(np.concatenate([[0, m - 1, m // 2], i]) for i, m in zip(index, modes))
    k = [i - m // 2 for i, m in zip(index, modes)]
    with mpmath.workdps(30):  # k x in double precision would be off by 1e-11 at |k| = 65536
        x = [[mpmath.mpf(float(v)) for v in xd] for xd in points]
        c = [mpmath.mpc(complex(v)) for v in strengths]
        slow = np.array([complex(mpmath.fsum(cj * mpmath.expj(-mpmath.fsum(int(kd[i]) * xd[j] for kd, xd in zip(k, x)))
                                             for j, cj in enumerate(c)))
                         for i in range(len(k[0]))])
    # eps is finufft's target for the relative l2 error, not a bound on each mode: 2.6's edge modes reach
    # 1.2 eps sum |c_j| (measured), so 10, as in the lattice test above
    assert np.max(np.abs(fast[index] - slow)) <= 10 * eps * np.abs(strengths).sum()


def test_a_lone_frequency_goes_to_the_direct_sum():
    lattices, rest = plan_lattices(np.array([0.3, 1e8 + 0.37]), 1000)
    assert not lattices and list(rest) == [0, 1]


def test_direct_sum_temporaries_stay_bounded_over_samples():
    """Many samples, few runs: the direct sum tiles over samples too (once it held (runs, omegas, N) whole)."""
    samples = np.random.default_rng(0).random((2, 200_000))
    omegas = np.random.default_rng(1).random(30) * 100 + 0.1
    tracemalloc.start()
    direct_periodogram("complex", samples, omegas)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 200 * 2**20, peak  # the untiled sum needed about 2 * 30 * 2e5 * 64 B = 770 MB


def test_lattice_path_temporaries_stay_bounded_over_runs():
    """Many short runs through one progression: the spectra are held a bounded number of runs at a time."""
    samples = np.random.default_rng(0).random((3000, 16))
    omegas = 3 + 0.37 * np.arange(2000)
    assert plan_lattices(omegas, 16)[0]  # the progression path
    tracemalloc.start()
    out = periodogram("real", samples, omegas)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    # the output's own arrays (complex sums, their real part, |F|^2: about 5 output sizes of P) plus
    # 2 x 32 MiB of spectra and their gathered copy; the unbounded version held all runs' spectra at once
    assert peak < 5 * out.nbytes + 100 * 2**20, peak
