"""The 2D torus: closed forms, ring expectations, point files, the torus-rings command."""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from whitenoise_verify.derivations import N
from whitenoise_verify.derivations.general import general_variance, kappa
from whitenoise_verify.derivations.torus import (TORUS_BASES, check_frequency_vector, check_torus_basis,
    complex_pair_covariance, omega1, omega2, pair_moments, torus_mean_power, torus_variance)
from whitenoise_verify.numeric.pointsets.torus import (_cos_cos_classes, averaged_periodogram,
    expected_ring_variance, measure_rings, read_points, ring_periodograms, ring_vectors, white_noise_points,
    white_ring, write_points)


def test_complex_mean_is_the_product_of_the_1d_factors():
    """Reference typed independently: |E f|^2 = sinc^2(pi w1) sinc^2(pi w2) for the product measure."""
    s = lambda w: sp.sinc(sp.pi * w)  # noqa: E731
    reference = 1 + (N - 1) * s(omega1) ** 2 * s(omega2) ** 2
    assert sp.expand(torus_mean_power("complex") - reference) == 0


@pytest.mark.parametrize("basis,kappa_value", [("complex", None), ("cos-cos", sp.Rational(9, 4)),
                                               ("cos-sin", sp.Rational(9, 4)), ("sin-sin", sp.Rational(9, 4))])
def test_variance_at_integer_vectors_is_the_general_theorem(basis, kappa_value):
    k1, k2 = sp.symbols("k1 k2", integer=True, nonzero=True)
    at_integers = sp.expand(torus_variance(basis).subs({omega1: k1, omega2: k2}))
    expected = 1 - 1 / N if kappa_value is None else general_variance("real").subs(kappa, kappa_value)
    assert sp.expand(at_integers - expected) == 0


def test_closed_form_against_a_direct_average_at_a_non_integer_vector():
    """E[P] for N = 2 by an independent 2D quadrature of the pair's cross term."""
    import mpmath

    w = (0.3, 1.7)
    exact = float(torus_mean_power("cos-cos").subs({omega1: w[0], omega2: w[1], N: 2}))
    f = lambda a, b: 2 * mpmath.cos(2 * mpmath.pi * w[0] * a) * mpmath.cos(2 * mpmath.pi * w[1] * b)  # noqa: E731
    m1 = mpmath.quad(f, [0, 1], [0, 1])
    m2 = mpmath.quad(lambda a, b: f(a, b) ** 2, [0, 1], [0, 1])
    reference = float(m2 + (2 - 1) * m1**2)  # E P = E f^2 + (N - 1) (E f)^2
    assert abs(exact - reference) < 1e-10


def test_complex_pairs_are_uncorrelated_unless_equal_or_opposite():
    assert complex_pair_covariance("other") == 0
    assert sp.expand(complex_pair_covariance("opposite") - complex_pair_covariance("same")) == 0


def test_cos_cos_pair_moments():
    assert pair_moments("cos-cos", (1, 2), (1, 3)) == (0, sp.Rational(3, 2))    # share a component
    assert pair_moments("cos-cos", (1, 2), (-1, 2)) == (1, sp.Rational(9, 4))   # the same function
    assert pair_moments("cos-cos", (1, 2), (3, 4)) == (0, 1)                    # independent factors


def test_ring_expectation_counts_repeats():
    """Complex ring of n values in n/2 identical pairs: E s^2 = (Var/K) (n - 2)/(n - 1)."""
    vectors = ring_vectors(1.0, 1.0, 3)
    assert len(vectors) == 8 and all((-a, -b) in vectors for a, b in vectors)
    var = float(torus_variance("complex").subs({omega1: 1, omega2: 0, N: 64}))
    assert abs(expected_ring_variance("complex", vectors, 64, 10) - var / 10 * 6 / 7) < 1e-12


def test_ring_periodogram_matches_the_direct_sum():
    points = white_noise_points(3, 20, 2)
    vectors = [(1, 0), (2, -1), (0, 3)]
    fast = ring_periodograms("cos-cos", points, vectors, 3)
    for i, (a, b) in enumerate(vectors):
        fa = np.sqrt(2) * np.cos(2 * np.pi * a * points[..., 0]) if a else 1.0
        fb = np.sqrt(2) * np.cos(2 * np.pi * b * points[..., 1]) if b else 1.0
        direct = (fa * fb).sum(axis=1) ** 2 / 20
        assert np.allclose(fast[:, i], direct, rtol=1e-9)


@pytest.mark.parametrize("basis", ["complex", "cos-cos"])
@pytest.mark.parametrize("r_low,width", [(1.0, 1.0), (2.5, 2.0), (0.5, 4.0), (6.0, 0.75)])
def test_fast_ring_expectation_is_the_full_covariance_matrix(basis, r_low, width):
    """The O(n) counting of ``white_ring`` against the n x n matrix of ``expected_ring_variance`` (its slow twin)."""
    vectors = ring_vectors(r_low, width, 10)
    mean, sd, variance = white_ring(basis, np.array(vectors), 24, 7)
    assert mean == 1.0 and variance == pytest.approx(expected_ring_variance(basis, vectors, 24, 7), rel=1e-12)
    assert sd > 0


def test_cos_cos_classes_cover_every_pair():
    """Each coordinate's (E ab, E a^2 b^2) depends only on |k| = |l| = 0, |k| = |l| > 0 or |k| != |l|."""
    same0, same, other = _cos_cos_classes()
    rng = np.random.default_rng(7)
    for _ in range(40):
        a, b = tuple(rng.integers(-4, 5, 2)), tuple(rng.integers(-4, 5, 2))
        expected = [1.0, 1.0]
        for axis in (0, 1):
            cls = (same0 if a[axis] == 0 else same) if abs(a[axis]) == abs(b[axis]) else other
            expected = [expected[0] * cls[0], expected[1] * cls[1]]
        assert [float(v) for v in pair_moments("cos-cos", a, b)] == pytest.approx(expected)


@pytest.mark.parametrize("basis", ["complex", "cos-cos"])
def test_averaged_periodogram_grid_matches_the_direct_sum(basis):
    points = white_noise_points(4, 15, 3)
    grid = averaged_periodogram(basis, points, 3)
    for a in range(-3, 4):
        for b in range(-3, 4):
            if basis == "complex":
                f = np.exp(-2j * np.pi * (a * points[..., 0] + b * points[..., 1])).sum(axis=1)
            else:
                fa = np.sqrt(2) * np.cos(2 * np.pi * a * points[..., 0]) if a else np.ones(points.shape[:2])
                fb = np.sqrt(2) * np.cos(2 * np.pi * b * points[..., 1]) if b else np.ones(points.shape[:2])
                f = (fa * fb).sum(axis=1)
            assert grid[a + 3, b + 3] == pytest.approx((np.abs(f) ** 2 / 15).mean(), rel=1e-9, abs=1e-12)


def test_measured_rings_agree_with_the_exact_expectation():
    for m in measure_rings("cos-cos", 32, 10, 800, ((1.0, 1.0), (4.0, 1.0)), seed=2):
        assert abs(m.mean - 1) < 6 * m.mean_se
        assert abs(m.ring_variance - m.expected_variance) < 6 * m.ring_variance_se


def test_point_files_round_trip(tmp_path):
    points = white_noise_points(1, 50, 1)[0]
    write_points(tmp_path / "p.txt", points)
    assert np.array_equal(read_points(tmp_path / "p.txt"), points)


@pytest.mark.parametrize("content,message", [
    ("0.1 0.2\n0.3\n", r"p.txt:2: '0.3' is not a point"),
    ("0.1 0.2\n0.3 nan\n", r"p.txt:2: '0.3 nan'"),
    ("1.5 0.2\n", r"p.txt:1: point \(1.5, 0.2\) is outside"),
    ("# only a comment\n", "no points"),
])
def test_malformed_point_files(tmp_path, content, message):
    (tmp_path / "p.txt").write_text(content)
    with pytest.raises(ValueError, match=message):
        read_points(tmp_path / "p.txt")


def test_bad_torus_arguments():
    with pytest.raises(ValueError, match="has 3 components; the torus needs 2"):
        check_frequency_vector((1, 2, 3))
    with pytest.raises(ValueError, match="basis='hex'"):
        check_torus_basis("hex")
    assert set(TORUS_BASES) >= {"complex", "cos-cos", "cos-sin", "sin-cos", "sin-sin"}


def test_torus_rings_command(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "whitenoise_verify", "torus-rings", *a],  # noqa: E731
                                    capture_output=True, text=True)
    assert run("--generate", str(tmp_path), "--N", "64", "--K", "3").returncode == 0
    files = sorted(str(p) for p in tmp_path.glob("points-*.txt"))
    assert len(files) == 3
    done = run(*files, "--rings", "3")
    assert done.returncode == 0 and done.stdout.count(" <= |k| < ") == 3
    (tmp_path / "bad.txt").write_text("0.5 0.5\nzero one\n")
    done = run(str(tmp_path / "bad.txt"))
    assert done.returncode == 2 and "bad.txt:2: 'zero one'" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("argv,code,needle", [
    (["sphere", "1", "0"], 0, "kappa = E Y^4 = 9/5"),
    (["sphere", "0", "0"], 2, "l=0 must be an integer >= 1"),
    (["sphere", "2", "-3"], 2, "m=-3 must be an integer with |m| <= l = 2"),
    (["torus", "1", "0", "--N", "64"], 0, "Var P  = 63/64 = 0.984375"),
    (["torus", "1", "2", "3"], 2, "frequency vector (1, 2, 3) has 3 components; the torus needs 2"),
    (["torus", "0.5"], 2, "(0.5) has 1 component; the torus needs 2"),
    (["torus", "0.3", "inf"], 2, "omega component 'inf' must be a finite"),
])
def test_sphere_and_torus_value_commands(argv, code, needle):
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", *argv], capture_output=True, text=True)
    assert done.returncode == code
    out = done.stdout if code == 0 else done.stderr
    assert needle in out
    if code:
        assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
