"""Surfaces: the mesh eigenbasis, its exact fourth moments, convergence to the sphere and the square, Monte Carlo."""

import itertools
import math

import igl
import numpy as np
import pytest
import sympy as sp
import trimesh

from whitenoise_verify.derivations.sphere import cross_fourth_moment, kappa_lm
from whitenoise_verify.numeric.surfaces.mesh import (area_uniform, check_mesh, eigenbasis, interpolate, locate,
    operators, positions)
from whitenoise_verify.numeric.pointsets.sphere import expected_ring_variance
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.numeric.surfaces.bands import (bands, fourth_moments, kappas, monomial_mean, periodograms,
    quadratic_gram, reference, white_noise_sets)
from whitenoise_verify.numeric.surfaces.checks import band_checks, decide, mode_checks


def icosphere(subdivisions: int):
    m = trimesh.creation.icosphere(subdivisions=subdivisions)
    return check_mesh(m.vertices, m.faces)


def bumpy_sphere(seed: int = 0):
    """An icosphere with radii perturbed by 15%: no symmetry, kappas unlike the sphere's."""
    m = trimesh.creation.icosphere(subdivisions=2)
    radii = 1 + 0.15 * stream(seed, 99).standard_normal(len(m.vertices)).clip(-2, 2)
    return check_mesh(m.vertices * radii[:, None], m.faces)


def unit_square(n: int):
    """The unit square cut into n x n cells, each split along its main diagonal."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1), indexing="ij")
    vertices = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    b, c, d = a + (n + 1), a + (n + 1) + 1, a + 1
    return check_mesh(vertices, np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]))


@pytest.fixture(scope="module")
def sphere_bases():
    return {s: eigenbasis(icosphere(s), 8) for s in (2, 3, 4)}


# --- exact quadrature ------------------------------------------------------------------------------------

@pytest.mark.parametrize("exponents", [e for e in itertools.product(range(5), repeat=3) if sum(e) <= 4])
def test_monomial_mean_is_the_integral_over_the_reference_triangle(exponents):
    """Independent route: SymPy integrates over (0,0), (1,0), (0,1) (area 1/2), lambda1 = 1 - x - y."""
    x, y = sp.symbols("x y")
    a, b, c = exponents
    integral = sp.integrate(sp.integrate((1 - x - y) ** a * x**b * y**c, (y, 0, 1 - x)), (x, 0, 1))
    assert monomial_mean(exponents) == pytest.approx(float(2 * integral), rel=1e-15)


# Radon's 7-point rule, exact to degree 5 (an independent, typed reference): weights on the area.
_S = math.sqrt(15)
_A, _B, _C, _D = (6 - _S) / 21, (9 + 2 * _S) / 21, (6 + _S) / 21, (9 - 2 * _S) / 21
RULE_POINTS = np.array([[1 / 3] * 3, [_A, _A, _B], [_A, _B, _A], [_B, _A, _A], [_C, _C, _D], [_C, _D, _C],
                        [_D, _C, _C]])
RULE_WEIGHTS = np.array([9 / 40] + [(155 - _S) / 1200] * 3 + [(155 + _S) / 1200] * 3)


def test_the_reference_rule_agrees_with_the_closed_form():
    for exponents in itertools.product(range(5), repeat=3):
        if sum(exponents) <= 4:
            rule = (RULE_WEIGHTS * np.prod(RULE_POINTS ** np.array(exponents), axis=1)).sum()
            assert rule == pytest.approx(monomial_mean(exponents), rel=1e-13)


def test_quadratic_gram_is_positive_definite():
    assert np.linalg.eigvalsh(quadratic_gram()).min() > 0


def test_fourth_moments_match_a_slow_per_triangle_quadrature():
    """The one-GEMM route against a loop over triangles with the 7-point rule (the slow twin)."""
    basis = eigenbasis(bumpy_sphere(), 6)
    mesh, slow = basis.mesh, np.zeros((6, 6))
    for t, face in enumerate(mesh.faces):
        at_points = RULE_POINTS @ basis.values[face]  # (7, modes)
        squared = at_points**2
        slow += mesh.areas[t] / mesh.area * (squared.T * RULE_WEIGHTS) @ squared
    np.testing.assert_allclose(fourth_moments(basis), slow, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fourth_moments(basis, chunk=7), slow, rtol=1e-12, atol=1e-14)


def test_the_basis_is_orthonormal_with_zero_mean_under_the_area_measure():
    basis = eigenbasis(bumpy_sphere(), 10)
    np.testing.assert_allclose(basis.gram(), np.eye(10), atol=1e-12)
    _, mass = operators(basis.mesh)
    np.testing.assert_allclose(np.asarray(mass.sum(axis=0)).ravel() @ basis.values / basis.mesh.area, 0, atol=1e-12)


def test_a_lumped_mass_would_not_be_orthonormal_under_the_area_measure():
    """Why the consistent mass: the Voronoi-lumped eigenvectors miss E f_i f_j = delta by far more than rounding."""
    import scipy.linalg

    mesh = bumpy_sphere()
    stiffness, mass = operators(mesh)
    lumped = igl.massmatrix(mesh.vertices, mesh.faces, igl.MASSMATRIX_TYPE_VORONOI)
    _, vectors = scipy.linalg.eigh(stiffness.toarray(), lumped.toarray() / mesh.area)
    gram = vectors[:, 1:7].T @ (mass @ vectors[:, 1:7]) / mesh.area
    assert np.abs(gram - np.eye(6)).max() > 1e-3


# --- the sphere and the square ---------------------------------------------------------------------------

def test_icosphere_eigenvalues_approach_l_l_plus_1_with_multiplicities_3_and_5(sphere_bases):
    errors = []
    for s, basis in sphere_bases.items():
        w = basis.eigenvalues
        assert np.ptp(w[:3]) < 1e-8 * w[0] and np.ptp(w[3:8]) < 1e-8 * w[3]  # degenerate by symmetry
        errors.append(max(abs(w[0] - 2) / 2, abs(w[3] - 6) / 6))
    # second order in the edge length, which halves per subdivision: the error falls about 4-fold
    assert errors[0] > 3 * errors[1] > 9 * errors[2] and errors[2] < 5e-3


def test_icosphere_kappas_approach_9_5_and_15_7(sphere_bases):
    """Every unit function of degree 1 or 2 on S^2 has the same kappa, so each mode is compared whatever
    rotation of its eigenspace the mesh gives (on the mesh kappa varies slightly with the direction, so
    these errors shrink but not at a clean rate); the eigenspace's mean kappa against the mean over m of
    kappa_lm, and the rotation-invariant sum_ij E f_i^2 f_j^2 against the sphere's, converge at second order."""
    per_mode, invariant = [], []
    for s, basis in sphere_bases.items():
        c = fourth_moments(basis)
        k = np.diag(c)
        per_mode.append(max(np.abs(k[:3] - 1.8).max(), np.abs(k[3:8] - 15 / 7).max()))
        sphere_mean = {l: float(sum(kappa_lm(l, m) for m in range(-l, l + 1)) / (2 * l + 1)) for l in (1, 2)}
        sphere_sum = {l: float(sum(cross_fourth_moment(l, a, b) for a in range(-l, l + 1) for b in range(-l, l + 1)))
                      for l in (1, 2)}
        invariant.append(max(abs(k[:3].mean() - sphere_mean[1]), abs(k[3:8].mean() - sphere_mean[2]),
                             abs(c[:3, :3].sum() / sphere_sum[1] - 1), abs(c[3:8, 3:8].sum() / sphere_sum[2] - 1)))
    assert per_mode[0] > per_mode[1] > per_mode[2] and per_mode[2] < 5e-5
    assert invariant[0] > 3 * invariant[1] > 9 * invariant[2] and invariant[2] < 5e-6


def test_icosphere_band_variance_approaches_the_spheres_degree_ring(sphere_bases):
    """The surface reference against numeric.sphere's route for degrees 1 and 2 (invariant there)."""
    basis = sphere_bases[4]
    band_list = bands(basis, 1.0)
    assert [len(b.modes) for b in band_list] == [3, 5]
    for l, ref in zip((1, 2), reference(basis, band_list, 16, 10)):
        assert ref.mean == 1.0
        assert ref.variance == pytest.approx(expected_ring_variance(l, 16, 10), rel=1e-4)


def test_flat_square_modes_are_the_neumann_cosines():
    exact = np.pi**2 * np.array(sorted(a * a + b * b for a in range(4) for b in range(4))[1:9])
    errors = []
    for n in (12, 24):
        basis = eigenbasis(unit_square(n), 8)
        errors.append(np.abs(basis.eigenvalues / exact - 1).max())
        k = kappas(basis)
        # the (1, 1) mode 2 cos(pi x) cos(pi y) is the only one of eigenvalue 2 pi^2: kappa = (3/2)^2
        assert k[2] == pytest.approx(9 / 4, rel=1e-3)
    assert errors[0] > errors[1] and errors[1] < 0.03


# --- points ----------------------------------------------------------------------------------------------

def test_located_points_are_where_they_were_drawn():
    mesh = bumpy_sphere()
    triangles, barycentric = area_uniform(mesh, stream(0, 98), 200)
    found, bary, distance = locate(mesh, positions(mesh, triangles, barycentric))
    assert distance.max() < 1e-12
    np.testing.assert_allclose(positions(mesh, found, bary), positions(mesh, triangles, barycentric), atol=1e-12)


def test_locate_finds_the_nearest_triangle_like_brute_force():
    """Slow twin: trimesh's closest point on every triangle, the minimum taken by hand."""
    mesh = bumpy_sphere()
    points = stream(1, 98).standard_normal((30, 3)) * 1.2
    _, _, distance = locate(mesh, points)
    corners = mesh.vertices[mesh.faces]
    for p, d in zip(points, distance):
        closest = trimesh.triangles.closest_point(corners, np.repeat(p[None], len(corners), axis=0))
        assert d == pytest.approx(np.linalg.norm(closest - p, axis=1).min(), rel=1e-9, abs=1e-12)


def test_periodograms_match_an_explicit_sum():
    basis = eigenbasis(bumpy_sphere(), 5)
    triangles, barycentric = white_noise_sets(basis, 3, 7, 2)
    fast = periodograms(basis, triangles, barycentric)
    for k in range(2):
        for i in range(5):
            total = sum(sum(barycentric[k, j, a] * basis.values[basis.mesh.faces[triangles[k, j], a], i]
                            for a in range(3)) for j in range(7))
            assert fast[k, i] == pytest.approx(total**2 / 7, rel=1e-12)
    np.testing.assert_allclose(interpolate(basis, triangles[0], barycentric[0]).shape, (7, 5))


def test_bands_partition_the_modes_by_frequency():
    basis = eigenbasis(bumpy_sphere(), 20)
    band_list = bands(basis, 0.7)
    assert sorted(np.concatenate([b.modes for b in band_list])) == list(range(20))
    for b in band_list:
        assert ((basis.frequencies[b.modes] >= b.low) & (basis.frequencies[b.modes] < b.low + b.width)).all()


# --- Monte Carlo -----------------------------------------------------------------------------------------

def test_monte_carlo_matches_the_discrete_modes_and_bands_and_rejects_the_controls():
    """E[P] = 1, Var P = 2 - (3 - kappa_i)/N and the band variances with covariances counted, on a mesh
    without symmetry, Holm at FWER 1e-6; kappa = 3 and 'covariances ignored' must be rejected."""
    basis = eigenbasis(bumpy_sphere(), 15)
    assert np.abs(kappas(basis)[3:8] - 15 / 7).max() > 0.1  # not the sphere's values: the discrete kappas are tested
    band_list = bands(basis, 1.2)
    assert sorted(len(b.modes) for b in band_list) == [1, 7, 7]
    checks = (mode_checks(basis, 2, 20000, seed=0) + mode_checks(basis, 16, 20000, seed=0, control_kappa=None)
              + band_checks(basis, band_list, 2, 80000, seed=0))
    decided, z_crit = decide(checks)
    assert z_crit > 5 and len(decided) == 15 * 4 + 1 + 2 + 1
    controls = [c for c in decided if c.group == "control"]
    assert [c.expect for c in controls] == ["fails", "fails"] and all(c.rejected for c in controls)
    assert all(not c.rejected for c in decided if c.expect == "holds")


def test_the_basis_inside_degenerate_eigenspaces_does_not_depend_on_how_many_modes_were_asked():
    """eigsh returns an arbitrary rotation of each eigenspace; the canonical choice removes it (a torus of
    revolution has many 2-dimensional eigenspaces, cos and sin of the angle around the axis)."""
    t = trimesh.creation.torus(major_radius=1.0, minor_radius=0.4, major_sections=32, minor_sections=16)
    mesh = check_mesh(t.vertices, t.faces)
    a, b = eigenbasis(mesh, 30), eigenbasis(mesh, 37).first(30)
    pairs = np.flatnonzero(np.diff(a.eigenvalues) < 1e-6 * a.eigenvalues[1:])
    assert len(pairs) >= 10  # the test exercises degenerate eigenspaces
    np.testing.assert_allclose(a.values, b.values, atol=1e-8)
    np.testing.assert_allclose(a.gram(), np.eye(30), atol=1e-12)


def test_bands_know_when_the_last_one_is_cut():
    basis = eigenbasis(icosphere(2), 6)  # degree 2 has 5 modes: only 3 of them computed
    band_list = bands(basis, 1.0, next_frequency=math.sqrt(6.28))
    assert [b.complete for b in band_list] == [True, False] and band_list[-1].label.endswith("(cut)")
    assert bands(basis, 1.0)[-1].complete


def test_the_inertia_count_matches_a_dense_solve():
    import scipy.linalg

    from whitenoise_verify.numeric.surfaces.lowest import eigenvalues_below

    mesh = icosphere(2)
    stiffness, mass = operators(mesh)
    dense = scipy.linalg.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True)
    for tau in (1.0, 2.5, 6.5, 20.0, 45.0):
        assert eigenvalues_below(stiffness, mass, tau) == int((dense < tau).sum())


def _one_copy_per_eigenvalue(real):
    """eigsh as Lanczos is in exact arithmetic: one vector per distinct eigenvalue it converges to.

    A single start vector meets each eigenspace in one direction only, so without rounding
    every further copy of a multiple eigenvalue is missed, on any machine and with any BLAS;
    a solver that only asks again for more, from the same start, never gets them.
    """
    def eigsh(*args, **kwargs):
        w, v = real(*args, **kwargs)
        order = np.argsort(w)
        w, v = w[order], v[:, order]
        first = np.concatenate([[True], np.diff(w) > 1e-6 * np.abs(w[1:])])
        return w[first], v[:, first]

    return eigsh


def test_every_copy_of_a_multiple_eigenvalue_is_found_when_lanczos_finds_one_copy_of_each(monkeypatch):
    import scipy.linalg
    import scipy.sparse.linalg as sla

    mesh = icosphere(2)
    stiffness, mass = operators(mesh)
    dense = scipy.linalg.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True)
    expected = eigenbasis(mesh, 24)  # whole eigenspaces (3 + 5 + 3 + 4 + 5 + 4): a cut one has no fixed basis
    calls = []
    one_copy = _one_copy_per_eigenvalue(sla.eigsh)

    def counted(*args, **kwargs):
        calls.append(kwargs["k"])
        return one_copy(*args, **kwargs)

    monkeypatch.setattr(sla, "eigsh", counted)
    repaired = eigenbasis(mesh, 24)
    assert len(calls) >= 5  # the multiplicity 5 takes at least five rounds of one new copy each
    np.testing.assert_allclose(repaired.eigenvalues, dense[1:25], rtol=1e-10)
    np.testing.assert_allclose(repaired.values, expected.values, atol=1e-8)


@pytest.mark.parametrize("subdivisions, mode_counts", [(2, range(4, 80)), (3, (20, 29, 47, 48, 99, 120))])
def test_the_eigenvalues_are_the_dense_solve_s_at_every_mode_count(subdivisions, mode_counts):
    """Every count, including those that cut an eigenspace (20, 29 missed a copy on one machine)."""
    import scipy.linalg

    mesh = icosphere(subdivisions)
    stiffness, mass = operators(mesh)
    dense = scipy.linalg.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True)
    for modes in mode_counts:
        np.testing.assert_allclose(eigenbasis(mesh, modes).eigenvalues, dense[1:modes + 1], rtol=1e-9,
                                   err_msg=f"modes={modes}")


def test_white_envelope_spans_the_exact_spread_of_the_radial_mean():
    from whitenoise_verify.numeric.surfaces.bands import white_envelope

    basis = eigenbasis(icosphere(2), 8)
    band_list = bands(basis, 1.0)
    refs = reference(basis, band_list, 16, 10)
    envelope = white_envelope(basis, band_list, 16, 10, 2000, seed=0)
    assert envelope.shape == (2, 2, 2)
    for (mean_range, db_range), ref in zip(envelope, refs):
        assert mean_range[0] < 1.0 < mean_range[1] and db_range[0] < ref.anisotropy_db < db_range[1]
        # nearly Gaussian at K = 10: the 5-95% range is about 2 x 1.645 exact standard deviations
        assert (mean_range[1] - mean_range[0]) / (2 * 1.645 * ref.mean_sd) == pytest.approx(1.0, abs=0.15)


def test_white_envelope_reports_its_progress_block_by_block_and_the_result_does_not_depend_on_it(monkeypatch):
    from whitenoise_verify.numeric.surfaces import bands as bands_module
    from whitenoise_verify.numeric.surfaces.bands import white_envelope

    basis = eigenbasis(icosphere(2), 8)
    band_list = bands(basis, 1.0)
    plain = white_envelope(basis, band_list, 16, 10, 300, seed=0)
    monkeypatch.setattr(bands_module, "_ENVELOPE_POINTS", 16 * 10 * 64)  # 64 measurements a block
    done = []
    tracked = white_envelope(basis, band_list, 16, 10, 300, seed=0, progress=done.append)
    assert done == [64, 64, 64, 64, 44]
    assert tracked.shape == plain.shape


def test_periodograms_do_not_depend_on_the_chunking(monkeypatch):
    from whitenoise_verify.numeric.surfaces import bands

    basis = eigenbasis(bumpy_sphere(), 5)
    triangles, barycentric = white_noise_sets(basis, 4, 13, 6)
    whole = periodograms(basis, triangles, barycentric)
    monkeypatch.setattr(bands, "_CHUNK_VALUES", 5 * 7)  # 7 points a chunk: sets split across chunks
    np.testing.assert_allclose(periodograms(basis, triangles, barycentric), whole, rtol=1e-12)
