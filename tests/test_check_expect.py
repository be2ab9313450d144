"""``check STATEMENT --expect VERDICT [--expect-set SET]``: exit codes for one statement, and the one comparison.

The verdicts and sets expected here are worked out by hand and typed in as references:
E[P] = 1 + (N-1) sinc^2(pi omega) = 1 holds at N = 1 (every omega) and where sinc(pi omega) = 0,
omega a nonzero integer; on the torus, where sinc(pi omega_1) sinc(pi omega_2) = 0 or N = 1;
E[P] = 2 + (N-1) sinc^2(pi omega) is off by 1 everywhere, so it holds nowhere.
"""

import doctest
import json

import pytest

from whitenoise_verify.commands.cli import main
from whitenoise_verify.derivations import expectations
from whitenoise_verify.derivations.expectations import Difference, compare

Z = {"q": 1, "r": [0], "zero": False}
MEAN_IS_ONE = json.dumps([{"omega": ["any"], "N": {"only": [1]}}, [Z]])  # where E[P] = 1
OFF_BY_ONE = "E[P] = 2 + (N-1)*sinc(pi*omega)^2"


def _run(capsys, *argv):
    code = main(["check", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def _one_line_error(code, out, err, code_wanted=2):
    assert code == code_wanted
    assert err.startswith("whitenoise-verify: error: ") and err.count("\n") == 1, err


def test_a_matching_verdict_and_set_exit_0(capsys):
    code, out, _ = _run(capsys, "E[P] = 1", "--expect", "exact under condition", "--expect-set", MEAN_IS_ONE)
    assert code == 0 and "expected    met" in out


def test_a_different_verdict_exits_1_saying_recorded_and_now(capsys):
    code, out, _ = _run(capsys, "Var[P] = 1 - 1/N", "--expect", "exact")
    assert code == 1
    assert "expected    DIFFERS: verdict: recorded 'exact', now 'exact under condition'" in out


def test_a_different_set_exits_1_even_when_the_verdict_matches(capsys):
    code, out, _ = _run(capsys, "E[P] = 1", "--expect", "exact under condition", "--expect-set", '[["any"]]',
                        "--json")
    result = json.loads(out)
    assert code == 1 and result["changes"] == [
        'set: recorded [["any"]], now [{"N": {"only": [1]}, "omega": ["any"]}, [{"q": 1, "r": [0], "zero": false}]]']
    assert result["expected"] == {"expected_verdict": "exact under condition", "expected_set": [["any"]]}


def test_the_union_s_order_does_not_matter_but_the_components_order_does(capsys):
    whole = [{"omega": ["any", "any"], "N": {"only": [1]}}, ["any", Z], [Z, "any"]]
    code, _, _ = _run(capsys, "E[P] = 1", "--torus", "--expect", "exact under condition",
                      "--expect-set", json.dumps(whole[::-1]))
    assert code == 0
    code, _, _ = _run(capsys, "E[P] = 1", "--torus", "--expect", "exact under condition",
                      "--expect-set", json.dumps(whole[:2]))
    assert code == 1  # part of the set is not the set


def test_without_expect_the_exit_is_0_whatever_the_verdict(capsys):
    code, out, _ = _run(capsys, OFF_BY_ONE)
    assert code == 0 and "verdict     false as written" in out and "expected" not in out


def test_a_false_statement_expected_false_exits_0(capsys):
    assert _run(capsys, OFF_BY_ONE, "--expect", "false as written", "--expect-set", "[]")[0] == 0


@pytest.mark.parametrize("argv, message", [
    (["--expect", "exactly"], "--expect='exactly' is not a verdict; allowed: 'exact', 'exact under condition', "
                              "'asymptotic only', 'rounded', 'false as written'"),
    (["--expect", ""], "--expect='' is not a verdict"),
    (["--expect", "EXACT"], "--expect='EXACT' is not a verdict"),
    (["--expect-set", '[["any"]]'], "--expect-set needs --expect VERDICT as well"),
    (["--expect", "exact", "--expect-set", "any"], "--expect-set='any' is not JSON"),
    (["--expect", "exact", "--expect-set", '{"q": 1}'], "is not a set: a list of alternatives"),
    (["--expect", "exact", "--expect-set", '["any"]'], "is not a set: a list of alternatives"),
    (["--expect", "exact", "--expect-set", '[[{"q": 0, "r": [], "zero": false}]]'], "not a set in the output's JSON"),
    (["--expect", "exact", "--expect-set", '[[{"q": 2, "r": [5], "zero": false}]]'], "not a set in the output's JSON"),
    (["--expect", "exact", "--expect-set", '[[{"r": [0]}]]'], "not a set in the output's JSON"),
])
def test_bad_expectations_are_one_line_exit_2_before_anything_is_checked(capsys, argv, message):
    code, out, err = _run(capsys, "E[P] = 1", *argv)
    _one_line_error(code, out, err)
    assert message in err and out == ""


def test_expect_is_for_one_statement_not_a_file(capsys, tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text('[[claim]]\nid = "a"\nstatement = "E[P] = 1"\n')
    code, out, err = _run(capsys, str(path), "--expect", "exact")
    _one_line_error(code, out, err)
    assert "--expect and --expect-set apply to one statement" in err


def test_a_bad_expectation_in_a_file_is_one_line_exit_2(capsys, tmp_path):
    path = tmp_path / "claims.toml"
    for line, message in [('expected_verdict = "exactly"', "expected_verdict='exactly' is not a verdict"),
                          ("expected_set = [1]", "expected_set=[1] is not a set"),
                          ("expected_condition = 3", "expected_condition=3 must be a string")]:
        path.write_text(f'[[claim]]\nid = "a"\nstatement = "E[P] = 1"\n{line}\n')
        code, out, err = _run(capsys, str(path))
        _one_line_error(code, out, err)
        assert f"claim 1 (a): {message}" in err


def test_montecarlo_that_cannot_run_says_why_and_exits_3(capsys):
    code, out, err = _run(capsys, "E[P] = 1", "--torus", "--montecarlo", "--expect", "exact under condition")
    _one_line_error(code, out, err, code_wanted=3)
    assert "--montecarlo cannot run for this statement: torus statements have no Monte Carlo test" in err
    assert "verdict     exact under condition" in out  # the symbolic answer is still printed
    code, out, err = _run(capsys, "S(n) = 2 - 1/N", "--montecarlo")
    _one_line_error(code, out, err, code_wanted=3)
    assert "needs exactly one of E[P], E[P^2], Var[P], Delta_R, Delta_S" in err


def test_montecarlo_optional_goes_on_without_it_and_keeps_the_expectation_s_exit(capsys):
    code, out, err = _run(capsys, "E[P] = 1", "--torus", "--montecarlo-optional", "--expect", "exact under condition")
    assert code == 0 and err == "" and "Monte Carlo not run: torus statements" in out
    code, _, err = _run(capsys, "E[P] = 1", "--torus", "--montecarlo-optional", "--expect", "exact", "--json")
    assert code == 1 and err == ""


def test_montecarlo_that_runs_and_agrees_keeps_exit_0_with_expect(capsys):
    code, out, _ = _run(capsys, "Var[P] = 1 - 1/N", "--montecarlo", "--runs", "2000", "--expect",
                        "exact under condition", "--json")
    result = json.loads(out)
    assert code == 0 and result["montecarlo"]["ran"] and result["montecarlo"]["checks"] and result["changes"] == []


# --- the one comparison ------------------------------------------------------------------------


def test_compare_reports_each_expectation_not_met_and_only_those_recorded():
    computed = {"verdict": "exact under condition", "condition": "omega a nonzero integer", "set": [[Z]]}
    assert compare({}, computed) == ()
    assert compare({"verdict": "exact under condition", "set": [[Z]]}, computed) == ()
    assert compare({"verdict": "exact", "condition": "omega any real"}, computed) == (
        Difference("verdict", "exact", "exact under condition"),
        Difference("condition", "omega any real", "omega a nonzero integer"))
    assert compare({"set": [["any"]]}, computed) == (Difference("set", [["any"]], [[Z]]),)
    assert str(compare({"verdict": "exact"}, {})[0]) == "verdict: recorded 'exact', but this engine reports none"


def test_compare_a_union_in_any_order_but_not_a_swap_of_components():
    assert compare({"set": [["any", Z], [Z, "any"]]}, {"set": [[Z, "any"], ["any", Z]]}) == ()
    assert compare({"set": [["any", Z]]}, {"set": [[Z, "any"]]}) != ()
    assert compare({"set": [[{"r": [0], "q": 1, "zero": False}]]}, {"set": [[Z]]}) == ()  # keys of an element


def test_the_document_s_record_is_compared_by_the_same_function(monkeypatch):
    from whitenoise_verify.derivations import report

    calls = []
    original = expectations.compare
    monkeypatch.setattr(report, "compare", lambda e, c: calls.append((e, c)) or original(e, c))
    row = report.Row(*["x"] * 8, holds_under=(), expected_verdict="exact", expected_condition="omega any real",
                     statement_latex="", rebuilt_latex="", threshold=None, holds_exactly_on=[["any"]],
                     holds_on="omega any real", holds_on_latex="", limits=[], witnesses=[], classes_tried=0,
                     expected_set=[["any"]])
    assert not row.matches  # the row's verdict is "x", not "exact"
    assert calls and calls[0][0] == {"verdict": "exact", "condition": "omega any real", "set": [["any"]]}


def test_the_docstring_examples_of_expectations_hold():
    result = doctest.testmod(expectations)
    assert result.attempted >= 3 and result.failed == 0
