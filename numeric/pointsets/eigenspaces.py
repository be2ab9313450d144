"""Basis-independent band statistics: the ring variance averaged over a Haar-random basis of each eigenspace.

The closed forms are ``derivations.haar``'s: for an eigenspace E of dimension d with
K-averaged coefficient matrix G_E = (1/K) sum_s a_s a_s^T (a_s the set's coefficients
F_i / sqrt N on E's modes), E_Q sum_{i in E} P_i^2 = ((tr G_E)^2 + 2 tr G_E^2) / (d + 2);
the band's radial mean, (1/n) sum_i P_i = (1/n) sum_E tr G_E, does not depend on the basis
at all.  So the band's Haar variance, (sum_E E_Q sum_E P_i^2 - n mean^2) / (n - 1), is a
function of the point sets and of the eigenspaces alone: the same for every rotation the
solver returns, every vertex order and every rotation of mesh and points together.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import sympy as sp

from whitenoise_verify.derivations.haar import S, T1, T2, d, haar_square_sum, white_trace_moments
from whitenoise_verify.derivations.model import K

DEGENERATE_GAP = 1e-6
"""Eigenvalues closer than this (relative) form one eigenspace: equal by symmetry, apart only by rounding."""


def eigenspaces(eigenvalues: np.ndarray, gap: float = DEGENERATE_GAP) -> list[np.ndarray]:
    """The modes grouped into eigenspaces: runs of sorted eigenvalues each within ``gap`` (relative) of the next.

    >>> [s.tolist() for s in eigenspaces(np.array([1.0, 2.0, 2.0 + 1e-9, 2.0 + 2e-9, 3.0]))]
    [[0], [1, 2, 3], [4]]
    """
    values = np.asarray(eigenvalues, dtype=np.float64)
    if len(values) == 0:
        return []
    order = np.argsort(values, kind="stable")
    ordered = values[order]
    breaks = np.flatnonzero(np.diff(ordered) > gap * np.maximum(np.abs(ordered[1:]), np.finfo(float).tiny)) + 1
    return [np.sort(order[part]) for part in np.split(np.arange(len(values)), breaks)]


@cache
def _forms():
    square = sp.lambdify((T1, T2, d), haar_square_sum(), modules="numpy")
    first, second = white_trace_moments()
    return square, sp.lambdify((S, d, K), first, modules="numpy"), sp.lambdify((S, d, K), second, modules="numpy")


def haar_band(coefficients: np.ndarray, spaces: list[np.ndarray]) -> tuple[float, float]:
    """(radial mean, Haar-expected unbiased variance) of a band from its coefficients (K, modes).

    ``spaces`` partition the band's columns into eigenspaces (indices into ``coefficients``'
    columns).  Leave-one-out rows work too: pass the K - 1 remaining sets.
    """
    a = np.asarray(coefficients, dtype=np.float64)
    runs_k, n = a.shape
    square, _, _ = _forms()
    total, squares = 0.0, 0.0
    for space in spaces:
        g = a[:, space].T @ a[:, space] / runs_k
        trace = float(np.trace(g))
        total += trace
        squares += float(square(trace**2, float((g * g).sum()), len(space)))
    mean = total / n
    return mean, ((squares - n * mean**2) / (n - 1) if n > 1 else float("nan"))


def white_haar_variance(second_moments: np.ndarray, spaces: list[np.ndarray], runs_k: int) -> float:
    """E over white noise of the band's Haar variance, exactly.

    ``second_moments`` is E[P_i P_j] of one set over the band's modes (n x n: the general
    theorem's covariance + 1); E (tr G_E)^2 and E tr G_E^2 follow from its sums over each
    eigenspace (``derivations.haar.white_trace_moments``), and E (sum_i P_i)^2 from its sum
    over the band, by the same formula with the band as one block.
    """
    m = np.asarray(second_moments, dtype=np.float64)
    n = m.shape[0]
    if n < 2:
        return float("nan")
    square, first, second = _forms()
    squares = 0.0
    for space in spaces:
        block = float(m[np.ix_(space, space)].sum())
        squares += float(square(first(block, len(space), runs_k), second(block, len(space), runs_k), len(space)))
    mean_square_n = float(first(float(m.sum()), n, runs_k)) / n  # E (sum P)^2 / n = n E mean^2
    return (squares - mean_square_n) / (n - 1)
