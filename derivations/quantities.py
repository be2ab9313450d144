"""What the document computes from R and S: E[P], E[P^2], Var P, anisotropy, dB, limits.

All of it is built from ``induction``'s closed forms; nothing here is typed in.
"""

from __future__ import annotations

import numbers
from functools import cache

import sympy as sp

from whitenoise_verify.derivations.errors import InvalidArgument, check_basis, check_moment
from whitenoise_verify.derivations.induction import large_omega_limit, moments_of_sum, partial_moment
from whitenoise_verify.derivations.model import K, N, n, omega

epsilon = sp.Symbol("epsilon", positive=True)
"""Tolerance on an accumulated residual (``residual_threshold``)."""

_integer = sp.Symbol("k", integer=True, nonzero=True)
_any_integer = sp.Symbol("j", integer=True)


def mean_power(basis: str) -> sp.Expr:
    """E[P(omega)] = R(N; N), the radial mean at one frequency (Eq. 4, 8)."""
    return partial_moment(basis, "R").subs(n, N)


def second_moment(basis: str) -> sp.Expr:
    """E[P(omega)^2] = S(N; N) (Eq. 11, 18)."""
    return partial_moment(basis, "S").subs(n, N)


def power_variance(basis: str) -> sp.Expr:
    """Var P(omega) = E[P^2] - E[P]^2 (Eq. 12, 19)."""
    return sp.expand(second_moment(basis) - mean_power(basis) ** 2)


def _check_runs(runs: object) -> sp.Expr:
    if runs == K:
        return K
    if isinstance(runs, bool) or not isinstance(runs, (numbers.Integral, sp.Integer)) or not runs >= 1:
        raise InvalidArgument(f"runs={runs!r} must be an integer >= 1 or the symbol K")
    return sp.Integer(int(runs))


@cache
def _averaged_moments(basis: str) -> tuple[sp.Expr, sp.Expr]:
    """E and E[.^2] of the sum of K i.i.d. periodograms, by the same engine as R and S."""
    one_run = {(1,): mean_power(basis), (2,): second_moment(basis)}
    sums = moments_of_sum((2,), lambda idx: one_run[idx], count=K)
    return sums[(1,)], sums[(2,)]


def averaged_mean(basis: str, runs: object = 1) -> sp.Expr:
    """E of the average of ``runs`` periodograms (section 2.1)."""
    runs = _check_runs(runs)
    first, _ = _averaged_moments(check_basis(basis))
    return sp.cancel(first / K).subs(K, runs)


def averaged_variance(basis: str, runs: object = 1) -> sp.Expr:
    """Var of the average of ``runs`` i.i.d. periodograms (section 2.1)."""
    runs = _check_runs(runs)
    first, second = _averaged_moments(check_basis(basis))
    return sp.factor(sp.expand(second - first**2) / K**2).subs(K, runs)


def anisotropy(basis: str, runs: object = 1) -> sp.Expr:
    """Var / E^2 of the average of ``runs`` periodograms: Var P / (K E[P]^2)."""
    return averaged_variance(basis, runs) / averaged_mean(basis, runs) ** 2


def decibels(value: sp.Expr) -> sp.Expr:
    """10 log10(value), the unit the paper's anisotropy plots use."""
    return 10 * sp.log(value, 10)


def anisotropy_db(basis: str, runs: object = 1) -> sp.Expr:
    return decibels(anisotropy(basis, runs))


def at_integer_omega(expr: sp.Expr) -> sp.Expr:
    """expr at omega = k, k any nonzero integer (SymPy evaluates sinc(pi k) = 0)."""
    return sp.expand(expr.subs(omega, _integer))


def at_half_integer_omega(expr: sp.Expr) -> sp.Expr:
    """expr at omega = j + 1/2, j any integer.

    Written j + 1/2 rather than k/2: SymPy 1.14 evaluates sinc(pi k/2) for an integer
    k as if k were odd, which is wrong for even k.
    """
    return sp.expand(expr.subs(omega, _any_integer + sp.Rational(1, 2)))


def large_N_limit(expr: sp.Expr) -> sp.Expr:
    return sp.limit(expr, N, sp.oo)


def accumulated_residual(basis: str, moment: str) -> sp.Expr:
    """R(N) or S(N) minus its large-omega value: the sum of all N steps' residuals."""
    exact = partial_moment(basis, check_moment(moment)).subs(n, N)
    return sp.expand(exact - large_omega_limit(exact))


def _envelope_coefficients(expr: sp.Expr) -> dict[int, sp.Expr]:
    """Coefficients b_j(N) >= 0 with |expr| <= sum_j b_j / |omega|^j for every real omega != 0.

    Each monomial c(N) prod sinc(a_i omega)^e_i is bounded with |sinc(a omega)| <= 1/|a omega|
    and |c(N)| by c itself where c is a nonnegative polynomial for N >= 1 (all
    coefficients of c(1 + t) >= 0), else by the sum of its coefficients' magnitudes.
    """
    t = sp.Dummy("t", nonnegative=True)
    envelope: dict[int, sp.Expr] = {}
    atoms = sorted(expr.atoms(sp.sinc), key=sp.default_sort_key)
    poly = sp.Poly(expr, *atoms)
    for exponents, coeff in poly.terms():
        degree, bound = 0, sp.Integer(1)
        for atom, e in zip(atoms, exponents):
            rate = sp.Abs(atom.args[0] / omega)
            degree, bound = degree + e, bound / rate**e
        numerator, denominator = sp.fraction(sp.together(coeff))
        shifted = sp.Poly(sp.expand(numerator.subs(N, 1 + t)), t)
        if all(c >= 0 for c in shifted.coeffs()):
            magnitude = numerator
        elif all(c <= 0 for c in shifted.coeffs()):
            magnitude = -numerator
        else:
            magnitude = sum(abs(c) * N**d for (d,), c in sp.Poly(numerator, N).terms())
        envelope[degree] = envelope.get(degree, 0) + magnitude / denominator * bound
    assert 0 not in envelope, "a residual with a part that does not decay in omega"
    return envelope


def residual_threshold(basis: str, moment: str) -> sp.Expr:
    """omega*(N, epsilon) with |accumulated residual| <= epsilon for every |omega| >= omega*.

    The document drops the residuals "for a sufficiently large omega"; this says how
    large, as a closed form.  It is sufficient, and tight when the envelope has one term:
    with J envelope terms b_j/|omega|^j, each is held below epsilon/J.
    """
    envelope = _envelope_coefficients(accumulated_residual(check_basis(basis), moment))
    share = len(envelope)
    bounds = [sp.root(share * b / epsilon, j) for j, b in sorted(envelope.items())]
    return sp.Max(*bounds) if len(bounds) > 1 else bounds[0]
