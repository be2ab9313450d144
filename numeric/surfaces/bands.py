"""White noise on a triangle mesh: the exact reference per mode and per band, and measurements.

For the P1 eigenbasis of ``numeric.surfaces.mesh`` (E f_i = 0, E f_i f_j = delta_ij exactly under
the area-uniform measure), the general theorem gives E[P_i] = 1, Var P_i =
2 - (3 - kappa_i)/N and Cov(P_i, P_j) from c_ij = E f_i^2 f_j^2.  f_i^2 f_j^2 is a
polynomial of degree 4 in each triangle's barycentric coordinates, so its mean is
exact from the closed form  int lambda1^a lambda2^b lambda3^c dA = 2 A a! b! c! / (a+b+c+2)!.
Written for all pairs at once: on a triangle f_i^2 is a quadratic form with
coefficients q_i in the six degree-2 monomials, and int f_i^2 f_j^2 dA = q_i^T G q_j
with G the monomials' Gram matrix (from the closed form); with G = R^T R, the matrix
of all c_ij is one product U^T U of the stacked, area-weighted R q_i.

A band is the modes with band_low <= sqrt(lambda) < band_low + width (the analogue of
a ring |k|); its radial mean is the mean of the K-averaged P_i over the band, its
anisotropy the unbiased variance over the band / radial mean^2, and the exact
expectation of that variance counts every covariance (``rings.expected_unbiased_variance``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from itertools import combinations_with_replacement

import numpy as np
import sympy as sp

from whitenoise_verify.derivations import N as N_symbol
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.general import (cross, general_covariance, general_mean_power,
    general_variance, kappa, rho)

from whitenoise_verify.numeric.surfaces.mesh import Eigenbasis, area_uniform, interpolate, one_blas_thread
from whitenoise_verify.numeric.pointsets.rings import Ring, expected_unbiased_variance
from whitenoise_verify.numeric.streams import stream

STREAM_TAG = 12  # every surface stream starts with it; the keys are listed in numeric/streams.py
QUADRATIC = tuple(combinations_with_replacement(range(3), 2))  # lambda_a lambda_b, a <= b: six monomials


def monomial_mean(exponents: tuple[int, int, int]) -> float:
    """(1/A) int lambda1^a lambda2^b lambda3^c dA over a triangle: 2 a! b! c! / (a+b+c+2)!."""
    a, b, c = exponents
    return 2.0 * math.factorial(a) * math.factorial(b) * math.factorial(c) / math.factorial(a + b + c + 2)


def _exponents(*indices: int) -> tuple[int, int, int]:
    return tuple(indices.count(k) for k in range(3))


@cache
def quadratic_gram() -> np.ndarray:
    """(1/A) int m_p m_q dA for the six degree-2 barycentric monomials m_p."""
    return np.array([[monomial_mean(_exponents(*p, *q)) for q in QUADRATIC] for p in QUADRATIC])


def _square_coefficients(corner_values: np.ndarray) -> np.ndarray:
    """f^2 = sum_{a<=b} q_ab lambda_a lambda_b for f = sum_a v_a lambda_a: q_aa = v_a^2, q_ab = 2 v_a v_b."""
    return np.stack([(1.0 if a == b else 2.0) * corner_values[:, a] * corner_values[:, b] for a, b in QUADRATIC],
                    axis=1)


def fourth_moments(basis: Eigenbasis, modes: np.ndarray | None = None, chunk: int = 4096) -> np.ndarray:
    """c_ij = E f_i^2 f_j^2 (kappa_i on the diagonal) under the area-uniform measure, exactly.

    ``modes`` picks columns (default all); triangles go in chunks so that memory stays
    at about 6 x chunk x modes floats whatever the mesh.
    """
    values = basis.values if modes is None else basis.values[:, modes]
    mesh = basis.mesh
    root = np.linalg.cholesky(quadratic_gram()).T  # G = R^T R
    weights = np.sqrt(mesh.areas / mesh.area)
    total = np.zeros((values.shape[1], values.shape[1]))
    with one_blas_thread():  # see numeric.mesh.one_blas_thread
        for start in range(0, len(mesh.faces), chunk):
            part = slice(start, start + chunk)
            q = _square_coefficients(values[mesh.faces[part]])  # (triangles, 6, modes)
            u = (np.einsum("pq,tqm->tpm", root, q) * weights[part, None, None]).reshape(-1, values.shape[1])
            total += u.T @ u
    return total


def kappas(basis: Eigenbasis) -> np.ndarray:
    return np.diag(fourth_moments(basis)).copy()


def check_band_width(width: object) -> float:
    if isinstance(width, bool) or not isinstance(width, (int, float)) or not (0 < width < math.inf):
        raise InvalidArgument(f"band width={width!r} must be a finite number > 0 (in units of sqrt(lambda))")
    return float(width)


def default_band_width(area: float) -> float:
    """One degree of the sphere with the same area: sqrt(4 pi / area) (1 on the unit sphere)."""
    return math.sqrt(4 * math.pi / area)


@dataclass(frozen=True)
class Band:
    low: float
    width: float
    modes: np.ndarray  # indices into the eigenbasis
    complete: bool = True  # False when the next mode beyond the basis would fall in the band too

    @property
    def label(self) -> str:
        return f"{self.low:.4g} <= sqrt(lambda) < {self.low + self.width:.4g}" + ("" if self.complete else " (cut)")


def bands(basis: Eigenbasis, width: float, next_frequency: float = math.inf) -> list[Band]:
    """Non-empty bands floor(sqrt(lambda) / width) = b, in increasing frequency.

    ``next_frequency``, sqrt of the first eigenvalue not in the basis, tells whether the
    last band holds all its modes or was cut by the number of modes computed.
    """
    width = check_band_width(width)
    index = np.floor(basis.frequencies / width).astype(np.int64)
    last = int(index.max())
    return [Band(float(b * width), width, np.flatnonzero(index == b),
                 complete=not (b == last and next_frequency < (b + 1) * width)) for b in np.unique(index)]


@cache
def _closed_forms():
    """E[P], Var P(kappa, N), Cov(c, N) at rho = 0, from the general theorem, as numpy functions."""
    return (float(general_mean_power("real")),
            sp.lambdify((kappa, N_symbol), general_variance("real"), "numpy"),
            sp.lambdify((cross, N_symbol), general_covariance().subs(rho, 0), "numpy"))


def periodogram_covariance(moments: np.ndarray, n_samples: int) -> np.ndarray:
    """Cov(P_i, P_j) of one point set of N white-noise points, from c_ij (kappa_i on the diagonal)."""
    _, variance, covariance = _closed_forms()
    cov = np.asarray(covariance(moments, n_samples), dtype=np.float64) * np.ones_like(moments)
    np.fill_diagonal(cov, variance(np.diag(moments), n_samples))
    return cov


@dataclass(frozen=True)
class BandReference:
    """What white noise of N points, K sets, gives in a band, exactly."""

    band: Band
    mean: float
    mean_sd: float  # standard deviation of the radial mean
    variance: float  # E of the unbiased variance over the band
    kappa: np.ndarray  # E f_i^4 of the band's modes

    @property
    def anisotropy_db(self) -> float:
        return 10 * math.log10(self.variance / self.mean**2) if self.variance > 0 else -math.inf


def reference(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs_k: int) -> list[BandReference]:
    moments = fourth_moments(basis)
    out = []
    for band in band_list:
        cov = periodogram_covariance(moments[np.ix_(band.modes, band.modes)], n_samples) / runs_k
        size = len(band.modes)
        variance = expected_unbiased_variance(cov) if size > 1 else math.nan
        out.append(BandReference(band, _closed_forms()[0], math.sqrt(cov.sum()) / size, variance,
                                 np.diag(moments)[band.modes].copy()))
    return out


_CHUNK_VALUES = 1 << 22  # point x mode values per chunk: the interpolation holds 3 times that (about 100 MB)


def periodograms(basis: Eigenbasis, triangles: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """P_i = (sum_j f_i(x_j))^2 / N of each set: triangles (sets, N), barycentric (sets, N, 3) -> (sets, modes).

    The points are interpolated in chunks, so memory does not grow with sets x N.
    """
    sets, n_samples = triangles.shape
    flat_triangles, flat_barycentric = triangles.ravel(), barycentric.reshape(-1, 3)
    sums = np.zeros((sets, basis.values.shape[1]))
    chunk = max(1, _CHUNK_VALUES // basis.values.shape[1])
    for start in range(0, sets * n_samples, chunk):
        stop = min(start + chunk, sets * n_samples)
        values = interpolate(basis, flat_triangles[start:stop], flat_barycentric[start:stop])
        owner = np.arange(start, stop) // n_samples
        first = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])  # where each set's run begins
        sums[owner[first]] += np.add.reduceat(values, first, axis=0)
    return sums**2 / n_samples


def _band_statistics(p: np.ndarray) -> np.ndarray:
    """(radial mean, unbiased variance over the band, anisotropy in dB) along the last axis."""
    mean = p.mean(axis=-1)
    variance = p.var(axis=-1, ddof=1) if p.shape[-1] > 1 else np.full(p.shape[:-1], np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([mean, variance, 10 * np.log10(variance / mean**2)])


@dataclass(frozen=True)
class BandMeasurement:
    ring: Ring
    anisotropy_db_se: float
    reference: BandReference


def measure_bands(p: np.ndarray, n_samples: int, band_list: list[Band],
                  references: list[BandReference]) -> list[BandMeasurement]:
    """Radial mean and band variance of the K-averaged periodograms p (K, modes), jackknife SEs over K.

    The jackknife (leave one set out) is a standard error for smooth functions of the
    K sets' mean, which the band statistics of the average are; with K = 1 there is none.
    """
    runs_k = p.shape[0]
    leave_one_out = (p.sum(axis=0)[None, :] - p) / (runs_k - 1) if runs_k > 1 else None
    out = []
    for band, ref in zip(band_list, references):
        stats = _band_statistics(p.mean(axis=0)[band.modes])
        se = np.full(3, np.nan)
        if leave_one_out is not None:
            jack = _band_statistics(leave_one_out[:, band.modes])
            se = np.sqrt((runs_k - 1) / runs_k * ((jack - jack.mean(axis=1, keepdims=True)) ** 2).sum(axis=1))
        ring = Ring(band.label, len(band.modes), n_samples, runs_k, 1, float(stats[0]), float(se[0]),
                    float(stats[1]), float(se[1]), ref.variance)
        out.append(BandMeasurement(ring, float(se[2]), ref))
    return out


def white_noise_sets(basis: Eigenbasis, seed: int, n_samples: int, runs_k: int):
    """K sets of N area-uniform points on the mesh as (triangles (K, N), barycentric (K, N, 3))."""
    triangles, barycentric = area_uniform(basis.mesh, stream(seed, STREAM_TAG, 0, n_samples, runs_k),
                                          runs_k * n_samples)
    return triangles.reshape(runs_k, n_samples), barycentric.reshape(runs_k, n_samples, 3)


ENVELOPE = (0.05, 0.95)
_ENVELOPE_POINTS = 1 << 20  # points drawn per block of replicas (periodograms then go in chunks)


def white_envelope(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs_k: int, replicas: int,
                   seed: int = 0) -> np.ndarray:
    """The 5% and 95% quantiles of white noise's radial mean and anisotropy (dB) per band, by Monte Carlo.

    ``replicas`` measurements of K sets of N area-uniform points each, in the same basis
    and bands; shape (bands, 2 statistics (radial mean, anisotropy dB), 2 quantiles).
    The exact reference gives the expectations; this gives the spread of one
    measurement, which for a band of few modes is wide and skewed in dB.
    Streams (12, 5, N, K, block).
    """
    per_block = max(1, _ENVELOPE_POINTS // (runs_k * n_samples))
    stats = []
    for block, start in enumerate(range(0, replicas, per_block)):
        size = min(per_block, replicas - start)
        rng = stream(seed, STREAM_TAG, 5, n_samples, runs_k, block)
        triangles, barycentric = area_uniform(basis.mesh, rng, size * runs_k * n_samples)
        p = periodograms(basis, triangles.reshape(-1, n_samples), barycentric.reshape(-1, n_samples, 3))
        averaged = p.reshape(size, runs_k, -1).mean(axis=1)
        stats.append(np.stack([_band_statistics(averaged[:, b.modes])[[0, 2]] for b in band_list]))
    values = np.concatenate(stats, axis=2)  # (bands, 2, replicas)
    return np.quantile(values, ENVELOPE, axis=2).transpose(1, 2, 0)
