"""Streaming, mergeable moment accumulators with standard errors.

``Moments`` holds, per column, the count, the mean and the sums of 2nd, 3rd and 4th
central powers; two accumulators merge exactly by Pebay's (2008) formulas, so a long
run is processed block by block in bounded memory.  ``CoMoments`` holds the mean
vector and the matrix of summed cross products of deviations (Chan, Golub and LeVeque's
pairwise update), what a linear combination of columns with any weights needs: its
mean and its standard error.  Merging in a fixed block order makes the result
independent of how blocks were grouped into chunks or workers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Moments:
    count: int
    mean: np.ndarray
    m2: np.ndarray
    m3: np.ndarray
    m4: np.ndarray

    @classmethod
    def of(cls, values: np.ndarray) -> "Moments":
        """Moments of the rows of ``values`` (shape (n, columns)), by two passes."""
        values = np.asarray(values, dtype=np.float64)
        mean = values.mean(axis=0)
        d = values - mean
        d2 = d * d
        return cls(values.shape[0], mean, d2.sum(axis=0), (d2 * d).sum(axis=0), (d2 * d2).sum(axis=0))

    def merge(self, other: "Moments") -> "Moments":
        na, nb = self.count, other.count
        n = na + nb
        delta = other.mean - self.mean
        mean = self.mean + delta * (nb / n)
        m2 = self.m2 + other.m2 + delta**2 * (na * nb / n)
        m3 = (self.m3 + other.m3 + delta**3 * (na * nb * (na - nb) / n**2)
              + 3 * delta * (na * other.m2 - nb * self.m2) / n)
        m4 = (self.m4 + other.m4 + delta**4 * (na * nb * (na * na - na * nb + nb * nb) / n**3)
              + 6 * delta**2 * (na * na * other.m2 + nb * nb * self.m2) / n**2
              + 4 * delta * (na * other.m3 - nb * self.m3) / n)
        return Moments(n, mean, m2, m3, m4)

    @property
    def variance(self) -> np.ndarray:
        """The unbiased sample variance of each column."""
        return self.m2 / (self.count - 1)

    @property
    def mean_se(self) -> np.ndarray:
        return np.sqrt(self.variance / self.count)

    @property
    def variance_se(self) -> np.ndarray:
        """Standard error of the unbiased variance: sqrt((mu4 - (n-3)/(n-1) sigma^4) / n)."""
        n = self.count
        mu4 = self.m4 / n
        s2 = self.variance
        return np.sqrt(np.maximum(mu4 - (n - 3) / (n - 1) * s2 * s2, 0.0) / n)


@dataclass(frozen=True)
class CoMoments:
    """Count, mean vector and co-moment matrix sum (x - mean)(x - mean)^T of the rows seen so far."""

    count: int
    mean: np.ndarray
    comoment: np.ndarray

    @classmethod
    def of(cls, values: np.ndarray) -> "CoMoments":
        """Co-moments of the rows of ``values`` (shape (n, columns)), by two passes.

        The products are summed by numpy's pairwise sum, not by BLAS, whose blocking can
        depend on its thread count: the result must be bitwise the same in every process.
        """
        values = np.asarray(values, dtype=np.float64)
        mean = values.mean(axis=0)
        d = values - mean
        return cls(values.shape[0], mean, (d[:, :, None] * d[:, None, :]).sum(axis=0))

    def merge(self, other: "CoMoments") -> "CoMoments":
        na, nb = self.count, other.count
        n = na + nb
        delta = other.mean - self.mean
        return CoMoments(n, self.mean + delta * (nb / n),
                         self.comoment + other.comoment + np.outer(delta, delta) * (na * nb / n))

    @property
    def covariance(self) -> np.ndarray:
        """The unbiased sample covariance matrix of the columns."""
        return self.comoment / (self.count - 1)

    def combination(self, weights: np.ndarray) -> tuple[float, float]:
        """Mean of sum_i w_i x_i over the rows, and its standard error sqrt(w' C w / n).

        Examples
        --------
        >>> import numpy as np
        >>> m = CoMoments.of(np.array([[1.0, 2.0], [3.0, 2.0], [5.0, 5.0]]))
        >>> [round(float(v), 6) for v in m.combination(np.array([1.0, -1.0]))]
        [0.0, 0.57735]
        """
        w = np.asarray(weights, dtype=np.float64)
        variance = float(w @ self.covariance @ w)
        return float(w @ self.mean), float(np.sqrt(max(variance, 0.0) / self.count))


def merge_all(parts: list[Moments]) -> Moments:
    """Left fold in the given order: the order, not the grouping, fixes the floating-point result."""
    total = parts[0]
    for part in parts[1:]:
        total = total.merge(part)
    return total
