"""The direct sum F(omega) = sum_j f(x_j) with the exact phase: the slow twin of every fast path.

The tests hold every fast path (``lattice``, ``grid``) to it, with a tolerance tied
to finufft's requested precision (as finufft's own tests do); ``naive_periodogram``
is the benchmark's baseline without phase care.
"""

from __future__ import annotations

import numpy as np

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.spectra.phase import sample_parts, turns_from_parts

_TEMP_BYTES = 64 << 20  # every temporary of the direct sum stays near 64 MiB
_VALUES_PER_CHUNK_BYTES = 96  # bytes per (run, omega, sample) value the direct sum holds at once


def checked_arguments(basis, samples, omegas):
    basis = validation.check_basis(basis)
    samples = validation.check_sample_array(samples)
    omegas = validation.check_omegas(omegas)
    validation.check_memory(samples.shape[0] * omegas.size * 16, "the periodogram array")
    return basis, samples, omegas


def _basis_sum(basis: str, turns: np.ndarray) -> np.ndarray:
    """F = sum_j f(x_j) over the last axis, from the reduced phases in turns."""
    angle = 2.0 * np.pi * turns
    if basis == "complex":
        return np.cos(angle).sum(axis=-1) - 1j * np.sin(angle).sum(axis=-1)
    return np.sqrt(2.0) * np.cos(angle).sum(axis=-1)


def _rows_per_chunk(n_samples: int, n_omegas: int, bytes_per_value: int = 64) -> int:
    """Runs per chunk so that the temporary (runs, omegas, N) arrays stay near 64 MiB."""
    return max(1, _TEMP_BYTES // max(1, n_samples * n_omegas * bytes_per_value))


def _chunks(runs: int, n_samples: int, n_omegas: int):
    """(run slice, sample slice, omega slice) tiles whose (runs, omegas, samples) temporaries stay bounded."""
    budget = max(1, _TEMP_BYTES // _VALUES_PER_CHUNK_BYTES)
    omega_step = max(1, min(n_omegas, budget))
    sample_step = max(1, min(n_samples, budget // omega_step))
    run_step = max(1, budget // (omega_step * sample_step))
    for r in range(0, runs, run_step):
        for w in range(0, n_omegas, omega_step):
            for s in range(0, n_samples, sample_step):
                yield slice(r, r + run_step), slice(s, s + sample_step), slice(w, w + omega_step)


def direct_sums(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """F(omega) for each run by the direct sum: shape (runs, len(omegas)), complex (or real for 'real').

    Tiles over runs, samples and frequencies, so no temporary exceeds ~64 MiB whatever
    the shape (partial sums over sample tiles are added up).
    """
    runs, n_samples = samples.shape
    out = np.zeros((runs, omegas.size), dtype=np.complex128 if basis == "complex" else np.float64)
    for rows, cols, freqs in _chunks(runs, n_samples, omegas.size):
        parts = sample_parts(samples[rows, cols])
        turns = turns_from_parts(omegas[None, freqs, None], tuple(p[:, None, :] for p in parts))
        out[rows, freqs] += _basis_sum(basis, turns)
    return out


def direct_periodogram(basis: str, samples, omegas) -> np.ndarray:
    """P by the direct exact-phase sum only: the slow reference twin of ``periodogram``."""
    basis, samples, omegas = checked_arguments(basis, samples, omegas)
    return np.abs(direct_sums(basis, samples, omegas)) ** 2 / samples.shape[1]


def naive_periodogram(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """The textbook sum of exponentials in float64, no phase care: the benchmark's baseline."""
    phase = 2.0 * np.pi * omegas[None, :, None] * samples[:, None, :]
    if basis == "complex":
        sums = np.exp(-1j * phase).sum(axis=-1)
    else:
        sums = np.sqrt(2.0) * np.cos(phase).sum(axis=-1)
    return np.abs(sums) ** 2 / samples.shape[1]
