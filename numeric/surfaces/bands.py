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

from whitenoise_verify.numeric.surfaces.lowest import one_blas_thread
from whitenoise_verify.numeric.surfaces.mesh import Eigenbasis, area_uniform, interpolate
from whitenoise_verify.numeric.pointsets.eigenspaces import (DEGENERATE_GAP, eigenspaces, haar_band,
    white_haar_variance)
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
    with one_blas_thread():  # see numeric.surfaces.lowest.one_blas_thread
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


def bands(basis: Eigenbasis, width: float, next_frequency: float = math.inf, gap: float = DEGENERATE_GAP) -> list[Band]:
    """Non-empty bands floor(sqrt(lambda) / width) = b, in increasing frequency, whole eigenspaces in each.

    ``next_frequency``, sqrt of the first eigenvalue not in the basis, tells whether the
    last band holds all its modes or was cut by the number of modes computed.  Each
    eigenspace (eigenvalues within ``gap``, relative) goes to the band of its mean
    frequency, so that no edge splits one.
    """
    width = check_band_width(width)
    frequencies = basis.frequencies.copy()
    for space in eigenspaces(basis.eigenvalues, gap):
        frequencies[space] = frequencies[space].mean()
    index = np.floor(frequencies / width).astype(np.int64)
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
    """What white noise of N points, K sets, gives in a band, exactly.

    ``haar_variance`` is E of the band's variance expected over a Haar-random basis of each
    eigenspace (``spaces``, positions within the band): the reference of the basis-independent
    anisotropy; ``variance`` that of the fixed (canonical) basis's per-mode variance.
    """

    band: Band
    mean: float
    mean_sd: float  # standard deviation of the radial mean
    variance: float  # E of the unbiased variance over the band, per mode of the fixed basis
    kappa: np.ndarray  # E f_i^4 of the band's modes
    haar_variance: float = math.nan
    spaces: tuple = ()

    @property
    def anisotropy_db(self) -> float:
        """Basis-independent (Haar) when the eigenspaces are known, else the fixed basis's."""
        variance = self.haar_variance if self.spaces else self.variance
        return 10 * math.log10(variance / self.mean**2) if variance > 0 else -math.inf

    @property
    def per_mode_anisotropy_db(self) -> float:
        return 10 * math.log10(self.variance / self.mean**2) if self.variance > 0 else -math.inf


def reference(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs_k: int,
              gap: float = DEGENERATE_GAP) -> list[BandReference]:
    moments = fourth_moments(basis)
    mean = _closed_forms()[0]
    out = []
    for band in band_list:
        single = periodogram_covariance(moments[np.ix_(band.modes, band.modes)], n_samples)
        cov = single / runs_k
        size = len(band.modes)
        variance = expected_unbiased_variance(cov) if size > 1 else math.nan
        spaces = tuple(eigenspaces(basis.eigenvalues[band.modes], gap))
        haar = white_haar_variance(single + mean**2, list(spaces), runs_k)
        out.append(BandReference(band, mean, math.sqrt(cov.sum()) / size, variance,
                                 np.diag(moments)[band.modes].copy(), haar, spaces))
    return out


_CHUNK_VALUES = 1 << 22  # point x mode values per chunk: the interpolation holds 3 times that (about 100 MB)


def periodograms(basis: Eigenbasis, triangles: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """P_i = (sum_j f_i(x_j))^2 / N of each set: triangles (sets, N), barycentric (sets, N, 3) -> (sets, modes)."""
    return coefficients(basis, triangles, barycentric) ** 2


def coefficients(basis: Eigenbasis, triangles: np.ndarray, barycentric: np.ndarray) -> np.ndarray:
    """a_i = sum_j f_i(x_j) / sqrt(N) of each set (P_i = a_i^2): shape (sets, modes).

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
    return sums / np.sqrt(n_samples)


def _band_statistics(p: np.ndarray) -> np.ndarray:
    """(radial mean, unbiased variance over the band, anisotropy in dB) along the last axis."""
    mean = p.mean(axis=-1)
    variance = p.var(axis=-1, ddof=1) if p.shape[-1] > 1 else np.full(p.shape[:-1], np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([mean, variance, 10 * np.log10(variance / mean**2)])


@dataclass(frozen=True)
class BandMeasurement:
    """A band's measurement: ``ring`` holds the radial mean and the band variance the anisotropy is made of.

    With the sets' coefficients (``measure_bands(..., coefficients=a)``) that variance is the
    Haar one, basis-independent (``basis_independent``), and the fixed basis's per-mode
    variance is kept beside; without them it is the per-mode one.
    """

    ring: Ring
    anisotropy_db_se: float
    reference: BandReference
    per_mode_variance: float = math.nan
    per_mode_anisotropy_db_se: float = math.nan
    basis_independent: bool = False

    @property
    def per_mode_anisotropy_db(self) -> float:
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(10 * np.log10(self.per_mode_variance / self.ring.mean**2))


ROUND_OFF = 1e-10
"""A P1 eigenvector is accurate to about this (relative): a band whose mean power is below 100 N ROUND_OFF^2
holds no power that can be told from zero, and has no anisotropy."""


def _jackknife(values: np.ndarray) -> np.ndarray:
    k = values.shape[-1]
    return np.sqrt((k - 1) / k * ((values - values.mean(axis=-1, keepdims=True)) ** 2).sum(axis=-1))


def _haar_statistics(a: np.ndarray, spaces) -> np.ndarray:
    mean, variance = haar_band(a, list(spaces))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.array([mean, variance, 10 * np.log10(variance / mean**2)])


def measure_bands(p: np.ndarray | None, n_samples: int, band_list: list[Band],
                  references: list[BandReference], coefficients: np.ndarray | None = None) -> list[BandMeasurement]:
    """Radial mean and band variance of the K-averaged periodograms p (K, modes), jackknife SEs over K.

    Pass the sets' ``coefficients`` (K, modes) (``p`` may then be None) for the basis-independent
    anisotropy: the band variance expected over a Haar-random basis of each eigenspace of the
    references.  The jackknife (leave one set out) is a standard error for smooth functions
    of the K sets' mean, which the band statistics of the average are; with K = 1 there is none.
    """
    if p is None:
        p = coefficients**2
    runs_k = p.shape[0]
    leave_one_out = (p.sum(axis=0)[None, :] - p) / (runs_k - 1) if runs_k > 1 else None
    out = []
    for band, ref in zip(band_list, references):
        stats = _band_statistics(p.mean(axis=0)[band.modes])
        se = np.full(3, np.nan)
        if leave_one_out is not None:
            se = _jackknife(_band_statistics(leave_one_out[:, band.modes]))
        per_mode_variance, per_mode_se = float(stats[1]), float(se[2])
        haar = coefficients is not None and bool(ref.spaces)
        if haar:
            a = coefficients[:, band.modes]
            stats = _haar_statistics(a, ref.spaces)
            if runs_k > 1:
                se = _jackknife(np.stack([_haar_statistics(np.delete(a, s, axis=0), ref.spaces)
                                          for s in range(runs_k)], axis=1))
        silent = not stats[0] > 100 * n_samples * ROUND_OFF**2
        variance = math.nan if silent else float(stats[1])
        ring = Ring(band.label, len(band.modes), n_samples, runs_k, 1, float(stats[0]), float(se[0]),
                    variance, float(se[1]), ref.haar_variance if haar else ref.variance)
        out.append(BandMeasurement(ring, math.nan if silent else float(se[2]), ref,
                                   math.nan if silent else per_mode_variance, per_mode_se, haar))
    return out


def white_noise_sets(basis: Eigenbasis, seed: int, n_samples: int, runs_k: int):
    """K sets of N area-uniform points on the mesh as (triangles (K, N), barycentric (K, N, 3))."""
    triangles, barycentric = area_uniform(basis.mesh, stream(seed, STREAM_TAG, 0, n_samples, runs_k),
                                          runs_k * n_samples)
    return triangles.reshape(runs_k, n_samples), barycentric.reshape(runs_k, n_samples, 3)


ENVELOPE = (0.05, 0.95)
_ENVELOPE_POINTS = 1 << 20  # points drawn per block of replicas (periodograms then go in chunks)


def white_envelope(basis: Eigenbasis, band_list: list[Band], n_samples: int, runs_k: int, replicas: int,
                   seed: int = 0, spaces: list | None = None, progress=None) -> np.ndarray:
    """The 5% and 95% quantiles of white noise's radial mean and anisotropy (dB) per band, by Monte Carlo.

    ``replicas`` measurements of K sets of N area-uniform points each, in the same basis
    and bands; shape (bands, 2 statistics (radial mean, anisotropy dB), 2 quantiles).
    The exact reference gives the expectations; this gives the spread of one
    measurement, which for a band of few modes is wide and skewed in dB.  With ``spaces``
    (per band, its eigenspaces, as in ``BandReference.spaces``) the anisotropy is the
    basis-independent (Haar) one.  Streams (12, 5, N, K, block).  ``progress(done)`` is called
    after each block with the measurements it made (a progress bar's update).
    """
    per_block = max(1, _ENVELOPE_POINTS // (runs_k * n_samples))
    stats = []
    for block, start in enumerate(range(0, replicas, per_block)):
        size = min(per_block, replicas - start)
        rng = stream(seed, STREAM_TAG, 5, n_samples, runs_k, block)
        triangles, barycentric = area_uniform(basis.mesh, rng, size * runs_k * n_samples)
        a = coefficients(basis, triangles.reshape(-1, n_samples), barycentric.reshape(-1, n_samples, 3))
        a = a.reshape(size, runs_k, -1)
        averaged = (a**2).mean(axis=1)
        per_band = []
        for j, b in enumerate(band_list):
            if spaces is None:
                per_band.append(_band_statistics(averaged[:, b.modes])[[0, 2]])
            else:
                per_band.append(np.stack([_haar_statistics(a[r][:, b.modes], spaces[j])[[0, 2]]
                                          for r in range(size)], axis=1))
        stats.append(np.stack(per_band))
        if progress is not None:
            progress(size)
    values = np.concatenate(stats, axis=2)  # (bands, 2, replicas)
    return np.quantile(values, ENVELOPE, axis=2).transpose(1, 2, 0)
