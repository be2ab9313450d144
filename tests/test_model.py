"""One sample integrated out: the characteristic function and the one-sample moments.

References here are SymPy's integrate on concrete numbers and mpmath's quadrature,
independent of the sinc rewriting in ``derivations.model``.
"""

import mpmath
import pytest
import sympy as sp

from whitenoise_verify.derivations.model import (basis_function, characteristic_function, cosine_transform,
    expect_one_sample, omega, one_sample_moment, x)

FREQUENCIES = [sp.Integer(0), sp.Rational(3, 10), sp.Rational(1, 2), sp.Integer(1), sp.Rational(3, 2),
               sp.Integer(2), sp.Rational(-27, 10), sp.Rational(1, 4)]


def test_characteristic_function_is_one_at_zero():
    assert characteristic_function()(0) == 1


@pytest.mark.parametrize("t", [0.0, 1e-9, 0.7, -2.5, 31.4])
def test_characteristic_function_matches_quadrature(t):
    phi = complex(sp.N(characteristic_function()(sp.Float(t, 30)), 30))
    with mpmath.workdps(30):
        ref = mpmath.quad(lambda u: mpmath.exp(-1j * t * u), mpmath.linspace(0, 1, 8))
    assert abs(phi - complex(ref)) < 1e-20


@pytest.mark.parametrize("t", [1e-7, 3.0, 1e6 + 0.25, -1e8])
def test_characteristic_function_matches_antiderivative(t):
    """(1 - e^{-it}) / (it): the integral by its antiderivative, at 50 digits."""
    phi = complex(sp.N(characteristic_function()(sp.Float(t, 50)), 40))
    with mpmath.workdps(50):
        tt = mpmath.mpf(t)
        ref = (1 - mpmath.exp(-1j * tt)) / (1j * tt)
    assert abs(phi - complex(ref)) < 1e-25


def test_cosine_transform_is_mean_of_phi_at_plus_and_minus_t():
    t = sp.Symbol("t", real=True)
    phi, cosine = characteristic_function(), cosine_transform()
    difference = (phi(t) + phi(-t)) / 2 - cosine(t)
    opened = difference.replace(sp.sinc, lambda a: sp.sin(a) / a)
    assert sp.simplify(opened.rewrite(sp.exp)) == 0
    assert difference.subs(t, 0) == 0


# The real basis is its own conjugate, so its moments need q = 0 only.
MOMENT_CASES = [("complex", p, q) for p, q in [(1, 0), (0, 1), (1, 1), (2, 0), (2, 1), (2, 2)]] + [
    ("real", p, 0) for p in (1, 2, 3, 4)]


@pytest.mark.parametrize("basis,p,q", MOMENT_CASES)
@pytest.mark.parametrize("frequency", FREQUENCIES, ids=str)
def test_one_sample_moment_matches_direct_integral_at_numbers(basis, p, q, frequency):
    f = basis_function(basis).subs(omega, frequency)
    direct = sp.integrate(sp.expand(f**p * sp.conjugate(f) ** q), (x, 0, 1))
    ours = one_sample_moment(basis, p, q).subs(omega, frequency)
    assert abs(complex(sp.N(ours - direct, 30))) < 1e-25


def test_m_equals_n_seam_of_the_exponential():
    """SymPy 1.14 integrates exp(2 pi i (m - n) x) to 0 for integer m, n: wrong at m = n."""
    m = sp.Symbol("m", integer=True)
    ours = expect_one_sample(sp.exp(2 * sp.pi * sp.I * (m - m) * x))
    assert ours == 1
    k = sp.Symbol("k", integer=True, nonzero=True)
    assert expect_one_sample(sp.exp(2 * sp.pi * sp.I * k * x)) == 0


def test_half_integer_sinc_is_not_taken_from_sympy_k_over_2():
    """SymPy evaluates sinc(pi k/2) for integer k as if k were odd; our substitution must not."""
    from whitenoise_verify.derivations.quantities import at_half_integer_omega, at_integer_omega

    assert at_half_integer_omega(sp.sinc(2 * sp.pi * omega)) == 0
    assert at_half_integer_omega(sp.sinc(sp.pi * omega)) != 0
    assert at_integer_omega(sp.sinc(sp.pi * omega)) == 0
    j = sp.Symbol("j", integer=True)
    value = at_half_integer_omega(sp.sinc(sp.pi * omega)).subs(j, 1)
    assert abs(float(value) - float(sp.sin(sp.pi * 3 / 2) / (sp.pi * 3 / 2))) < 1e-15
