"""The periodogram P(omega) = |F(omega)|^2 / N for a batch of runs, by the fastest exact path.

Integer frequencies, arithmetic progressions and clusters of arbitrary real
frequencies go through one finufft type-1 transform per run (``lattice``), with the
residual off the lattice handled by a short Taylor series; what is left goes through
``direct.direct_sums``, the plain sum over samples with the phase reduced exactly
(``phase``).
"""

from __future__ import annotations

import numpy as np

from whitenoise_verify.numeric.spectra.direct import checked_arguments
from whitenoise_verify.numeric.spectra.lattice import fast_sums


def periodogram(basis: str, samples, omegas) -> np.ndarray:
    """P(omega) = |F(omega)|^2 / N for every run and every real omega: shape (runs, len(omegas)).

    Exact phase for every finite omega; integer grids, arithmetic progressions and dense
    clusters of frequencies go through finufft (``lattice``), the rest directly.
    """
    basis, samples, omegas = checked_arguments(basis, samples, omegas)
    return np.abs(fast_sums(basis, samples, omegas)) ** 2 / samples.shape[1]
