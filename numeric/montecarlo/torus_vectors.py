"""Monte Carlo of E[P] and Var P on the torus at real frequency vectors (omega_1, omega_2).

P = |F|^2 / N with F = sum_j f(x_j, y_j), f = exp(-2 pi i (omega_1 x + omega_2 y)) for
the complex basis or (sqrt 2 cos 2 pi omega_1 x)(sqrt 2 cos 2 pi omega_2 y) for cos-cos,
the phases reduced exactly (``kernels.fractional_turns``).  Held to the closed forms
of ``derivations.torus.torus_moments`` at 30 digits.
Randomness: block b of N points draws from ``stream(seed, 7, N, b)``.
"""

from __future__ import annotations

from functools import cache

import mpmath
import numpy as np
import sympy as sp

from whitenoise_verify.derivations import N as N_symbol

from whitenoise_verify.numeric.estimators import Moments
from whitenoise_verify.numeric.spectra.phase import fractional_turns
from whitenoise_verify.numeric.montecarlo.simulation import block_plan, merge_into
from whitenoise_verify.numeric.streams import stream

VECTORS = ((1.0, 0.37), (1 / 3, 5.0), (0.5, 0.5), (1.0, 0.25), (1.5, 1.75))
BASES = ("complex", "cos-cos")
_BLOCK_POINTS = 1 << 18


def _block(basis: str, n_samples: int, vectors, seed: int, block: int, size: int) -> Moments:
    points = stream(seed, 7, n_samples, block).random((size, n_samples, 2))
    columns = []
    for w1, w2 in vectors:
        t1 = fractional_turns(w1, points[..., 0])
        t2 = fractional_turns(w2, points[..., 1])
        if basis == "complex":
            angle = 2 * np.pi * (t1 + t2)
            p = (np.cos(angle).sum(-1) ** 2 + np.sin(angle).sum(-1) ** 2) / n_samples
        else:
            p = (2 * np.cos(2 * np.pi * t1) * np.cos(2 * np.pi * t2)).sum(-1) ** 2 / n_samples
        columns += [p, p * p]
    return Moments.of(np.stack(columns, axis=1))


def simulate_vectors(basis: str, n_samples: int, runs: int, seed: int, vectors=VECTORS) -> Moments:
    """Moments of (P, P^2) at each vector, columns interleaved, merged in block order."""
    per = max(1, _BLOCK_POINTS // n_samples)
    total = None
    for b, size in block_plan(runs, per):
        total = merge_into(total, {"m": _block(basis, n_samples, vectors, seed, b, size)})
    return total["m"]


@cache
def _compiled(basis: str):
    from whitenoise_verify.derivations.torus import omega1, omega2, torus_moments

    mean, second = torus_moments(basis)  # derived once per basis (the induction engine: seconds)
    return sp.lambdify((omega1, omega2, N_symbol), (mean, second), modules="mpmath")


def exact_moments(basis: str, n_samples: int, w1: float, w2: float) -> tuple[float, float]:
    """(E[P], Var P) from the closed forms, at 30 digits."""
    with mpmath.workdps(30):
        mean, second = (mpmath.re(v) for v in _compiled(basis)(mpmath.mpf(w1), mpmath.mpf(w2), n_samples))
        return float(mean), float(second - mean * mean)
