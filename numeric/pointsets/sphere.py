"""Monte Carlo on the sphere: periodogram values of real spherical harmonics.

Points are uniform on S^2 (t = cos(theta) uniform on [-1, 1], phi uniform), drawn
per block from ``SeedSequence(seed, spawn_key=(3, N, block))``.  For a mode (l, m)
the periodogram value is P = (sum_j Y_lm(x_j))^2 / N, the spectrum on a surface in
the sense of the paper (eigenfunctions instead of Fourier modes).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from whitenoise_verify.derivations.general import (cross, general_covariance, general_mean_power,
    general_variance, kappa, rho)
from whitenoise_verify.derivations.sphere import (check_degree_order, cross_fourth_moment, harmonic, kappa_lm,
    phi, t)

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.estimators import Moments, merge_all
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.numeric.pointsets.rings import (Ring, expected_unbiased_variance, measure,
    unbiased_variance_expectation)

_BLOCK = 4096


@cache
def _evaluator(l: int, m: int):
    return sp.lambdify((t, phi), harmonic(l, m), modules="numpy")


def harmonic_values(l: int, m: int, cos_theta: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    check_degree_order(l, m)
    values = _evaluator(l, m)(cos_theta, azimuth)
    return np.broadcast_to(values, np.shape(cos_theta)).astype(np.float64)


def sphere_points(seed: int, n_samples: int, block: int, size: int) -> tuple[np.ndarray, np.ndarray]:
    rng = stream(seed, 3, n_samples, block)
    u = rng.random((2, size, n_samples))
    return 2.0 * u[0] - 1.0, 2.0 * np.pi * u[1]


def _periodograms(modes, cos_theta, azimuth) -> np.ndarray:
    """P for every run and mode: shape (runs, len(modes))."""
    n_samples = cos_theta.shape[1]
    return np.stack([harmonic_values(l, m, cos_theta, azimuth).sum(axis=1) ** 2 / n_samples for l, m in modes],
                    axis=1)


def simulate_modes(modes, n_samples: int, runs: int, seed: int = 0) -> Moments:
    """Moments of (P, P^2) for each mode, columns interleaved as (P, P^2) per mode."""
    n_samples, runs, seed = (validation.check_samples_count(n_samples), validation.check_runs(runs),
                             validation.check_seed(seed))
    for l, m in modes:
        check_degree_order(l, m)
    parts = []
    for block, start in enumerate(range(0, runs, _BLOCK)):
        size = min(_BLOCK, runs - start)
        p = _periodograms(modes, *sphere_points(seed, n_samples, block, size))
        parts.append(Moments.of(np.stack([p, p * p], axis=2).reshape(size, -1)))
    return merge_all(parts)


def exact_mean(n_samples: int) -> float:
    from whitenoise_verify.derivations import N

    return float(general_mean_power("real").subs(N, n_samples))


def exact_variance(l: int, m: int, n_samples: int, kappa_value: sp.Expr | None = None) -> float:
    """Var P = 2 - (3 - kappa_lm)/N by the general theorem (kappa_value overrides, for controls)."""
    value = kappa_lm(l, m) if kappa_value is None else kappa_value
    from whitenoise_verify.derivations import N

    return float(general_variance("real").subs({kappa: value, N: n_samples}))


def expected_ring_variance(l: int, n_samples: int, runs_k: int) -> float:
    """E of the unbiased variance over the 2l+1 modes of degree l, from the exact covariances.

    E s^2 = (sum_m Var_m - (1/n) sum_{m,m'} Cov_mm') / (n - 1), with Var and Cov of the
    K-averaged values (both divided by K); the modes' values are correlated, so this is
    not Var / K.
    """
    from whitenoise_verify.derivations import N

    orders = list(range(-l, l + 1))
    pair = general_covariance().subs({rho: 0, N: n_samples})
    cov = np.array([[exact_variance(l, a, n_samples) if a == b else float(pair.subs(cross, cross_fourth_moment(l, a, b)))
                     for b in orders] for a in orders])
    return expected_unbiased_variance(cov / runs_k)


def degree_rings(degrees, n_samples: int, runs_k: int, repetitions: int, seed: int = 0) -> list[Ring]:
    modes = [(l, m) for l in degrees for m in range(-l, l + 1)]
    rng = stream(seed, 4, n_samples, runs_k)
    u = rng.random((2, repetitions * runs_k, n_samples))
    p = _periodograms(modes, 2.0 * u[0] - 1.0, 2.0 * np.pi * u[1])
    averaged = p.reshape(repetitions, runs_k, -1).mean(axis=1)
    rings, start = [], 0
    for l in degrees:
        values = averaged[:, start:start + 2 * l + 1]
        start += 2 * l + 1
        rings.append(measure(f"degree {l}", values, n_samples, runs_k, expected_ring_variance(l, n_samples, runs_k)))
    return rings


# ---- Per-degree rings of a user's point sets: vectorised harmonics, exact white noise by quadrature ----

def degree_modes(lmax: int) -> list[tuple[int, int]]:
    """(l, m) for l = 1 .. lmax, m = -l .. l: the order of every per-mode array below."""
    return [(l, m) for l in range(1, lmax + 1) for m in range(-l, l + 1)]


def normalized_legendre(lmax: int, t: np.ndarray, degrees=None):
    """Yield (l, m, Q_lm(t)) for m >= 0 and l in ``degrees`` (default 0 .. lmax), E Q_lm^2 = 1 for t uniform on [-1, 1].

    Q_lm = sqrt((2l+1)(l-m)!/(l+m)!) |P_l^m| up to sign, by the standard stable recurrences
    of fully normalized associated Legendre functions: Q_mm from Q_m-1,m-1 by
    sqrt((2m+1)/(2m)) sin(theta), Q_m+1,m = sqrt(2m+3) t Q_mm, then Q_lm = a (t Q_l-1,m -
    b Q_l-2,m).  No Condon-Shortley phase (only squares of sums enter a periodogram).  Only
    two columns are held at a time, so memory is a few arrays of the points' size.
    """
    wanted = set(range(lmax + 1)) if degrees is None else set(degrees)
    s = np.sqrt(np.clip(1.0 - t * t, 0.0, None))
    diagonal = np.ones_like(t)
    for m in range(0, lmax + 1):
        if m:
            diagonal = np.sqrt((2 * m + 1) / (2 * m)) * s * diagonal
        if m in wanted:
            yield m, m, diagonal
        previous, current = diagonal, np.sqrt(2 * m + 3) * t * diagonal
        for l in range(m + 1, lmax + 1):
            if l > m + 1:
                a = np.sqrt((4 * l * l - 1) / (l * l - m * m))
                b = np.sqrt(((l - 1) ** 2 - m * m) / (4 * (l - 1) ** 2 - 1))
                previous, current = current, a * (t * current - b * previous)
            if l in wanted:
                yield l, m, current


def real_harmonics(lmax: int, cos_theta: np.ndarray, azimuth: np.ndarray, degrees=None) -> np.ndarray:
    """Y_lm at the points for the modes of ``degree_modes(lmax)`` (or of ``degrees`` only): shape (modes, points).

    sqrt 2 cos(m phi) Q_lm for m > 0, Q_l0, sqrt 2 sin(|m| phi) Q_l|m| for m < 0, as in
    ``derivations.sphere.harmonic`` (whose sign may differ), E Y^2 = 1.
    """
    degrees = list(range(1, lmax + 1)) if degrees is None else list(degrees)
    modes = [(l, m) for l in degrees for m in range(-l, l + 1)]
    row = {mode: i for i, mode in enumerate(modes)}
    out = np.empty((len(modes),) + np.shape(cos_theta))
    for l, m, q in normalized_legendre(lmax, cos_theta, degrees):
        if m == 0:
            out[row[l, 0]] = q
        else:
            out[row[l, m]] = np.sqrt(2.0) * np.cos(m * azimuth) * q
            out[row[l, -m]] = np.sqrt(2.0) * np.sin(m * azimuth) * q
    return out


def _angles(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.clip(vectors[..., 2], -1.0, 1.0), np.arctan2(vectors[..., 1], vectors[..., 0])


POINTS_PER_CHUNK = 1 << 18
"""Point values held per array while summing harmonics (2 MiB each, a handful of arrays)."""


def _harmonic_sums(cos_theta: np.ndarray, azimuth: np.ndarray, lmax: int) -> np.ndarray:
    """sum over the last axis of Y_lm, for every mode of ``degree_modes(lmax)``: shape (..., modes).

    Sums are accumulated column by column of the recurrence, so no (modes x points) array exists.
    """
    row = {mode: i for i, mode in enumerate(degree_modes(lmax))}
    out = np.empty(cos_theta.shape[:-1] + (len(row),))
    trig = {}
    for l, m, q in normalized_legendre(lmax, cos_theta, range(1, lmax + 1)):
        if m == 0:
            out[..., row[l, 0]] = q.sum(axis=-1)
            continue
        if m not in trig:
            trig = {m: (np.sqrt(2.0) * np.cos(m * azimuth), np.sqrt(2.0) * np.sin(m * azimuth))}
        cos_m, sin_m = trig[m]
        out[..., row[l, m]] = (q * cos_m).sum(axis=-1)
        out[..., row[l, -m]] = (q * sin_m).sum(axis=-1)
    return out


def degree_coefficients(point_sets: np.ndarray, lmax: int) -> np.ndarray:
    """a_lm = sum_j Y_lm(x_j) / sqrt(N) of each set of unit vectors (K, N, 3): shape (K, modes of ``degree_modes``).

    All K sets go through the recurrence together (arrays of shape (K, chunk)), the points in
    chunks so memory stays bounded whatever K, N and lmax.
    """
    sets, n_samples, _ = point_sets.shape
    chunk = max(1, POINTS_PER_CHUNK // sets)
    sums = np.zeros((sets, len(degree_modes(lmax))))
    for start in range(0, n_samples, chunk):
        sums += _harmonic_sums(*_angles(point_sets[:, start:start + chunk]), lmax)
    return sums / np.sqrt(n_samples)


def averaged_degree_periodogram(point_sets: np.ndarray, lmax: int) -> np.ndarray:
    """The K-averaged periodogram (sum_j Y_lm(x_j))^2 / N of unit vectors (K, N, 3), per mode of ``degree_modes``."""
    return (degree_coefficients(point_sets, lmax) ** 2).mean(axis=0)


@cache
def degree_cross_moments(l: int) -> np.ndarray:
    """E Y_la^2 Y_lb^2 for all orders a, b of degree l (diagonal: kappa_la), by exact quadrature.

    The measure is a product, so E = E_t[Q_l|a|^2 Q_l|b|^2] E_phi[T_a^2 T_b^2].  The t part is a
    polynomial of degree 4l: Gauss-Legendre with 2l + 1 nodes is exact to degree 4l + 1.  The
    phi part is a trigonometric polynomial of degree <= 4l: the uniform (4l + 1)-point rule is
    exact below degree 4l + 1.  Exact up to rounding; the tests compare with SymPy for l <= 4.
    """
    nodes, weights = np.polynomial.legendre.leggauss(2 * l + 1)
    q = {m: values for _, m, values in normalized_legendre(l, nodes, [l])}
    orders = range(-l, l + 1)
    t_part = np.array([q[abs(m)] ** 2 for m in orders])
    over_t = (t_part * (weights / 2)) @ t_part.T
    phis = 2 * np.pi * np.arange(4 * l + 1) / (4 * l + 1)
    trig = np.array([np.ones_like(phis) if m == 0 else 2 * (np.cos(m * phis) if m > 0 else np.sin(-m * phis)) ** 2
                     for m in orders])
    over_phi = trig @ trig.T / len(phis)
    return over_t * over_phi


SUM_ROUNDING = 1e-14
"""Relative rounding of a harmonic sum (the normalized recurrences to l = 64 and N additions, generously)."""


@dataclass(frozen=True)
class DegreeRow:
    """Degree l's 2l+1 modes of a user's K point sets, next to exact white noise of the same N and K.

    ``anisotropy_db`` is basis-independent: the degree's 2l + 1 harmonics span one eigenspace
    of the sphere's Laplacian, and ``haar_variance`` is the variance over m expected for a
    Haar-random orthonormal basis of it (``eigenspaces.haar_band``), the same for any rotation
    of the points.  ``ring_variance`` and ``per_mode_anisotropy_db`` are those of the real
    harmonics as fixed by the z axis: they change when the points are rotated.
    """

    l: int
    modes: int
    radial_mean: float
    ring_variance: float
    white_radial_mean: float
    white_radial_mean_sd: float
    white_ring_variance: float
    haar_variance: float = float("nan")
    white_haar_variance: float = float("nan")
    round_off: float = 0.0

    @staticmethod
    def _db(variance: float, mean: float) -> float | None:
        if not (variance > 1e-24 * mean**2) or not np.isfinite(variance):
            return None
        return float(10 * np.log10(variance / mean**2))

    @property
    def no_power(self) -> bool:
        """The degree's mean power is at round-off level (N (1e-14)^2 x 100): no anisotropy."""
        return not self.radial_mean > self.round_off

    @property
    def anisotropy_db(self) -> float | None:
        return None if self.no_power else self._db(self.haar_variance, self.radial_mean)

    @property
    def white_anisotropy_db(self) -> float | None:
        return self._db(self.white_haar_variance, self.white_radial_mean)

    @property
    def per_mode_anisotropy_db(self) -> float | None:
        """The variance over the 2l + 1 real harmonics of the fixed z axis: depends on the basis (the points' rotation)."""
        return None if self.no_power else self._db(self.ring_variance, self.radial_mean)

    @property
    def white_per_mode_anisotropy_db(self) -> float | None:
        return self._db(self.white_ring_variance, self.white_radial_mean)


@cache
def _degree_forms(n_samples: int):
    from whitenoise_verify.derivations import N

    return (sp.lambdify(cross, general_covariance().subs({rho: 0, N: n_samples}), modules="numpy"),
            sp.lambdify(kappa, general_variance("real").subs(N, n_samples), modules="numpy"))


def _degree_covariance(l: int, n_samples: int) -> np.ndarray:
    """Cov(P_a, P_b) of one set over degree l's orders, from kappa_lm and E Y_la^2 Y_lb^2."""
    c = degree_cross_moments(l)
    pair, variance = _degree_forms(n_samples)
    return np.where(np.eye(len(c), dtype=bool), variance(c), pair(c))


def white_degree(l: int, n_samples: int, runs_k: int) -> tuple[float, float, float]:
    """Exact white noise on degree l: (E radial mean, SD of the radial mean, E unbiased variance over m).

    Cov of two modes from the general theorem with rho = 0 (orthogonal) and c = E Y_a^2 Y_b^2;
    a mode with itself is Var P = 2 - (3 - kappa_lm)/N.
    """
    cov = _degree_covariance(l, n_samples) / runs_k
    means = np.full(len(cov), exact_mean(n_samples))
    # cov.sum() is the variance of the sum over m: >= 0, and exactly 0 at N = 1 (sum_m Y_lm^2 = 2l + 1 at
    # every point), where rounding can leave it at -1e-17: clipped, so the SD is 0, never NaN
    return float(means.mean()), float(np.sqrt(max(cov.sum(), 0.0)) / len(cov)), \
        unbiased_variance_expectation(np.trace(cov), cov.sum(), means)


def white_degree_haar(l: int, n_samples: int, runs_k: int) -> float:
    """Exact white noise's Haar variance over degree l (one eigenspace of dimension 2l + 1)."""
    from whitenoise_verify.numeric.pointsets.eigenspaces import white_haar_variance

    second = _degree_covariance(l, n_samples) + exact_mean(n_samples) ** 2  # E P_a P_b of one set
    return white_haar_variance(second, [np.arange(2 * l + 1)], runs_k)


def measure_degrees(point_sets: np.ndarray, lmax: int) -> list[DegreeRow]:
    """Per degree l = 1 .. lmax: radial mean, Haar (basis-independent) and per-mode variance, exact white noise beside."""
    from whitenoise_verify.numeric.pointsets.eigenspaces import haar_band

    runs_k, n_samples, _ = point_sets.shape
    a = degree_coefficients(point_sets, lmax)
    p = (a**2).mean(axis=0)
    floor = 100 * n_samples * SUM_ROUNDING**2
    rows, start = [], 0
    for l in range(1, lmax + 1):
        modes = slice(start, start + 2 * l + 1)
        start += 2 * l + 1
        values = p[modes]
        _, haar = haar_band(a[:, modes], [np.arange(2 * l + 1)])
        rows.append(DegreeRow(l, 2 * l + 1, float(values.mean()), float(values.var(ddof=1)),
                              *white_degree(l, n_samples, runs_k), haar, white_degree_haar(l, n_samples, runs_k),
                              floor))
    return rows


def uniform_sphere_points(seed: int, n_samples: int, sets: int, tag: int = 0) -> np.ndarray:
    """``sets`` sets of N uniform unit vectors: z = cos(theta) uniform on [-1, 1], phi uniform. Shape (sets, N, 3)."""
    u = stream(seed, 10, 1, n_samples, tag).random((2, sets, n_samples))
    z, azimuth = 2.0 * u[0] - 1.0, 2.0 * np.pi * u[1]
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(azimuth), r * np.sin(azimuth), z], axis=-1)
