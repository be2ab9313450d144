"""A ring of periodogram values (an annulus of frequency vectors, or a degree's 2l+1 modes).

Radial mean = mean over the ring; the ring variance is the unbiased variance over it.
Over repetitions each gets a mean and a standard error; the anisotropy shown is the
ratio of those averages, which carries no per-measurement ratio bias.  The exact
expectation of the ring variance follows from the covariance matrix of the values.
"""

from __future__ import annotations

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
    start at |k| = 1 and leave it out).  psa's layout (``psa_layout``) instead bins as psa
    does, in single precision: ring (int)(sqrtf(kx^2 + ky^2) / dx) with dx the float
    ``single_width``, on psa's grid kx, ky in [-``grid_high`` - 1, ``grid_high``]; that moves
    some vectors across the nominal edges i dx (at N = 121, |k| = 55 = ftsize falls in the
    last ring), so ``edges`` are then nominal and the membership is psa's.
    """

    name: str
    start: Fraction
    width: Fraction
    count: int
    include_dc: bool
    single_width: float | None = None
    grid_high: int | None = None

    def edges(self) -> list[tuple[Fraction, Fraction]]:
        return [(self.start + i * self.width, self.start + (i + 1) * self.width) for i in range(self.count)]

    @property
    def outer(self) -> Fraction:
        return self.start + self.count * self.width

    def as_json(self) -> dict:
        out = {"name": self.name, "start": float(self.start), "width": float(self.width),
               "width_exact": str(self.width), "count": self.count, "outer": float(self.outer),
               "k0_included": self.include_dc,
               "arithmetic": "exact" if self.single_width is None else "single precision, as psa"}
        if self.single_width is not None:
            out.update(width_single=self.single_width, grid=[-self.grid_high - 1, self.grid_high])
        return out

    def ring_index(self, k2: np.ndarray) -> np.ndarray:
        """The ring of each integer |k|^2, or -1; exact (integer comparisons), or psa's float arithmetic."""
        k2 = np.asarray(k2, dtype=np.int64)
        if self.single_width is not None:
            # psa: float r = sqrtf(cx*cx + cy*cy); int i = (int)((r - 0.f) / dx); kept when i < nbins
            i = (np.sqrt(k2.astype(np.float32)) / np.float32(self.single_width)).astype(np.int64)
            return np.where(i < self.count, i, -1)
        p, q, s = self.width.numerator, self.width.denominator, int(self.start * self.width.denominator)
        reaches = lambda i: (s + i * p <= 0) | ((s + i * p) ** 2 <= k2 * q * q)  # noqa: E731  edge_i <= |k|
        i = np.floor((q * np.sqrt(k2) - s) / p).astype(np.int64)
        i = np.where(reaches(i + 1), i + 1, i)  # the float estimate may sit one ring off at an edge
        i = np.where(reaches(i), i, i - 1)
        keep = (i >= 0) & (i < self.count) & ((k2 > 0) | self.include_dc)
        return np.where(keep, i, -1)

    def ring_of(self, kx: np.ndarray, ky: np.ndarray) -> np.ndarray:
        """The ring of each integer vector (kx, ky), or -1: ``ring_index`` limited to the layout's grid."""
        kx, ky = np.asarray(kx, dtype=np.int64), np.asarray(ky, dtype=np.int64)
        ring = self.ring_index(kx**2 + ky**2)
        if self.grid_high is None:
            return ring
        inside = (kx <= self.grid_high) & (ky <= self.grid_high) & (kx >= -self.grid_high - 1) & \
            (ky >= -self.grid_high - 1)
        return np.where(inside, ring, -1)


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


def psa_layout(n_samples: int, config=None) -> RingLayout:
    """psa's rings for N points (default config: frange 10, fbinsize 0.5), k = 0 in ring 0, psa's arithmetic.

    ftsize = (int)(frange / (2.f / sqrtf(N))) and nbins = (int)(ftsize * fbinsize) in single
    precision (``psa_config``): int(5 sqrt N) except at N = 225, 900, 2601, ... where the float
    quotient falls just below an integer; nominal width ftsize / nbins; vectors binned by
    psa's float ``(int)(sqrtf(k^2) / dx)`` on its grid [-ftsize, ftsize - 1]^2.

    >>> layout = psa_layout(225)
    >>> layout.count, layout.width, psa_layout(900).count, psa_layout(900).width
    (37, Fraction(2, 1), 74, Fraction(149, 74))
    """
    from whitenoise_verify.numeric.pointsets.psa_config import PsaConfig, check_psa_sizes, ring_count, ring_width
    from whitenoise_verify.numeric.pointsets.psa_config import ftsize as psa_ft

    config = PsaConfig() if config is None else config
    check_psa_sizes(n_samples, config)
    size, nbins = psa_ft(n_samples, config), ring_count(n_samples, config)
    return RingLayout("psa", Fraction(0), Fraction(size, nbins), nbins, True,
                      single_width=float(ring_width(n_samples, config)), grid_high=size - 1)


def psa_ftsize(n_samples: int, config=None) -> int:
    """psa's ftsize, in its single-precision arithmetic (``psa_config.ftsize``)."""
    from whitenoise_verify.numeric.pointsets.psa_config import PsaConfig, ftsize

    return ftsize(n_samples, PsaConfig() if config is None else config)


def unbiased_variance_expectation(trace: float, total: float, means: np.ndarray) -> float:
    """E of the unbiased variance of n values: covariance trace and sum, and their exact means.

    E sum (P_i - mean)^2 = tr C - sum C / n + sum (mu_i - mean mu)^2; the last term is
    the spread of the means (nonzero when k = 0, where P = N, shares a ring).
    """
    n = len(means)
    return float((trace - total / n + ((means - means.mean()) ** 2).sum()) / (n - 1))
