"""The exact white-noise references of psa's spatial statistics, held against two routes and seeded Monte Carlo.

Every Monte Carlo family is Holm-corrected at the campaign's family-wise error 1e-6 and has
a control that must be rejected: the planar disc area pi r^2 where the torus clips it, and
pair counts taken as Poisson (no 1 - p) in a bin wide enough to tell.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from whitenoise_verify.derivations import N
from whitenoise_verify.derivations.torus_points import (disc_area, disc_area_geometric, nearest_neighbour_mean_inner,
    pair_count_moments, r, shared_point_moment)
from whitenoise_verify.numeric.montecarlo.campaign import ALPHA, POWER_MARGIN, Check, holm
from whitenoise_verify.numeric.pointsets import psa_reference as ref
from whitenoise_verify.numeric.streams import stream


def _decide(checks: list[Check]) -> list[Check]:
    """Holm over the family; a control is required to fail only where its difference is resolvable."""
    from statistics import NormalDist

    z_crit = -NormalDist().inv_cdf(ALPHA / len(checks) / 2)
    resolved = []
    for c in checks:
        if c.expect == "decide":
            resolvable = abs(c.exact - c.tested) >= (z_crit + POWER_MARGIN) * c.se
            c = Check(**{**c.__dict__, "expect": "fails" if resolvable else "unresolved"})
        resolved.append(c)
    return holm(resolved)


def _assert_family(checks: list[Check]) -> None:
    decided = _decide(checks)
    for c in decided:
        if c.expect == "holds":
            assert not c.rejected, (c.label, c.estimate, c.tested, c.z)
        elif c.expect == "fails":
            assert c.rejected, (c.label, c.estimate, c.tested, c.z)
    assert any(c.expect == "fails" for c in decided), "no control was resolvable"


def _torus_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.abs(a - b)
    d = np.minimum(d, 1 - d)
    return np.sqrt((d**2).sum(axis=-1))


# ---- A(r): two routes and a grid count ----

@pytest.mark.parametrize("value", [sp.Rational(51, 100), sp.Rational(3, 5), sp.Rational(7, 10)])
def test_disc_area_two_routes(value):
    clipped = disc_area().subs(r, value)
    assert abs(sp.N(clipped - disc_area_geometric().subs(r, value), 40)) < 1e-35
    assert 0 < sp.N(clipped) < sp.N(sp.pi * value**2)  # clipped: less than the whole disc


def test_disc_area_seams_and_a_grid_count():
    area = disc_area()
    assert sp.simplify(area.args[1][0].subs(r, sp.Rational(1, 2)) - sp.pi / 4) == 0  # continuous at 1/2
    assert sp.simplify(area.args[1][0].subs(r, sp.sqrt(2) / 2) - 1) == 0  # and at the corner
    side = 2000  # midpoints of a side x side grid of the unit square, distances to (0, 0) on the torus
    u = (np.arange(side) + 0.5) / side
    d = np.hypot(*np.meshgrid(np.minimum(u, 1 - u), np.minimum(u, 1 - u), indexing="ij"))
    for radius in (0.2, 0.5, 0.55, 0.62, 0.7, 0.8):
        counted = (d <= radius).mean()
        assert ref.disc_area_value(radius) == pytest.approx(counted, abs=4 * radius / side)  # boundary cells


def test_nearest_neighbour_inner_part_is_the_integral():
    for n in (1, 2, 3, 7):
        direct = sp.integrate((1 - sp.pi * r**2) ** (n - 1), (r, 0, sp.Rational(1, 2)))
        assert sp.N(nearest_neighbour_mean_inner().subs(N, n) - direct, 30) == pytest.approx(0, abs=1e-25)


def test_pair_count_variance_is_binomial():
    mean, variance = pair_count_moments()
    p, m = sp.Symbol("p", positive=True), N * (N - 1) / 2
    assert sp.simplify(mean - m * p) == 0 and sp.simplify(variance - m * p * (1 - p)) == 0
    assert sp.simplify(shared_point_moment() - p**2) == 0


# ---- Monte Carlo ----

def test_nearest_neighbour_distance_by_monte_carlo():
    """E d_NN at N = 2, 5, 30 and P(d_NN > r) at N = 5; control: the planar mean (no clipping beyond 1/2)."""
    from scipy.special import beta

    checks = []
    for n, sets in ((2, 400_000), (5, 200_000), (30, 20_000)):
        x = stream(0, 10, 3, n, 900).random((sets, n, 2))
        nearest = np.empty((sets, n))
        for start in range(0, sets, 20_000):
            part = x[start:start + 20_000]
            d = _torus_distance(part[:, :, None, :], part[:, None, :, :])
            d[:, np.arange(n), np.arange(n)] = np.inf
            nearest[start:start + 20_000] = d.min(axis=2)
        per_set = nearest.mean(axis=1)
        est, se = float(per_set.mean()), float(per_set.std(ddof=1) / math.sqrt(sets))
        exact = ref.nearest_neighbour_mean(n)
        checks.append(Check("torus", f"E d_NN, N = {n}", "mean", "torus", n, None, exact, exact, est, se))
        planar = beta(0.5, n) / (2 * math.sqrt(math.pi))  # int_0^(1/sqrt pi) (1 - pi r^2)^(N-1) dr
        checks.append(Check("control", f"E d_NN planar, N = {n}", "mean", "torus", n, None, exact, planar, est, se,
                            expect="decide"))
        if n == 5:
            for radius in (0.1, 0.3, 0.52, 0.6):
                hit = (nearest[:, 0] > radius).astype(float)
                survival = float(ref.nearest_neighbour_survival(radius, n))
                se = math.sqrt(survival * (1 - survival) / sets)  # binomial, at the value tested
                checks.append(Check("torus", f"P(d_NN > {radius})", "mean", "torus", n, None, survival, survival,
                                    float(hit.mean()), se))
    _assert_family(checks)


def test_rdf_mean_and_variance_by_monte_carlo():
    """psa's RDF at N = 20 on bins out to 0.72 (beyond 1/2 the torus clips the annuli), 40000 sets."""
    n, sets, nbins, dx = 20, 40_000, 6, 0.12
    x = stream(0, 10, 3, n, 901).random((sets, n, 2))
    i, j = np.triu_indices(n, k=1)
    d = _torus_distance(x[:, i, :], x[:, j, :])
    index = np.floor(d / dx).astype(np.int64)
    counts = np.stack([(index == b).sum(axis=1) for b in range(nbins)], axis=1).astype(float)
    annulus = np.pi * dx * dx * (2 * np.arange(nbins) + 1)
    g = counts / (n * (n - 1) / 2 * annulus)
    mean, sd = ref.white_rdf(nbins, dx, [n])
    checks = []
    for b in range(nbins):
        est, se = float(g[:, b].mean()), float(g[:, b].std(ddof=1) / math.sqrt(sets))
        checks.append(Check("torus", f"E g, bin {b}", "mean", "torus", n, None, mean[b], mean[b], est, se))
        centred = (g[:, b] - g[:, b].mean()) ** 2
        var_est, var_se = float(centred.sum() / (sets - 1)), float(centred.std(ddof=1) / math.sqrt(sets))
        checks.append(Check("torus", f"Var g, bin {b}", "variance", "torus", n, None, sd[b] ** 2, sd[b] ** 2, var_est,
                            var_se))
        if (b + 1) * dx > 0.5:  # control: the plane's annulus, E g = 1, where the torus clips it
            checks.append(Check("control", f"E g planar, bin {b}", "mean", "torus", n, None, mean[b], 1.0, est, se,
                                expect="decide"))
    p = ref.bin_probabilities(nbins, dx)
    widest = int(np.argmax(p))
    poisson = (n * (n - 1) / 2) * p[widest] / (n * (n - 1) / 2 * annulus[widest]) ** 2  # no 1 - p
    checks.append(Check("control", "Var g Poisson", "variance", "torus", n, None, sd[widest] ** 2, poisson,
                        checks[2 * widest + 1].estimate, checks[2 * widest + 1].se, expect="decide"))
    assert mean[-1] < 0.5 and mean[0] == pytest.approx(1.0, abs=1e-12)
    _assert_family(checks)


def test_pairs_sharing_a_point_are_independent_by_monte_carlo():
    """The triple integral: E[1(d12 in b) 1(d13 in b)] = p^2 (control: p, as if the two were one)."""
    sets = 400_000
    x = stream(0, 10, 3, 3, 902).random((sets, 3, 2))
    low, high = 0.3, 0.6
    first = (_torus_distance(x[:, 0], x[:, 1]) >= low) & (_torus_distance(x[:, 0], x[:, 1]) < high)
    second = (_torus_distance(x[:, 0], x[:, 2]) >= low) & (_torus_distance(x[:, 0], x[:, 2]) < high)
    both = (first & second).astype(float)
    p = float(ref.disc_area_value(high) - ref.disc_area_value(low))
    est, se = float(both.mean()), float(both.std(ddof=1) / math.sqrt(sets))
    _assert_family([Check("torus", "shared point", "mean", "torus", 3, None, p * p, p * p, est, se),
                    Check("control", "shared point, correlated", "mean", "torus", 3, None, p * p, p, est, se,
                          expect="decide")])


def test_simulated_average_distance_sits_on_the_exact_mean():
    """The simulation pipeline (psa's A-MD of white noise) against the exact E d_NN: the two routes meet."""
    sim = ref.simulate_statistics([64], replicas=300, seed=3)["average_min_distance"]
    exact = ref.nearest_neighbour_mean(64) * ref.psa_units(64)["average_min_distance"]
    assert abs(sim.mean - exact) <= 4.5 * sim.mean_se
    assert ref.simulate_statistics([64, 70], replicas=3, seed=3) == ref.simulate_statistics([64, 70], replicas=3, seed=3)
    assert ref.simulate_statistics([64], replicas=3, seed=4) != ref.simulate_statistics([64], replicas=3, seed=3)
