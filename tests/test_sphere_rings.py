"""sphere-rings: vectorised harmonics against scipy, exact quadrature against SymPy, the command."""

import json
import math

import numpy as np
import pytest
import sympy as sp
from scipy import special

from whitenoise_verify.derivations.sphere import cross_fourth_moment, harmonic, phi, t
from whitenoise_verify.numeric.pointsets.pointfiles import format_points
from whitenoise_verify.numeric.pointsets.sphere import (degree_cross_moments, degree_modes,
    expected_ring_variance, measure_degrees, real_harmonics, uniform_sphere_points, white_degree)
from whitenoise_verify.numeric.streams import stream
from whitenoise_verify.commands.cli import main


def scipy_real_harmonic(l: int, m: int, theta: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    """sqrt(4 pi) times the real orthonormal harmonic from scipy's complex one, Condon-Shortley phase undone."""
    y = special.sph_harm_y(l, abs(m), theta, azimuth)
    part = y.real if m > 0 else y.imag if m < 0 else y.real
    return math.sqrt(4 * math.pi) * (math.sqrt(2) if m else 1.0) * (-1) ** abs(m) * part


def test_harmonics_match_scipy_at_a_few_points():
    rng = stream(0, 10, 3, 0, 10)
    theta, azimuth = np.arccos(rng.uniform(-1, 1, 7)), rng.uniform(0, 2 * np.pi, 7)
    theta[0], theta[1] = 0.0, np.pi  # the poles, where sin(theta) = 0
    values = real_harmonics(16, np.cos(theta), azimuth)
    for i, (l, m) in enumerate(degree_modes(16)):
        assert np.allclose(values[i], scipy_real_harmonic(l, m, theta, azimuth), rtol=1e-10, atol=1e-10), (l, m)


def test_harmonics_match_the_sympy_definition_up_to_sign():
    points = np.array([-0.9, -0.2, 0.35, 0.8]), np.array([0.1, 2.0, 4.0, 5.9])
    values = real_harmonics(4, *points)
    for i, (l, m) in enumerate(degree_modes(4)):
        reference = np.broadcast_to(sp.lambdify((t, phi), harmonic(l, m))(*points), (4,))
        assert np.allclose(np.abs(values[i]), np.abs(reference), rtol=1e-12)


@pytest.mark.parametrize("l", [1, 2, 3, 4])
def test_quadrature_cross_moments_are_the_exact_ones(l):
    exact = np.array([[float(cross_fourth_moment(l, a, b)) for b in range(-l, l + 1)] for a in range(-l, l + 1)])
    assert np.allclose(degree_cross_moments(l), exact, rtol=1e-13, atol=0)


@pytest.mark.parametrize("l,n,runs_k", [(1, 16, 10), (2, 3, 1), (4, 64, 5)])
def test_white_degree_is_the_sympy_ring_expectation(l, n, runs_k):
    mean, sd, variance = white_degree(l, n, runs_k)
    assert mean == 1.0
    assert variance == pytest.approx(expected_ring_variance(l, n, runs_k), rel=1e-12)
    assert sd > 0


def test_per_degree_values_match_a_direct_scipy_sum():
    sets = uniform_sphere_points(4, 40, 3)
    theta, azimuth = np.arccos(np.clip(sets[..., 2], -1, 1)), np.arctan2(sets[..., 1], sets[..., 0])
    rows = measure_degrees(sets, 6)
    for row in rows:
        p = np.array([(scipy_real_harmonic(row.l, m, theta, azimuth).sum(axis=1) ** 2 / 40).mean()
                      for m in range(-row.l, row.l + 1)])
        assert row.radial_mean == pytest.approx(p.mean(), rel=1e-10)
        assert row.ring_variance == pytest.approx(p.var(ddof=1), rel=1e-9)


def test_degree_ring_variance_by_monte_carlo():
    """Seeded: E of the variance over m of degree 1 at N = 2, K = 1, where the modes' covariances matter most.

    100000 repetitions; z within 4 (one check); the control Var/K, which ignores the
    covariances (12.5 % lower here), must be rejected.
    """
    from whitenoise_verify.numeric.pointsets.sphere import exact_variance

    n, reps = 2, 100000
    u = stream(2, 10, 3, n, 11).random((2, reps * n))
    y = real_harmonics(1, 2 * u[0] - 1, 2 * np.pi * u[1]).reshape(3, reps, n)
    s2 = ((y.sum(axis=2) ** 2) / n).var(axis=0, ddof=1)
    se = s2.std(ddof=1) / math.sqrt(reps)
    exact = white_degree(1, n, 1)[2]
    assert abs(s2.mean() - exact) / se < 4
    control = np.mean([exact_variance(1, m, n) for m in range(-1, 2)])
    assert abs(s2.mean() - control) / se > 6


def test_sphere_rings_command(tmp_path, capsys):
    assert main(["sphere-rings", "--generate", str(tmp_path / "g"), "--N", "50", "--K", "3", "--seed", "2"]) == 0
    files = sorted(str(p) for p in (tmp_path / "g").glob("points-*.txt"))
    assert len(files) == 3
    capsys.readouterr()
    assert main(["sphere-rings", *files, "--lmax", "5", "--json", "--plot", str(tmp_path / "s")]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["N"] == 50 and result["K"] == 3 and [d["l"] for d in result["degrees"]] == [1, 2, 3, 4, 5]
    fields = {"radial_mean", "anisotropy_db", "white_radial_mean", "white_anisotropy_db", "modes"}
    assert fields <= set(result["degrees"][0])
    assert (tmp_path / "s.png").stat().st_size > 1000 and (tmp_path / "s.pdf").exists()
    np.save(tmp_path / "v.npy", uniform_sphere_points(0, 50, 1)[0])
    (tmp_path / "v.csv").write_text("x,y,z\n" + format_points(uniform_sphere_points(1, 50, 1)[0]).replace(" ", ","))
    assert main(["sphere-rings", str(tmp_path / "v.npy"), str(tmp_path / "v.csv"), "--lmax", "3", "--csv"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("l,modes,radial_mean") and len(lines) == 4
