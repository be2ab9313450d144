"""Symbolic half of whitenoise-verify: the document's derivation rebuilt in SymPy.

Every function returns a SymPy expression in ``N`` and ``omega``, correct for every
real omega (omega = 0 included) and every integer N >= 1.  ``basis`` is
``"complex"`` or ``"real"``.

The names below are imported on first use (PEP 562), so that reading a statement
(``derivations.statements.grammar``) or raising ``InvalidArgument`` does not load
SymPy and build every claim first.
"""

from whitenoise_verify.derivations._lazy import face
from whitenoise_verify.derivations.errors import BASES, MOMENTS, InvalidArgument

_QUANTITIES = ("accumulated_residual", "anisotropy", "anisotropy_db", "at_half_integer_omega", "at_integer_omega",
               "averaged_mean", "averaged_variance", "epsilon", "large_N_limit", "mean_power", "power_variance",
               "residual_threshold", "second_moment")
_NAMES = {
    "claims": "claims", "document_step": "induction", "partial_moment": "induction", "step_residual": "induction",
    "large_omega_limit": "induction", "K": "model", "N": "model", "omega": "model",
    "VERDICTS": "verdicts", "Claim": "verdicts", "Verdict": "verdicts", "check": "verdicts",
    **{name: "quantities" for name in _QUANTITIES},
}


__getattr__, __dir__ = face(__name__, {**_NAMES, "sets": None})


__all__ = [
    "BASES", "MOMENTS", "VERDICTS", "Claim", "InvalidArgument", "K", "N", "Verdict",
    "accumulated_residual", "anisotropy", "anisotropy_db", "at_half_integer_omega",
    "at_integer_omega", "averaged_mean", "averaged_variance", "check", "claims",
    "document_step", "epsilon", "large_N_limit", "large_omega_limit", "mean_power",
    "omega", "partial_moment", "sets", "power_variance", "residual_threshold", "second_moment",
    "step_residual",
]
