"""The periodogram P(omega) = |F(omega)|^2 / N for a batch of runs.

``periodogram`` picks the fastest exact path for the frequencies it is given
(``numeric.lattice``): integer frequencies, arithmetic progressions and clusters of
arbitrary real frequencies go through one finufft type-1 transform per run, with
the residual off the lattice handled by a short Taylor series; what is left goes
through ``direct_sums``, the plain sum over samples with the phase reduced exactly.
The direct sum is the reference the tests hold every fast path to, with a tolerance
tied to finufft's requested precision (as finufft's own tests do).

Why the exact phase: omega and x are floats, that is dyadic rationals, so omega x
mod 1 is a well-defined number that float64 arithmetic can form exactly.  Write
x = M 2^(e - 53) with M < 2^53 an integer (``frexp``); then omega x = w M with
w = omega 2^(e - 53) (a power-of-two scaling: exact), and w M = (w - rint w) M mod 1
because rint(w) M is an integer.  g = w - rint(w) lies in [-1/2, 1/2], so g M is
formed exactly as p + err (Dekker's error-free product, no overflow possible) and
p - rint(p) + err is omega x mod 1 up to one final rounding (~1e-16 turns), for
every finite omega up to 1.8e308.  Where |omega x| < 1/4 the plain product is used
instead: it is exact to 2^-53 relative there, and the scaling could underflow.  The plain float64 phase 2 pi omega x is off by
~1e-7 rad at omega = 1e8 and meaningless beyond 1e16.
"""

from __future__ import annotations

import numpy as np

from . import validation

_SPLIT = 134217729.0  # 2^27 + 1: Veltkamp's splitter for float64
_TEMP_BYTES = 64 << 20  # every temporary of the direct sum stays near 64 MiB
_VALUES_PER_CHUNK_BYTES = 96  # bytes per (run, omega, sample) value the direct sum holds at once


def _split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = _SPLIT * a
    high = c - (c - a)
    return high, a - high


def sample_parts(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x = M 2^(e - 53) with M an integer below 2^53: (exponent e - 53, M's two halves, x)."""
    fraction, exponent = np.frexp(x)
    mantissa = np.ldexp(fraction, 53)
    m_hi, m_lo = _split(mantissa)
    return exponent - 53, m_hi, m_lo, x


def turns_from_parts(omega: np.ndarray, parts) -> np.ndarray:
    """omega x mod 1 (in [-1, 1]) from ``sample_parts(x)``, exact up to the last rounding."""
    shift, m_hi, m_lo, x = parts
    w = np.ldexp(omega, shift)  # only scaled down: no overflow; underflow only where |omega x| < 2^-969
    g = w - np.rint(w)  # exact, in [-1/2, 1/2]
    p = g * (m_hi + m_lo)
    g_hi, g_lo = _split(g)
    err = ((g_hi * m_hi - p) + g_hi * m_lo + g_lo * m_hi) + g_lo * m_lo
    product = omega * x  # the plain product: within 2^-53 relative of omega x, so exact enough when small
    return np.where(np.abs(product) < 0.25, product, (p - np.rint(p)) + err)


def fractional_turns(omega, x) -> np.ndarray:
    """omega * x minus an integer, formed exactly for every finite float omega and x in [0, 1]."""
    omega, x = np.broadcast_arrays(np.asarray(omega, dtype=np.float64), np.asarray(x, dtype=np.float64))
    return turns_from_parts(omega, sample_parts(x))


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
    basis, samples, omegas = _checked(basis, samples, omegas)
    return np.abs(direct_sums(basis, samples, omegas)) ** 2 / samples.shape[1]


def _checked(basis, samples, omegas):
    basis = validation.check_basis(basis)
    samples = validation.check_sample_array(samples)
    omegas = validation.check_omegas(omegas)
    validation.check_memory(samples.shape[0] * omegas.size * 16, "the periodogram array")
    return basis, samples, omegas


def periodogram(basis: str, samples, omegas) -> np.ndarray:
    """P(omega) = |F(omega)|^2 / N for every run and every real omega: shape (runs, len(omegas)).

    Exact phase for every finite omega; integer grids, arithmetic progressions and dense
    clusters of frequencies go through finufft (``numeric.lattice``), the rest directly.
    """
    from .lattice import fast_sums

    basis, samples, omegas = _checked(basis, samples, omegas)
    return np.abs(fast_sums(basis, samples, omegas)) ** 2 / samples.shape[1]


GRID_EPS = 1e-12
"""finufft's requested relative precision for the integer grid."""


def grid_plan(k_max: int, eps: float = GRID_EPS):
    """finufft's type-1 plan for the modes -k_max..k_max (reusable: new points per run)."""
    import finufft

    return finufft.Plan(1, (2 * k_max + 1,), n_trans=1, eps=eps, isign=-1, nthreads=1, modeord=0)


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


def naive_periodogram(basis: str, samples: np.ndarray, omegas: np.ndarray) -> np.ndarray:
    """The textbook sum of exponentials in float64, no phase care: the benchmark's baseline."""
    phase = 2.0 * np.pi * omegas[None, :, None] * samples[:, None, :]
    if basis == "complex":
        sums = np.exp(-1j * phase).sum(axis=-1)
    else:
        sums = np.sqrt(2.0) * np.cos(phase).sum(axis=-1)
    return np.abs(sums) ** 2 / samples.shape[1]
