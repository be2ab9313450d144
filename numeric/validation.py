"""Argument checks for the numeric half; every failure is a derivations.InvalidArgument.

Comparisons are written so that NaN fails them (``not (x >= 1)``).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument, check_basis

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


def _real_array(values: object, name: str, what: str, look_at_items: bool = False) -> np.ndarray:
    """``values`` as a float64 array, refusing what would be converted silently or lossily.

    numpy would drop a complex value's imaginary part (with only a warning), read "0.5" or
    True as numbers, and turn a ragged list into a bare ValueError.
    """
    if look_at_items and isinstance(values, (list, tuple)):  # numpy would read [True, 2.0] as [1.0, 2.0]
        for item in values:
            if isinstance(item, (bool, np.bool_, str, bytes, complex, np.complexfloating)) or item is None:
                raise InvalidArgument(f"{name}={item!r} must be a real number ({what})")
    try:
        array = np.asarray(values)
    except (ValueError, TypeError):
        raise InvalidArgument(f"{name}s must be a rectangular array of real numbers ({what})") from None
    kind = array.dtype.kind
    if kind == "O":
        for item in array.flat:
            if isinstance(item, (bool, np.bool_, str, bytes)) or not isinstance(item, numbers.Real):
                raise InvalidArgument(f"{name}={item!r} must be a real number ({what})")
    elif kind not in "iuf":
        shown = repr(array.flat[0].item()) if array.size else f"an empty array of dtype {array.dtype}"
        reason = ("complex values are refused rather than losing their imaginary part" if kind == "c"
                  else f"dtype {array.dtype} is not real numbers")
        raise InvalidArgument(f"{name}={shown} must be a real number ({what}): {reason}")
    try:
        return array.astype(np.float64, copy=False)
    except OverflowError:  # Python integers beyond float64's range, in an object array
        raise InvalidArgument(f"{name}s must be real numbers within float64's range ({what})") from None


def check_omega(value: object, name: str = "omega") -> float:
    """One frequency: a finite real number (not a bool, a string or a complex number)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InvalidArgument(f"{name}={value!r} must be a finite real number")
    try:
        as_float = float(value)
    except OverflowError:  # an int or a Fraction beyond float64's range
        raise InvalidArgument(f"{name}={value!r} must be a finite real number within float64's range") from None
    if not math.isfinite(as_float):
        raise InvalidArgument(f"{name}={value!r} must be a finite real number")
    return as_float


def check_omegas(values: object) -> np.ndarray:
    array = _real_array(values, "omega", "frequencies", look_at_items=True)
    if array.ndim != 1 or array.size == 0:
        raise InvalidArgument(f"omegas of shape {array.shape} must be a non-empty 1-D array of frequencies")
    bad = array[~np.isfinite(array)]
    if bad.size:
        raise InvalidArgument(f"omega={float(bad[0])!r} must be a finite real number")
    return array


def check_sample_array(samples: object) -> np.ndarray:
    array = _real_array(samples, "sample", "positions in [0, 1]")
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


DIGITS_MIN, DIGITS_MAX = 15, 1000


def check_digits(value: object) -> int:
    """Working precision of a closed form: below 15 digits it is no better than float64, above 1000 slow."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not DIGITS_MIN <= value <= DIGITS_MAX:
        raise InvalidArgument(f"digits={value!r} must be an integer from {DIGITS_MIN} to {DIGITS_MAX}")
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
