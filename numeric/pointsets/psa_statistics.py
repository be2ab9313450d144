"""psa's spatial and spectral statistics of point sets on the unit torus, computed the way psa computes them.

psa (``statistics.cpp``, ``point.cpp``, ``delaunay.cpp``) reports, per set or averaged over
files (``--avg``):

* the radial distribution function (RDF): pairs i < j binned by their torus distance on
  int(rbinsize N) bins of [0, rrange / rnorm), bin i divided by N (N-1)/2 * pi dx^2 (2i + 1),
  the expected count of a uniform pair density in that annulus;
* the global minimum distance and the average nearest-neighbour distance, printed times
  rnorm (so in units of the hexagonal lattice's spacing sqrt(2 / (sqrt 3 N)));
* the bond-orientational order |sum over Delaunay neighbours of exp(6 i angle)| (needs CGAL
  in psa; here scipy.spatial's Delaunay triangulation of the periodic tiling);
* the effective Nyquist frequency and the oscillations metric, both from a radial power
  spectrum that psa derives from a fine RDF (100 sqrt N bins on [0, 1/2)) by a windowed
  Hankel transform.

Distances are binned in single precision as psa does (float coordinates, ``fabsf``, the
wrap ``x > .5f ? 1.f - x : x``, ``sqrtf``, ``(int)(d / dx)``), so every bin holds the same
pairs as psa's; the rest is double precision following psa's formulas and its
integration rule term by term.  The tests hold each against psa's own output.
scipy (the ``psa`` extra) is imported where it is used, so reading psa's points needs none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from whitenoise_verify.numeric.pointsets.psa_config import f32

PAIR_BLOCK_VALUES = 1 << 22
"""Pair distances held at once while binning (16 MiB of float32 per array)."""


def as_psa_points(points: np.ndarray) -> np.ndarray:
    """The coordinates psa works with: each read into a C float (nearest single-precision number)."""
    return np.asarray(points, dtype=np.float64).astype(np.float32)


def _torus_distance_single(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Point::DistUnitTorus in float: per axis fabsf, then the shorter way round, then sqrtf(x*x + y*y)."""
    d = np.abs(a[:, None, :] - b[None, :, :])
    d = np.where(d > f32(0.5), f32(1) - d, d)
    return np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1])


def _bin_index(d: np.ndarray, dx: np.float32) -> np.ndarray:
    return (d / np.float32(dx)).astype(np.int64)  # Curve::ToIndex: (int)((d - 0.f) / dx)


def pair_counts(points: np.ndarray, nbins: int, dx: np.float32) -> np.ndarray:
    """How many pairs i < j psa puts in each bin: idx = (int)(dist / dx), kept when 0 <= idx < nbins.

    ``points`` as float32 (``as_psa_points``); O(N^2) like psa, in blocks of rows: the block
    against the points after it, and the block's own upper triangle.
    """
    counts = np.zeros(nbins, dtype=np.int64)
    n = len(points)
    if nbins < 1 or n < 2:
        return counts

    def add(d):
        index = _bin_index(d, dx).ravel()
        counts[:] += np.bincount(index[index < nbins], minlength=nbins)[:nbins]

    rows = max(1, min(n, PAIR_BLOCK_VALUES // n))
    for start in range(0, n, rows):
        stop = min(n, start + rows)
        block = points[start:stop]
        if stop < n:
            add(_torus_distance_single(block, points[stop:]))
        upper = np.triu_indices(stop - start, k=1)
        add(_torus_distance_single(block, block)[upper])
    return counts


def rdf_from_counts(counts: np.ndarray, n_points: int, dx: float) -> np.ndarray:
    """psa's normalization: count / (N (N-1)/2 * pi dx^2 (2i + 1)), the annulus's expected count."""
    i = np.arange(len(counts))
    if n_points < 2:  # no pair: psa divides 0 by 0
        return np.full(len(counts), np.nan)
    scale = (n_points * (n_points - 1) // 2) * np.pi * float(dx) ** 2
    return counts / (scale * (2 * i + 1))


def rdf(points: np.ndarray, nbins: int, dx: np.float32) -> np.ndarray:
    """PointSet::RDF: the radial distribution function of one set on psa's bins."""
    return rdf_from_counts(pair_counts(points, nbins, dx), len(points), dx)


# ---- distances and the bond-orientational order ----

def nearest_neighbour_distances(points: np.ndarray) -> np.ndarray:
    """Each point's distance to its nearest other point on the torus (periodic k-d tree), double precision."""
    from scipy.spatial import cKDTree

    wrapped = np.mod(np.asarray(points, dtype=np.float64), 1.0)  # a float 0.99999999 may have rounded to 1.0f
    wrapped[wrapped >= 1.0] = 0.0
    distance, _ = cKDTree(wrapped, boxsize=1.0).query(wrapped, k=2)
    return distance[:, 1]


def _tiling(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """psa's periodic tiling: every replica (8 shifts) inside [-e, 1 + e]^2, e = 4 / sqrt(N); (points, original index)."""
    n = len(points)
    e = 4.0 / np.sqrt(n)
    tiles, owners = [points], [np.arange(n)]
    for u in (-1, 0, 1):
        for v in (-1, 0, 1):
            if u or v:
                shifted = points + np.array([u, v], dtype=np.float64)
                inside = ((shifted >= -e) & (shifted <= 1 + e)).all(axis=1)
                tiles.append(shifted[inside])
                owners.append(np.flatnonzero(inside))
    return np.concatenate(tiles), np.concatenate(owners)


COCIRCULAR = 1e-9
"""An in-circle determinant below this fraction of the triangle's scale^4 counts as four cocircular points."""


def _cocircular(tiled: np.ndarray, triangulation, owners: np.ndarray) -> bool:
    """Whether any triangle at an original point has a neighbour whose far vertex is on its circumcircle.

    Then the Delaunay triangulation is not unique (a regular grid's squares), and what psa
    (CGAL) and scipy (Qhull) each pick depends on their insertion order.
    """
    simplices, neighbours = triangulation.simplices, triangulation.neighbors
    mine = np.flatnonzero((simplices < len(owners)).any(axis=1))
    a, b, c = (tiled[simplices[mine, k]] for k in range(3))
    scale = np.maximum.reduce([((a - b) ** 2).sum(1), ((b - c) ** 2).sum(1), ((c - a) ** 2).sum(1)]) ** 2
    for k in range(3):
        other = neighbours[mine, k]
        valid = other >= 0
        far = simplices[other[valid]]
        shared = (far[:, :, None] == simplices[mine[valid]][:, None, :]).any(axis=2)
        d = tiled[far[~shared]]  # the one vertex of the neighbour not on the common edge
        rows = [v[valid] - d for v in (a, b, c)]
        m = np.stack([np.stack([r[:, 0], r[:, 1], (r**2).sum(1)], axis=1) for r in rows], axis=1)
        if (np.abs(np.linalg.det(m)) <= COCIRCULAR * scale[valid]).any():
            return True
    return False


@dataclass(frozen=True)
class BondOrder:
    value: float
    unique: bool  # False: the Delaunay triangulation is not unique (cocircular points), nor is the value


def orientational_order(points: np.ndarray) -> BondOrder:
    """Delaunay::GetStatistics' bond-orientational order: sum_i |sum_k exp(6 i arg(v_k - v_k+1))| / sum_i n_i.

    For each original point, its Delaunay neighbours v_1 .. v_n in angular order (CGAL's
    incident-vertex circulator) and the edges between consecutive ones; the triangulation is
    of the periodic tiling, as psa's.  For cocircular points (lattices) the triangulation,
    and with it this value, is not unique: ``unique`` says so.
    """
    from scipy.spatial import Delaunay

    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    if n < 3:
        return BondOrder(float("nan"), True)
    tiled, owners = _tiling(points)
    triangulation = Delaunay(tiled)
    pointers, neighbours = triangulation.vertex_neighbor_vertices
    total, bonds = 0.0, 0
    for i in range(n):
        around = tiled[neighbours[pointers[i]:pointers[i + 1]]]
        angle = np.arctan2(around[:, 1] - points[i, 1], around[:, 0] - points[i, 0])
        ring = around[np.argsort(angle)]
        edge = ring - np.roll(ring, -1, axis=0)
        total += abs(np.exp(6j * np.arctan2(edge[:, 1], edge[:, 0])).sum())
        bonds += len(ring)
    return BondOrder(float(total / bonds), not _cocircular(tiled, triangulation, owners[:n]))


@dataclass(frozen=True)
class SpatialStatistics:
    """One set's (global minimum distance, average nearest-neighbour distance, orientational order), raw units."""

    mindist: float
    avgmindist: float
    orientorder: float
    triangulation_unique: bool = True


def spatial_statistics(points: np.ndarray, n_used: int) -> SpatialStatistics:
    """SpatialStatistics(points, npoints) of psa built with CGAL: the first ``n_used`` points.

    (psa built without CGAL divides the sum of nearest-neighbour distances by the file's
    full size instead of ``n_used``; with files of one N the two builds agree.)
    """
    used = points[:n_used]
    if n_used < 2:
        return SpatialStatistics(float("nan"), float("nan"), float("nan"))
    nearest = nearest_neighbour_distances(used)
    order = orientational_order(used)
    return SpatialStatistics(float(nearest.min()), float(nearest.mean()), order.value, order.unique)


# ---- the spectral statistics: a radial power spectrum from the RDF ----

def integration_weights(size: int, i0: int, i1: int) -> np.ndarray:
    """The weights of psa's ``Integrate`` (statistics.cpp) on indices i0 .. i1, before the factor dx.

    T = (c[i0] + c[i1]) / 2 plus c[i] for i = i0 + 2, i0 + 4, .. < i1; M adds c[i - 1] for
    the same i.  A trapezoid rule when i1 - i0 is odd; when it is even, c[i1 - 1] is left out.
    """
    w = np.zeros(size)
    w[i0] += 0.5
    w[i1] += 0.5
    evens = np.arange(i0 + 2, i1, 2)
    w[evens] += 1.0
    w[evens - 1] += 1.0
    return w


def to_x(index, dx) -> np.ndarray:
    """Curve::ToX in float: x0 + i * dx with x0 = 0."""
    return f32(0) + np.asarray(index, dtype=np.float32) * np.float32(dx)


def to_index(x, dx) -> int:
    """Curve::ToIndex in float: (int)((x - x0) / dx) with x0 = 0."""
    return int((np.float32(x) - f32(0)) / np.float32(dx))


def _clamped(index: int, size: int) -> int:
    return min(max(index, 0), size - 1)


def integrate(values: np.ndarray, dx, a, b) -> float:
    """psa's ``Integrate(c, a, b)`` of a curve from x0 = 0 with step dx (indices in float, as psa)."""
    size = len(values)
    i0 = _clamped(to_index(a, dx), size)
    i1 = _clamped(to_index(np.float32(b) + np.float32(dx), dx), size)
    return float(np.float32(dx)) * float(integration_weights(size, i0, i1) @ values)


def blackman(x: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """psa's window: 0.43 + 0.5 cos(pi x / L) + 0.08 cos(2 pi x / L) for x <= L, else 0."""
    return np.where(x > limit, 0.0, 0.43 + 0.5 * np.cos(np.pi * x / limit) + 0.08 * np.cos(2 * np.pi * x / limit))


def spectral_bins(n_used: int) -> int:
    """SpectralStatistics' nbins = (int)(100 * sqrtf(npoints))."""
    return int(f32(100) * np.sqrt(f32(n_used)))


def _spectral_steps(n_used: int) -> tuple[np.float32, np.float32]:
    """(dx of the fine RDF on [0, 0.5f), dx of its radial power on [0, 0.5f * N)), as psa's Curve computes them."""
    nbins = f32(spectral_bins(n_used))
    return f32(0.5) / nbins, (f32(0.5) * f32(n_used)) / nbins


HANKEL_BLOCK_VALUES = 1 << 22
"""Entries of the RDF-to-power matrix held at once (32 MiB)."""


def _hankel_rows(n_used: int, rows: slice) -> np.ndarray:
    """Rows of RDFtoRP as a matrix W, rp = |1 + W (rdf - 1)|: rp bin i at u_i, rdf bin j at x_j.

    W_ij = 2 pi N dx_rdf w_j J0(2 pi u_i x_j) x_j window(x_j; L_i), L_i = (1/2) min(1/2,
    max(1/5, 4 u_i / sqrt N)), w_j the weights of psa's ``Integrate`` over the whole curve.
    psa uses cephes' single-precision j0f; this uses scipy's double-precision J0.
    """
    from scipy.special import j0

    nbins = spectral_bins(n_used)
    dx_rdf, dx_rp = _spectral_steps(n_used)
    x = to_x(np.arange(nbins), dx_rdf).astype(np.float64)
    u = to_x(np.arange(nbins)[rows], dx_rp).astype(np.float64)
    limit = 0.5 * np.minimum(0.5, np.maximum(0.2, 4.0 * u / np.sqrt(n_used)))
    last = _clamped(to_index(f32(0.5) + dx_rdf, dx_rdf), nbins)
    weights = integration_weights(nbins, 0, last)
    w = np.zeros((len(u), nbins))
    reach = int(np.searchsorted(x, limit.max(), side="right"))  # the window is 0 beyond its limit
    near = x[:reach]
    w[:, :reach] = j0(2 * np.pi * np.outer(u, near)) * (near * weights[:reach])[None, :] * \
        blackman(near[None, :], limit[:, None])
    return 2 * np.pi * n_used * float(dx_rdf) * w


def fine_rdf(points: np.ndarray, n_used: int) -> np.ndarray:
    """The RDF psa's spectral statistics start from: all of the set's points, 100 sqrt(n_used) bins on [0, 1/2)."""
    return rdf(points, spectral_bins(n_used), _spectral_steps(n_used)[0])


def radial_power_from_rdf(rdfs: np.ndarray, n_used: int) -> np.ndarray:
    """RDFtoRP of each row of ``rdfs`` (sets, bins): the radial power of each set, shape (sets, bins).

    psa's spectral statistics average these over the sets (``avgrp``) before taking the
    effective Nyquist frequency and the oscillations.  The matrix is built in row blocks.
    """
    rdfs = np.atleast_2d(rdfs) - 1.0
    nbins = rdfs.shape[1]
    out = np.empty_like(rdfs)
    step = max(1, HANKEL_BLOCK_VALUES // nbins)
    for start in range(0, nbins, step):
        rows = slice(start, min(nbins, start + step))
        out[:, rows] = np.abs(1.0 + rdfs @ _hankel_rows(n_used, rows).T)
    return out


def effective_nyquist(rp: np.ndarray, n_used: int) -> float:
    """EffectiveNyquist: the frequency below which the cumulative power stays under 0.1, halved (raw units).

    cum(f) = sum_{f' <= f} P(f') 2 f' df / f^2; from the first frequency >= sqrt(N)/2 where
    cum > 0.5, the last lower frequency where cum < 0.1; 0 when there is none.
    """
    nbins = len(rp)
    dx = _spectral_steps(n_used)[1]
    f = to_x(np.arange(nbins), dx).astype(np.float64)
    cumulative = np.cumsum(rp * float(dx) * 2 * f)
    cumulative[1:] /= f[1:] ** 2
    below = np.where((cumulative < 0.1) & (np.arange(nbins) > 0), np.arange(nbins), -1)
    last_below = np.maximum.accumulate(below)
    for i in range(max(to_index(np.sqrt(f32(n_used)) / f32(2), dx), 0), nbins):
        if cumulative[i] > 0.5 and last_below[i] > 0:
            return float(to_x(last_below[i], dx)) / 2
    return 0.0


def oscillations(rp: np.ndarray, n_used: int) -> float:
    """OscillationsMetric: 10 sqrt(2 pi int (P - 1)^2 nu dnu / (pi (x1^2 - x0^2))) from the first peak near 1.

    x0 = the frequency of the running maximum of P until it reaches 0.98; x1 = x0 + 10 sqrt(N)/2
    (at most the range's end).
    """
    nbins = len(rp)
    dx = _spectral_steps(n_used)[1]
    nu = to_x(np.arange(nbins), dx)
    peak, top = f32(0), 0.0
    for i in range(nbins):
        if top >= 0.98:
            break
        if rp[i] > top:
            top, peak = rp[i], nu[i]
    x0 = peak
    x1 = min(x0 + f32(10) * (np.sqrt(f32(n_used)) / f32(2)), f32(0.5) * f32(n_used))
    curve = np.where(nu < x0, 0.0, (rp - 1.0) ** 2 * nu.astype(np.float64))
    area = np.pi * (float(x1) ** 2 - float(x0) ** 2)
    return float(10 * np.sqrt(2 * np.pi * integrate(curve, dx, x0, x1) / area))
