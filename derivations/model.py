"""The model: symbols with their assumptions, the two bases, one sample integrated out.

N independent samples x_j ~ U[0, 1].  The complex basis is f(x) = exp(-2 pi i omega x),
the real basis f(x) = sqrt(2) cos(2 pi omega x); F = sum_j f(x_j) and P = |F|^2 / N.

Every one-sample expectation is reduced to the characteristic function of U[0, 1],
phi(t) = E exp(-i t x), which SymPy integrates once (``characteristic_function``).
The integral comes back as a Piecewise with a separate branch at t = 0; writing
sin(a) = a sinc(a) turns the t != 0 branch into an expression that is also right
at t = 0 (sinc(0) = 1), and ``characteristic_function`` proves that it is, so the
closed forms built on it hold for every real omega, omega = 0 included.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from whitenoise_verify.derivations.errors import check_basis

N = sp.Symbol("N", integer=True, positive=True)
"""Number of samples in one run."""
omega = sp.Symbol("omega", real=True)
"""Frequency: any real number."""
K = sp.Symbol("K", integer=True, positive=True)
"""Number of averaged runs (periodograms)."""
n = sp.Symbol("n", integer=True, nonnegative=True)
"""Number of sample terms in a partial sum (the document's induction index)."""
x = sp.Symbol("x", real=True)
"""One sample's position in [0, 1]."""

_t = sp.Dummy("t", real=True)


def basis_function(basis: str) -> sp.Expr:
    """f(x) for the named basis: Eq. 1 (complex) or Eq. 13 (real)."""
    if check_basis(basis) == "complex":
        return sp.exp(-2 * sp.pi * sp.I * omega * x)
    return sp.sqrt(2) * sp.cos(2 * sp.pi * omega * x)


def _sinc_form(integral: sp.Piecewise) -> sp.Lambda:
    """Turn SymPy's two-branch integral over [0, 1] into one expression valid for every t.

    The t != 0 branch is rewritten with sin(a) = a sinc(a) (an identity at every a);
    the result is then proved equal to SymPy's t != 0 branch and to its t = 0 branch.
    """
    (generic, generic_cond), (at_zero, _) = integral.args
    assert generic_cond == sp.Ne(_t, 0), integral
    # Factor out any half-period phase so that what is left is real, of the form sin(a)/a.
    phase = sp.exp(-sp.I * _t / 2) if generic.has(sp.I) else sp.Integer(1)
    real_part = sp.simplify((generic / phase).rewrite(sp.sin))
    real_part = sp.simplify(real_part.replace(sp.sin, lambda a: a * sp.sinc(a)))
    form = phase * real_part
    off_zero = form.replace(sp.sinc, lambda a: sp.sin(a) / a)
    assert sp.simplify((off_zero - generic).rewrite(sp.exp)) == 0, form
    assert form.subs(_t, 0) == at_zero, form
    return sp.Lambda(_t, form)


@cache
def characteristic_function() -> sp.Lambda:
    """phi(t) = E exp(-i t x) for x ~ U[0, 1], valid for every real t (t = 0 included)."""
    return _sinc_form(sp.integrate(sp.exp(-sp.I * _t * x), (x, 0, 1)))


@cache
def cosine_transform() -> sp.Lambda:
    """C(t) = E cos(t x) for x ~ U[0, 1], valid for every real t.

    It equals (phi(t) + phi(-t)) / 2, but SymPy's own integral of the cosine comes out
    as a single sinc, which keeps the real basis' closed forms in sinc(2 pi k omega).
    """
    return _sinc_form(sp.integrate(sp.cos(_t * x), (x, 0, 1)))


def _exponential_rates(expr: sp.Expr) -> dict[sp.Expr, sp.Expr]:
    """Write expr as sum_t c_t exp(-i t x) and return {t: c_t}."""
    rates: dict[sp.Expr, sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(sp.powsimp(sp.expand(expr.rewrite(sp.exp))))):
        if term == 0:
            continue
        coeff, dependent = term.as_independent(x, as_Add=False)
        rate = sp.Integer(0)
        if dependent != 1:
            dependent = sp.powsimp(dependent)
            if not isinstance(dependent, sp.exp):
                raise NotImplementedError(f"cannot integrate {dependent} over one sample")
            rate = sp.expand(sp.I * dependent.args[0] / x)
            assert not rate.has(x), dependent
        rates[rate] = rates.get(rate, 0) + coeff
    return rates


def expect_one_sample(expr: sp.Expr) -> sp.Expr:
    """E over one sample x ~ U[0, 1] of an expression in x built from exp, cos and sin of x.

    The expression is written as a sum of c_t exp(-i t x).  A pair c (exp(-i t x) +
    exp(i t x)) integrates as 2 c C(t), any other term as c phi(t).  This is the
    document's "integrating over dx_1".
    """
    phi, cosine = characteristic_function(), cosine_transform()
    rates = _exponential_rates(expr)
    total = sp.Integer(0)
    for rate, coeff in rates.items():
        partner = rates.get(-rate)
        if rate != 0 and partner is not None and sp.expand(partner - coeff) == 0:
            if sp.default_sort_key(rate) < sp.default_sort_key(-rate):
                total += 2 * coeff * cosine(rate)
            continue
        total += coeff * phi(rate)
    return sp.expand(total)


@cache
def one_sample_moment(basis: str, p: int, q: int) -> sp.Expr:
    """E[f^p conj(f)^q] for one sample: the building block of every moment of F."""
    f = basis_function(basis)
    return expect_one_sample(f**p * sp.conjugate(f) ** q)
