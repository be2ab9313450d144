"""Argument checks for the numeric half; every failure is a derivations.InvalidArgument.

Comparisons are written so that NaN fails them (``not (x >= 1)``).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from derivations.errors import InvalidArgument, check_basis

MEMORY_LIMIT_BYTES = 1 << 30
"""Peak memory the numeric kernels may plan for (1 GiB)."""

SEED_MAX = 2**63 - 1


def check_samples_count(value: object, name: str = "N") -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not value >= 1:
        raise InvalidArgument(f"{name}={value!r} must be an integer >= 1")
    return int(value)


def check_runs(value: object) -> int:
    return check_samples_count(value, name="runs")


def check_seed(value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value <= SEED_MAX:
        raise InvalidArgument(f"seed={value!r} must be an integer from 0 to 2**63 - 1")
    return int(value)


def check_omegas(values: object) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 1 or array.size == 0:
        raise InvalidArgument(f"omegas of shape {array.shape} must be a non-empty 1-D array of frequencies")
    bad = array[~np.isfinite(array)]
    if bad.size:
        raise InvalidArgument(f"omega={float(bad[0])!r} must be a finite real number")
    return array


def check_sample_array(samples: object) -> np.ndarray:
    array = np.asarray(samples, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] == 0:
        raise InvalidArgument(f"samples of shape {array.shape} must have shape (runs, N) with N >= 1")
    if not (np.all(array >= 0) and np.all(array <= 1)):
        raise InvalidArgument("samples must lie in [0, 1] (white-noise positions), and none may be NaN")
    return array


def check_workers(value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not value >= 1:
        raise InvalidArgument(f"workers={value!r} must be an integer >= 1 (1: this process only)")
    return int(value)


def check_chunk_blocks(value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not value >= 1:
        raise InvalidArgument(f"chunk_blocks={value!r} must be an integer >= 1 (blocks per task)")
    return int(value)


def check_budget(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (value > 0 and math.isfinite(value)):
        raise InvalidArgument(f"budget={value!r} must be a positive number of seconds")
    return float(value)


def check_memory(nbytes: int, what: str) -> None:
    if not nbytes <= MEMORY_LIMIT_BYTES:
        raise InvalidArgument(
            f"{what} would need {nbytes / 2**30:.1f} GiB, over the 1 GiB limit; ask for fewer runs or samples")


__all__ = ["InvalidArgument", "check_basis"]
