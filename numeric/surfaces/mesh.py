"""A triangle mesh's Laplace-Beltrami eigenbasis, orthonormal under the area-uniform measure.

The paper takes a surface's spectrum in the eigenfunctions of its Laplacian.  On a
mesh these are the piecewise-linear (P1) functions solving the generalized problem
``S f = lambda M f`` with S = -(libigl's cotangent matrix) and M libigl's
*consistent* P1 mass matrix (``MASSMATRIX_TYPE_FULL``): M is exactly the Gram matrix
of the hat functions, so ``f_i^T (M / area) f_j`` is exactly E f_i f_j under the
area-uniform probability measure, and the general theorem (``derivations.general``)
applies to the interpolants with no discretization error in the reference.  A lumped
(diagonal) mass would make that inner product an approximation.

The eigenpairs come from ``scipy.sparse.linalg.eigsh`` in shift-invert mode around a
small negative shift (S is singular: the constant), with our own sparse LU of
S - sigma M so that the solves can be counted for a progress bar, followed by a
Rayleigh-Ritz step that makes the returned interpolants orthonormal and of zero mean
to rounding.  The constant mode (lambda = 0) is dropped, like DC.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.numeric.surfaces.lowest import DEGENERATE_GAP, lowest_pairs

DEGENERATE_AREA = 1e-12  # a triangle with area below this fraction of its longest edge squared is degenerate


@dataclass(frozen=True)
class Mesh:
    """Vertices (n, 3) and triangles (m, 3), checked by ``check_mesh``."""

    vertices: np.ndarray
    faces: np.ndarray

    @cached_property
    def areas(self) -> np.ndarray:
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)

    @property
    def area(self) -> float:
        return float(self.areas.sum())

    @property
    def size(self) -> float:
        """The bounding-box diagonal: the length tolerances are relative to."""
        return float(np.linalg.norm(self.vertices.max(axis=0) - self.vertices.min(axis=0)))


def _vertices(vertices) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
        raise InvalidArgument(f"mesh vertices of shape {v.shape} must be n >= 1 points with 3 coordinates")
    if not np.isfinite(v).all():
        row = int(np.flatnonzero(~np.isfinite(v).all(axis=1))[0])
        raise InvalidArgument(f"mesh vertex {row} = {v[row].tolist()} is not finite")
    return v


def _faces(faces, n_vertices: int) -> np.ndarray:
    f = np.asarray(faces)
    if f.size == 0:
        raise InvalidArgument("mesh has no faces: a surface needs at least one triangle")
    if f.ndim != 2 or f.shape[1] != 3 or not np.issubdtype(f.dtype, np.integer):
        raise InvalidArgument(f"mesh faces of shape {f.shape} must be triangles: integer index triples")
    bad = (f < 0) | (f >= n_vertices)
    if bad.any():
        row = int(np.flatnonzero(bad.any(axis=1))[0])
        raise InvalidArgument(f"mesh face {row} = {f[row].tolist()} has a vertex index out of range "
                              f"0..{n_vertices - 1}")
    return f.astype(np.int64)


def _check_degenerate(mesh: Mesh) -> None:
    v, f = mesh.vertices, mesh.faces
    edges = np.stack([v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 1]], v[f[:, 0]] - v[f[:, 2]]], axis=1)
    longest = (edges**2).sum(axis=2).max(axis=1)
    degenerate = ~(mesh.areas > DEGENERATE_AREA * longest)  # NaN counts as degenerate
    if degenerate.any():
        row = int(np.flatnonzero(degenerate)[0])
        raise InvalidArgument(f"mesh face {row} = {f[row].tolist()} is a degenerate triangle (area "
                              f"{mesh.areas[row]:.3g}): repeated or collinear vertices")


def _check_manifold(mesh: Mesh) -> None:
    f = mesh.faces
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    if (counts > 2).any():
        k = int(np.flatnonzero(counts > 2)[0])
        raise InvalidArgument(f"mesh edge {unique[k].tolist()} is non-manifold: shared by {counts[k]} triangles "
                              f"(at most 2 allowed)")


def _check_connected(mesh: Mesh) -> None:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n, f = len(mesh.vertices), mesh.faces
    used = np.zeros(n, dtype=bool)
    used[f.ravel()] = True
    if not used.all():
        raise InvalidArgument(f"mesh vertex {int(np.flatnonzero(~used)[0])} is in no triangle "
                              f"(remove unreferenced vertices)")
    rows, cols = f[:, [0, 1, 2]].ravel(), f[:, [1, 2, 0]].ravel()
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    count, _ = connected_components(graph, directed=False)
    if count != 1:
        raise InvalidArgument(f"mesh has {count} connected components: one surface is needed "
                              f"(each component would carry its own constant mode)")


def check_mesh(vertices, faces) -> Mesh:
    """The mesh, or an InvalidArgument naming the first problem found."""
    v = _vertices(vertices)
    mesh = Mesh(v, _faces(faces, len(v)))
    _check_degenerate(mesh)
    _check_manifold(mesh)
    _check_connected(mesh)
    return mesh


def operators(mesh: Mesh):
    """(S, M): the cotangent stiffness (positive semidefinite) and the consistent P1 mass, CSC."""
    import igl

    stiffness = -igl.cotmatrix(mesh.vertices, mesh.faces)
    mass = igl.massmatrix(mesh.vertices, mesh.faces, igl.MASSMATRIX_TYPE_FULL)
    return stiffness.tocsc(), mass.tocsc()


@dataclass(frozen=True)
class Eigenbasis:
    """The first non-constant eigenpairs; ``values[:, i]`` is f_i at the vertices, E f_i f_j = delta_ij."""

    mesh: Mesh
    eigenvalues: np.ndarray
    values: np.ndarray
    solves: int

    @property
    def frequencies(self) -> np.ndarray:
        """sqrt(lambda): the analogue of |k| (on the unit sphere, about l + 1/2)."""
        return np.sqrt(np.maximum(self.eigenvalues, 0.0))

    def first(self, modes: int) -> "Eigenbasis":
        return Eigenbasis(self.mesh, self.eigenvalues[:modes], self.values[:, :modes], self.solves)

    def gram(self) -> np.ndarray:
        """E f_i f_j under the area-uniform measure, from the consistent mass matrix."""
        _, mass = operators(self.mesh)
        return self.values.T @ (mass @ self.values) / self.mesh.area


def check_modes(modes: object, mesh: Mesh) -> int:
    limit = len(mesh.vertices) - 2
    if isinstance(modes, bool) or not isinstance(modes, int) or not 1 <= modes <= limit:
        raise InvalidArgument(f"modes={modes!r} must be an integer from 1 to {limit} (the mesh's vertices - 2)")
    return modes


def _rayleigh_ritz(stiffness, mass, area: float, vectors: np.ndarray):
    """Ritz pairs of the span of ``vectors`` after removing its constant component.

    The result is exactly (to rounding) M-orthogonal to the constants, i.e. E f = 0,
    and orthonormal: V^T (M / area) V = I, whatever eigsh's accuracy in a degenerate
    eigenspace.
    """
    from scipy.linalg import eigh

    ones = np.ones(vectors.shape[0])
    vectors = vectors - np.outer(ones, ones @ (mass @ vectors)) / area
    reduced_s = vectors.T @ (stiffness @ vectors)
    reduced_m = vectors.T @ (mass @ vectors) / area
    eigenvalues, coefficients = eigh((reduced_s + reduced_s.T) / 2, (reduced_m + reduced_m.T) / 2)
    return eigenvalues / area, vectors @ coefficients  # S c = mu (M / area) c, so lambda = mu / area


def _canonical(eigenvalues: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Fix the basis inside each degenerate eigenspace, which eigsh returns in an arbitrary rotation.

    The P_i of one eigenspace (so a band's anisotropy, not its radial mean) depend on
    that rotation.  Diagonalizing a fixed generic weight on the vertices inside the
    eigenspace (seeded numbers by vertex index, stream (12, 2, vertices): a weight made of the
    coordinates would share the mesh's symmetries and leave the rotation free) makes
    the basis a function of the mesh file alone, the same for any --modes, start vector
    or BLAS; the sign of each vector is fixed by a second weight.
    """
    from scipy.linalg import eigh

    from whitenoise_verify.numeric.streams import stream

    weight, sign_weight = stream(0, 12, 2, values.shape[0]).random((2, values.shape[0]))
    values = values.copy()
    start = 0
    while start < len(eigenvalues):
        stop = start + 1
        while stop < len(eigenvalues) and eigenvalues[stop] - eigenvalues[start] <= DEGENERATE_GAP * eigenvalues[stop]:
            stop += 1
        if stop - start > 1:
            block = values[:, start:stop]
            _, rotation = eigh(block.T @ (weight[:, None] * block))
            values[:, start:stop] = block @ rotation
        start = stop
    return values * np.where(sign_weight @ values < 0, -1.0, 1.0)


def eigenbasis(mesh: Mesh, modes: int, progress=None) -> Eigenbasis:
    """The first ``modes`` non-constant eigenfunctions, normalized under the area-uniform measure.

    ``progress(solves)`` is called after each sparse solve of the shift-invert iteration.
    """
    import scipy.sparse.linalg as sla

    from whitenoise_verify.numeric.streams import stream

    modes = check_modes(modes, mesh)
    stiffness, mass = operators(mesh)
    # Shift below the spectrum, by a fraction of the first eigenvalue's scale 1/area, so
    # that S - sigma M is positive definite (S alone is singular on the constants).
    sigma = -1e-2 / mesh.area
    factor = sla.splu((stiffness - sigma * mass).tocsc())
    solves = [0]

    def solve(x):
        solves[0] += 1
        if progress is not None:
            progress(solves[0])
        return factor.solve(np.asarray(x, dtype=np.float64))

    k = modes + 1  # the constant comes first
    start = stream(0, 12, 3, stiffness.shape[0]).standard_normal(stiffness.shape[0])  # seeded: a run repeats
    _, vectors = lowest_pairs(stiffness, mass, k, sigma, solve, start)
    ritz, values = _rayleigh_ritz(stiffness, mass, mesh.area, vectors[:, 1:k])
    return Eigenbasis(mesh, ritz, _canonical(ritz, values), solves[0])


def interpolate(basis: Eigenbasis, triangles: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """f_i at points given by triangle index and barycentric coordinates: shape (points, modes)."""
    corners = basis.values[basis.mesh.faces[triangles]]  # (points, 3, modes)
    return np.einsum("pk,pkm->pm", barycentric, corners)


def area_uniform(mesh: Mesh, rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` area-uniform points as (triangle index, barycentric coordinates).

    A triangle with probability area / total, then (1 - sqrt(u), sqrt(u)(1 - v), sqrt(u) v),
    which is uniform on the triangle (the map from the unit square has constant Jacobian).
    """
    cumulative = np.cumsum(mesh.areas)
    triangles = np.minimum(np.searchsorted(cumulative, rng.random(count) * cumulative[-1], side="right"),
                           len(mesh.faces) - 1)
    u, v = rng.random(count), rng.random(count)
    root = np.sqrt(u)
    return triangles, np.stack([1.0 - root, root * (1.0 - v), root * v], axis=1)


def positions(mesh: Mesh, triangles: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    return np.einsum("pk,pkd->pd", barycentric, mesh.vertices[mesh.faces[triangles]])


def locate(mesh: Mesh, points: np.ndarray):
    """Each point's nearest triangle (libigl's AABB tree), barycentric coordinates and distance."""
    import igl

    points = np.ascontiguousarray(points, dtype=np.float64)
    squared, triangles, closest = igl.point_mesh_squared_distance(points, mesh.vertices, mesh.faces)
    a, b, c = (np.ascontiguousarray(mesh.vertices[mesh.faces[triangles, k]]) for k in range(3))
    barycentric = igl.barycentric_coordinates(np.ascontiguousarray(closest), a, b, c)
    # The closest point lies on the triangle: clip rounding outside [0, 1] and renormalize.
    barycentric = np.clip(barycentric, 0.0, 1.0)
    barycentric /= barycentric.sum(axis=1, keepdims=True)
    return np.asarray(triangles, dtype=np.int64), barycentric, np.sqrt(squared)
