"""A ring of periodogram values (an annulus of frequency vectors, or a degree's 2l+1 modes).

Radial mean = mean over the ring; the ring variance is the unbiased variance over it.
Over repetitions each gets a mean and a standard error; the anisotropy shown is the
ratio of those averages, which carries no per-measurement ratio bias.  The exact
expectation of the ring variance follows from the covariance matrix of the values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument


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


@dataclass(frozen=True)
class RingLayout:
    """Rings start + i width <= |k| < start + (i + 1) width, i = 0 .. count - 1, edges exact rationals.

    ``include_dc`` keeps k = 0 in the ring it falls in (psa does; the document's rings
    start at |k| = 1 and leave it out).
    """

    name: str
    start: Fraction
    width: Fraction
    count: int
    include_dc: bool

    def edges(self) -> list[tuple[Fraction, Fraction]]:
        return [(self.start + i * self.width, self.start + (i + 1) * self.width) for i in range(self.count)]

    @property
    def outer(self) -> Fraction:
        return self.start + self.count * self.width

    def as_json(self) -> dict:
        return {"name": self.name, "start": float(self.start), "width": float(self.width),
                "width_exact": str(self.width), "count": self.count, "outer": float(self.outer),
                "k0_included": self.include_dc}

    def ring_index(self, k2: np.ndarray) -> np.ndarray:
        """The ring of each integer |k|^2, or -1; exact (integer comparisons), not rounded at the edges."""
        k2 = np.asarray(k2, dtype=np.int64)
        p, q, s = self.width.numerator, self.width.denominator, int(self.start * self.width.denominator)
        reaches = lambda i: (s + i * p <= 0) | ((s + i * p) ** 2 <= k2 * q * q)  # noqa: E731  edge_i <= |k|
        i = np.floor((q * np.sqrt(k2) - s) / p).astype(np.int64)
        i = np.where(reaches(i + 1), i + 1, i)  # the float estimate may sit one ring off at an edge
        i = np.where(reaches(i), i, i - 1)
        keep = (i >= 0) & (i < self.count) & ((k2 > 0) | self.include_dc)
        return np.where(keep, i, -1)


MAX_DENOMINATOR = 1000
"""Ring widths are rationals p/q with q <= 1000, so the edge tests stay exact in 64-bit integers."""


def width_layout(width: object, count: object) -> RingLayout:
    """The document's rings: from |k| = 1, ``count`` rings of ``width``, k = 0 left out."""
    try:
        w = Fraction(str(width))
    except (ValueError, ZeroDivisionError):
        raise InvalidArgument(f"ring width {width!r} is not a number") from None
    if not w > 0 or w.denominator > MAX_DENOMINATOR:
        raise InvalidArgument(f"ring width {width!r} must be a number > 0 with a denominator <= {MAX_DENOMINATOR} "
                              f"(e.g. 1, 2.5, 3/2)")
    if isinstance(count, bool) or not isinstance(count, int) or not count >= 1:
        raise InvalidArgument(f"rings={count!r} must be an integer >= 1")
    return RingLayout("width", Fraction(1), w, count, False)


def psa_layout(n_samples: int) -> RingLayout:
    """psa's default rings for N points (config frange 10, fbinsize 0.5), k = 0 in ring 0.

    ftsize = int(5 sqrt(N)) (psa computes it in floating point, so do we), nbins =
    int(0.5 ftsize) rings of width ftsize / nbins from |k| = 0.
    """
    ftsize = int(5 * math.sqrt(n_samples))
    nbins = int(0.5 * ftsize)
    return RingLayout("psa", Fraction(0), Fraction(ftsize, nbins), nbins, True)


def psa_ftsize(n_samples: int) -> int:
    return int(5 * math.sqrt(n_samples))


def unbiased_variance_expectation(trace: float, total: float, means: np.ndarray) -> float:
    """E of the unbiased variance of n values: covariance trace and sum, and their exact means.

    E sum (P_i - mean)^2 = tr C - sum C / n + sum (mu_i - mean mu)^2; the last term is
    the spread of the means (nonzero when k = 0, where P = N, shares a ring).
    """
    n = len(means)
    return float((trace - total / n + ((means - means.mean()) ** 2).sum()) / (n - 1))
