"""Pooled E[P^2] and Var P with control variates whose means are known exactly.

At every nonzero integer omega (complex basis) and every nonzero half-integer omega
(real basis) one sample's term has the same distribution (a uniform phase; the
arcsine law of sqrt 2 cos), so every moment E[P^m] is the same at all of them, and
it is derived exactly by the induction engine (``derivations.induction``): E[P] = 1,
E[P^3] = 6 - 9/N + 4/N^2 (complex), ...  A run gives P at k of those frequencies by
one finufft transform and is reduced to its power means A_m = mean over the k values
of P^m, m = 1..M.  The estimators (every one but the first exactly unbiased):

- ``delta``: the campaign's, Var = mean A_2 - (mean A_1)^2, SE by the delta method
  (biased by -Var(A_1)/R);
- ``known mean``: Var = mean (A_2 - 2 mu_1 A_1 + mu_1^2), the mean of (P - mu_1)^2 with
  the exact mu_1 = E[P] = 1: exactly unbiased, no delta method;
- ``control variates`` on powers m in C (2 not in C): E[P^2] = mean (A_2 - sum_m c_m
  (A_m - mu_m)), Var = that - mu_1^2.  For any fixed c its expectation is E[P^2], since
  E[A_m] = mu_m exactly; c is fitted (least squares) on a pilot of runs from a stream of
  its own, so it is fixed with respect to the runs that are averaged, and the estimate
  stays exactly unbiased.

Each estimate is a linear combination of the run means of (A_1, ..., A_M), so one
``CoMoments`` accumulator (the mean vector and the co-moment matrix) merged over the
blocks gives every estimator, and its standard error sqrt(w' Cov w / R) from the spread
over runs (batch means: the k values of one run are not independent).

Randomness: block b of the runs at N draws from ``stream(seed, 13, 0, N, b)``; the pilot's
blocks from ``stream(seed, 13, 1, N, b)``.
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from dataclasses import dataclass
from functools import cache

import numpy as np

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.estimators import CoMoments
from whitenoise_verify.numeric.montecarlo import cluster
from whitenoise_verify.numeric.montecarlo.simulation import block_plan, merge_streamed
from whitenoise_verify.numeric.streams import stream

MAX_POWER = 4
"""Power means A_1..A_M kept per run; the default estimator uses P, P^3, ..., P^M as controls."""
NUFFT_EPS = 1e-12
STREAM_TAG = 13
MAIN, PILOT = 0, 1  # the second element of the stream key
_BLOCK_VALUES = 1 << 21  # samples + values per block: a few MiB whatever N


def values_per_run(n_samples: int) -> int:
    """Pooled frequencies per run, k: about 4 N (a power of 2), from 4096 to 65536.

    The k values of a run cost one transform of 2k + 1 modes on N points, plus a fixed
    cost per run; up to k of about 4 N (and 4096) that overhead and the points dominate,
    so more values are nearly free; beyond it each value costs the same, so more values
    per run stop paying, and beyond 65536 the transform leaves the cache and each value
    costs more (measured by ``bench`` and at N = 65536: docs/montecarlo-targets.md).  The
    values' correlation does not limit it: k times the variance of a run's estimate stays flat.
    """
    n_samples = validation.check_samples_count(n_samples)
    return int(min(65536, max(4096, 4 << max(0, math.ceil(math.log2(n_samples))))))


def frequencies(basis: str, k: int) -> np.ndarray:
    """The k pooled frequencies: 1..k (complex), 1/2, 1, ..., k/2 (real)."""
    return np.arange(1, k + 1, dtype=float) if validation.check_basis(basis) == "complex" else np.arange(1, k + 1) / 2.0


def where(basis: str, k: int) -> str:
    if basis == "complex":
        return f"pooled over omega = 1..{k}"
    return f"pooled over omega = 1/2, 1, ..., {k // 2}" + (" 1/2" if k % 2 else "")


def block_runs(n_samples: int, k: int) -> int:
    """Runs per block, a function of (N, k) alone, so that blocks are the same in every run."""
    return max(1, min(4096, _BLOCK_VALUES // (n_samples + 2 * k)))


def power_means_of(p: np.ndarray, max_power: int) -> np.ndarray:
    """(runs, M): the mean over each run's values of P, P^2, ..., P^M."""
    columns, power = [], p
    for m in range(1, max_power + 1):
        columns.append(power.mean(axis=1))
        if m < max_power:
            power = power * p
    return np.stack(columns, axis=1)


def _block(basis: str, n_samples: int, k: int, max_power: int, seed: int, role: int, block: int,
           size: int) -> tuple[int, list[dict[str, CoMoments]]]:
    from whitenoise_verify.numeric.spectra.plans import type1_plan

    samples = stream(seed, STREAM_TAG, role, n_samples, block).random((size, n_samples))
    plan = type1_plan((2 * k + 1,), NUFFT_EPS)
    # mode j: exp(-i j t x); t = 2 pi puts j on the integers, t = pi on the half-integers j/2
    scale = 2.0 * np.pi if basis == "complex" else np.pi
    strengths = np.ones(n_samples, dtype=np.complex128)
    sums = np.empty((size, k), dtype=np.complex128)
    for r in range(size):
        plan.setpts(scale * samples[r])
        sums[r] = plan.execute(strengths)[k + 1:]  # modes 1..k
    if basis == "complex":
        p = (sums.real ** 2 + sums.imag ** 2) / n_samples
    else:
        p = 2.0 * sums.real ** 2 / n_samples  # (sqrt 2 Re F)^2 / N
    return size, [{basis: CoMoments.of(power_means_of(p, max_power))}]


def simulate_powers(basis: str, n_samples: int, runs: int, seed: int = 0, k: int | None = None,
                    max_power: int = MAX_POWER, role: int = MAIN, workers: int = 1, scheduler: str | None = None,
                    pool=None, progress=None) -> CoMoments:
    """Co-moments of the per-run power means (A_1..A_M) over ``runs`` runs, merged in block order."""
    basis = validation.check_basis(basis)
    n_samples = validation.check_samples_count(n_samples)
    runs, seed = validation.check_runs(runs), validation.check_seed(seed)
    k = values_per_run(n_samples) if k is None else validation.check_samples_count(k, name="k")
    if runs < 2:
        raise validation.InvalidArgument(f"runs={runs} must be at least 2 for a standard error")
    per = block_runs(n_samples, k)
    validation.check_memory(per * (n_samples * 8 + k * 16 * 4), f"one pooled block of N={n_samples}, k={k}")
    calls = ((_block, (basis, n_samples, k, max_power, seed, role, b, size)) for b, size in block_plan(runs, per))
    with nullcontext(pool) if pool is not None else cluster.executor(workers, scheduler) as active:
        return merge_streamed(active, calls, progress)[basis]


# --- the known means ---------------------------------------------------------------


@cache
def _power_moment_forms(basis: str, max_power: int):
    """E[P^m], m = 1..M, at a pooled frequency, as expressions in N (derived by the induction engine)."""
    import sympy as sp

    from whitenoise_verify.derivations import N, at_integer_omega
    from whitenoise_verify.derivations.induction import moments_of_sum, term_moment

    one = term_moment(basis)
    order = (max_power, max_power) if basis == "complex" else (2 * max_power,)
    solved = moments_of_sum(order, lambda idx: at_integer_omega(one(idx)), count=N)
    key = (lambda m: (m, m)) if basis == "complex" else (lambda m: (2 * m,))
    return tuple(sp.factor(solved[key(m)] / N**m) for m in range(1, max_power + 1))


def power_moment_forms(basis: str, max_power: int = MAX_POWER):
    """The exact E[P^m] at every pooled frequency of ``basis``, m = 1..max_power, in N.

    Examples
    --------
    >>> power_moment_forms("complex", 3)[2]
    (6*N**2 - 9*N + 4)/N**2
    """
    return _power_moment_forms(validation.check_basis(basis), max_power)


def power_means(basis: str, n_samples: int, max_power: int = MAX_POWER) -> np.ndarray:
    """The exact E[P], E[P^2], ..., E[P^M] at N, as floats (each a rational in N, rounded once)."""
    from whitenoise_verify.derivations import N

    n_samples = validation.check_samples_count(n_samples)
    return np.array([float(form.subs(N, n_samples)) for form in power_moment_forms(basis, max_power)])


# --- estimators ---------------------------------------------------------------------


@dataclass(frozen=True)
class Estimator:
    """How E[P^2] and Var P are formed from the power means: ``delta``, ``known mean`` or control variates."""

    name: str
    controls: tuple[int, ...] = ()  # powers used as control variates (never 2)

    @property
    def label(self) -> str:
        if self.name != "control variates":
            return self.name
        return "control variates " + ", ".join("P" if m == 1 else f"P^{m}" for m in self.controls)

    @property
    def fitted(self) -> bool:
        return self.name == "control variates"


DELTA = Estimator("delta")
KNOWN_MEAN = Estimator("known mean")
LADDER = (DELTA, KNOWN_MEAN, *(Estimator("control variates", c) for c in ((1,), (1, 3), (1, 3, 4))))
"""Each rung adds one variance reduction to the one before (bench measures each)."""
DEFAULT = LADDER[-1]


def fit_coefficients(pilot: CoMoments, estimator: Estimator) -> np.ndarray:
    """Control coefficients c minimising Var(A_2 - sum c_m A_m) on the pilot (zeros but for fitted estimators).

    The columns are scaled to unit variance first: the raw powers' covariance matrix spans
    orders of magnitude (Var A_4 / Var A_1 is about 4e4 for the complex basis, 5e5 for the real).
    """
    c = np.zeros(pilot.mean.size)
    if not estimator.fitted:
        return c
    idx = [m - 1 for m in estimator.controls]
    cov = pilot.covariance
    scale = np.sqrt(np.diag(cov)[idx])
    s = cov[np.ix_(idx, idx)] / np.outer(scale, scale)
    b = cov[idx, 1] / scale
    c[idx] = np.linalg.solve(s, b) / scale
    return c


def weights(estimator: Estimator, means: np.ndarray, coefficients: np.ndarray, mean_a1: float) -> np.ndarray:
    """w such that the per-run value of E[P^2]'s estimate is w . (A_1..A_M) (plus a constant)."""
    w = np.zeros(means.size)
    w[1] = 1.0
    if estimator.name == "delta":
        w[0] = -2.0 * mean_a1  # the delta method's linearisation of mean A_2 - (mean A_1)^2
    elif estimator.name == "known mean":
        w[0] = -2.0 * means[0]
    else:
        w -= coefficients
    return w


@dataclass(frozen=True)
class ControlVariateResult:
    """E[P], E[P^2], Var P pooled over k frequencies per run, with the estimator that made them."""

    basis: str
    N: int
    runs: int
    k: int
    seed: int
    estimator: Estimator
    coefficients: tuple[float, ...]
    mean: float
    mean_se: float
    second_moment: float
    second_moment_se: float
    variance: float
    variance_se: float
    power_estimates: tuple[float, ...]  # plain run means of A_1..A_M
    power_se: tuple[float, ...]
    power_exact: tuple[float, ...]

    @property
    def where(self) -> str:
        return f"{where(self.basis, self.k)}; {self.estimator.label}"


def estimate(main: CoMoments, estimator: Estimator, means: np.ndarray, coefficients: np.ndarray,
             basis: str, n_samples: int, k: int, seed: int) -> ControlVariateResult:
    """The estimator applied to the merged co-moments of a run (``coefficients`` from its pilot)."""
    a1 = float(main.mean[0])
    w = weights(estimator, means, coefficients, a1)
    value, se = main.combination(w)
    if estimator.name == "delta":
        second, second_se = float(main.mean[1]), main.combination(np.eye(means.size)[1])[1]
        variance = second - a1 * a1
    else:
        # the constant that makes the per-run value unbiased: + sum_m c_m mu_m (known mean: 2 mu_1^2)
        shift = 2.0 * means[0] ** 2 if estimator.name == "known mean" else float(coefficients @ means)
        second, second_se = value + shift, se
        variance = second - means[0] ** 2
    plain = [main.combination(np.eye(means.size)[i]) for i in range(means.size)]
    return ControlVariateResult(
        basis, n_samples, main.count, k, seed, estimator, tuple(float(c) for c in coefficients),
        mean=plain[0][0], mean_se=plain[0][1], second_moment=second, second_moment_se=second_se,
        variance=variance, variance_se=se, power_estimates=tuple(v for v, _ in plain),
        power_se=tuple(s for _, s in plain), power_exact=tuple(float(m) for m in means))


def per_run_sd(pilot: CoMoments, estimator: Estimator, means: np.ndarray, coefficients: np.ndarray) -> float:
    """The standard deviation of one run's contribution to Var P's estimate, from the pilot (for planning)."""
    w = weights(estimator, means, coefficients, float(pilot.mean[0]))
    return float(math.sqrt(max(float(w @ pilot.covariance @ w), 0.0)))


def pooled_with_controls(basis: str, n_samples: int, runs: int, seed: int = 0, estimator: Estimator = DEFAULT,
                         k: int | None = None, pilot_runs: int = 1000, workers: int = 1,
                         scheduler: str | None = None) -> ControlVariateResult:
    """E[P], E[P^2] and Var P pooled over k frequencies per run, by ``estimator`` (a pilot fits its controls).

    Examples
    --------
    >>> r = pooled_with_controls("complex", 64, 400, seed=0, k=256, pilot_runs=200)
    >>> abs(r.variance - (1 - 1 / 64)) < 6 * r.variance_se
    True
    """
    k = values_per_run(n_samples) if k is None else k
    means = power_means(basis, n_samples)
    coefficients = np.zeros(means.size)
    if estimator.fitted:
        pilot = simulate_powers(basis, n_samples, pilot_runs, seed, k, role=PILOT)
        coefficients = fit_coefficients(pilot, estimator)
    main = simulate_powers(basis, n_samples, runs, seed, k, workers=workers, scheduler=scheduler)
    return estimate(main, estimator, means, coefficients, basis, n_samples, k, seed)
