"""Monte Carlo check of the surface reference: area-uniform points against the general theorem.

For each discrete mode, E[P_i] = 1 and Var P_i = 2 - (3 - kappa_i)/N with kappa_i from
the exact quadrature; for each band of two or more modes, the expected unbiased
variance over the band with every covariance counted.  All are z-tests in one Holm
family at the campaign's family-wise error rate, with controls that must be rejected
wherever the Monte Carlo can resolve them: the lowest-kappa mode's variance with the
Gaussian kappa = 3, and the largest band's variance with the covariances ignored.
Points come per block from ``stream(seed, 12, 1, N, block)`` (modes) and
``stream(seed, 12, 4, N, block)`` (bands).
"""

from __future__ import annotations

from dataclasses import replace
from statistics import NormalDist

import numpy as np

from whitenoise_verify.numeric.montecarlo.campaign import ALPHA, POWER_MARGIN, Check, holm
from whitenoise_verify.numeric.estimators import Moments, merge_all
from whitenoise_verify.numeric.surfaces.mesh import Eigenbasis, area_uniform
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.numeric.surfaces.bands import (STREAM_TAG, Band, _closed_forms, fourth_moments, kappas,
    periodogram_covariance, periodograms)

_BLOCK = 4096
CONTROL_KAPPA = 3.0


def _blocks(basis: Eigenbasis, n_samples: int, runs: int, seed: int, purpose: int, columns, progress=None) -> Moments:
    """Moments of columns(P) over ``runs`` sets of N area-uniform points, block by block.

    ``progress(sets)`` is called after each block with the point sets it drew (a progress bar's update).
    """
    parts = []
    for block, start in enumerate(range(0, runs, _BLOCK)):
        size = min(_BLOCK, runs - start)
        rng = stream(seed, STREAM_TAG, purpose, n_samples, block)
        triangles, barycentric = area_uniform(basis.mesh, rng, size * n_samples)
        p = periodograms(basis, triangles.reshape(size, n_samples), barycentric.reshape(size, n_samples, 3))
        parts.append(Moments.of(columns(p)))
        if progress is not None:
            progress(size)
    return merge_all(parts)


def simulate_modes(basis: Eigenbasis, n_samples: int, runs: int, seed: int = 0, progress=None) -> Moments:
    """Moments of (P_i, P_i^2), columns (P, P^2) per mode."""
    return _blocks(basis, n_samples, runs, seed, 1, lambda p: np.stack([p, p * p], axis=2).reshape(len(p), -1),
                   progress)


def simulate_bands(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs: int, seed: int = 0,
                   progress=None) -> Moments:
    """Moments of the unbiased variance over each band of one set's P (K = 1), one column per band."""
    return _blocks(basis, n_samples, runs, seed, 4,
                   lambda p: np.stack([p[:, b.modes].var(axis=1, ddof=1) for b in band_list], axis=1), progress)


def mode_checks(basis: Eigenbasis, n_samples: int, runs: int, seed: int = 0,
                control_kappa: float | None = CONTROL_KAPPA, progress=None) -> list[Check]:
    """E[P] and Var P of every mode at N, and (unless None) the control on the lowest-kappa mode."""
    mean, variance, _ = _closed_forms()
    moments = simulate_modes(basis, n_samples, runs, seed, progress)
    k = kappas(basis)
    control = int(np.argmin(k))  # farthest from 3: the most resolvable
    checks = []
    for i, kappa_i in enumerate(k):
        where = f"mode {i + 1} (lambda = {basis.eigenvalues[i]:.6g}, kappa = {kappa_i:.6f})"
        var, est, se = float(variance(kappa_i, n_samples)), float(moments.variance[2 * i]), float(moments.variance_se[2 * i])
        checks.append(Check("surface", f"E[P], {where}", "mean", "surface", n_samples, None, mean, mean,
                            float(moments.mean[2 * i]), float(moments.mean_se[2 * i])))
        checks.append(Check("surface", f"Var P, {where}", "variance", "surface", n_samples, None, var, var, est, se))
        if i == control and control_kappa is not None:
            checks.append(Check("control", f"Var P, {where}, with kappa = {control_kappa:g}", "variance", "surface",
                                n_samples, None, var, float(variance(control_kappa, n_samples)), est, se,
                                expect="decide"))
    return checks


def band_checks(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs: int, seed: int = 0,
                progress=None) -> list[Check]:
    """The variance over each band of two or more modes (K = 1), and the control on the largest band."""
    band_list = [b for b in band_list if len(b.modes) > 1]
    if not band_list:
        return []
    moments = simulate_bands(basis, band_list, n_samples, runs, seed, progress)
    c = fourth_moments(basis)
    largest = max(range(len(band_list)), key=lambda j: len(band_list[j].modes))
    checks = []
    for j, band in enumerate(band_list):
        cov = periodogram_covariance(c[np.ix_(band.modes, band.modes)], n_samples)
        exact = (np.trace(cov) - cov.sum() / len(band.modes)) / (len(band.modes) - 1)
        est, se = float(moments.mean[j]), float(moments.mean_se[j])
        label = f"band variance, {band.label} ({len(band.modes)} modes)"
        checks.append(Check("surface", label, "ring_variance", "surface", n_samples, None, exact, exact, est, se))
        if j == largest:
            naive = float(np.trace(cov) / len(band.modes))  # as if the modes' values were uncorrelated
            checks.append(Check("control", f"{label}, covariances ignored", "ring_variance", "surface", n_samples,
                                None, exact, naive, est, se, expect="decide"))
    return checks


def decide(checks: list[Check], alpha: float = ALPHA) -> tuple[list[Check], float]:
    """Holm-Bonferroni over the family, after each control is marked as must-fail where resolvable.

    A control whose false value is within (critical z + POWER_MARGIN) standard errors
    of the exact one cannot be told apart by this many runs: it is "unresolved".
    """
    z_crit = -NormalDist().inv_cdf(alpha / len(checks) / 2)

    def resolve(check: Check) -> Check:
        if check.expect != "decide":
            return check
        resolvable = abs(check.exact - check.tested) >= (z_crit + POWER_MARGIN) * check.se
        return replace(check, expect="fails" if resolvable else "unresolved")

    return holm([resolve(c) for c in checks], alpha), z_crit
