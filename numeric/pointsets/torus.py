"""The 2D torus: point sets, their spectra on integer frequency vectors, rings.

Rings are annuli r_low <= |k| < r_low + width of integer vectors, DC excluded, with k
and -k both in (so a complex-basis value appears twice, a cos-cos value up to four
times); radial mean = ring mean of the K-averaged periodogram, anisotropy = unbiased
variance over the ring / ring mean^2, as point-set-analysis tools compute them.  The
exact expectation of the ring variance counts those repeats and every covariance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import sympy as sp

from whitenoise_verify.derivations import N as N_symbol
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.general import cross, general_covariance, general_mean_power, rho
from whitenoise_verify.derivations.torus import check_torus_basis, complex_pair_covariance, pair_moments

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.spectra.plans import achievable_eps, type1_plan
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.numeric.pointsets.rings import (Ring, RingLayout, expected_unbiased_variance, measure,
    unbiased_variance_expectation)

RING_BASES = ("complex", "cos-cos")


def white_noise_points(seed: int, n_samples: int, sets: int, tag: int = 0) -> np.ndarray:
    """``sets`` point sets of N uniform points on [0, 1)^2: shape (sets, N, 2)."""
    return stream(seed, 5, n_samples, tag).random((sets, n_samples, 2))


def write_points(path: Path, points: np.ndarray) -> None:
    """One point per line, 'x y' with 17 significant digits (round-trips float64)."""
    from whitenoise_verify.io.files import write_atomic

    from whitenoise_verify.numeric.pointsets.pointfiles import format_points

    write_atomic(Path(path), format_points(points))


def read_points(path: Path) -> np.ndarray:
    """A point set of [0, 1)^2 in any format ``pointfiles`` reads (psa's, plain, CSV, .npy)."""
    from whitenoise_verify.numeric.pointsets.pointfiles import read_plane_points

    return read_plane_points(path).points


TRANSFORM_EPS = 1e-12
"""finufft's requested precision in ``averaged_periodogram``: |F| is off by at most about eps * N."""


def ring_vectors(r_low: float, width: float, r_max: int) -> list[tuple[int, int]]:
    k = range(-r_max, r_max + 1)
    return [(a, b) for a in k for b in k if (a, b) != (0, 0) and r_low <= np.hypot(a, b) < r_low + width]


def _complex_grid(points: np.ndarray, k_max: int) -> np.ndarray:
    """F(k) = sum_j exp(-2 pi i k . x_j) for k in [-k_max, k_max]^2, per set: finufft type 1 in 2D."""
    sets, n_samples, _ = points.shape
    modes = 2 * k_max + 1
    plan = type1_plan((modes, modes), TRANSFORM_EPS)
    strengths = np.ones(n_samples, dtype=np.complex128)
    out = np.empty((sets, modes, modes), dtype=np.complex128)
    for s in range(sets):
        plan.setpts(2 * np.pi * points[s, :, 0], 2 * np.pi * points[s, :, 1])
        out[s] = plan.execute(strengths)  # out[s, k1 + k_max, k2 + k_max]
    return out


def ring_periodograms(basis: str, points: np.ndarray, vectors: list[tuple[int, int]], k_max: int) -> np.ndarray:
    """P at each vector for each set: shape (sets, len(vectors))."""
    basis = check_torus_basis(basis)
    if basis not in RING_BASES:
        raise InvalidArgument(f"basis={basis!r} has no ring measurement; allowed: {', '.join(map(repr, RING_BASES))}")
    n_samples = points.shape[1]
    grid = _complex_grid(points, k_max)
    idx = lambda a, b: (slice(None), a + k_max, b + k_max)  # noqa: E731
    values = []
    for a, b in vectors:
        if basis == "complex":
            f = grid[idx(a, b)]
        else:  # 2 cos(u) cos(v) = Re e^{-i(u+v)} + Re e^{-i(u-v)}; a cos factor at 0 is 1, not sqrt 2
            f = (grid[idx(a, b)].real + grid[idx(a, -b)].real) / (np.sqrt(2) ** ((a == 0) + (b == 0)))
        values.append(np.abs(f) ** 2 / n_samples)
    return np.stack(values, axis=1)


def expected_ring_variance(basis: str, vectors: list[tuple[int, int]], n_samples: int, runs_k: int) -> float:
    """E of the unbiased variance over the ring's values of K averaged periodograms, exactly."""
    n = len(vectors)
    cov = np.empty((n, n))
    if basis == "complex":
        forms = {r: float(complex_pair_covariance(r).subs(N_symbol, n_samples)) for r in ("same", "opposite", "other")}
        for i, a in enumerate(vectors):
            for j, b in enumerate(vectors):
                relation = "same" if a == b else "opposite" if a == (-b[0], -b[1]) else "other"
                cov[i, j] = forms[relation]
    else:
        general = sp.lambdify((rho, cross), general_covariance().subs(N_symbol, n_samples))
        for i, a in enumerate(vectors):
            for j, b in enumerate(vectors[i:], start=i):
                r, c = pair_moments(basis, a, b)
                cov[i, j] = cov[j, i] = general(float(r), float(c))
    return expected_unbiased_variance(cov / runs_k)


def measure_rings(basis: str, n_samples: int, runs_k: int, repetitions: int, rings, seed: int = 0,
                  points: np.ndarray | None = None) -> list[Ring]:
    """Radial mean and ring variance per ring, over ``repetitions`` sets of K point sets (or given points)."""
    n_samples = validation.check_samples_count(n_samples)
    k_max = int(np.ceil(max(r + w for r, w in rings)))
    vector_sets = [ring_vectors(r, w, k_max) for r, w in rings]
    flat = [v for vs in vector_sets for v in vs]
    if points is None:
        points = white_noise_points(seed, n_samples, repetitions * runs_k)
    p = ring_periodograms(basis, points, flat, k_max).reshape(repetitions, runs_k, -1).mean(axis=1)
    out, start = [], 0
    for (r, w), vectors in zip(rings, vector_sets):
        values = p[:, start:start + len(vectors)]
        start += len(vectors)
        out.append(measure(f"{r:g} <= |k| < {r + w:g}", values, n_samples, runs_k,
                           expected_ring_variance(basis, vectors, n_samples, runs_k)))
    return out


# ---- Rings of a user's point sets: the K-averaged periodogram on a grid, any ring layout ----

GRID_BYTES_PER_VECTOR = 48
"""Peak bytes per integer wavevector of the grid: the transform's complex output (16), the
K-averaged periodogram (8), |k|^2 (8), the ring index (8) and one temporary (8)."""


def grid_radius(layout: RingLayout) -> int:
    """The largest |kx|, |ky| any ring reaches (psa's grid [-ftsize, ftsize - 1] lies inside)."""
    return max(1, math.ceil(layout.outer))


def check_grid_memory(k_max: int, n_samples: int, remedy: str = "use fewer or narrower rings") -> None:
    modes = 2 * k_max + 1
    needed = GRID_BYTES_PER_VECTOR * modes**2 + 40 * n_samples
    if needed > validation.MEMORY_LIMIT_BYTES:
        raise InvalidArgument(f"rings out to |k| = {k_max} need a {modes} x {modes} grid of wavevectors, about "
                              f"{needed / 2**30:.1f} GiB (limit {validation.MEMORY_LIMIT_BYTES / 2**30:.0f} GiB); "
                              f"{remedy}")


def averaged_periodogram(basis: str, point_sets: np.ndarray, k_max: int, eps: float = TRANSFORM_EPS) -> np.ndarray:
    """The K-averaged periodogram at every integer vector with |kx|, |ky| <= k_max: grid[kx + k_max, ky + k_max].

    One finufft type-1 transform per set, accumulated, so memory does not grow with K;
    ``eps`` is finufft's requested relative precision (the tests hold it against a direct sum).
    cos-cos: 2 cos(u) cos(v) = Re e^{-i(u+v)} + Re e^{-i(u-v)}, a cos factor at 0 is 1, not sqrt 2.
    """
    basis = check_torus_basis(basis)
    if basis not in RING_BASES:
        raise InvalidArgument(f"basis={basis!r} has no ring measurement; allowed: {', '.join(map(repr, RING_BASES))}")
    sets, n_samples, _ = point_sets.shape
    check_grid_memory(k_max, n_samples)
    modes = 2 * k_max + 1
    plan = type1_plan((modes, modes), eps)
    strengths = np.ones(n_samples, dtype=np.complex128)
    total = np.zeros((modes, modes))
    k = np.arange(-k_max, k_max + 1)
    zeros = (k == 0)[:, None].astype(int) + (k == 0)[None, :].astype(int)
    for points in point_sets:
        plan.setpts(2 * np.pi * points[:, 0], 2 * np.pi * points[:, 1])
        f = plan.execute(strengths)
        if basis == "complex":
            total += f.real**2 + f.imag**2
        else:
            total += ((f.real + f.real[:, ::-1]) / np.sqrt(2.0) ** zeros) ** 2
    return total / (sets * n_samples)


def wavevectors(k_max: int) -> tuple[np.ndarray, np.ndarray]:
    k = np.arange(-k_max, k_max + 1)
    return np.meshgrid(k, k, indexing="ij")


DOUBLE_ROUNDING = 2.0**-53
"""How far a coordinate read into a double may be from the file's decimal (half an ulp below 1)."""
SINGLE_ROUNDING = 2.0**-25
"""The same for a float, as psa reads its coordinates."""
ROUND_OFF_MARGIN = 100.0
"""A factor 10 in amplitude on the bounds below, so that a ring called round-off is far inside them."""


def round_off_floor(n_samples: int, k_outer: float, coordinate_rounding: float = DOUBLE_ROUNDING,
                    transform_eps: float = TRANSFORM_EPS) -> float:
    """The largest ring mean that rounding alone can produce in a ring reaching |k| = k_outer.

    F(k) = sum_j exp(-2 pi i k . x_j) is off by at most eps N from the transform (``transform_eps``,
    what the grid's plan asked for: ``plans.achievable_eps``) and by at
    most 2 pi |k| delta N from coordinates off by delta (each phase moves by 2 pi |k| delta),
    so P = |F|^2 / N by at most N (eps + 2 pi |k| delta)^2: a ring whose mean is below that
    (times ``ROUND_OFF_MARGIN``) holds no power that can be told from zero, and its
    anisotropy, a ratio of two round-off values, is undefined (a regular grid's empty rings).
    """
    return ROUND_OFF_MARGIN * n_samples * (transform_eps + 2 * math.pi * k_outer * coordinate_rounding) ** 2


@dataclass(frozen=True)
class RingRow:
    """One ring of a user's K point sets, next to exact white noise for the same N, K, basis and ring.

    ``round_off`` is ``round_off_floor`` for this ring: a radial mean at or below it is
    power at round-off level, and the ring has no anisotropy (``no_power``).
    """

    r_low: float
    r_high: float
    vectors: int
    radial_mean: float | None
    ring_variance: float | None
    white_radial_mean: float | None
    white_radial_mean_sd: float | None
    white_ring_variance: float | None
    round_off: float = 0.0

    @staticmethod
    def _db(variance, mean):
        # zero variance (complex N = 1: P = 1 at every k) has no dB value: None, never -inf
        if variance is None or mean is None or not variance > 1e-24 * mean**2:
            return None
        return float(10 * np.log10(variance / mean**2))

    @property
    def no_power(self) -> bool:
        """The ring has vectors, but its mean power is at round-off level (see ``round_off_floor``)."""
        return self.radial_mean is not None and not self.radial_mean > self.round_off

    @property
    def anisotropy_db(self) -> float | None:
        return None if self.no_power else self._db(self.ring_variance, self.radial_mean)

    @property
    def white_anisotropy_db(self) -> float | None:
        """10 log10(E s^2 / (E mean)^2): the exact expectations of numerator and denominator."""
        return self._db(self.white_ring_variance, self.white_radial_mean)

    def psa_values(self) -> tuple[float, float]:
        """(radial power, anisotropy dB) as psa writes them: 0 and 0 dB for an empty ring, -inf dB for one vector.

        Periodogram::RadialPower leaves an empty ring at 0; Anisotropy divides the sum of
        squares by Nr - 1 only when Nr > 1 and gives 1 (0 dB) when the mean is 0.
        """
        if not self.vectors:
            return 0.0, 0.0
        mean = float(self.radial_mean)
        if self.vectors == 1:
            return mean, (-math.inf if mean > 0 else 0.0)
        if not mean > 0:
            return mean, 0.0
        return mean, float(10 * np.log10(self.ring_variance / mean**2)) if self.ring_variance > 0 else -math.inf


@cache
def _cos_cos_classes():
    """(E ab, E a^2 b^2) of two 1D factors of a cos-cos lattice function: |k| = |l| = 0, |k| = |l| > 0, |k| != |l|.

    From ``pair_moments`` at representatives; that these classes are all there is (a 0
    against a nonzero frequency gives what two different nonzero ones give) is checked here
    on the derived values and in the tests against ``pair_moments`` on many pairs.
    """
    same0, same, zero_other, other = (tuple(float(v) for v in pair_moments("cos-cos", (a, 0), (b, 0)))
                                      for a, b in ((0, 0), (1, 1), (0, 1), (1, 2)))
    assert zero_other == other, "the cos-cos covariance classes need a zero-frequency case of their own"
    return same0, same, other


@cache
def _white_forms(basis: str, n_samples: int):
    """The exact pieces every ring needs at this N, evaluated once: E P(k != 0) and the pair covariances."""
    if basis == "complex":
        mean = float(general_mean_power("complex").subs(N_symbol, n_samples))  # any f with E f = 0, E |f|^2 = 1
        return mean, tuple(float(complex_pair_covariance(r).subs(N_symbol, n_samples))
                           for r in ("same", "opposite", "other"))
    mean = float(general_mean_power("real").subs(N_symbol, n_samples))
    return mean, sp.lambdify((rho, cross), general_covariance().subs(N_symbol, n_samples), modules="numpy")


def _covariance_sums(basis: str, vectors: np.ndarray, n_samples: int) -> tuple[float, float]:
    """(trace, sum) of the covariance matrix of the (single-set) periodogram values at nonzero ``vectors``.

    Complex: only k = +-k' are correlated (``complex_pair_covariance``).  cos-cos: the pair's
    (rho, cross) are products of the two coordinates' classes, so counting the vectors that
    share |kx|, |ky| or both gives the sum in O(n) instead of forming the n x n matrix.
    """
    n = len(vectors)
    if n == 0:
        return 0.0, 0.0
    key = lambda v: v[:, 0] * (1 << 32) + v[:, 1]  # noqa: E731
    if basis == "complex":
        same, opposite, other = _white_forms(basis, n_samples)[1]
        opposites = int(np.isin(key(-vectors), key(vectors)).sum())
        return n * same, n * same + opposites * opposite + (n * n - n - opposites) * other
    (_, c0), (_, c1), (_, c_other) = _cos_cos_classes()
    g = _white_forms(basis, n_samples)[1]
    u, w = np.abs(vectors[:, 0]), np.abs(vectors[:, 1])
    count = lambda a: np.unique(a, return_inverse=True, return_counts=True)  # noqa: E731
    _, iu, cu = count(u)
    _, iw, cw = count(w)
    _, iuw, cuw = count(u * (1 << 32) + w)
    both, only_u, only_w = cuw[iuw], cu[iu] - cuw[iuw], cw[iw] - cuw[iuw]
    rest = n - both - only_u - only_w
    cu_same, cw_same = np.where(u == 0, c0, c1), np.where(w == 0, c0, c1)
    diagonal = g(1.0, cu_same * cw_same) * np.ones(n)
    total = (both * diagonal + only_u * g(0.0, cu_same * c_other) + only_w * g(0.0, c_other * cw_same)
             + rest * g(0.0, c_other * c_other))
    return float(diagonal.sum()), float(np.sum(total))


def white_ring(basis: str, vectors: np.ndarray, n_samples: int, runs_k: int) -> tuple[float, float, float | None]:
    """Exact white noise on one ring: (E radial mean, SD of the radial mean, E unbiased ring variance).

    P(0) = N exactly (every basis function is 1 at k = 0), a constant: it adds to the
    ring's mean and to the spread of its values, not to the covariances.
    """
    vectors = np.asarray(vectors, dtype=np.int64).reshape(-1, 2)
    dc = (vectors == 0).all(axis=1)
    means = np.where(dc, float(n_samples), _white_forms(basis, n_samples)[0])
    trace, total = (s / runs_k for s in _covariance_sums(basis, vectors[~dc], n_samples))
    n = len(vectors)
    variance = unbiased_variance_expectation(trace, total, means) if n >= 2 else None
    return float(means.mean()), float(np.sqrt(max(total, 0.0)) / n), variance


def ring_moments(grid: np.ndarray, layout: RingLayout) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(ring of each grid vector, ring sizes, ring means, unbiased ring variances) of a periodogram grid."""
    k_max = (grid.shape[0] - 1) // 2
    kx, ky = wavevectors(k_max)
    ring = layout.ring_of(kx, ky).ravel()
    values = grid.ravel()
    inside = ring >= 0
    sizes = np.bincount(ring[inside], minlength=layout.count)
    sums = np.bincount(ring[inside], weights=values[inside], minlength=layout.count)
    means = np.divide(sums, sizes, out=np.full(layout.count, np.nan), where=sizes > 0)
    deviations = (values[inside] - means[ring[inside]]) ** 2  # two passes: no cancellation next to P(0) = N
    squares = np.bincount(ring[inside], weights=deviations, minlength=layout.count)
    variances = np.divide(squares, sizes - 1, out=np.full(layout.count, np.nan), where=sizes > 1)
    return ring, sizes, means, variances


def measure_layout(basis: str, point_sets: np.ndarray, layout: RingLayout,
                   coordinate_rounding: float = DOUBLE_ROUNDING) -> tuple[list[RingRow], np.ndarray]:
    """Each ring's radial mean and unbiased variance of the K-averaged periodogram, with exact white noise beside.

    Returns the rows and the averaged periodogram grid (for the picture).  ``coordinate_rounding``
    is how far the coordinates may be from the file's values (``SINGLE_ROUNDING`` when they
    were read into floats, as psa does); it sets each ring's ``round_off`` level.
    """
    runs_k, n_samples, _ = point_sets.shape
    k_max = grid_radius(layout)
    grid = averaged_periodogram(basis, point_sets, k_max)
    transform_eps = achievable_eps(TRANSFORM_EPS, (2 * k_max + 1,) * 2)
    ring, sizes, means, variances = ring_moments(grid, layout)
    kx, ky = wavevectors(k_max)
    order = np.argsort(ring, kind="stable")
    starts = np.searchsorted(ring[order], np.arange(layout.count))
    flat_vectors = np.stack([kx.ravel(), ky.ravel()], axis=1)[order]
    rows = []
    for i, (low, high) in enumerate(layout.edges()):
        n = int(sizes[i])
        members = flat_vectors[starts[i]:starts[i] + n]
        white_mean, white_sd, white_var = white_ring(basis, members, n_samples, runs_k) if n else (None, None, None)
        reach = float(np.sqrt((members**2).sum(axis=1).max())) if n else float(high)
        rows.append(RingRow(float(low), float(high), n, float(means[i]) if n else None,
                            float(variances[i]) if n >= 2 else None, white_mean, white_sd, white_var,
                            round_off_floor(n_samples, reach, coordinate_rounding, transform_eps)))
    return rows, grid
