"""Symbolic half of whitenoise-verify: the document's derivation rebuilt in SymPy.

Every function returns a SymPy expression in ``N`` and ``omega``, correct for every
real omega (omega = 0 included) and every integer N >= 1.  ``basis`` is
``"complex"`` or ``"real"``.
"""

from whitenoise_verify.derivations import sets
from whitenoise_verify.derivations.claims import claims
from whitenoise_verify.derivations.errors import BASES, MOMENTS, InvalidArgument
from whitenoise_verify.derivations.induction import document_step, partial_moment, step_residual
from whitenoise_verify.derivations.model import K, N, omega
from whitenoise_verify.derivations.quantities import (accumulated_residual, anisotropy, anisotropy_db,
    at_half_integer_omega, at_integer_omega, averaged_mean, averaged_variance, epsilon, large_N_limit, mean_power,
    power_variance, residual_threshold, second_moment)
from whitenoise_verify.derivations.induction import large_omega_limit
from whitenoise_verify.derivations.verdicts import VERDICTS, Claim, Verdict, check

__all__ = [
    "BASES", "MOMENTS", "VERDICTS", "Claim", "InvalidArgument", "K", "N", "Verdict",
    "accumulated_residual", "anisotropy", "anisotropy_db", "at_half_integer_omega",
    "at_integer_omega", "averaged_mean", "averaged_variance", "check", "claims",
    "document_step", "epsilon", "large_N_limit", "large_omega_limit", "mean_power",
    "omega", "partial_moment", "sets", "power_variance", "residual_threshold", "second_moment",
    "step_residual",
]
