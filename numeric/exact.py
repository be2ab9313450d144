"""The closed forms evaluated at >= 30 digits with mpmath, through ``sympy.lambdify``."""

from __future__ import annotations

import numbers
from functools import cache

import mpmath
import sympy as sp

from whitenoise_verify import derivations
from whitenoise_verify.derivations import N, omega

from whitenoise_verify.numeric import validation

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
    return _QUANTITIES[quantity](validation.check_basis(basis))


def _check_quantity(quantity: object) -> str:
    if not isinstance(quantity, str) or quantity not in _QUANTITIES:  # isinstance first: a list is unhashable
        raise derivations.InvalidArgument(
            f"quantity={quantity!r} is not known; allowed: {', '.join(map(repr, _QUANTITIES))}")
    return quantity


def _mp_frequency(frequency: numbers.Real) -> mpmath.mpf:
    """omega at the working precision: a rational (Fraction, SymPy Rational) exactly, not via float."""
    if isinstance(frequency, numbers.Rational) and not isinstance(frequency, numbers.Integral):
        return mpmath.mpf(int(frequency.numerator)) / int(frequency.denominator)
    return mpmath.mpf(frequency)


class Digits(mpmath.mpf):
    """An mpf that prints the digits it was computed to (mpmath prints every mpf at its global 15 digits).

    It is an ``mpmath.mpf`` in every other way; arithmetic on it gives plain mpf values
    at mpmath's working precision.
    """

    __slots__ = ("digits",)

    def __new__(cls, value, digits: int):
        with mpmath.workdps(digits):
            self = super().__new__(cls, value)
        self.digits = digits
        return self

    def __str__(self) -> str:
        return mpmath.nstr(self, self.digits)

    def __repr__(self) -> str:
        return f"mpf('{self}')"


def exact_value(quantity: str, basis: str, n_samples: int, frequency, digits: int = 40) -> Digits:
    """E[P], E[P^2], Var P or the last step's residual Delta_R, Delta_S at (N, omega).

    ``quantity`` is one of 'mean', 'second_moment', 'variance', 'residual_R', 'residual_S';
    ``basis`` 'complex' or 'real'; ``n_samples`` an integer N >= 1; ``frequency`` a finite
    real omega (not a bool, string or complex number); ``digits`` from 15 to 1000.
    Anything else raises InvalidArgument naming the value.  The result is an mpf that
    prints its ``digits`` digits (``Digits``).

    Examples
    --------
    >>> exact_value("variance", "complex", 64, 3)
    mpf('0.984375')
    >>> print(exact_value("mean", "complex", 64, 0.25, digits=30))
    52.0658765557382368077152494577
    """
    quantity = _check_quantity(quantity)
    basis = validation.check_basis(basis)
    n_samples = validation.check_samples_count(n_samples, "N")
    validation.check_omega(frequency)
    digits = validation.check_digits(digits)
    with mpmath.workdps(digits):
        value = +_compiled(quantity, basis)(mpmath.mpf(n_samples), _mp_frequency(frequency))
    return Digits(value, digits)
