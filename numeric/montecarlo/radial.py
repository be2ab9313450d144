"""Radial mean and anisotropy as practitioners measure them (Lagae and Dutre 2008).

Average the periodograms of K point sets, take a band of integer frequencies, and
compute radial mean = band mean and anisotropy = unbiased variance over the band /
(band mean)^2.  Repeating the measurement on independent point sets gives its mean
and standard error.  Values at distinct positive integer frequencies are
uncorrelated for white noise, so the band variance estimates Var P / K; the ratio
adds a bias of order A / band size, below the resolution at the default sizes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.spectra.grid import grid_plan, grid_sums
from whitenoise_verify.numeric.streams import stream


@dataclass(frozen=True)
class BandMeasurement:
    basis: str
    N: int
    K: int
    band: tuple[int, int]
    repetitions: int
    seed: int
    radial_mean: float
    radial_mean_se: float
    anisotropy: float
    anisotropy_se: float

    @property
    def anisotropy_db(self) -> float:
        return 10 * np.log10(self.anisotropy)

    @property
    def anisotropy_db_se(self) -> float:
        return 10 / np.log(10) * self.anisotropy_se / self.anisotropy


def band_measurements(bases, n_samples: int, runs_k: int, k_low: int, k_high: int,
                      repetitions: int, seed: int = 0) -> dict[str, BandMeasurement]:
    """Radial mean and anisotropy over k_low..k_high of K-averaged periodograms, for each basis."""
    n_samples = validation.check_samples_count(n_samples)
    runs_k = validation.check_samples_count(runs_k, name="K")
    repetitions = validation.check_samples_count(repetitions, name="repetitions")
    if not 1 <= k_low < k_high:
        raise validation.InvalidArgument(f"band {k_low}..{k_high} must satisfy 1 <= low < high")
    means = {b: np.empty(repetitions) for b in bases}
    anis = {b: np.empty(repetitions) for b in bases}
    plan = grid_plan(k_high)
    for rep in range(repetitions):
        samples = _point_sets(seed, n_samples, rep, runs_k)
        sums = grid_sums("complex", samples, k_high, plan=plan)  # one transform serves both bases
        for basis in bases:
            f = sums if basis == "complex" else np.sqrt(2.0) * sums.real
            spectrum = (np.abs(f) ** 2 / n_samples).mean(axis=0)[k_low:]
            band_mean = spectrum.mean()
            means[basis][rep] = band_mean
            anis[basis][rep] = spectrum.var(ddof=1) / band_mean**2
    return {
        b: BandMeasurement(b, n_samples, runs_k, (k_low, k_high), repetitions, seed,
                           float(means[b].mean()), float(means[b].std(ddof=1) / np.sqrt(repetitions)),
                           float(anis[b].mean()), float(anis[b].std(ddof=1) / np.sqrt(repetitions)))
        for b in bases
    }


def _point_sets(seed: int, n_samples: int, repetition: int, runs_k: int) -> np.ndarray:
    # A spawn key of its own (tagged 1) keeps these point sets apart from montecarlo's blocks.
    return stream(seed, 1, n_samples, repetition).random((runs_k, n_samples))
