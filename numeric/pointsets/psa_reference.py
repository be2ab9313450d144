"""White noise beside each of psa's statistics: exact where a closed form exists, simulated where none does.

Exact (``derivations.torus_points``, evaluated here): the RDF's mean and standard deviation
per bin, from the area A(r) of a disc on the unit torus and the pair counts' moments; the
mean nearest-neighbour distance E d_NN = B(pi/4; 1/2, N) / (2 sqrt pi) + the corner
integral (1/2 < r < sqrt 2 / 2) of (1 - A(r))^(N-1), evaluated by adaptive quadrature.
Simulated (no closed form): the global minimum distance, the bond-orientational order,
the effective Nyquist frequency, the oscillations metric, and the spread of the average
nearest-neighbour distance: ``replicas`` runs of the same file sizes through the same
pipeline, streams (10, 4, N, K, replica).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from whitenoise_verify.derivations import N as N_symbol
from whitenoise_verify.derivations.torus_points import (disc_area, nearest_neighbour_corner_integrand,
    nearest_neighbour_mean_inner, p, pair_correlation_moments, r)

from whitenoise_verify.numeric.pointsets import psa_statistics as stats
from whitenoise_verify.numeric.pointsets.psa_config import fnorm, rnorm
from whitenoise_verify.numeric.streams import stream

BAND_PERCENTILES = (2.275, 97.725)  # the normal +-2 sigma probability content


@cache
def _area():
    return sp.lambdify(r, disc_area(), modules="numpy")


def disc_area_value(radius) -> np.ndarray:
    """A(r), the exact area within torus distance r of a point, at each r >= 0 (``derivations.torus_points``)."""
    radius = np.asarray(radius, dtype=np.float64)
    with np.errstate(invalid="ignore"):  # the lambdified Piecewise evaluates every branch everywhere
        return np.where(radius > 0, _area()(np.maximum(radius, 1e-300)), 0.0)


def bin_probabilities(nbins: int, dx: float) -> np.ndarray:
    """p_i = A((i + 1) dx) - A(i dx): one pair's chance to fall in bin i (exact annuli while (i + 1) dx <= 1/2)."""
    i = np.arange(nbins, dtype=np.float64)
    low, high = i * dx, (i + 1) * dx
    flat = np.pi * dx * dx * (2 * i + 1)  # no cancellation where the disc is whole
    return np.where(high <= 0.5, flat, disc_area_value(high) - disc_area_value(low))


@cache
def _rdf_forms():
    annulus = sp.Symbol("annulus", positive=True)
    mean, variance = pair_correlation_moments(annulus)
    return (sp.lambdify((p, annulus), mean, modules="numpy"),
            sp.lambdify((p, annulus, N_symbol), variance, modules="numpy"))


def white_rdf(nbins: int, dx: float, sizes: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """(E, SD) of psa's RDF averaged over files of these sizes, per bin: exact.

    Each file's RDF is C_i / (M pi dx^2 (2i + 1)) with E C_i = M p_i and Var C_i = M p_i (1 - p_i);
    files are independent, so the average's variance is the mean of theirs over K.
    """
    if nbins < 1:
        return np.zeros(0), np.zeros(0)
    p = bin_probabilities(nbins, dx)
    annulus = np.pi * dx * dx * (2 * np.arange(nbins) + 1)
    mean_form, variance_form = _rdf_forms()
    mean = mean_form(p, annulus) * np.ones(nbins)
    variance = sum(variance_form(p, annulus, n) if n >= 2 else np.full(nbins, np.nan) for n in sizes) / len(sizes)**2
    return mean, np.sqrt(variance)


@cache
def nearest_neighbour_mean(n_samples: int) -> float:
    """E d_NN of one of N uniform points on the unit torus (raw units); N >= 2."""
    from scipy.integrate import quad
    from scipy.special import beta, betainc

    if n_samples < 2:
        return math.nan
    inner_form = nearest_neighbour_mean_inner()  # betainc(1/2, N, 0, pi/4) / (2 sqrt pi), symbolically
    assert inner_form.has(sp.betainc)
    inner = betainc(0.5, n_samples, math.pi / 4) * beta(0.5, n_samples) / (2 * math.sqrt(math.pi))
    corner = sp.lambdify(r, nearest_neighbour_corner_integrand().subs(N_symbol, n_samples), modules="math")
    tail, _ = quad(corner, 0.5, math.sqrt(2) / 2, epsabs=1e-15, epsrel=1e-12, limit=200)
    return float(inner + tail)


def nearest_neighbour_survival(radius, n_samples: int) -> np.ndarray:
    """P(d_NN > r) = (1 - A(r))^(N - 1)."""
    return (1.0 - disc_area_value(radius)) ** (n_samples - 1)


# ---- simulated references ----

STATISTICS = ("global_min_distance", "average_min_distance", "orientational_order", "effective_nyquist",
              "oscillations")


@dataclass(frozen=True)
class Simulated:
    """A statistic of white noise over ``replicas`` simulated runs of the same file sizes."""

    mean: float
    sd: float
    mean_se: float
    low: float
    high: float
    replicas: int
    seed: int

    def as_json(self) -> dict:
        return {"kind": "simulated", "mean": self.mean, "sd": self.sd, "mean_se": self.mean_se,
                "band": [self.low, self.high], "band_probability": 0.9545, "replicas": self.replicas,
                "seed": self.seed}


def psa_units(n_used: int) -> dict[str, float]:
    """The factors psa prints each statistic with: distances times rnorm, the Nyquist frequency times fnorm."""
    return {"global_min_distance": float(rnorm(n_used)), "average_min_distance": float(rnorm(n_used)),
            "orientational_order": 1.0, "effective_nyquist": float(fnorm(n_used)), "oscillations": 1.0}


def _spatial_raw(point_sets: list[np.ndarray], n_used: int) -> tuple[dict[str, float], bool]:
    spatial = [stats.spatial_statistics(p, n_used) for p in point_sets]
    return ({"global_min_distance": float(np.mean([s.mindist for s in spatial])),
             "average_min_distance": float(np.mean([s.avgmindist for s in spatial])),
             "orientational_order": float(np.mean([s.orientorder for s in spatial]))},
            all(s.triangulation_unique for s in spatial))


def _spectral_raw(rp: np.ndarray, n_used: int) -> dict[str, float]:
    return {"effective_nyquist": stats.effective_nyquist(rp, n_used), "oscillations": stats.oscillations(rp, n_used)}


def _in_psa_units(raw: dict[str, float], n_used: int) -> dict[str, float]:
    unit = psa_units(n_used)
    return {name: raw[name] * unit[name] for name in STATISTICS}


def measure_statistics(point_sets: list[np.ndarray], n_used: int) -> tuple[dict[str, float], bool]:
    """psa's five statistics of K files averaged as ``psa --avg`` does, in psa's printed units.

    Spatial ones (first ``n_used`` points of each file) are averaged over the files; the
    spectral ones come from the files' radial power spectra (each from its whole set's fine
    RDF) averaged first.  The flag says whether every file's Delaunay triangulation (and so
    its orientational order) is unique.
    """
    spatial, unique = _spatial_raw(point_sets, n_used)
    fine = np.stack([stats.fine_rdf(p, n_used) for p in point_sets])
    rp = stats.radial_power_from_rdf(fine, n_used).mean(axis=0)
    return _in_psa_units({**spatial, **_spectral_raw(rp, n_used)}, n_used), unique


def simulate_statistics(sizes: list[int], replicas: int, seed: int = 0, progress=None) -> dict[str, Simulated]:
    """The five statistics of white noise: ``replicas`` runs of K uniform files of these sizes, psa's pipeline.

    Streams (10, 4, min N, K, replica); ``progress()`` is called after each replica.  The
    fine RDFs of every run go through the RDF-to-power matrix together, so it is built once.
    """
    n_used, runs_k = min(sizes), len(sizes)
    spatial, fine = [], []
    for replica in range(replicas):
        rng = stream(seed, 10, 4, n_used, runs_k, replica)
        sets = [stats.as_psa_points(rng.random((n, 2))) for n in sizes]
        spatial.append(_spatial_raw(sets, n_used)[0])
        fine.extend(stats.fine_rdf(p, n_used) for p in sets)
        if progress is not None:
            progress()
    rp = stats.radial_power_from_rdf(np.stack(fine), n_used).reshape(replicas, runs_k, -1).mean(axis=1)
    rows = [_in_psa_units({**spatial[i], **_spectral_raw(rp[i], n_used)}, n_used) for i in range(replicas)]
    out = {}
    for name in STATISTICS:
        v = np.array([row[name] for row in rows])
        low, high = np.percentile(v, BAND_PERCENTILES)
        sd = float(v.std(ddof=1)) if replicas > 1 else math.nan
        out[name] = Simulated(float(v.mean()), sd, sd / math.sqrt(replicas), float(low), float(high), replicas, seed)
    return out
