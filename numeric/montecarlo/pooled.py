"""Monte Carlo pooled over the frequencies where the value under test is the same.

E[P] and E[P^2] are the same at every nonzero integer omega for the complex basis,
and at every nonzero half-integer omega (integers included) for the real one.  One
finufft transform per run gives F at omega = j/2 for j = 1..2K at once (points
pi x_j), so a run yields P at K integers (complex) and 2K half-integers (real).
Values at different frequencies of one run are not independent, so a run is reduced
to its own averages A = mean P, B = mean P^2, and the estimates and their standard
errors come from the spread of (A, B) over runs (batch means over runs):

    E[P] ~ mean A,  E[P^2] ~ mean B,  Var P ~ mean B - (mean A)^2,
    SE(Var)^2 = (Var B - 4 mu Cov(A, B) + 4 mu^2 Var A) / R   (delta method, mu = mean A).

The bias of (mean A)^2, Var A / R, is below 1e-3 standard errors at the campaign's sizes.
Randomness: block b of N samples draws from ``stream(seed, 6, N, b)``.
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from whitenoise_verify.derivations import BASES

from whitenoise_verify.numeric.montecarlo import cluster
from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.estimators import Moments
from whitenoise_verify.numeric.montecarlo.simulation import block_plan, merge_streamed
from whitenoise_verify.numeric.streams import stream

POOL_K = 1024
"""Integer frequencies per run (the real basis gets twice as many half-integers)."""
POOL_EPS = 1e-12
_BLOCK_VALUES = 1 << 21  # samples + modes per block: blocks of a few MiB whatever N


def pooled_block_runs(n_samples: int, k_max: int = POOL_K) -> int:
    return max(1, min(4096, _BLOCK_VALUES // (n_samples + 4 * k_max)))


def frequencies(basis: str, k_max: int = POOL_K) -> np.ndarray:
    """The pooled frequencies: 1..K for the complex basis, 1/2, 1, ..., K for the real one."""
    return np.arange(1, k_max + 1, dtype=float) if basis == "complex" else np.arange(1, 2 * k_max + 1) / 2.0


def _block(n_samples: int, seed: int, block: int, size: int, k_max: int) -> tuple[int, list[dict[str, Moments]]]:
    from whitenoise_verify.numeric.spectra.plans import type1_plan

    samples = stream(seed, 6, n_samples, block).random((size, n_samples))
    modes = 4 * k_max + 1  # j = -2K..2K
    plan = type1_plan((modes,), POOL_EPS)
    strengths = np.ones(n_samples, dtype=np.complex128)
    sums = np.empty((size, 2 * k_max), dtype=np.complex128)
    for r in range(size):
        plan.setpts(np.pi * samples[r])  # mode j: exp(-i j pi x) = exp(-2 pi i (j/2) x)
        sums[r] = plan.execute(strengths)[2 * k_max + 1:]  # j = 1..2K
    per_basis = {
        "complex": np.abs(sums[:, 1::2]) ** 2 / n_samples,  # j even: the integers 1..K
        "real": 2.0 * sums.real ** 2 / n_samples,  # sqrt 2 Re F at every half-integer
    }
    out = {}
    for basis, p in per_basis.items():
        a, b = p.mean(axis=1), (p * p).mean(axis=1)
        out[basis] = Moments.of(np.stack([a, b, a * b], axis=1))
    return size, [out]


@dataclass(frozen=True)
class PooledResult:
    basis: str
    N: int
    runs: int
    k_max: int
    seed: int
    mean: float
    mean_se: float
    second_moment: float
    second_moment_se: float
    variance: float
    variance_se: float

    @property
    def where(self) -> str:
        if self.basis == "complex":
            return f"pooled over omega = 1..{self.k_max}"
        return f"pooled over omega = 1/2, 1, ..., {self.k_max}"


def _result(basis: str, n_samples: int, runs: int, k_max: int, seed: int, m: Moments) -> PooledResult:
    mean_a, mean_b, mean_ab = (float(v) for v in m.mean)
    var_a, var_b = float(m.variance[0]), float(m.variance[1])
    cov_ab = (mean_ab - mean_a * mean_b) * runs / (runs - 1)
    var_linear = max(var_b - 4 * mean_a * cov_ab + 4 * mean_a**2 * var_a, 0.0)
    return PooledResult(basis, n_samples, runs, k_max, seed, mean_a, math.sqrt(var_a / runs), mean_b,
                        math.sqrt(var_b / runs), mean_b - mean_a**2, math.sqrt(var_linear / runs))


def simulate_pooled(n_samples: int, runs: int, seed: int = 0, k_max: int = POOL_K, workers: int = 1,
                    scheduler: str | None = None, pool=None, progress=None) -> dict[str, PooledResult]:
    """Pooled E[P], E[P^2], Var P with batch-means standard errors, for both bases."""
    n_samples = validation.check_samples_count(n_samples)
    runs = validation.check_runs(runs)
    seed = validation.check_seed(seed)
    k_max = validation.check_samples_count(k_max, name="k_max")
    workers = validation.check_workers(workers)
    if runs < 2:
        raise validation.InvalidArgument(f"runs={runs} must be at least 2 for a standard error")
    per = pooled_block_runs(n_samples, k_max)
    validation.check_memory(per * (n_samples + 6 * k_max) * 16, f"one pooled block of N={n_samples}")
    calls = ((_block, (n_samples, seed, b, size, k_max)) for b, size in block_plan(runs, per))
    with nullcontext(pool) if pool is not None else cluster.executor(workers, scheduler) as active:
        moments = merge_streamed(active, calls, progress)
    return {b: _result(b, n_samples, runs, k_max, seed, moments[b]) for b in BASES}
