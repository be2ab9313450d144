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

from derivations.general import cross, general_covariance, general_mean_power, general_variance, kappa, rho
from derivations.sphere import check_degree_order, cross_fourth_moment, harmonic, kappa_lm, phi, t

from . import validation
from .estimators import Moments, merge_all
from .streams import stream
from .rings import Ring, expected_unbiased_variance, measure, unbiased_variance_expectation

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
    from derivations import N

    return float(general_mean_power("real").subs(N, n_samples))


def exact_variance(l: int, m: int, n_samples: int, kappa_value: sp.Expr | None = None) -> float:
    """Var P = 2 - (3 - kappa_lm)/N by the general theorem (kappa_value overrides, for controls)."""
    value = kappa_lm(l, m) if kappa_value is None else kappa_value
    from derivations import N

    return float(general_variance("real").subs({kappa: value, N: n_samples}))


def expected_ring_variance(l: int, n_samples: int, runs_k: int) -> float:
    """E of the unbiased variance over the 2l+1 modes of degree l, from the exact covariances.

    E s^2 = (sum_m Var_m - (1/n) sum_{m,m'} Cov_mm') / (n - 1), with Var and Cov of the
    K-averaged values (both divided by K); the modes' values are correlated, so this is
    not Var / K.
    """
    from derivations import N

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


def normalized_legendre(lmax: int, t: np.ndarray) -> dict[tuple[int, int], np.ndarray]:
    """Q_lm(t), m >= 0, with E Q_lm^2 = 1 for t uniform on [-1, 1]: sqrt((2l+1)(l-m)!/(l+m)!) |P_l^m(t)| up to sign.

    The standard stable recurrences of fully normalized associated Legendre functions:
    Q_mm from Q_m-1,m-1 by sqrt((2m+1)/(2m)) sin(theta), Q_m+1,m = sqrt(2m+3) t Q_mm, then
    Q_lm = a (t Q_l-1,m - b Q_l-2,m).  The sign (Condon-Shortley phase) is dropped: only
    squares of sums enter a periodogram.
    """
    s = np.sqrt(np.clip(1.0 - t * t, 0.0, None))
    q = {(0, 0): np.ones_like(t)}
    for m in range(1, lmax + 1):
        q[m, m] = np.sqrt((2 * m + 1) / (2 * m)) * s * q[m - 1, m - 1]
    for m in range(0, lmax):
        q[m + 1, m] = np.sqrt(2 * m + 3) * t * q[m, m]
        for l in range(m + 2, lmax + 1):
            a = np.sqrt((4 * l * l - 1) / (l * l - m * m))
            b = np.sqrt(((l - 1) ** 2 - m * m) / (4 * (l - 1) ** 2 - 1))
            q[l, m] = a * (t * q[l - 1, m] - b * q[l - 2, m])
    return q


def real_harmonics(lmax: int, cos_theta: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    """Y_lm at the points for every mode of ``degree_modes(lmax)``: shape (modes, points), E Y^2 = 1.

    sqrt 2 cos(m phi) Q_lm for m > 0, Q_l0, sqrt 2 sin(|m| phi) Q_l|m| for m < 0, as in
    ``derivations.sphere.harmonic`` (up to sign).
    """
    q = normalized_legendre(lmax, cos_theta)
    rows = []
    for l, m in degree_modes(lmax):
        angular = 1.0 if m == 0 else np.sqrt(2.0) * (np.cos(m * azimuth) if m > 0 else np.sin(-m * azimuth))
        rows.append(q[l, abs(m)] * angular)
    return np.array(rows)


def _angles(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.clip(vectors[..., 2], -1.0, 1.0), np.arctan2(vectors[..., 1], vectors[..., 0])


def averaged_degree_periodogram(point_sets: np.ndarray, lmax: int, chunk: int = 4096) -> np.ndarray:
    """The K-averaged periodogram (sum_j Y_lm(x_j))^2 / N of unit vectors (K, N, 3), per mode of ``degree_modes``."""
    sets, n_samples, _ = point_sets.shape
    total = np.zeros(len(degree_modes(lmax)))
    for points in point_sets:
        sums = np.zeros_like(total)
        for start in range(0, n_samples, chunk):  # bounded memory: modes x chunk values at a time
            sums += real_harmonics(lmax, *_angles(points[start:start + chunk])).sum(axis=1)
        total += sums**2
    return total / (sets * n_samples)


@cache
def degree_cross_moments(l: int) -> np.ndarray:
    """E Y_la^2 Y_lb^2 for all orders a, b of degree l (diagonal: kappa_la), by exact quadrature.

    Y_a^2 Y_b^2 is a polynomial of degree 4l in t times a trigonometric polynomial of
    degree <= 4l in phi: Gauss-Legendre with 2l + 1 nodes (exact to degree 4l + 1) times the
    uniform (4l + 1)-point rule in phi (exact below degree 4l + 1) integrates it exactly,
    up to rounding.  The tests compare it with the SymPy values for l <= 4.
    """
    nodes, weights = np.polynomial.legendre.leggauss(2 * l + 1)
    phis = 2 * np.pi * np.arange(4 * l + 1) / (4 * l + 1)
    t_grid, phi_grid = np.meshgrid(nodes, phis, indexing="ij")
    w = (np.outer(weights / 2, np.full(len(phis), 1 / len(phis)))).ravel()
    first = sum(2 * k + 1 for k in range(1, l))  # the offset of degree l in ``degree_modes``
    squares = real_harmonics(l, t_grid.ravel(), phi_grid.ravel())[first:first + 2 * l + 1] ** 2
    return (squares * w) @ squares.T


@dataclass(frozen=True)
class DegreeRow:
    """Degree l's 2l+1 modes of a user's K point sets, next to exact white noise of the same N and K."""

    l: int
    modes: int
    radial_mean: float
    ring_variance: float
    white_radial_mean: float
    white_radial_mean_sd: float
    white_ring_variance: float

    @property
    def anisotropy_db(self) -> float | None:
        return None if not self.ring_variance > 1e-24 * self.radial_mean**2 else \
            float(10 * np.log10(self.ring_variance / self.radial_mean**2))

    @property
    def white_anisotropy_db(self) -> float | None:
        return float(10 * np.log10(self.white_ring_variance / self.white_radial_mean**2))


def white_degree(l: int, n_samples: int, runs_k: int) -> tuple[float, float, float]:
    """Exact white noise on degree l: (E radial mean, SD of the radial mean, E unbiased variance over m).

    Cov of two modes from the general theorem with rho = 0 (orthogonal) and c = E Y_a^2 Y_b^2;
    a mode with itself is Var P = 2 - (3 - kappa_lm)/N.
    """
    from derivations import N

    c = degree_cross_moments(l)
    pair = sp.lambdify(cross, general_covariance().subs({rho: 0, N: n_samples}), modules="numpy")
    variance = sp.lambdify(kappa, general_variance("real").subs(N, n_samples), modules="numpy")
    cov = np.where(np.eye(len(c), dtype=bool), variance(c), pair(c)) / runs_k
    means = np.full(len(c), exact_mean(n_samples))
    return float(means.mean()), float(np.sqrt(cov.sum()) / len(c)), \
        unbiased_variance_expectation(np.trace(cov), cov.sum(), means)


def measure_degrees(point_sets: np.ndarray, lmax: int) -> list[DegreeRow]:
    runs_k, n_samples, _ = point_sets.shape
    p = averaged_degree_periodogram(point_sets, lmax)
    rows, start = [], 0
    for l in range(1, lmax + 1):
        values = p[start:start + 2 * l + 1]
        start += 2 * l + 1
        rows.append(DegreeRow(l, 2 * l + 1, float(values.mean()), float(values.var(ddof=1)),
                              *white_degree(l, n_samples, runs_k)))
    return rows


def uniform_sphere_points(seed: int, n_samples: int, sets: int, tag: int = 0) -> np.ndarray:
    """``sets`` sets of N uniform unit vectors: z = cos(theta) uniform on [-1, 1], phi uniform. Shape (sets, N, 3)."""
    u = stream(seed, 10, 1, n_samples, tag).random((2, sets, n_samples))
    z, azimuth = 2.0 * u[0] - 1.0, 2.0 * np.pi * u[1]
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(azimuth), r * np.sin(azimuth), z], axis=-1)
