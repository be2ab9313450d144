"""The periodogram P(omega) = |F(omega)|^2 / N for a batch of runs.

Two paths, as in finufft's own tests: ``direct`` is the reference, a plain sum over
samples with the phase reduced exactly; ``grid`` computes integer frequencies
0..K with finufft's type-1 transform.  The tests hold the fast path to the direct
one with a tolerance tied to the requested precision.

Why the exact phase: at omega ~ 1e8 the float64 product 2 pi omega x is off by
~1e-7 rad.  We form omega x exactly as p + e (Dekker's error-free product), take
p minus its nearest integer (exact in float64), add e, and only then multiply by
2 pi, so the phase is right to ~1e-16 rad whatever omega.
"""

from __future__ import annotations

import numpy as np

from . import validation

_SPLIT = 134217729.0  # 2^27 + 1: Veltkamp's splitter for float64


def _split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = _SPLIT * a
    high = c - (c - a)
    return high, a - high


def fractional_turns(omega: np.ndarray, x: np.ndarray) -> np.ndarray:
    """omega * x minus its nearest integer, computed without losing the product's low bits.

    Exact product p + e = omega x (Dekker): the fraction p - round(p) is exact in float64,
    so the only rounding left is the final addition of e (below 1e-16 in turns).
    """
    p = omega * x
    a_hi, a_lo = _split(omega)
    b_hi, b_lo = _split(x)
    e = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return (p - np.rint(p)) + e


def _basis_sum(basis: str, turns: np.ndarray) -> np.ndarray:
    """F = sum_j f(x_j) over the last axis, from the reduced phases in turns."""
    angle = 2.0 * np.pi * turns
    if basis == "complex":
        return np.cos(angle).sum(axis=-1) - 1j * np.sin(angle).sum(axis=-1)
    return np.sqrt(2.0) * np.cos(angle).sum(axis=-1)


def _rows_per_chunk(n_samples: int, n_omegas: int, bytes_per_value: int = 64) -> int:
    """Runs per chunk so that the temporary (runs, omegas, N) arrays stay near 64 MiB."""
    return max(1, (64 << 20) // max(1, n_samples * n_omegas * bytes_per_value))


def sums_direct(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """F(omega) for each run: shape (runs, len(omegas)), complex (or real for 'real')."""
    runs, n_samples = samples.shape
    out = np.empty((runs, omegas.size), dtype=np.complex128 if basis == "complex" else np.float64)
    step = _rows_per_chunk(n_samples, omegas.size)
    for start in range(0, runs, step):
        block = samples[start:start + step]
        turns = fractional_turns(omegas[None, :, None], block[:, None, :])
        out[start:start + step] = _basis_sum(basis, turns)
    return out


def periodogram(basis: str, samples, omegas) -> np.ndarray:
    """P(omega) = |F(omega)|^2 / N for every run and every real omega: shape (runs, len(omegas))."""
    basis = validation.check_basis(basis)
    samples = validation.check_sample_array(samples)
    omegas = validation.check_omegas(omegas)
    validation.check_memory(samples.shape[0] * omegas.size * 16, "the periodogram array")
    sums = sums_direct(basis, samples, omegas)
    return np.abs(sums) ** 2 / samples.shape[1]


GRID_EPS = 1e-12
"""finufft's requested relative precision for the integer grid."""


def grid_sums(basis: str, samples: np.ndarray, k_max: int, eps: float = GRID_EPS) -> np.ndarray:
    """F(k) for k = 0..k_max for each run, by finufft type 1 (one plan, new points per run)."""
    import finufft

    runs, n_samples = samples.shape
    plan = finufft.Plan(1, (2 * k_max + 1,), n_trans=1, eps=eps, isign=-1, nthreads=1, modeord=0)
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


def naive_periodogram(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """The textbook sum of exponentials in float64, no phase care: the benchmark's baseline."""
    phase = 2.0 * np.pi * omegas[None, :, None] * samples[:, None, :]
    if basis == "complex":
        sums = np.exp(-1j * phase).sum(axis=-1)
    else:
        sums = np.sqrt(2.0) * np.cos(phase).sum(axis=-1)
    return np.abs(sums) ** 2 / samples.shape[1]
