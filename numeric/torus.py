"""The 2D torus: point sets, their spectra on integer frequency vectors, rings.

Rings are annuli r_low <= |k| < r_low + width of integer vectors, DC excluded, with k
and -k both in (so a complex-basis value appears twice, a cos-cos value up to four
times); radial mean = ring mean of the K-averaged periodogram, anisotropy = unbiased
variance over the ring / ring mean^2, as point-set-analysis tools compute them.  The
exact expectation of the ring variance counts those repeats and every covariance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import sympy as sp

from derivations import N as N_symbol
from derivations.errors import InvalidArgument
from derivations.general import cross, general_covariance, rho
from derivations.torus import check_torus_basis, complex_pair_covariance, pair_moments

from . import validation
from .streams import stream
from .rings import Ring, expected_unbiased_variance, measure

RING_BASES = ("complex", "cos-cos")


def white_noise_points(seed: int, n_samples: int, sets: int, tag: int = 0) -> np.ndarray:
    """``sets`` point sets of N uniform points on [0, 1)^2: shape (sets, N, 2)."""
    return stream(seed, 5, n_samples, tag).random((sets, n_samples, 2))


def write_points(path: Path, points: np.ndarray) -> None:
    """One point per line, 'x y' with 17 significant digits (round-trips float64)."""
    from whitenoise_io.files import write_atomic

    write_atomic(Path(path), "".join(f"{x:.17g} {y:.17g}\n" for x, y in points))


def read_points(path: Path) -> np.ndarray:
    """A point set written one point per line ('x y', blank lines and '#' comments allowed)."""
    rows = []
    for number, line in enumerate(Path(path).read_text().splitlines(), start=1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        fields = text.replace(",", " ").split()
        try:
            values = [float(v) for v in fields]
        except ValueError:
            values = []
        if len(values) != 2 or not all(0.0 <= v <= 1.0 for v in values):
            raise InvalidArgument(f"{path}:{number}: {line.strip()!r} is not a point 'x y' with 0 <= x, y <= 1")
        rows.append(values)
    if not rows:
        raise InvalidArgument(f"{path}: no points in the file")
    return np.array(rows)


def ring_vectors(r_low: float, width: float, r_max: int) -> list[tuple[int, int]]:
    k = range(-r_max, r_max + 1)
    return [(a, b) for a in k for b in k if (a, b) != (0, 0) and r_low <= np.hypot(a, b) < r_low + width]


def _complex_grid(points: np.ndarray, k_max: int) -> np.ndarray:
    """F(k) = sum_j exp(-2 pi i k . x_j) for k in [-k_max, k_max]^2, per set: finufft type 1 in 2D."""
    import finufft

    sets, n_samples, _ = points.shape
    modes = 2 * k_max + 1
    plan = finufft.Plan(1, (modes, modes), n_trans=1, eps=1e-12, isign=-1, nthreads=1, modeord=0)
    strengths = np.ones(n_samples, dtype=np.complex128)
    out = np.empty((sets, modes, modes), dtype=np.complex128)
    for s in range(sets):
        plan.setpts(2 * np.pi * points[s, :, 0], 2 * np.pi * points[s, :, 1])
        out[s] = plan.execute(strengths)  # out[s, k1 + k_max, k2 + k_max]
    return out


def ring_periodograms(basis: str, points: np.ndarray, vectors: list[tuple[int, int]], k_max: int) -> np.ndarray:
    """P at each vector for each set: shape (sets, len(vectors))."""
    basis = check_torus_basis(basis)
    if basis not in RING_BASES:
        raise InvalidArgument(f"basis={basis!r} has no ring measurement; allowed: {', '.join(map(repr, RING_BASES))}")
    n_samples = points.shape[1]
    grid = _complex_grid(points, k_max)
    idx = lambda a, b: (slice(None), a + k_max, b + k_max)  # noqa: E731
    values = []
    for a, b in vectors:
        if basis == "complex":
            f = grid[idx(a, b)]
        else:  # 2 cos(u) cos(v) = Re e^{-i(u+v)} + Re e^{-i(u-v)}; a cos factor at 0 is 1, not sqrt 2
            f = (grid[idx(a, b)].real + grid[idx(a, -b)].real) / (np.sqrt(2) ** ((a == 0) + (b == 0)))
        values.append(np.abs(f) ** 2 / n_samples)
    return np.stack(values, axis=1)


def expected_ring_variance(basis: str, vectors: list[tuple[int, int]], n_samples: int, runs_k: int) -> float:
    """E of the unbiased variance over the ring's values of K averaged periodograms, exactly."""
    n = len(vectors)
    cov = np.empty((n, n))
    if basis == "complex":
        forms = {r: float(complex_pair_covariance(r).subs(N_symbol, n_samples)) for r in ("same", "opposite", "other")}
        for i, a in enumerate(vectors):
            for j, b in enumerate(vectors):
                relation = "same" if a == b else "opposite" if a == (-b[0], -b[1]) else "other"
                cov[i, j] = forms[relation]
    else:
        general = sp.lambdify((rho, cross), general_covariance().subs(N_symbol, n_samples))
        for i, a in enumerate(vectors):
            for j, b in enumerate(vectors[i:], start=i):
                r, c = pair_moments(basis, a, b)
                cov[i, j] = cov[j, i] = general(float(r), float(c))
    return expected_unbiased_variance(cov / runs_k)


def measure_rings(basis: str, n_samples: int, runs_k: int, repetitions: int, rings, seed: int = 0,
                  points: np.ndarray | None = None) -> list[Ring]:
    """Radial mean and ring variance per ring, over ``repetitions`` sets of K point sets (or given points)."""
    n_samples = validation.check_samples_count(n_samples)
    k_max = int(np.ceil(max(r + w for r, w in rings)))
    vector_sets = [ring_vectors(r, w, k_max) for r, w in rings]
    flat = [v for vs in vector_sets for v in vs]
    if points is None:
        points = white_noise_points(seed, n_samples, repetitions * runs_k)
    p = ring_periodograms(basis, points, flat, k_max).reshape(repetitions, runs_k, -1).mean(axis=1)
    out, start = [], 0
    for (r, w), vectors in zip(rings, vector_sets):
        values = p[:, start:start + len(vectors)]
        start += len(vectors)
        out.append(measure(f"{r:g} <= |k| < {r + w:g}", values, n_samples, runs_k,
                           expected_ring_variance(basis, vectors, n_samples, runs_k)))
    return out
