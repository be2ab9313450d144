"""The complete set procedure (issue 17): the issue's six statements, planted zero sets, the set object.

Every reference is typed in here and computed independently of the procedure: the
statements' differences as closed forms a reader can check by hand, evaluated with
mpmath at 40 digits on every class r/q with q <= 60 (zero when below 1e-30, far below
the ~1e-2 size of the smallest nonzero value met), and roots found by mpmath's
``findroot`` at 40 digits.
"""

from fractions import Fraction
from math import gcd

import mpmath
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from whitenoise_verify.derivations import N, check, claims, omega, sets
from whitenoise_verify.derivations.sets import procedure
from whitenoise_verify.derivations.sets.exact_set import ExactSet, same_set
from whitenoise_verify.derivations.statements import user_claim

mp = mpmath.mp
CLAIMS = {c.id: c for c in claims()}


@pytest.fixture(autouse=True)
def forty_digits():
    with mpmath.workdps(40):
        yield


def _sinc(x):
    return mpmath.mpf(1) if x == 0 else mpmath.sin(x) / x


def _mean(w, n):  # E[P] of the complex basis, typed in: 1 + (N - 1) sinc^2(pi omega)
    return 1 + (n - 1) * _sinc(mpmath.pi * w) ** 2


def _rationals(limit=60):
    for q in range(1, limit + 1):
        for r in range(0, 2 * q):
            if gcd(r, q) == 1 or (r == 0 and q == 1):
                yield Fraction(r, q)


def _agrees(found: ExactSet, reference, shifts=(0, 1, -3), sizes=(1, 2, 5)):
    """At every class r/q, q <= 60 (shifted), and N: the set holds the point exactly where the reference is 0."""
    for w in _rationals():
        for k in shifts:
            point = w + k
            for n in sizes:
                value = reference(mpmath.mpf(point.numerator) / point.denominator, n)
                zero = abs(value) < mpmath.mpf(10) ** -30
                assert found.contains(point, n) is zero, (point, n, value)


def _set_of(text, basis="complex"):
    verdict = check(user_claim(text, basis=basis))
    return verdict, verdict.set


# --- the six statements -----------------------------------------------------


def test_cos_squared_three_quarters_holds_on_the_twelfths():
    verdict, found = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*omega)^2 - 3/4")
    assert found.json == [[{"q": 12, "r": [1, 5, 7, 11], "zero": False}]]
    assert found.words == "12 omega an integer prime to 12" and found.complete
    assert found.latex.startswith(r"\omega \in \left(\tfrac{1}{12} + \mathbb{Z}\right)")
    assert verdict.verdict == "exact under condition"
    _agrees(found, lambda w, n: _mean(w, n) - (1 + (n - 1) * _sinc(mpmath.pi * w) ** 2
                                               + mpmath.cos(2 * mpmath.pi * w) ** 2 - mpmath.mpf(3) / 4))


def test_a_period_two_class_says_2Z():
    verdict, found = _set_of("E[P] = 2 + (N-1)*sinc(pi*omega)^2 - cos(pi*omega)")
    assert found.json == [[{"q": 1, "r": [0], "zero": True, "period": 2}]]
    assert found.words == "omega an even integer" and found.latex == r"\omega \in 2\mathbb{Z}"
    assert found.contains(-4) and found.contains(0) and not found.contains(3) and not found.contains(1)
    _agrees(found, lambda w, n: mpmath.cos(mpmath.pi * w) - 1)


def _half_root():
    return mpmath.findroot(lambda w: _sinc(mpmath.pi * w) ** 2 - mpmath.mpf(1) / 2, 0.44)


def test_isolated_roots_of_sinc_squared_one_half_are_certified_and_complete():
    verdict, found = _set_of("E[P] = 1 + (N-1)/2")
    w0 = _half_root()
    assert abs(w0 - mpmath.mpf("0.4429464706894524")) < 1e-15
    (at_one, roots) = found.alternatives
    assert at_one.n == sets.only(1) and at_one.elements == (sets.ANY,)
    (element,) = roots.elements
    assert element.complete and element.period is None and len(element.roots) == 2
    for (lo, hi), root in zip(element.roots, (-w0, w0)):
        assert mpmath.mpf(lo.numerator) / lo.denominator <= root <= mpmath.mpf(hi.numerator) / hi.denominator
        assert hi - lo < Fraction(1, 10**12)
    # No other root: a scan of the typed-in reference over [-40, 40] finds only these two sign changes.
    grid = [mpmath.mpf(k) / 64 for k in range(-40 * 64, 40 * 64 + 1)]
    changes = [(a, b) for a, b in zip(grid, grid[1:])
               if (_sinc(mpmath.pi * a) ** 2 - 0.5) * (_sinc(mpmath.pi * b) ** 2 - 0.5) < 0]
    assert len(changes) == 2
    assert found.contains(float(w0), 7) and found.contains(float(-w0), 2) and found.contains(0.3, 1)
    assert found.contains(0.3, 5) is False and found.contains(Fraction(1, 2), 3) is False
    assert "0.442946" in found.words and "N = 1" in found.words
    assert found.json[1][0]["complete"] is True and found.json[1][0]["period"] is None


def test_an_algebraic_constant_is_read_exactly():
    verdict, found = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + 2*cos(2*pi*omega) - sqrt(2)")
    assert found.json == [[{"q": 8, "r": [1, 7], "zero": False}]] and found.complete
    assert found.words == "omega in 1/8, 7/8 + Z"
    _agrees(found, lambda w, n: 2 * mpmath.cos(2 * mpmath.pi * w) - mpmath.sqrt(2))


def _phi(t):  # E exp(-i t x), x ~ U[0, 1]
    return mpmath.mpf(1) if t == 0 else (1 - mpmath.exp(-1j * t)) / (1j * t)


def _moment(w, n, signs):
    """E of prod_s a_{i_s}^(+-1), a_j = exp(-2 pi i w x_j), summed over every index tuple (brute force)."""
    from itertools import product

    total = mpmath.mpc(0)
    for indices in product(range(n), repeat=len(signs)):
        net: dict = {}
        for i, s in zip(indices, signs):
            net[i] = net.get(i, 0) + s
        term = mpmath.mpc(1)
        for count in net.values():
            term *= _phi(2 * mpmath.pi * w * count)
        total += term
    return total


def _variance(w, n):
    """Var P = (E|F|^4 - (E|F|^2)^2) / N^2 for the complex basis, by brute force over the index tuples."""
    e2, e4 = _moment(w, n, (1, -1)), _moment(w, n, (1, -1, 1, -1))
    return mpmath.re(e4 - e2**2) / n**2


def test_variance_zero_holds_at_omega_zero_and_at_N_one_and_says_what_it_leaves_out():
    verdict, found = _set_of("Var[P] = 0")
    for n in range(1, 6):
        assert found.contains(0, n) and abs(_variance(mpmath.mpf(0), n)) < 1e-30
    for w in (0.3, Fraction(1, 3), 2):
        assert found.contains(w, 1) and abs(_variance(mpmath.mpf(float(w)), 1)) < 1e-30
    # Elsewhere the typed-in variance is positive, and the set never claims more than it proved:
    for w, n in ((Fraction(3, 10), 4), (Fraction(1, 2), 2), (Fraction(5, 7), 9)):
        assert _variance(mpmath.mpf(w.numerator) / w.denominator, n) > 1e-3
        assert found.contains(w, n) is not True
    assert not found.complete and any(isinstance(a.elements[0], sets.Relation) for a in found.alternatives)
    assert "not solved" in found.words


def test_eq13_is_about_nonnegative_indices():
    found = check(CLAIMS["eq13"]).set
    assert found.words == "m a positive integer, n = 0; or m = 0, 1, 2, ..., n a positive integer"
    assert found.contains((1, -1)) is False and found.contains((-2, 3)) is False and found.contains((0, 0)) is False
    for point in [(1, 1), (0, 3), (4, 0), (2, 5), (7, 7)]:
        assert found.contains(point)
    assert found.json[0][0] == {"q": 1, "r": [0], "zero": False, "sign": "nonnegative"}


def test_the_minus_7_dB_rounding_holds_exactly_for_N_at_least_7_at_half_integers():
    verdict = check(CLAIMS["runs_K10_real_dB"])
    within = verdict.within_precision
    assert within.json == [{"omega": [{"q": 2, "r": [0, 1], "zero": False}], "N": {"min": 7}}]
    # The reference: at 2 omega a nonzero integer, A = (2 - 3/(2N)) / 10 (Eq. 19 there, E[P] = 1).
    holds = [n for n in range(1, 200) if abs(10 * mpmath.log10((2 - mpmath.mpf(3) / (2 * n)) / 10) + 7) <= 0.5]
    assert holds == list(range(7, 200))
    assert within.contains(Fraction(3, 2), 7) and not within.contains(Fraction(3, 2), 6)
    assert "N >= 7" in verdict.reason
    complex_dB = check(CLAIMS["runs_K10_complex_dB"]).within_precision
    assert complex_dB.json == [{"omega": [{"q": 1, "r": [0], "zero": False}], "N": {"min": 10}}]
    holds = [n for n in range(2, 200) if abs(10 * mpmath.log10((1 - mpmath.mpf(1) / n) / 10) + 10) <= 0.5]
    assert holds == list(range(10, 200))


def test_an_irrational_class_is_reported_with_its_equation_and_certified_representatives():
    _, found = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*omega) - 1/3")
    (alternative,) = found.alternatives
    (element,) = alternative.elements
    assert element.equation == "cos(2*pi*omega) = 1/3" and element.period == 1 and element.complete
    theta = mpmath.acos(mpmath.mpf(1) / 3) / (2 * mpmath.pi)
    for (lo, hi), root in zip(element.roots, (theta, 1 - theta)):
        assert mpmath.mpf(lo.numerator) / lo.denominator <= root <= mpmath.mpf(hi.numerator) / hi.denominator
    assert found.contains(float(theta) + 3) and found.contains(float(-theta)) and not found.contains(Fraction(1, 5))


# --- planted zero sets ----------------------------------------------------------------


def _cyclotomic_factor(M: int, p: int):
    """A real trig polynomial vanishing exactly on omega in p k / M + p Z, gcd(k, M) = 1."""
    z = sp.Symbol("z")
    phi = sp.cyclotomic_poly(M, z)
    n = sp.degree(phi, z)
    expr = sp.expand(phi.subs(z, sp.exp(2 * sp.pi * sp.I * omega / p)) * sp.exp(-sp.pi * sp.I * omega * n / p))
    expr = sp.expand(sp.expand_complex(expr.rewrite(sp.cos)))
    real, imag = sp.expand(sp.re(expr)), sp.expand(sp.im(expr))
    return real if real != 0 else imag  # z^(-n/2) Phi_M(z) is real, or i times real (M = 1, 2)


@settings(max_examples=12, deadline=None)
@given(M=st.integers(1, 30), p=st.integers(1, 4), c=st.fractions(Fraction(-9, 10), Fraction(9, 10)),
       h=st.fractions(Fraction(1, 10), Fraction(9, 10)), n0=st.integers(1, 6), seed=st.integers(0, 10**6))
def test_planted_zero_sets_are_found_whole_and_nothing_else(M, p, c, h, n0, seed):
    if c in (0, Fraction(1, 2), Fraction(-1, 2)):
        c = Fraction(1, 3)  # cos(2 pi omega) = c is a root of unity exactly at these (Niven)
    irrational = sp.cos(2 * sp.pi * omega) - sp.Rational(c.numerator, c.denominator)
    isolated = sp.sinc(sp.pi * omega) ** 2 - sp.Rational(h.numerator, h.denominator)
    d = sp.expand(_cyclotomic_factor(M, p) * irrational * isolated * (N - n0))
    found = procedure.exact_set(d, omega, N)
    assert found.complete, found.leaves_out
    rng = __import__("random").Random(seed)
    for k in (k for k in range(M) if gcd(k, M) == 1):
        for j in (0, 1, -2):
            point = Fraction(p * k, M) + p * j
            assert found.contains(point, rng.randint(1, 9)), point
    theta = mpmath.acos(mpmath.mpf(c.numerator) / c.denominator) / (2 * mpmath.pi)
    for point in (theta, -theta + 2, theta - 5):
        assert found.contains(float(point), rng.randint(1, 9)), float(point)
    root = mpmath.findroot(lambda w: _sinc(mpmath.pi * w) ** 2 - mpmath.mpf(h.numerator) / h.denominator, 0.5)
    assert 0 < root < 1
    assert found.contains(float(root), 3) and found.contains(float(-root), 8)
    assert found.contains(rng.random() * 50, n0)  # N = n0: every omega
    planted = {Fraction(p * k, M) % p for k in range(M) if gcd(k, M) == 1}
    for _ in range(40):
        w = Fraction(rng.randint(-300, 300), rng.randint(1, 60))
        n = rng.choice([m for m in range(1, 10) if m != n0])
        assert found.contains(w, n) is (w % p in planted), (w, n)
    far = [x for x in (rng.uniform(-9, 9) for _ in range(20))
           if min(abs(x - float(r)) for r in (root, -root, theta, -theta)) > 1e-3
           and min(abs((x - float(theta)) % 1 - s) for s in (0, 1)) > 1e-3
           and min(abs((x + float(theta)) % 1 - s) for s in (0, 1)) > 1e-3]
    for x in far:
        assert found.contains(x, 2) is False, x


# --- seams ------------------------------------------------------------------------------


@pytest.mark.parametrize("text,at_zero", [("Delta_R = 2*(N-1)*sin(pi*omega)^2/(N*pi^2*omega^2)", False),
                                          ("E[P] = 1 + (N-1)*sinc(pi*omega)^2", True)])
def test_omega_zero_is_decided_as_printed(text, at_zero):
    _, found = _set_of(text)
    assert found.contains(0, 3) is at_zero and found.contains(0.37, 3)


def test_integer_half_integer_and_N_one_seams():
    _, mean_real = _set_of("E[P] = 1", basis="real")
    assert mean_real.contains(Fraction(1, 2), 4) and mean_real.contains(3, 4) and mean_real.contains(-5, 1)
    assert mean_real.contains(Fraction(1, 4), 4) is False and mean_real.contains(0, 4) is False
    _, mean_complex = _set_of("E[P] = 1")
    assert mean_complex.contains(Fraction(1, 2), 1) and mean_complex.contains(Fraction(1, 2), 2) is False
    assert mean_complex.contains(2, 9) and mean_complex.complete


# --- the set object: JSON, canonical form, equality by meaning ------------------------------


def test_two_spellings_of_one_set_are_the_same_set():
    one = ExactSet.from_json([[{"q": 4, "r": [0, 1, 2, 3], "zero": False}]])
    other = ExactSet.from_json([[{"q": 2, "r": [1], "zero": False}], [{"q": 4, "r": [3, 1], "zero": False}],
                                [{"q": 1, "r": [0], "zero": False}]])
    assert one == other and same_set(one, other) and one.json == other.json
    assert ExactSet.from_json([[{"q": 1, "r": [0, 2], "zero": True, "period": 4}]]) == \
        ExactSet.from_json([[{"q": 1, "r": [0], "zero": True, "period": 2}]])
    n_sets = ExactSet.from_json([{"omega": ["any"], "N": {"only": [2]}}, {"omega": ["any"], "N": {"only": [1]}}])
    assert n_sets == ExactSet.from_json([{"omega": ["any"], "N": {"only": [1, 2]}}])
    assert one != ExactSet.from_json([[{"q": 4, "r": [0, 1, 3], "zero": False}]])


def test_root_intervals_compare_by_overlap():
    def roots(lo, hi):
        return ExactSet.from_json([[{"equation": "sinc(pi*omega)**2 - 1/2 = 0", "roots": [[lo, hi]],
                                     "period": None, "complete": True}]])

    assert roots(0.44294, 0.44295) == roots(0.4429464706, 0.4429464707)
    assert roots(0.44294, 0.44295) != roots(0.45, 0.46)


def test_a_set_reads_back_from_its_own_json():
    for text in ("E[P] = 1 + (N-1)/2", "E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*omega) - 1/3", "E[P] = 1"):
        _, found = _set_of(text)
        again = ExactSet.from_json(found.json)
        assert again == found and again.json == found.json and again.words == found.words


def test_a_rational_isolated_root_is_exact_and_endless_roots_say_so():
    _, line = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + omega - 1/2")
    assert line.json == [[{"equation": "1/2 - omega = 0", "roots": [[0.5, 0.5]], "period": None, "complete": True}]]
    assert line.contains(Fraction(1, 2), 4) and line.contains(Fraction(1, 3), 4) is False
    # omega cos(pi omega) = 1: the top coefficient cos(pi omega) vanishes on the circle, so roots go on
    # forever; those in |omega| <= 10 are listed (omega = -1 exactly), and the set says it is not complete.
    _, endless = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(pi*omega)*omega - 1")
    (element,) = endless.alternatives[0].elements
    assert not element.complete and "more may lie beyond" in element.pattern
    assert endless.contains(-1, 3) and endless.contains(Fraction(1, 3), 3) is False
    assert endless.contains(Fraction(41, 2), 3) is None  # beyond the window: not decided
    for lo, hi in element.roots:
        mid = (lo + hi) / 2
        value = mpmath.mpf(mid.numerator) / mid.denominator
        assert abs(value * mpmath.cos(mpmath.pi * value) - 1) < 1e-10
    grid = [mpmath.mpf(k) / 256 for k in range(-10 * 256, 10 * 256 + 1)]
    values = [w * mpmath.cos(mpmath.pi * w) - 1 for w in grid]
    changes = sum(1 for u, v in zip(values, values[1:]) if u * v < 0) + sum(1 for v in values if v == 0)
    assert changes == len(element.roots)  # the exact root -1 is a grid point: counted once


def test_e_is_kept_apart_from_pi_and_the_set_says_on_what_assumption():
    verdict, found = _set_of("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + e*cos(pi*omega) - e")
    assert found.words == "omega an even integer" and not found.complete
    assert "Schanuel" in verdict.reason


def test_the_set_object_validates_its_arguments_and_reads_floats_exactly():
    from whitenoise_verify.derivations.errors import InvalidArgument

    quarters = sets.FrequencySet(((sets.classes(4, (0, 1, 3)),),))
    assert quarters.contains(0.25) and quarters.contains(sp.Rational(5, 4)) and not quarters.contains(0.3)
    assert not quarters.contains(sp.sqrt(2) / 4) and not quarters.contains(0)
    assert sets.FrequencySet(((sets.ANY,),)).contains(sp.pi) and sets.FrequencySet(()).nowhere
    assert str(quarters) == quarters.words and not quarters.everywhere
    with pytest.raises(InvalidArgument, match="N=0 must be an integer >= 1"):
        quarters.contains(1, 0)
    with pytest.raises(InvalidArgument, match="has 2 components"):
        quarters.contains((1, 2))
    with pytest.raises(InvalidArgument, match="finite real"):
        quarters.contains(float("nan"))


def test_nowhere_is_printed_only_where_the_procedure_proved_it():
    from whitenoise_verify.derivations.claims import claims
    from whitenoise_verify.derivations.verdicts import check

    by_id = {c.id: c for c in claims()}
    proved = check(by_id["general_real_K10"])  # 1D: every class and every N decided
    assert not proved.holds_exactly_on and "exactly nowhere" in proved.reason
    searched = check(by_id["torus_variance_complex"])  # the torus: points where both are special searched, bounded
    assert not searched.holds_exactly_on and "not decided" in searched.reason
    assert "nowhere" not in searched.reason and "exactly at no point found" in searched.reason


def test_a_set_that_leaves_points_undecided_says_so_and_never_answers_false_outside():
    from whitenoise_verify import check
    from whitenoise_verify.derivations.claims import claims
    from whitenoise_verify.derivations.verdicts import check as check_claim

    # outside the complete procedure: N^N holds at N = 1 for every omega, omega^omega at omega = 1
    for statement, point, n_samples in (("E[P] = N^N", "3/10", 1), ("E[P] = omega^omega", 1, 4),
                                        ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*N*omega) - 1", 1, 4)):
        result = check(statement)
        assert result.set.leaves_out and result.contains(point, N=n_samples) is None, statement
    assert check("E[P] = N^N").set.words == "no point found"
    # the torus: Var P = 2 (cos-cos) holds at (1/2, 0.23584290696...) for N = 4, on a curve not solved
    cos_cos = check_claim({c.id: c for c in claims()}["torus_variance_cos_cos"]).set
    assert cos_cos.words == "no point found" and cos_cos.contains((Fraction(1, 2), 0.2358429069633825), 4) is None
    # a complete set still answers False outside, and "nowhere" only when proved
    complete = check("Var[P] = 1 - 1/N")
    assert not complete.set.leaves_out and complete.contains("3/10", N=4) is False
    assert check("E[P] = 2 + (N-1)*sinc(pi*omega)^2").set.words == "nowhere"


def test_no_point_found_reads_back_as_the_empty_set():
    from whitenoise_verify.derivations.sets import read_condition

    assert read_condition("no point found").json == [] == read_condition("nowhere").json


def test_a_statement_in_the_sample_count_n_leaves_the_small_N_undecided():
    from whitenoise_verify import check

    # R(n) = R(n-1) + 1/N: at N = 1 the only n is 1, where it holds for every omega (R(1) = 1/N)
    step = check("R(n) = R(n-1) + 1/N")
    assert any("n <= N" in note for note in step.set.leaves_out)
    assert step.contains("3/10", N=1) is None and step.contains(1, N=4) is True
    assert "every other omega and N proved to fail" not in step.reason and "not decided: N where" in step.reason
    assert check("R(1) = R(0) + 1/N").verdict == "exact"
