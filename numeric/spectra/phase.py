"""The exact phase omega x mod 1 for every finite float omega and x in [0, 1].

Why the exact phase: omega and x are floats, that is dyadic rationals, so omega x
mod 1 is a well-defined number that float64 arithmetic can form exactly.  Write
x = M 2^(e - 53) with M < 2^53 an integer (``frexp``); then omega x = w M with
w = omega 2^(e - 53) (a power-of-two scaling: exact), and w M = (w - rint w) M mod 1
because rint(w) M is an integer.  g = w - rint(w) lies in [-1/2, 1/2], so g M is
formed exactly as p + err (Dekker's error-free product, no overflow possible) and
p - rint(p) + err is omega x mod 1 up to one final rounding (~1e-16 turns), for
every finite omega up to 1.8e308.  Where |omega x| < 1/4 the plain product is used
instead: it is exact to 2^-53 relative there, and the scaling could underflow.  The
plain float64 phase 2 pi omega x is off by ~1e-7 rad at omega = 1e8 and meaningless
beyond 1e16.
"""

from __future__ import annotations

import numpy as np

_SPLIT = 134217729.0  # 2^27 + 1: Veltkamp's splitter for float64


def split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = _SPLIT * a
    high = c - (c - a)
    return high, a - high


def sample_parts(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x = M 2^(e - 53) with M an integer below 2^53: (exponent e - 53, M's two halves, x)."""
    fraction, exponent = np.frexp(x)
    mantissa = np.ldexp(fraction, 53)
    m_hi, m_lo = split(mantissa)
    return exponent - 53, m_hi, m_lo, x


def turns_from_parts(omega: np.ndarray, parts) -> np.ndarray:
    """omega x mod 1 (in [-1, 1]) from ``sample_parts(x)``, exact up to the last rounding."""
    shift, m_hi, m_lo, x = parts
    w = np.ldexp(omega, shift)  # only scaled down: no overflow; underflow only where |omega x| < 2^-969
    g = w - np.rint(w)  # exact, in [-1/2, 1/2]
    p = g * (m_hi + m_lo)
    g_hi, g_lo = split(g)
    err = ((g_hi * m_hi - p) + g_hi * m_lo + g_lo * m_hi) + g_lo * m_lo
    product = omega * x  # the plain product: within 2^-53 relative of omega x, so exact enough when small
    return np.where(np.abs(product) < 0.25, product, (p - np.rint(p)) + err)


def fractional_turns(omega, x) -> np.ndarray:
    """omega * x minus an integer, formed exactly for every finite float omega and x in [0, 1]."""
    omega, x = np.broadcast_arrays(np.asarray(omega, dtype=np.float64), np.asarray(x, dtype=np.float64))
    return turns_from_parts(omega, sample_parts(x))
