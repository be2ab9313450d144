"""Monte Carlo on the sphere: periodogram values of real spherical harmonics.

Points are uniform on S^2 (t = cos(theta) uniform on [-1, 1], phi uniform), drawn
per block from ``SeedSequence(seed, spawn_key=(3, N, block))``.  For a mode (l, m)
the periodogram value is P = (sum_j Y_lm(x_j))^2 / N, the spectrum on a surface in
the sense of the paper (eigenfunctions instead of Fourier modes).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import sympy as sp

from derivations.general import cross, general_covariance, general_mean_power, general_variance, kappa, rho
from derivations.sphere import check_degree_order, cross_fourth_moment, harmonic, kappa_lm, phi, t

from . import validation
from .estimators import Moments, merge_all
from .streams import stream
from .rings import Ring, expected_unbiased_variance, measure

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
