"""A ring of periodogram values (an annulus of frequency vectors, or a degree's 2l+1 modes).

Radial mean = mean over the ring; the ring variance is the unbiased variance over it.
Over repetitions each gets a mean and a standard error; the anisotropy shown is the
ratio of those averages, which carries no per-measurement ratio bias.  The exact
expectation of the ring variance follows from the covariance matrix of the values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ring:
    label: str
    size: int
    N: int
    K: int
    repetitions: int
    mean: float
    mean_se: float
    ring_variance: float
    ring_variance_se: float
    expected_variance: float

    @property
    def anisotropy(self) -> float:
        return self.ring_variance / self.mean**2

    @property
    def anisotropy_db(self) -> float:
        return float(10 * np.log10(self.anisotropy))


def expected_unbiased_variance(covariance: np.ndarray) -> float:
    """E of the unbiased variance of values with this covariance matrix and equal means."""
    n = covariance.shape[0]
    return float((np.trace(covariance) - covariance.sum() / n) / (n - 1))


def measure(label: str, values: np.ndarray, n_samples: int, runs_k: int, expected: float) -> Ring:
    """A ring from its K-averaged values over repetitions: shape (repetitions, ring size)."""
    repetitions = values.shape[0]
    means, variances = values.mean(axis=1), values.var(axis=1, ddof=1)
    se = (lambda a: float(a.std(ddof=1) / np.sqrt(repetitions))) if repetitions > 1 else (lambda a: float("nan"))
    return Ring(label, values.shape[1], n_samples, runs_k, repetitions, float(means.mean()), se(means),
                float(variances.mean()), se(variances), expected)
