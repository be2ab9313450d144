"""Monte Carlo estimates of E[P], E[P^2], Var P and the per-step residuals.

Randomness: the runs are cut into blocks of a size fixed by N alone; block b of a
run with seed s and N samples draws from ``Generator(PCG64(SeedSequence(s,
spawn_key=(N, b))))``.  Each block is reduced to a ``Moments`` accumulator, and the
blocks are merged in block order, so a result depends on (seed, N, runs) only, not
on the chunk size or the number of worker processes.

Per-step residuals use common random numbers: F_{N-1} is F_N without its last
sample, so Delta = E[step of one run] - (the document's printed terms) has the small
variance of a difference.
"""

from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass
from functools import cache

import numpy as np

from whitenoise_verify.derivations import BASES, document_step

from whitenoise_verify.numeric.montecarlo import cluster
from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.estimators import Moments
from whitenoise_verify.numeric.spectra.direct import _rows_per_chunk
from whitenoise_verify.numeric.spectra.phase import sample_parts, turns_from_parts
from whitenoise_verify.numeric.streams import stream

# Per-run columns, per frequency, in this order.
COLUMNS = ("P", "P2", "step_R", "step_S")

_BLOCK_VALUES = 1 << 22  # samples per block: a block is 32 MiB of float64 whatever N


def block_runs(n_samples: int) -> int:
    """Runs in one block, a function of N alone so that blocks are the same in every run."""
    return max(1, min(1024, _BLOCK_VALUES // n_samples))


def block_samples(seed: int, n_samples: int, block: int, size: int, tag: tuple[int, ...] = ()) -> np.ndarray:
    """The samples of one block: stream (N, block), or (*tag, N, block) for another purpose (a pilot)."""
    return stream(seed, *tag, n_samples, block).random((size, n_samples))


@cache
def _printed_terms(basis: str) -> tuple[float, float, float]:
    """The document's printed step terms (derived): c0 of R, c0 and c1 of S."""
    r, s = document_step(basis, "R"), document_step(basis, "S")
    return float(r.constant), float(s.constant), float(s.r_coefficient)


def _columns(basis: str, sums: np.ndarray, last: np.ndarray, n_samples: int) -> np.ndarray:
    """Per-run values (runs, omegas, 4): P, P^2, and the one-run R and S steps minus printed terms."""
    c0_r, c0_s, c1_s = _printed_terms(basis)
    now = np.abs(sums) ** 2
    before = np.abs(sums - last) ** 2
    n = float(n_samples)
    step_r = (now - before) / n - c0_r / n
    step_s = (now * now - before * before - c1_s * before) / n**2 - c0_s / n**2
    return np.stack([now / n, (now / n) ** 2, step_r, step_s], axis=-1)


def block_moments(bases: tuple[str, ...], n_samples: int, omegas: np.ndarray, seed: int,
                  block: int, size: int, tag: tuple[int, ...] = ()) -> dict[str, Moments]:
    """One block of runs reduced to moments of every column, for each basis."""
    samples = block_samples(seed, n_samples, block, size, tag)
    out = {}
    rows = _rows_per_chunk(n_samples, omegas.size, bytes_per_value=32)
    parts: dict[str, list[np.ndarray]] = {b: [] for b in bases}
    for start in range(0, size, rows):
        chunk = samples[start:start + rows]
        per_sample = tuple(p[:, None, :] for p in sample_parts(chunk))  # once per sample, not per frequency
        angle = 2.0 * np.pi * turns_from_parts(omegas[None, :, None], per_sample)
        cos, sin = np.cos(angle), np.sin(angle)
        for basis in bases:
            if basis == "complex":
                terms_sum, last = cos.sum(-1) - 1j * sin.sum(-1), cos[..., -1] - 1j * sin[..., -1]
            else:
                terms_sum, last = np.sqrt(2.0) * cos.sum(-1), np.sqrt(2.0) * cos[..., -1]
            parts[basis].append(_columns(basis, terms_sum, last, n_samples))
    for basis in bases:
        values = np.concatenate(parts[basis]).reshape(size, -1)
        out[basis] = Moments.of(values)
    return out


def _blocks_task(bases, n_samples, omegas, seed, blocks, tag=()) -> tuple[int, list[dict[str, Moments]]]:
    """Runs done and each block's moments, for ``merge_streamed`` to fold one block at a time, in order."""
    return sum(size for _, size in blocks), [block_moments(bases, n_samples, omegas, seed, b, size, tag)
                                             for b, size in blocks]


def merge_into(total: dict[str, Moments] | None, part: dict[str, Moments]) -> dict[str, Moments]:
    """The left fold's next step, per key: total (earlier blocks) merged with part (the next ones)."""
    if total is None:
        return part
    return {key: total[key].merge(value) for key, value in part.items()}


def block_plan(runs: int, per_block: int):
    """(block, runs in it) for every block, lazily: nothing is built per block up front."""
    for b in range((runs + per_block - 1) // per_block):
        yield b, min(per_block, runs - b * per_block)


def _grouped(plan, size: int):
    group = []
    for item in plan:
        group.append(item)
        if len(group) == size:
            yield group
            group = []
    if group:
        yield group


def merge_streamed(pool, calls, progress=None) -> dict[str, Moments]:
    """Fold the (runs, [moments per block]) results of ``calls`` block by block, in order, a bounded number
    in flight, nothing kept per block: the same left fold whatever the grouping of blocks into calls."""
    total = None
    for runs_done, blocks in cluster.ordered_results(pool, calls, cluster.window_for(pool)):
        for moments in blocks:
            total = merge_into(total, moments)
        if progress is not None:
            progress(runs_done)
    return total


def simulate(bases, n_samples: int, omegas, runs: int, seed: int = 0, workers: int = 1,
             chunk_blocks: int = 4, progress=None, scheduler: str | None = None, pool=None,
             tag: tuple[int, ...] = ()) -> dict[str, Moments]:
    """Moments of the per-run columns for each basis, merged over all blocks in block order.

    ``pool``: an open executor (``numeric.montecarlo.cluster``) to share; otherwise one is opened for
    ``workers`` local processes or the Dask ``scheduler``.  The result does not depend on either.
    ``tag``: a stream key prefix of another purpose (``numeric.streams``); () is the campaign's.
    """
    bases = tuple(validation.check_basis(b) for b in bases)
    n_samples = validation.check_samples_count(n_samples)
    omegas = validation.check_omegas(omegas)
    runs = validation.check_runs(runs)
    seed = validation.check_seed(seed)
    workers = validation.check_workers(workers)
    chunk_blocks = validation.check_chunk_blocks(chunk_blocks)
    if runs < 2:
        raise validation.InvalidArgument(f"runs={runs} must be at least 2 for a standard error")
    validation.check_memory(block_runs(n_samples) * n_samples * 8 * 3 + n_samples * omegas.size * 8 * 6,
                            f"one block of N={n_samples} samples at {omegas.size} frequencies")
    calls = ((_blocks_task, (bases, n_samples, omegas, seed, group, tag))
             for group in _grouped(block_plan(runs, block_runs(n_samples)), chunk_blocks))
    with _open(pool, workers, scheduler) as active:
        return merge_streamed(active, calls, progress)


def _open(pool, workers: int, scheduler: str | None):
    return nullcontext(pool) if pool is not None else cluster.executor(workers, scheduler)


@dataclass(frozen=True)
class MonteCarloResult:
    """Estimates and standard errors at each frequency, with what reproduces them."""

    basis: str
    N: int
    omegas: np.ndarray
    runs: int
    seed: int
    mean: np.ndarray
    mean_se: np.ndarray
    second_moment: np.ndarray
    second_moment_se: np.ndarray
    variance: np.ndarray
    variance_se: np.ndarray
    residual_R: np.ndarray
    residual_R_se: np.ndarray
    residual_S: np.ndarray
    residual_S_se: np.ndarray


def result_from_moments(basis: str, n_samples: int, omegas: np.ndarray, runs: int, seed: int,
                        moments: Moments) -> MonteCarloResult:
    k = len(COLUMNS)
    col = lambda i: slice(i, None, k)  # noqa: E731  (columns are interleaved per frequency)
    p, p2, r, s = (col(i) for i in range(k))
    return MonteCarloResult(
        basis, n_samples, omegas, runs, seed,
        mean=moments.mean[p], mean_se=moments.mean_se[p],
        second_moment=moments.mean[p2], second_moment_se=moments.mean_se[p2],
        variance=moments.variance[p], variance_se=moments.variance_se[p],
        residual_R=moments.mean[r], residual_R_se=moments.mean_se[r],
        residual_S=moments.mean[s], residual_S_se=moments.mean_se[s],
    )


def monte_carlo(basis: str, N: int, omegas, runs: int, seed: int = 0, workers: int = 1,
                chunk_blocks: int = 4, scheduler: str | None = None) -> MonteCarloResult:
    """E[P], E[P^2], Var P and the last step's residuals, estimated from ``runs`` runs of N samples."""
    omegas = validation.check_omegas(omegas)
    moments = simulate((basis,), N, omegas, runs, seed, workers, chunk_blocks,
                       scheduler=scheduler)[validation.check_basis(basis)]
    return result_from_moments(basis, N, omegas, runs, seed, moments)


__all__ = ["BASES", "COLUMNS", "MonteCarloResult", "monte_carlo", "simulate"]
