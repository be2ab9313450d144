"""Expectations by meaning (issue 24, item 2): a condition in words is read into a set (``sets.reader``).

The references are typed in: the JSON of each spelling's set is written by hand from
``docs/sets.md`` (q, r, zero, period, sign), and the statement used for the claims files,
E[P] = 1 + (N-1) sinc^2(pi omega) + sinc(pi omega), differs from E[P] by sinc(pi omega),
which vanishes exactly at the nonzero integers.
"""

import doctest
import json
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings, strategies as st

from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations import claims, expectations, report
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.expectations import compare
from whitenoise_verify.derivations.sets import (ANY, NONNEGATIVE, NONZERO, ZERO, Alternative, ExactSet, NSet,
    Relation, Roots, classes, reader, same_set)
from whitenoise_verify.derivations.sets.exact_set import EVERY_N, _alternative_words
from whitenoise_verify.derivations.sets.reader import condition_names, read_condition

pytest_plugins = ["pytester"]

ZEROS_OF_SINC = "E[P] = 1 + (N-1)*sinc(pi*omega)^2 + sinc(pi*omega)"
Z_STAR = {"q": 1, "r": [0], "zero": False}
HALVES = {"q": 2, "r": [0, 1], "zero": False}
EVEN = {"q": 1, "r": [0], "zero": True, "period": 2}
ROOTS = {"equation": "sinc(pi*omega)**2 = 1/2", "roots": [[-0.4429464706894525, -0.4429464706894522],
         [0.4429464706894522, 0.4429464706894525]], "period": None, "complete": True}  # docs/sets.md's output
RELATION = {"equation": "N*sinc(pi*omega)**2 - sinc(pi*omega)**2 - 1 = 0", "roots": [], "period": None,
            "complete": False, "pattern": "a relation between omega and N: for each N its own omega, not solved"}
WORDS_OF_RELATION = "at each N possibly isolated omega where a relation between omega and N holds (not solved)"


def _same(text: str, json_set) -> bool:
    return same_set(read_condition(text), ExactSet.from_json(json_set))


# --- what a person types reads to the set it means ------------------------------------------------

SPELLINGS = [
    (["omega is a nonzero integer", "omega a nonzero integer", "omega an integer other than 0",
      "an integer other than 0", "omega is an integer except 0", "omega in Z \\ {0}", "ω ∈ ℤ ∖ {0}",
      "omega in Z, omega != 0", "omega != 0 and omega an integer", "Omega is a non-zero integer."], [[Z_STAR]]),
    (["omega any real", "any real", "every real omega", "omega is any real number", "everywhere", "omega in R"],
     [["any"]]),
    (["omega != 0", "omega ≠ 0", "omega is nonzero", "omega is not 0", "omega in R \\ {0}"], [["nonzero"]]),
    (["2 omega a nonzero integer", "2*omega a nonzero integer", "2omega is a nonzero integer",
      "omega in 0, 1/2 + Z, omega != 0", "omega a nonzero integer or 2 omega an odd integer",
      "omega in 1/2 + Z or omega in Z \\ {0}"], [[HALVES]]),
    (["4 omega an odd integer", "4*omega an odd integer", "omega in 1/4, 3/4 + Z", "omega in {1/4, 3/4} + Z",
      "omega in Z + 1/4 or omega in Z + 3/4"], [[{"q": 4, "r": [1, 3], "zero": False}]]),
    (["omega an even integer", "omega in 2Z", "omega a multiple of 2", "omega = ..., -2, 0, 2, ..."], [[EVEN]]),
    (["12 omega an integer prime to 12", "omega in 1/12, 5/12, 7/12, 11/12 + Z"],
     [[{"q": 12, "r": [1, 5, 7, 11], "zero": False}]]),
    (["omega in 1/3, 5/3 + 2Z", "3 omega an odd integer, omega in 1/3 + Z or omega in 2/3 + Z"],
     [[{"q": 3, "r": [1, 5], "zero": False, "period": 2}]]),
    (["omega = 1, 2, 3, ...", "omega a positive integer", "omega = 1, 2, ...", "omega an integer, omega > 0"],
     [[dict(Z_STAR, sign="nonnegative")]]),
    (["omega = 0, 1, 2, ...", "omega a nonnegative integer", "omega an integer, omega >= 0"],
     [[{"q": 1, "r": [0], "zero": True, "sign": "nonnegative"}]]),
    (["omega = 0", "omega is 0", "omega = 0, 0"], [[{"q": 1, "r": [], "zero": True}]]),
    (["N = 1 (omega any real); or omega a nonzero integer", "N = 1 or omega is a nonzero integer",
      "omega a nonzero integer; or N is 1"], [{"omega": ["any"], "N": {"only": [1]}}, [Z_STAR]]),
    (["N >= 7 (omega any real)", "N > 6", "every real omega, N >= 7", "N >= 7, N >= 3"],
     [{"omega": ["any"], "N": {"min": 7}}]),
    (["2 omega a nonzero integer, N >= 7", "N >= 7 and 2*omega a nonzero integer"],
     [{"omega": [HALVES], "N": {"min": 7}}]),
    (["N in {1, 2} (omega any real)", "N = 1, 2", "N = 1 or N = 2", "N <= 2", "N < 3"],
     [{"omega": ["any"], "N": {"only": [1, 2]}}]),
    (["N != 3", "N != 3 (omega any real)"], [{"omega": ["any"], "N": {"except": [3]}}]),
    (["N not in {3, 5}", "N != 3, N != 5", "N ∉ {3, 5}"], [{"omega": ["any"], "N": {"except": [3, 5]}}]),
    (["omega_1 any real, omega_2 a nonzero integer; or omega_1 a nonzero integer, omega_2 any real",
      "omega_2 is a nonzero integer or omega_1 is a nonzero integer", "w1 a nonzero integer or w2 a nonzero integer"],
     [["any", Z_STAR], [Z_STAR, "any"]]),
    (["every real omega_1, omega_2, N = 1", "N = 1 (every real omega_1, omega_2)"],
     [{"omega": ["any", "any"], "N": {"only": [1]}}]),
    (["omega = -0.442946, 0.442946 (every real root of sinc(pi*omega)**2 = 1/2)",
      "omega = 0.4429464706894524, -0.4429464706894524 (every real root of sinc(pi*omega)**2 - 1/2 = 0)"], [[ROOTS]]),
    (["omega = 0, N = 2; or " + WORDS_OF_RELATION, "omega = 0 and N = 2; or " + WORDS_OF_RELATION],
     [{"omega": [{"q": 1, "r": [], "zero": True}], "N": {"only": [2]}}, [RELATION]]),
    (["nowhere"], []),
]


@pytest.mark.parametrize("text,json_set", [(t, j) for texts, j in SPELLINGS for t in texts])
def test_each_spelling_reads_to_the_set_it_means(text, json_set):
    assert _same(text, json_set), (text, read_condition(text).json)


NOT_THE_SAME = [
    ("omega an integer", [[Z_STAR]]),  # 0 is in it
    ("omega a nonzero integer", [[EVEN]]),
    ("2 omega an odd integer", [[HALVES]]),  # the integers are missing
    ("omega = 1, 2, 3, ...", [[Z_STAR]]),  # the negative integers are missing
    ("omega = 0, 1, 2, ...", [[{"q": 1, "r": [0], "zero": True}]]),
    ("omega in 1/3, 2/3 + 2Z", [[{"q": 3, "r": [1, 2], "zero": False}]]),
    ("N >= 8 (omega any real)", [{"omega": ["any"], "N": {"min": 7}}]),
    ("N = 1 (omega any real)", [{"omega": ["any"], "N": {"only": [1]}}, [Z_STAR]]),
    ("omega_1 a nonzero integer, omega_2 any real", [["any", Z_STAR]]),  # the components swapped
    ("omega = -0.442946, 0.442948 (every real root of sinc(pi*omega)**2 = 1/2)", [[ROOTS]]),  # one root elsewhere
    ("omega = 0.442946 (every real root of sinc(pi*omega)**2 = 1/2)", [[ROOTS]]),  # one root missing
    ("omega = -0.442946, 0.442946 (roots of sinc(pi*omega)**2 = 1/2; undecided intervals)", [[ROOTS]]),
    ("omega a nonzero integer or " + WORDS_OF_RELATION, [[Z_STAR]]),  # says it leaves something out
    ("nowhere", [["any"]]),
    # "or" binds tighter than ",": N = 2 restricts the relation too
    ("N = 2, omega = 0 or " + WORDS_OF_RELATION, [{"omega": [{"q": 1, "r": [], "zero": True}], "N": {"only": [2]}},
                                                 [RELATION]]),
]


@pytest.mark.parametrize("text,json_set", NOT_THE_SAME)
def test_a_different_set_is_not_the_same(text, json_set):
    assert not _same(text, json_set), text


# --- the suite's own words read back to the set they were printed from -----------------------------


def test_every_recorded_condition_and_set_of_the_document_reads_back():
    names = {c.id: c.names for c in claims()}
    for claim_id, record in report.expected_verdicts().items():
        recorded = ExactSet.from_json(record["holds_exactly_on"], names[claim_id])
        assert same_set(read_condition(record["condition"]), recorded), claim_id
        assert same_set(read_condition(recorded.words), recorded), claim_id
        if "within_precision" in record:
            within = ExactSet.from_json(record["within_precision"], names[claim_id])
            assert same_set(read_condition(within.words), within) and within.alternatives, claim_id


@pytest.mark.parametrize("statement,options", [
    ("E[P] = 2 + (N-1)*sinc(pi*omega)^2 - cos(pi*omega)", {}),  # a class with a period: omega an even integer
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*omega)^2 - 3/4", {}),  # the twelfths
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + 2*cos(2*pi*omega) - sqrt(2)", {}),  # omega in 1/8, 7/8 + Z
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(2*pi*omega) - 1/3", {}),  # an irrational class
    ("E[P] = 1 + (N-1)/2", {}),  # N = 1, and isolated certified roots
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + omega - 1/2", {}),  # an exact rational root
    ("E[P] = 1 + (N-1)*sinc(pi*omega)^2 + cos(pi*omega)*omega - 1", {}),  # roots without end: not complete
    ("E[P] = 2", {}),  # omega = 0 at N = 2, and a relation
    ("E[P] = 1", {"torus": True}),
    ("E[P] = 1", {"basis": "real"}),
])
def test_the_words_the_suite_prints_for_a_statement_read_back_to_its_set(statement, options):
    from whitenoise_verify import check

    found = check(statement, **options).set
    back = read_condition(found.words)
    assert same_set(back, found) and back.words == found.words, found.words


EQUATIONS = ["sinc(pi*omega)**2 = 1/2", "cos(2*pi*omega) = 1/3", "omega*cos(pi*omega) - 1 = 0"]
PATTERNS = ["roots listed for |omega| <= 10; more may lie beyond, where the leading coefficient in omega vanishes "
            "on the unit circle", "undecided intervals"]


@st.composite
def _classes(draw):
    q, period = draw(st.integers(1, 8)), draw(st.integers(1, 4))
    residues = draw(st.sets(st.integers(0, q * period - 1), max_size=6))
    sign = draw(st.sampled_from([None, NONNEGATIVE])) if residues else None
    return classes(q, residues, draw(st.booleans()), period, sign)


@st.composite
def _roots(draw, low, high):
    """Separated roots, each an exact rational or a float in a certified-looking interval (1e-15 to 1e-9 wide)."""
    picks = draw(st.lists(st.one_of(st.fractions(low, high, max_denominator=12),
                                    st.floats(float(low), float(high)).map(Fraction)), max_size=3))
    out = []
    for x in sorted(set(picks)):
        if not out or x - out[-1][1] > Fraction(1, 1000):
            exact = x.denominator <= 12
            width = Fraction(draw(st.sampled_from([1e-15, 1e-12, 1e-9])))
            out.append((x, x) if exact else (x - width, x + width))
    return tuple(out)


@st.composite
def _roots_element(draw):
    if draw(st.booleans()):  # an irrational class: representatives in [0, period)
        period = draw(st.integers(1, 3))
        found = draw(_roots(Fraction(0), Fraction(period) - Fraction(1, 12)))
        return Roots(draw(st.sampled_from(EQUATIONS)), found or ((Fraction(1, 3),) * 2,), period)
    found = draw(_roots(Fraction(-20), Fraction(20)))
    complete = bool(found) and draw(st.booleans())
    return Roots(draw(st.sampled_from(EQUATIONS)), found, None, complete,
                 "" if complete else draw(st.sampled_from(PATTERNS)))


@st.composite
def _n_sets(draw):
    kind = draw(st.sampled_from(["all", "all", "only", "min", "except"]))
    if kind == "all":
        return EVERY_N
    if kind == "min":
        return NSet("min", (draw(st.integers(2, 12)),))
    values = tuple(sorted(draw(st.sets(st.integers(1, 12), min_size=1, max_size=4))))
    if kind == "except" and values == tuple(range(1, values[-1] + 1)):
        values += (values[-1] + 2,)  # N != 1, 2 is N >= 3: the suite says that one as "N >= 3"
    return NSet(kind, values)


@st.composite
def _sets(draw):
    names = draw(st.sampled_from([("omega",), ("omega_1", "omega_2"), ("m", "n")]))
    relation = Relation("N*sinc(pi*omega)**2 - 1 = 0")
    kinds = st.one_of(st.just(ANY), st.just(NONZERO), st.just(ZERO), _classes(), _roots_element(), st.just(relation))
    alternatives = [Alternative(tuple(draw(kinds) for _ in names), draw(_n_sets()))
                    for _ in range(draw(st.integers(0, 3)))]
    found = ExactSet.of(alternatives, names)
    texts = [_alternative_words(a, names) for a in found.alternatives]
    assume(len(set(texts)) == len(texts))  # two alternatives printed alike (two relations) cannot be told apart
    return found


@settings(max_examples=300, deadline=None)
@given(_sets())
def test_any_set_reads_back_from_its_words(found):
    back = read_condition(found.words)
    assert same_set(back, found), (found.words, back.words)
    assert same_set(read_condition(back.words), back)


def test_a_restricted_class_beside_roots_is_printed_with_a_semicolon_so_it_reads_back():
    restricted = classes(3, (0, 1), False, 2)  # omega in 0, 1/3 + 2Z, omega != 0
    found = ExactSet.of([(restricted,), (Roots(EQUATIONS[0], ((Fraction(9, 20), Fraction(9, 20)),)),)])
    assert found.words == "omega in 0, 1/3 + 2Z, omega != 0; or omega = 9/20 (every real root of " \
                          "sinc(pi*omega)**2 = 1/2)"
    assert same_set(read_condition(found.words), found)
    # joined by a bare "or", the "!= 0" would read as restricting the roots too:
    assert read_condition("omega in 0, 1/3 + 2Z, omega != 0 or omega = 9/20").alternatives != found.alternatives


def test_a_set_read_from_words_answers_contains_and_leaves_a_relation_undecided():
    found = read_condition("N = 2, omega = 0; or " + WORDS_OF_RELATION)
    assert found.contains(0, 2) is True and found.contains(Fraction(1, 3), 2) is None
    assert read_condition("omega in 2Z").contains(4) and not read_condition("omega in 2Z").contains(3)
    assert read_condition("omega = 0, 1, 2, ...").contains(0) and not read_condition("m = 0, 1, 2, ...").contains(
        (-1, 5))


# --- the one comparison ------------------------------------------------------------------------------


def test_compare_takes_two_spellings_of_one_set_as_the_same():
    words = {"condition": "omega a nonzero integer", "set": [[Z_STAR]]}
    assert compare({"condition": "omega is a nonzero integer"}, words) == ()
    assert compare({"condition": "omega in Z \\ {0}", "set": [[{"zero": False, "r": [0], "q": 1}]]}, words) == ()
    halves = {"condition": "2 omega a nonzero integer", "set": [[HALVES]]}
    assert compare({"set": [[{"q": 2, "r": [1]}], [Z_STAR]]}, halves) == ()  # JSON spelled as two classes
    assert compare({"set": [[{"q": 4, "r": [0, 2], "zero": False}]]}, halves) == ()  # over q = 4
    assert compare({"set": [[{"q": 4, "r": [0, 2, 4, 6], "period": 2, "zero": False}]]}, halves) == ()  # over 2Z
    assert compare({"set": [[{"q": 4, "r": [0, 2, 4], "period": 2, "zero": False}]]}, halves) != ()  # 3/2 left out
    torus = "every real omega_1, omega_2, N = 1; or omega_1 any real, omega_2 a nonzero integer; or omega_1 a " \
            "nonzero integer, omega_2 any real"
    assert compare({"condition": "N = 1 or omega_1 is a nonzero integer or omega_2 is a nonzero integer"},
                   {"condition": torus}) == ()
    assert compare({"condition": "everywhere"}, {"condition": "every real omega_1, omega_2"}) == ()
    assert compare({"condition": "nowhere"}, {"condition": "nowhere"}) == ()


def test_compare_reports_a_different_condition_in_words_with_how_it_was_read():
    (difference,) = compare({"condition": "omega is an integer"}, {"condition": "omega a nonzero integer"})
    assert str(difference) == ("condition: recorded 'omega is an integer' (read as 'omega an integer'), "
                               "now 'omega a nonzero integer'")
    (difference,) = compare({"condition": "omega an integer"}, {"condition": "omega a nonzero integer"})
    assert str(difference) == "condition: recorded 'omega an integer', now 'omega a nonzero integer'"
    # over other components: a difference, not an error
    assert compare({"condition": "omega a nonzero integer"}, {"condition": "omega_1 a nonzero integer, omega_2 any "
                                                              "real"}) != ()


def test_compare_refuses_a_condition_it_cannot_read_naming_it():
    with pytest.raises(InvalidArgument, match=r"expected_condition='omega is a nonzero intger' cannot be read: "
                                              r"unknown word 'intger' \(character 20\); write the set as"):
        compare({"condition": "omega is a nonzero intger"}, {"condition": "omega a nonzero integer"})


# --- claims files: check FILE.toml and the pytest plugin ------------------------------------------------

CLAIMS = f"""\
[[claim]]
id = "zeros_of_sinc"
statement = "{ZEROS_OF_SINC}"
expected_verdict = "exact under condition"
expected_condition = "omega is a nonzero integer"
"""
WRONG = f"""\
[[claim]]
id = "wrong_condition"
statement = "{ZEROS_OF_SINC}"
expected_condition = "omega is an even integer"
"""


def _check(capsys, *argv):
    code = main(["check", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_condition_in_other_words_passes_under_check_file(capsys, tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text(CLAIMS)
    code, out, err = _check(capsys, str(path))
    assert (code, err) == (0, "")
    assert "zeros_of_sinc  exact under condition   omega a nonzero integer  ok" in out
    assert "1 of 1 recorded verdicts as recorded" in out


def test_a_wrong_condition_fails_under_check_file_with_both_sides_in_words(capsys, tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text(CLAIMS + "\n" + WRONG)
    code, out, err = _check(capsys, str(path), "--json")
    assert (code, err) == (1, "")
    outcomes = {o["id"]: o for o in json.loads(out)["claims"]}
    assert outcomes["zeros_of_sinc"]["changes"] == []
    assert outcomes["wrong_condition"]["changes"] == [
        "condition: recorded 'omega is an even integer' (read as 'omega an even integer'), now 'omega a nonzero "
        "integer'"]


@pytest.fixture(scope="module")
def _checker_loaded():
    """The checker imported before pytester's inner runs (each restores sys.modules as it found them)."""
    import importlib

    for name in ("whitenoise_verify.commands.check", "whitenoise_verify.commands.check_files",
                 "whitenoise_verify.derivations.latex", "whitenoise_verify.derivations.statements",
                 "whitenoise_verify.derivations.verdicts", "whitenoise_verify.derivations.expectations"):
        importlib.import_module(name)


def test_the_pytest_plugin_passes_the_other_spelling_and_fails_the_wrong_condition(pytester, _checker_loaded):
    pytester.makeini("[pytest]\nwhitenoise_claims = proofs/*.toml\n")
    (pytester.path / "proofs").mkdir()
    (pytester.path / "proofs" / "right.toml").write_text(CLAIMS)
    (pytester.path / "proofs" / "wrong.toml").write_text(WRONG)
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines([
        "*_ claim wrong_condition _*",
        "condition: recorded 'omega is an even integer' (read as 'omega an even integer'), now 'omega a nonzero "
        "integer'",
        "holds on   expected  omega is an even integer",
        "           computed  omega a nonzero integer   <- DIFFERS",
    ])
    assert "zeros_of_sinc" not in result.stdout.str().split("short test summary")[-1]


def test_the_pytest_plugin_reports_an_unreadable_condition_as_one_collection_error(pytester, _checker_loaded):
    (pytester.path / "bad.toml").write_text(CLAIMS.replace("omega is a nonzero integer", "omega is a nonzero intger"))
    result = pytester.runpytest("-p", "no:cacheprovider", "bad.toml")
    assert result.ret == pytest.ExitCode.INTERRUPTED
    result.assert_outcomes(errors=1)
    (line,) = [x for x in result.stdout.lines if "cannot be read" in x]
    assert "bad.toml: claim 1 (zeros_of_sinc): expected_condition='omega is a nonzero intger' cannot be read: " \
           "unknown word 'intger'" in line and "DIFFERS" not in result.stdout.str()


BAD_CONDITIONS = [
    ("omega is a nonzero intger", "unknown word 'intger' (character 20)"),
    ("omega = = 0", "expected a number, found '=' (character 9)"),
    ("omega in Z \\ {1}", "only {0} can be taken out of a set here"),
    ("omega > 0", "'omega > 0' alone is not a set the suite describes"),
    ("omega >= 0 or omega = 0", "restricts what it is joined to with ',', not with 'or'"),
    ("omega a nonzero integer, omega = 0.4 (every real root of x = 0)", "joined by ',' are not a set"),
    ("omega_1 a nonzero integer, omega a nonzero integer", "one set is over omega, over omega_1 and omega_2"),
    ("a nonzero integer, omega_2 any real", "say which of omega_1, omega_2 the condition is on"),
    ("omega = 3, 2, 1, ...", "needs two or more numbers rising by one step"),
    ("omega = 2, 3, 4, ...", "leaves out the nonnegative points below it"),
    ("omega in 0.5 + Z", "0.5 is a decimal; a class needs an exact number"),
    ("omega in 1/1999, 1/1997 + Z", "classes finer than q * period = 2000"),
    ("N = 0", "N must be an integer from 1 to 1000000000, not 0"),
    ("omega = 1 (the roots in [0, 1) of x = 0)", "belong to 'omega in theta + pZ"),
    ("omega = 1 (because)", "a roots note reads"),
    ("omega a nonzero integer (", "'(' is never closed"),
    ("__import__('os').system('true')", "unexpected character '_'"),
    ("omega a multiple of 1" + "0" * 40, "a number of more than 30 characters"),
    ("(" * 6 + "omega any real" + ")" * 6, "parentheses nested deeper than 4"),
    ("omega any real; " * 200, "more than 600 words and symbols"),
    ("omega " * 800, "too long; at most 4000 are read"),
    ("", "found the end (character 1)"),
]


@pytest.mark.parametrize("text,message", BAD_CONDITIONS)
def test_an_unreadable_condition_in_a_claims_file_is_one_line_exit_2(capsys, tmp_path, text, message):
    path = tmp_path / "claims.toml"
    path.write_text(CLAIMS.replace('"omega is a nonzero integer"', json.dumps(text, ensure_ascii=False)))
    code, out, err = _check(capsys, str(path))
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith(f"whitenoise-verify: error: {path}: claim 1 (zeros_of_sinc): expected_condition")
    assert message in err and "Traceback" not in err
    with pytest.raises(InvalidArgument, match="expected_condition"):
        expectations.check_condition(text)


def test_a_condition_that_is_not_a_string_is_refused():
    for value in (3, None, ["omega any real"]):
        with pytest.raises(InvalidArgument, match=r"must be a string \(the set in words"):
            expectations.check_condition(value)


def test_the_names_of_a_condition():
    assert condition_names("omega_2 a nonzero integer") == ("omega_1", "omega_2")
    assert condition_names("m a positive integer, n = 0") == ("m", "n")
    assert condition_names("N >= 7") is None and condition_names("w a nonzero integer") == ("omega",)


def test_the_docstring_examples_of_the_reader_hold():
    result = doctest.testmod(reader)
    assert result.attempted >= 4 and result.failed == 0
