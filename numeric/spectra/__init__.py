"""The periodogram kernels: P(omega) = |F(omega)|^2 / N with the exact phase for every finite omega.

``phase`` reduces omega x mod 1 exactly; ``direct`` is the plain sum (the slow twin
every fast path is tested against); ``lattice`` puts lattices of frequencies through
one finufft transform per run; ``grid`` is the integer grid; ``periodogram`` picks
the fastest exact path.
"""

from whitenoise_verify.numeric.spectra.direct import direct_periodogram
from whitenoise_verify.numeric.spectra.grid import grid_periodogram
from whitenoise_verify.numeric.spectra.periodogram import periodogram
from whitenoise_verify.numeric.spectra.phase import fractional_turns

__all__ = ["direct_periodogram", "fractional_turns", "grid_periodogram", "periodogram"]
