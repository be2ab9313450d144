"""Monte Carlo check of the surface reference: area-uniform points against the general theorem.

For each discrete mode, E[P_i] = 1 and Var P_i = 2 - (3 - kappa_i)/N with kappa_i from
the exact quadrature; z-tests in one Holm family at the campaign's family-wise error
rate, with a control that must be rejected: the first mode's variance with kappa = 3
(the Gaussian value a "generic" function would give).  Points are drawn per block
from ``stream(seed, 12, 1, N, block)``.
"""

from __future__ import annotations

from statistics import NormalDist

import numpy as np

from .campaign import ALPHA, Check, holm
from .estimators import Moments, merge_all
from .mesh import Eigenbasis, area_uniform
from .surface import STREAM_TAG, _closed_forms, kappas, periodograms

_BLOCK = 4096
CONTROL_KAPPA = 3.0


def simulate_modes(basis: Eigenbasis, n_samples: int, runs: int, seed: int = 0) -> Moments:
    """Moments of (P_i, P_i^2) over ``runs`` sets of N area-uniform points, columns (P, P^2) per mode."""
    parts = []
    for block, start in enumerate(range(0, runs, _BLOCK)):
        size = min(_BLOCK, runs - start)
        triangles, barycentric = area_uniform(basis.mesh, stream_for(seed, n_samples, block), size * n_samples)
        p = periodograms(basis, triangles.reshape(size, n_samples), barycentric.reshape(size, n_samples, 3))
        parts.append(Moments.of(np.stack([p, p * p], axis=2).reshape(size, -1)))
    return merge_all(parts)


def stream_for(seed: int, n_samples: int, block: int) -> np.random.Generator:
    from .streams import stream

    return stream(seed, STREAM_TAG, 1, n_samples, block)


def mode_checks(basis: Eigenbasis, n_samples: int, runs: int, seed: int = 0,
                control_kappa: float | None = CONTROL_KAPPA) -> list[Check]:
    """E[P] and Var P of every mode at N, and (unless None) the control, for ``decide``.

    The control is resolvable where (3 - kappa)/N is many standard errors: small N.
    """
    mean, variance, _ = _closed_forms()
    moments = simulate_modes(basis, n_samples, runs, seed)
    checks = []
    for i, k in enumerate(kappas(basis)):
        where = f"mode {i + 1} (lambda = {basis.eigenvalues[i]:.6g}, kappa = {k:.6f})"
        var = float(variance(k, n_samples))
        checks.append(Check("surface", f"E[P], {where}", "mean", "surface", n_samples, None, mean, mean,
                            float(moments.mean[2 * i]), float(moments.mean_se[2 * i])))
        checks.append(Check("surface", f"Var P, {where}", "variance", "surface", n_samples, None, var, var,
                            float(moments.variance[2 * i]), float(moments.variance_se[2 * i])))
        if i == 0 and control_kappa is not None:
            checks.append(Check("control", f"Var P, {where}, with kappa = {control_kappa:g}", "variance", "surface",
                                n_samples, None, var, float(variance(control_kappa, n_samples)),
                                float(moments.variance[2 * i]), float(moments.variance_se[2 * i]), expect="fails"))
    return checks


def decide(checks: list[Check], alpha: float = ALPHA) -> tuple[list[Check], float]:
    """Holm-Bonferroni over the family; also the Bonferroni critical |z| of its first step."""
    return holm(checks, alpha), -NormalDist().inv_cdf(alpha / len(checks) / 2)
