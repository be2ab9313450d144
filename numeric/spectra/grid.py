"""P at the integer frequencies k = 0..k_max by one finufft type-1 transform per run."""

from __future__ import annotations

import numpy as np

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.spectra.plans import type1_plan


GRID_EPS = 1e-12
"""finufft's requested relative precision for the integer grid."""


def grid_plan(k_max: int, eps: float = GRID_EPS):
    """finufft's type-1 plan for the modes -k_max..k_max (reusable: new points per run)."""
    return type1_plan((2 * k_max + 1,), eps)


def grid_sums(basis: str, samples: np.ndarray, k_max: int, eps: float = GRID_EPS, plan=None) -> np.ndarray:
    """F(k) for k = 0..k_max for each run, by finufft type 1 (one plan, new points per run)."""
    runs, n_samples = samples.shape
    plan = grid_plan(k_max, eps) if plan is None else plan
    # real basis: sqrt 2 sum cos(2 pi k x) = sqrt 2 Re F_complex(k)
    strengths = np.ones(n_samples, dtype=np.complex128)
    out = np.empty((runs, k_max + 1), dtype=np.complex128)
    for r in range(runs):
        plan.setpts(2.0 * np.pi * samples[r])
        out[r] = plan.execute(strengths)[k_max:]  # modes -k_max..k_max, keep k >= 0
    if basis == "real":
        return np.sqrt(2.0) * out.real
    return out


def grid_periodogram(basis: str, samples, k_max: int) -> np.ndarray:
    """P(k) for the integer frequencies k = 0..k_max: shape (runs, k_max + 1), by finufft."""
    basis = validation.check_basis(basis)
    samples = validation.check_sample_array(samples)
    k_max = validation.check_samples_count(k_max, name="k_max")
    validation.check_memory(samples.shape[0] * (k_max + 1) * 16, "the grid periodogram array")
    return np.abs(grid_sums(basis, samples, k_max)) ** 2 / samples.shape[1]
