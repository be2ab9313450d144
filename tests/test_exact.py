"""numeric.exact: the closed forms at high precision, stable at omega near 0 and huge omega."""

import mpmath
import pytest

from whitenoise_verify.numeric import exact_value


@pytest.mark.parametrize("basis,mean_at_zero", [("complex", 1), ("real", 2)])
@pytest.mark.parametrize("n_samples", [1, 4, 1024])
def test_omega_zero_and_its_neighbourhood(basis, mean_at_zero, n_samples):
    at_zero = exact_value("mean", basis, n_samples, 0)
    assert at_zero == mean_at_zero * n_samples
    near = exact_value("mean", basis, n_samples, mpmath.mpf("1e-20"))
    assert abs(near - at_zero) < mpmath.mpf(10) ** -30 * at_zero


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_huge_integer_omega_is_at_the_large_omega_values(basis):
    # At omega = 10^8 the phase 2 pi omega is reduced exactly by mpmath's sin: E[P] = 1.
    assert abs(exact_value("mean", basis, 64, 10**8) - 1) < mpmath.mpf(10) ** -30
    var = exact_value("variance", basis, 64, 10**8)
    expected = {"complex": 1 - mpmath.mpf(1) / 64, "real": 2 - mpmath.mpf(3) / 128}[basis]
    assert abs(var - expected) < mpmath.mpf(10) ** -30


def test_digits_are_honoured():
    with mpmath.workdps(60):
        value = exact_value("mean", "complex", 3, mpmath.mpf(3) / 10, digits=60)
        reference = 1 + 2 * (mpmath.sin(mpmath.pi * 3 / 10) / (mpmath.pi * 3 / 10)) ** 2
        assert abs(value - reference) < mpmath.mpf(10) ** -55
