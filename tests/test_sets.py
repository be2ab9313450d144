"""The exact sets where the document's statements hold, against references typed in here.

The references are the closed forms a reader can check by hand at the new points
(quarter-integers for the real basis' mean, torus vectors with one integer component),
not the code's own expressions; each is evaluated at 40 digits with mpmath.
"""

from fractions import Fraction

import mpmath
import pytest
import sympy as sp

from whitenoise_verify.derivations import N, check, claims, mean_power, omega, sets, step_residual
from whitenoise_verify.derivations.claims.complex_basis import EQ6_RESIDUAL
from whitenoise_verify.derivations.sets import ANY, NONZERO, Classes
from whitenoise_verify.derivations.torus import omega1, omega2, torus_mean_power, torus_variance

CLAIMS = {c.id: c for c in claims()}


@pytest.fixture(autouse=True)
def forty_digits():
    with mpmath.workdps(40):
        yield
QUARTERS = [Fraction(1, 4), Fraction(3, 4), Fraction(-7, 4), Fraction(1001, 4)]
SIZES = [2, 3, 17, 1000]


def _at(expr, **values):
    f = sp.lambdify(tuple(sp.Symbol(k) if k not in ("N", "omega", "omega_1", "omega_2") else
                          {"N": N, "omega": omega, "omega_1": omega1, "omega_2": omega2}[k] for k in values),
                    expr, modules="mpmath")
    with mpmath.workdps(40):
        return f(*(mpmath.mpf(v.numerator) / v.denominator if isinstance(v, Fraction) else mpmath.mpf(v)
                   for v in values.values()))


@pytest.mark.parametrize("w", QUARTERS)
@pytest.mark.parametrize("n", SIZES)
def test_both_means_are_one_plus_n_minus_one_over_2_pi2_omega2_at_quarter_integers(w, n):
    reference = 1 + (n - 1) / (2 * mpmath.pi**2 * (mpmath.mpf(w.numerator) / w.denominator) ** 2)
    for basis in ("real", "complex"):
        assert abs(_at(mean_power(basis), N=n, omega=w) - reference) < mpmath.mpf(10) ** -30


@pytest.mark.parametrize("w", QUARTERS)
@pytest.mark.parametrize("n", SIZES)
def test_real_residual_equals_eq6_at_quarter_integers(w, n):
    # (4 (N-1) sinc^2(2 pi w) + sinc(4 pi w)) / N with sin^2(2 pi w) = 1, sinc(4 pi w) = 0 there:
    reference = (n - 1) / (n * mpmath.pi**2 * (mpmath.mpf(w.numerator) / w.denominator) ** 2)
    assert abs(_at(step_residual("real", "R"), N=n, omega=w) - reference) < mpmath.mpf(10) ** -30
    assert abs(_at(EQ6_RESIDUAL, N=n, omega=w) - reference) < mpmath.mpf(10) ** -30


@pytest.mark.parametrize("claim_id", ["eq16", "abstract_same_mean"])
def test_quarter_integers_are_in_the_computed_set(claim_id):
    found = check(CLAIMS[claim_id]).holds_exactly_on
    every_N = [a.elements for a in found if a.complete]
    assert every_N == [(Classes(4, (0, 1, 3)),)]
    for w in QUARTERS + [Fraction(5), Fraction(-2)]:
        assert sets.member(found, (w,)), w
    for w in (Fraction(1, 2), Fraction(3, 10), Fraction(1, 3), Fraction(0), 0.37):
        assert not sets.member(found, (w,)), w


@pytest.mark.parametrize("w", [Fraction(1, 4) + Fraction(1, 1000), Fraction(3, 4) - Fraction(1, 10**6), Fraction(1, 2)])
def test_just_outside_the_quarter_classes_the_residuals_differ(w):
    # Next to 1/4 and 3/4, and at 1/2 (in 1/4 Z but not in the set), Eq. 6 is not the real residual.
    real, printed = _at(step_residual("real", "R"), N=3, omega=w), _at(EQ6_RESIDUAL, N=3, omega=w)
    assert abs(real - printed) > mpmath.mpf(10) ** -20


TORUS_ONE_INTEGER = [(Fraction(1), Fraction(37, 100)), (Fraction(1, 3), Fraction(5)), (Fraction(-2), 0.8660254)]


@pytest.mark.parametrize("w1,w2", TORUS_ONE_INTEGER)
@pytest.mark.parametrize("n", [2, 17, 1000])
def test_torus_complex_with_one_integer_component(w1, w2, n):
    assert abs(_at(torus_mean_power("complex"), N=n, omega_1=w1, omega_2=w2) - 1) < mpmath.mpf(10) ** -30
    variance = _at(torus_variance("complex"), N=n, omega_1=w1, omega_2=w2)
    assert abs(variance - (1 - mpmath.mpf(1) / n)) < mpmath.mpf(10) ** -30
    assert sets.member(check(CLAIMS["torus_mean"]).holds_exactly_on, (w1, w2))


COS_COS_POINTS = [(Fraction(1, 2), Fraction(1, 2)), (Fraction(1), Fraction(1, 4)), (Fraction(3, 2), Fraction(7, 4)),
                  (Fraction(1, 4), Fraction(3, 2))]


@pytest.mark.parametrize("w1,w2", COS_COS_POINTS)
@pytest.mark.parametrize("n", [2, 17, 1000])
def test_torus_cos_cos_is_the_theorem_with_kappa_9_4_there(w1, w2, n):
    # E f = 0, E f^2 = 1 and E f^4 = 16 (3/8)^2 = 9/4 there, so Var P = 2 - (3 - 9/4)/N.
    assert abs(_at(torus_mean_power("cos-cos"), N=n, omega_1=w1, omega_2=w2) - 1) < mpmath.mpf(10) ** -30
    variance = _at(torus_variance("cos-cos"), N=n, omega_1=w1, omega_2=w2)
    assert abs(variance - (2 - mpmath.mpf(3) / (4 * n))) < mpmath.mpf(10) ** -30
    assert sets.member(check(CLAIMS["torus_cos_cos_is_the_theorem"]).holds_exactly_on, (w1, w2))


def test_torus_cos_cos_set_excludes_points_where_the_theorem_fails():
    found = check(CLAIMS["torus_cos_cos_is_the_theorem"]).holds_exactly_on
    for point in [(Fraction(1, 4), Fraction(1, 4)), (Fraction(1, 3), Fraction(1)), (Fraction(3, 10), Fraction(1, 2)),
                  (Fraction(0), Fraction(1))]:
        assert not sets.member(found, point), point


def test_eq13_is_false_as_written_and_holds_off_the_zero_pair():
    verdict = check(CLAIMS["eq13"])
    assert verdict.verdict == "false as written"
    assert "m = 0, n = 0: left side 2" in verdict.reason
    for m, n in [(1, 1), (0, 3), (4, 0), (2, 5), (7, 7)]:
        assert sets.member(verdict.holds_exactly_on, (Fraction(m), Fraction(n))), (m, n)
    assert not sets.member(verdict.holds_exactly_on, (Fraction(0), Fraction(0)))


def test_eq4_is_exact_and_says_how_it_was_checked():
    verdict = check(CLAIMS["eq4"])
    assert verdict.verdict == "exact" and verdict.holds_exactly_on == (sets.Alternative((ANY,)),)
    assert "N = 1, 2" in verdict.reason


def test_no_reason_says_only_about_an_exact_set():
    for claim in claims():
        reason = check(claim).reason
        assert "holds exactly only" not in reason and "otherwise only" not in reason, claim.id


def test_a_statement_holding_only_on_a_relation_is_never_said_to_hold_nowhere():
    # E[P] = 3/2 is (N - 1) sinc^2(pi omega) = 1/2: no condition, but at N = 2 it holds at the
    # root of sinc^2(pi omega) = 1/2 (found here by mpmath, independently), so "nowhere" would be false.
    root = mpmath.findroot(lambda w: mpmath.sinc(mpmath.pi * w) ** 2 - mpmath.mpf(1) / 2, 0.44)
    assert abs(1 + (2 - 1) * mpmath.sinc(mpmath.pi * root) ** 2 - 1.5) < 1e-20 and 0.44 < root < 0.45
    from whitenoise_verify.derivations.statements import user_claim

    verdict = check(user_claim("E[P] = 3/2"))
    assert verdict.verdict == "false as written" and "nowhere" not in verdict.reason
    assert "exactly: at each N possibly isolated omega where a relation between omega and N holds" in verdict.reason
    assert "holds nowhere" in check(user_claim("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + 1")).reason  # d = 1


def test_omega_zero_is_its_own_seam():
    # Eq. 6 is 0/0 at omega = 0 as printed: the set is "omega != 0", not "every omega".
    assert check(CLAIMS["eq6"]).holds_exactly_on == (sets.Alternative((NONZERO,)),)
    assert check(CLAIMS["eq1"]).holds_exactly_on == (sets.Alternative((Classes(1, (), True),)),)


# --- the representation ----------------------------------------------------------


@pytest.mark.parametrize("element,words", [
    (Classes(4, (0, 1, 3)), "omega a nonzero integer or 4 omega an odd integer"),
    (Classes(4, (0, 1, 2, 3)), "4 omega a nonzero integer"),
    (Classes(2, (1,)), "2 omega an odd integer"),
    (Classes(1, (0,), True), "omega an integer"),
    (Classes(1, (), True), "omega = 0"),
    (Classes(3, (1, 2)), "3 omega an integer prime to 3"),
    (Classes(3, (1,)), "omega in 1/3 + Z"),
    (ANY, "omega any real"),
    (NONZERO, "omega != 0"),
])
def test_words(element, words):
    assert sets.words(((element,),), ("omega",)) == words


def test_classes_are_kept_in_lowest_terms():
    assert sets.classes(8, (0, 4)) == Classes(2, (0, 1))
    assert sets.classes(4, (2,)) == Classes(2, (1,))


def test_simplify_merges_and_drops_subsumed_alternatives():
    half, integer = Classes(2, (1,)), Classes(1, (0,))
    merged = sets.simplify([(integer, ANY), (half, ANY), (integer, integer)])
    assert merged == (sets.Alternative((Classes(2, (0, 1)), ANY)),)


def test_json_round_trip_and_format():
    alternatives = ((Classes(4, (0, 1, 3)), ANY), (NONZERO, Classes(1, (), True)))
    data = sets.as_json(alternatives)
    assert data == [[{"q": 4, "r": [0, 1, 3], "zero": False}, "any"], ["nonzero", {"q": 1, "r": [], "zero": True}]]
    assert sets.from_json(data) == sets.simplify(alternatives)


def test_membership_of_irrationals_and_zero():
    assert sets.member(((NONZERO,),), (0.37,)) and not sets.member(((NONZERO,),), (0,))
    assert not sets.member(((Classes(1, (0,)),),), (0.37,))


def test_a_half_rate_identity_is_proved_not_left_unproved():
    # sin^2(pi omega / 2) = (1 - cos(pi omega)) / 2 for every omega: the phase of the half rate
    # needs z = exp(i pi omega / 2), so the period must come from sin and cos too, not only exp.
    from whitenoise_verify.derivations import zeros

    d = sp.sin(sp.pi * omega / 2) ** 2 - (1 - sp.cos(sp.pi * omega)) / 2
    found = zeros.zero_set(d, (omega,), N)
    assert found.alternatives == (sets.Alternative((ANY,)),) and found.unproved == ()
    wrong = sp.sin(sp.pi * omega / 2) ** 2 - (1 + sp.cos(sp.pi * omega)) / 2
    assert zeros.zero_set(wrong, (omega,), N).alternatives != ((ANY,),)
