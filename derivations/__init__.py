"""Symbolic half of whitenoise-verify: the document's derivation rebuilt in SymPy.

Every function returns a SymPy expression in ``N`` and ``omega``, correct for every
real omega (omega = 0 included) and every integer N >= 1.  ``basis`` is
``"complex"`` or ``"real"``.
"""

from . import sets
from .claims import claims
from .errors import BASES, MOMENTS, InvalidArgument
from .induction import document_step, partial_moment, step_residual
from .model import K, N, omega
from .quantities import (
    accumulated_residual,
    anisotropy,
    anisotropy_db,
    at_half_integer_omega,
    at_integer_omega,
    averaged_mean,
    averaged_variance,
    epsilon,
    large_N_limit,
    mean_power,
    power_variance,
    residual_threshold,
    second_moment,
)
from .induction import large_omega_limit
from .verdicts import VERDICTS, Claim, Verdict, check

__all__ = [
    "BASES", "MOMENTS", "VERDICTS", "Claim", "InvalidArgument", "K", "N", "Verdict",
    "accumulated_residual", "anisotropy", "anisotropy_db", "at_half_integer_omega",
    "at_integer_omega", "averaged_mean", "averaged_variance", "check", "claims",
    "document_step", "epsilon", "large_N_limit", "large_omega_limit", "mean_power",
    "omega", "partial_moment", "sets", "power_variance", "residual_threshold", "second_moment",
    "step_residual",
]
