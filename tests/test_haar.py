"""The basis-independent (Haar) anisotropy: its derivation, its invariance, and white noise on its exact reference.

* derivation: the isotropic coefficient c = 1 / (d (d + 2)) by two routes, and by direct
  integration over the circle and the 2-sphere; the Haar band sum against an exact average
  over the rotation angle (d = 2) and over seeded Haar rotations (d = 3, 5);
* invariance: permuting a mesh's vertices, rotating mesh and points, rotating points on the
  sphere: the anisotropy is the same to 1e-9 while the old per-mode value moves by dB;
* sphere-rings vs surface-rings on icospheres: equal up to the mesh's discretization, which
  falls about fourfold per subdivision (equality to 1e-9 is not possible: the P1
  eigenfunctions of a mesh are not the spherical harmonics);
* Monte Carlo: white noise's Haar variance on the exact reference (sphere and mesh, K = 2),
  Holm at 1e-6, with the K = 1 reference (averaging ignored) as a control that must fail.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from whitenoise_verify.derivations.haar import (T1, T2, d, haar_square_sum, isotropic_coefficient,
    isotropic_coefficient_gaussian, projection_fourth_moment, white_trace_moments)
from whitenoise_verify.numeric.montecarlo.campaign import Check
from whitenoise_verify.numeric.pointsets.eigenspaces import eigenspaces, haar_band
from whitenoise_verify.numeric.streams import stream

from test_psa_reference import _assert_family


def test_isotropic_coefficient_two_routes_and_integrals():
    assert sp.simplify(isotropic_coefficient() - isotropic_coefficient_gaussian()) == 0
    theta, phi = sp.symbols("theta phi", real=True)
    circle = sp.integrate(sp.cos(theta) ** 4, (theta, 0, 2 * sp.pi)) / (2 * sp.pi)
    assert circle == 3 * isotropic_coefficient().subs(d, 2)  # E q_1^4 = 3 c
    z, x, y = sp.cos(theta), sp.sin(theta) * sp.cos(phi), sp.sin(theta) * sp.sin(phi)
    area = lambda f: sp.integrate(sp.integrate(f * sp.sin(theta), (phi, 0, 2 * sp.pi)), (theta, 0, sp.pi)) / (4 * sp.pi)  # noqa: E731
    assert sp.simplify(area(z**4) - 3 * isotropic_coefficient().subs(d, 3)) == 0
    assert sp.simplify(area(x**2 * y**2) - isotropic_coefficient().subs(d, 3)) == 0


def test_projection_moment_on_the_sphere():
    """E (q.a)^2 (q.b)^2 over the 2-sphere by integration, a and b symbolic, against the contracted tensor."""
    theta, phi = sp.symbols("theta phi", real=True)
    a, b = sp.symbols("a1:4", real=True), sp.symbols("b1:4", real=True)
    q = (sp.sin(theta) * sp.cos(phi), sp.sin(theta) * sp.sin(phi), sp.cos(theta))
    integrand = sp.expand(sum(qi * ai for qi, ai in zip(q, a)) ** 2 * sum(qi * bi for qi, bi in zip(q, b)) ** 2)
    direct = sp.integrate(sp.integrate(integrand * sp.sin(theta), (phi, 0, 2 * sp.pi)), (theta, 0, sp.pi)) / (4 * sp.pi)
    form, (aa, bb, ab) = projection_fourth_moment()
    dots = {aa: sum(v * v for v in a), bb: sum(v * v for v in b), ab: sum(u * v for u, v in zip(a, b))}
    assert sp.expand(direct - form.subs(dots).subs(d, 3)) == 0


def test_haar_square_sum_exactly_for_d_2():
    """d = 2: average over the rotation angle of sum_i P_i^2, K = 2 sets with symbolic coefficients."""
    t = sp.Symbol("t", real=True)
    a = [sp.symbols(f"a{s}1 a{s}2", real=True) for s in range(2)]
    rows = [(sp.cos(t), sp.sin(t)), (-sp.sin(t), sp.cos(t))]
    p = [sum((r[0] * v[0] + r[1] * v[1]) ** 2 for v in a) / 2 for r in rows]
    averaged = sp.integrate(sp.expand(sum(v**2 for v in p)), (t, 0, 2 * sp.pi)) / (2 * sp.pi)
    g = sp.Matrix(2, 2, lambda i, j: sum(v[i] * v[j] for v in a) / 2)
    formula = haar_square_sum().subs({T1: g.trace() ** 2, T2: (g * g).trace(), d: 2})
    assert sp.simplify(averaged - formula) == 0


@pytest.mark.parametrize("dim", [3, 5])
def test_haar_square_sum_over_seeded_rotations(dim):
    from scipy.stats import ortho_group

    rng = stream(0, 10, 3, dim, 903)
    a = rng.standard_normal((3, dim))  # K = 3 sets
    q = ortho_group.rvs(dim, size=40_000, random_state=np.random.default_rng(rng.integers(2**63)))
    b = np.einsum("rij,sj->rsi", q, a)
    values = ((b**2).mean(axis=1) ** 2).sum(axis=1)
    g = a.T @ a / 3
    exact = float(haar_square_sum().subs({T1: float(np.trace(g)) ** 2, T2: float((g * g).sum()), d: dim}))
    se = values.std(ddof=1) / math.sqrt(len(values))
    assert abs(values.mean() - exact) < 5 * se
    rank_one = 3 * np.trace(g) ** 2 / (dim + 2)  # what T2 = T1 (one set) would give: must be told apart
    assert abs(values.mean() - rank_one) > 20 * se


def test_white_trace_moments_at_k_1_are_one_set():
    first, second = white_trace_moments()
    from whitenoise_verify.derivations.haar import S
    from whitenoise_verify.derivations.model import K

    assert first.subs(K, 1) == S and second.subs(K, 1) == S  # one set: G = a a^T, tr G^2 = (tr G)^2


def test_eigenspaces_group_within_the_gap():
    values = np.array([2.0, 1.0, 2.0 * (1 + 1e-8), 3.0, 3.0 * (1 + 5e-7), 3.0 * (1 + 2e-6)])
    assert [s.tolist() for s in eigenspaces(values)] == [[1], [0, 2], [3, 4], [5]]
    assert [s.tolist() for s in eigenspaces(values, gap=1e-5)] == [[1], [0, 2], [3, 4, 5]]


# ---- invariance ----

def test_sphere_anisotropy_is_rotation_invariant():
    from scipy.spatial.transform import Rotation

    from whitenoise_verify.numeric.pointsets.sphere import measure_degrees, uniform_sphere_points

    x = uniform_sphere_points(0, 400, 5, tag=904)
    rotated = x @ Rotation.random(random_state=2).as_matrix().T
    before, after = measure_degrees(x, 10), measure_degrees(rotated, 10)
    assert max(abs(u.anisotropy_db - v.anisotropy_db) for u, v in zip(before, after)) < 1e-9
    assert max(abs(u.per_mode_anisotropy_db - v.per_mode_anisotropy_db) for u, v in zip(before, after)) > 1.0


def _icosphere(subdivisions: int):
    import trimesh

    return trimesh.creation.icosphere(subdivisions=subdivisions)


def _surface(vertices, faces, triangles, barycentric, modes=48, gap=1e-6):
    from whitenoise_verify.numeric.surfaces.bands import bands, coefficients, default_band_width, measure_bands, reference
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh, eigenbasis

    basis = eigenbasis(check_mesh(vertices, faces), modes)
    runs_k, n = triangles.shape
    band_list = bands(basis, default_band_width(basis.mesh.area), gap=gap)
    measured = measure_bands(None, n, band_list, reference(basis, band_list, n, runs_k, gap),
                             coefficients=coefficients(basis, triangles, barycentric))
    return (np.array([m.ring.anisotropy_db for m in measured]), np.array([m.per_mode_anisotropy_db for m in measured]),
            np.array([m.reference.anisotropy_db for m in measured]))


def _white_on(vertices, faces, n=512, runs_k=4):
    """K area-uniform sets as (triangles (K, N), barycentric (K, N, 3)), the tests' stream (10, 3, N, 907)."""
    from whitenoise_verify.numeric.surfaces.mesh import area_uniform, check_mesh

    triangles, barycentric = area_uniform(check_mesh(vertices, faces), stream(0, 10, 3, n, 907), runs_k * n)
    return triangles.reshape(runs_k, n), barycentric.reshape(runs_k, n, 3)


def test_surface_anisotropy_is_invariant_under_vertex_permutation_and_rotation():
    from scipy.spatial.transform import Rotation

    m = _icosphere(4)
    vertices, faces = np.asarray(m.vertices), np.asarray(m.faces)
    triangles, barycentric = _white_on(vertices, faces)
    haar, per_mode, white = _surface(vertices, faces, triangles, barycentric)
    order = np.random.default_rng(5).permutation(len(vertices))
    # the same mesh with its vertices renumbered: each triangle keeps its corners (and so the points their
    # barycentric coordinates), only the numbers change
    haar_p, per_mode_p, white_p = _surface(vertices[order], np.argsort(order)[faces], triangles, barycentric)
    assert np.abs(haar - haar_p).max() < 1e-9 and np.abs(white - white_p).max() < 1e-9
    assert np.abs(per_mode - per_mode_p).max() > 1.0  # the old value was a property of the vertex order
    rotation = Rotation.random(random_state=1).as_matrix()
    haar_r, _, white_r = _surface(vertices @ rotation.T, faces, triangles, barycentric)
    assert np.abs(haar - haar_r).max() < 1e-9 and np.abs(white - white_r).max() < 1e-9


def test_sphere_and_surface_rings_agree_up_to_the_discretization():
    """On icospheres of 642 and 2562 vertices, eigenspaces joined per degree (gap 1e-2): the gap to
    sphere-rings on the same points shrinks about fourfold per subdivision (second order)."""
    from whitenoise_verify.numeric.pointsets.sphere import measure_degrees
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh, positions

    gaps = []
    for subdivisions in (3, 4):
        m = _icosphere(subdivisions)
        vertices, faces = np.asarray(m.vertices), np.asarray(m.faces)
        triangles, barycentric = _white_on(vertices, faces)
        haar, _, _ = _surface(vertices, faces, triangles, barycentric, modes=24, gap=1e-2)
        points = positions(check_mesh(vertices, faces), triangles.ravel(), barycentric.reshape(-1, 3))
        points = (points / np.linalg.norm(points, axis=1, keepdims=True)).reshape(triangles.shape + (3,))
        sphere = np.array([row.anisotropy_db for row in measure_degrees(points, 4)])
        gaps.append(np.abs(haar[:4] - sphere).max())
    assert gaps[1] < 0.02 and gaps[0] / gaps[1] > 2.5, gaps


# ---- white noise on the exact reference ----

def _haar_batch(a: np.ndarray, spaces) -> np.ndarray:
    """The Haar band variance for a batch of replicas, from the formula, independently of ``haar_band``: a (R, K, n)."""
    runs_k, n = a.shape[1], a.shape[2]
    squares = 0.0
    for space in spaces:
        g = np.einsum("rki,rkj->rij", a[:, :, space], a[:, :, space]) / runs_k
        trace = np.trace(g, axis1=1, axis2=2)
        squares = squares + (trace**2 + 2 * (g * g).sum(axis=(1, 2))) / (len(space) + 2)
    mean = (a**2).mean(axis=1).mean(axis=1)
    return (squares - n * mean**2) / (n - 1)


def _family(values: np.ndarray, exact: float, control: float, label: str) -> list[Check]:
    est, se = float(values.mean()), float(values.std(ddof=1) / math.sqrt(len(values)))
    return [Check("haar", label, "ring_variance", "haar", 0, None, exact, exact, est, se),
            Check("control", f"{label}, K = 1 reference", "ring_variance", "haar", 0, None, exact, control, est, se,
                  expect="decide")]


def test_white_noise_sits_on_the_haar_reference_on_the_sphere():
    from whitenoise_verify.numeric.pointsets.sphere import degree_coefficients, uniform_sphere_points, white_degree_haar

    n, runs_k, replicas, lmax = 4, 2, 40_000, 3
    x = uniform_sphere_points(0, n, replicas * runs_k, tag=905)
    a = degree_coefficients(x, lmax).reshape(replicas, runs_k, -1)
    checks, start = [], 0
    for l in range(1, lmax + 1):
        block = a[:, :, start:start + 2 * l + 1]
        start += 2 * l + 1
        values = _haar_batch(block, [np.arange(2 * l + 1)])
        assert np.allclose(values[:5], [haar_band(b, [np.arange(2 * l + 1)])[1] for b in block[:5]], rtol=1e-12)
        checks += _family(values, white_degree_haar(l, n, runs_k), white_degree_haar(l, n, 1), f"degree {l}")
    _assert_family(checks)


def test_white_noise_sits_on_the_haar_reference_on_a_mesh():
    from whitenoise_verify.numeric.surfaces.bands import (area_uniform, bands, coefficients, default_band_width,
        reference)
    from whitenoise_verify.numeric.surfaces.mesh import check_mesh, eigenbasis

    m = _icosphere(2)
    basis = eigenbasis(check_mesh(m.vertices, m.faces), 24)
    n, runs_k, replicas = 6, 2, 30_000
    band_list = bands(basis, default_band_width(basis.mesh.area))
    references = reference(basis, band_list, n, runs_k)
    once = reference(basis, band_list, n, 1)
    triangles, barycentric = area_uniform(basis.mesh, stream(0, 10, 3, n, 906), replicas * runs_k * n)
    a = coefficients(basis, triangles.reshape(-1, n), barycentric.reshape(-1, n, 3)).reshape(replicas, runs_k, -1)
    checks = []
    for band, ref, ref_one in zip(band_list, references, once):
        if len(band.modes) < 2:
            continue
        values = _haar_batch(a[:, :, band.modes], ref.spaces)
        checks += _family(values, ref.haar_variance, ref_one.haar_variance, band.label)
    assert any(len(ref.spaces) > 1 for ref in references)  # a band of several eigenspaces is among them
    _assert_family(checks)
