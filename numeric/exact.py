"""The closed forms evaluated at >= 30 digits with mpmath, through ``sympy.lambdify``."""

from __future__ import annotations

from functools import cache

import mpmath
import sympy as sp

import derivations
from derivations import N, omega

_QUANTITIES = {
    "mean": derivations.mean_power,
    "second_moment": derivations.second_moment,
    "variance": derivations.power_variance,
    "residual_R": lambda basis: derivations.step_residual(basis, "R"),
    "residual_S": lambda basis: derivations.step_residual(basis, "S"),
}
QUANTITIES = tuple(_QUANTITIES)


@cache
def _compiled(quantity: str, basis: str):
    expr = _QUANTITIES[quantity](basis)
    # mpmath's sinc(0) = 1, so omega = 0 needs no special case.
    return sp.lambdify((N, omega), expr, modules="mpmath")


@cache
def exact_expression(quantity: str, basis: str) -> sp.Expr:
    _check_quantity(quantity)
    return _QUANTITIES[quantity](basis)


def _check_quantity(quantity: str) -> None:
    if quantity not in _QUANTITIES:
        raise derivations.InvalidArgument(
            f"quantity={quantity!r} is not known; allowed: {', '.join(map(repr, _QUANTITIES))}")


def exact_value(quantity: str, basis: str, n_samples: int, frequency, digits: int = 40) -> mpmath.mpf:
    """E[P], E[P^2], Var P or the last step's residual Delta_R, Delta_S at (N, omega).

    ``quantity`` is one of 'mean', 'second_moment', 'variance', 'residual_R', 'residual_S'.
    """
    _check_quantity(quantity)
    with mpmath.workdps(digits):
        return +_compiled(quantity, basis)(mpmath.mpf(n_samples), mpmath.mpf(frequency))
