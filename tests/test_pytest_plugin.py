"""The pytest plugin: claims files collected as tests, in a sample project run by pytest itself (pytester).

The sample project has two claims files: ``proofs/mean.toml`` records a wrong
expectation (E[P] = 1 "exact", everywhere; E[P] = 1 + (N-1) sinc^2(pi omega) is 1 only
at N = 1 or where sinc(pi omega) = 0, omega a nonzero integer), ``proofs/zero.toml`` a
true one (E[P] = N at N = 1 or omega = 0, where every sample's phase is 1 and |F|^2 = N^2).  The plugin is loaded the way a user's pytest loads it,
through the ``pytest11`` entry point.
"""

import subprocess
import sys
import xml.etree.ElementTree as ET
from importlib.metadata import entry_points

import pytest

pytest_plugins = ["pytester"]

WRONG = """\
# E[P] = 1 holds only at N = 1 or nonzero integer omega: this expectation is wrong
[[claim]]
id = "mean_is_one"
statement = "E[P] = 1"
expected_verdict = "exact"
expected_set = [["any"]]
"""
TRUE = """\
[[claim]]
id = "mean_at_zero"
statement = "E[P] = N"
expected_verdict = "exact under condition"
expected_set = [{omega = ["any"], N = {only = [1]}}, [{q = 1, r = [], zero = true}]]
"""
AT_ZERO = '[{"omega": ["any"], "N": {"only": [1]}}, [{"q": 1, "r": [], "zero": true}]]'


@pytest.fixture(autouse=True, scope="module")
def _checker_loaded():
    """Load the checker before pytester's inner runs: each run restores sys.modules as it found them, and
    would otherwise import SymPy and the checker again."""
    import importlib

    for name in ("whitenoise_verify.commands.check", "whitenoise_verify.commands.check_files",
                 "whitenoise_verify.derivations.latex", "whitenoise_verify.derivations.statements",
                 "whitenoise_verify.derivations.verdicts", "whitenoise_verify.derivations.expectations"):
        importlib.import_module(name)


@pytest.fixture
def project(pytester):
    """A user's project: two claims files under proofs/, found by the ini option."""
    pytester.makeini("[pytest]\nwhitenoise_claims = proofs/*.toml\n")
    (pytester.path / "proofs").mkdir()
    (pytester.path / "proofs" / "mean.toml").write_text(WRONG)
    (pytester.path / "proofs" / "zero.toml").write_text(TRUE)
    return pytester


def _run(pytester, *args):
    return pytester.runpytest("-p", "no:cacheprovider", *args)


def test_the_plugin_is_registered_as_a_pytest11_entry_point():
    (plugin,) = [e for e in entry_points(group="pytest11") if e.name == "whitenoise_verify"]
    assert plugin.value == "whitenoise_verify.pytest_plugin"


def test_plain_pytest_gives_one_pass_and_one_readable_failure_and_junit_has_both(project):
    result = _run(project, "--junit-xml=report.xml")
    result.assert_outcomes(passed=1, failed=1)
    assert result.ret == pytest.ExitCode.TESTS_FAILED
    out = result.stdout.str()
    # in pytest's style: the failure's section is named by the claim, then the statement, expected and
    # computed verdict and set in words, and the reason with its witness
    result.stdout.fnmatch_lines([
        "*_ claim mean_is_one _*",
        "verdict: recorded 'exact', now 'exact under condition'; set: *",
        "claim 'mean_is_one' (proofs/mean.toml, line 3) differs from its recorded expectation",
        "statement  E[P] = 1",
        "verdict    expected  'exact'",
        "           computed  'exact under condition'   <- DIFFERS",
        "set        expected  omega any real  *any*",
        "           computed  N = 1 (omega any real); or omega a nonzero integer  *<- DIFFERS",
        "reason     holds exactly for N = 1 (omega any real); or omega a nonzero integer*fails at omega = 3/10*",
        "FAILED proofs/mean.toml::mean_is_one - verdict: recorded 'exact'*",
    ])
    assert "Traceback" not in out and "pytest_plugin.py" not in out
    cases = {c.get("name"): c for c in ET.parse(project.path / "report.xml").getroot().iter("testcase")}
    assert set(cases) == {"mean_is_one", "mean_at_zero"}
    assert cases["mean_is_one"].find("failure") is not None and cases["mean_at_zero"].find("failure") is None
    props = {p.get("name"): p.get("value") for p in cases["mean_at_zero"].iter("property")}
    assert props["verdict"] == "exact under condition" and props["holds_exactly_on"] == AT_ZERO


def test_k_selects_a_claim_by_its_id_and_x_stops_at_the_first_failure(project):
    result = _run(project, "-k", "zero")
    result.assert_outcomes(passed=1, deselected=1)
    result = _run(project, "-x", "-v")  # mean.toml is collected first, and fails
    result.assert_outcomes(failed=1)
    assert "mean_at_zero" not in result.stdout.str()
    result = _run(project, "--collect-only", "-q")
    result.stdout.fnmatch_lines(["proofs/mean.toml::mean_is_one", "proofs/zero.toml::mean_at_zero"])


def test_whitenoise_record_rewrites_the_expectations_and_the_next_run_passes(project):
    zero = (project.path / "proofs" / "zero.toml").read_text()
    result = _run(project, "--whitenoise-record", "-k", "is_one")
    result.assert_outcomes(passed=1, deselected=1)
    result.stdout.fnmatch_lines(["wrote the expectations of proofs/mean.toml (1 of 1 claims run; *"])
    text = (project.path / "proofs" / "mean.toml").read_text()
    assert 'expected_verdict = "exact under condition"' in text
    assert 'expected_set = [{omega = ["any"], N = {only = [1]}}, [{q = 1, r = [0], zero = false}]]' in text
    assert "this expectation is wrong" not in text  # rewritten cleanly, as check --record does
    assert (project.path / "proofs" / "zero.toml").read_text() == zero  # not run: not touched
    _run(project).assert_outcomes(passed=2)


def test_pytest_xdist_runs_the_claims_on_two_workers(project):
    result = _run(project, "-n", "2", "--junit-xml=report.xml")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*computed  'exact under condition'   <- DIFFERS"])
    names = {c.get("name") for c in ET.parse(project.path / "report.xml").getroot().iter("testcase")}
    assert names == {"mean_is_one", "mean_at_zero"}


def test_recording_needs_one_process_per_file(project):
    result = _run(project, "-n", "2", "--whitenoise-record")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    result.stderr.fnmatch_lines(["*--whitenoise-record rewrites each claims file from one process*"])
    assert "exact under condition" not in (project.path / "proofs" / "mean.toml").read_text()


def test_the_command_line_pattern_is_relative_to_where_pytest_runs(pytester):
    (pytester.path / "proofs").mkdir()
    (pytester.path / "proofs" / "zero.toml").write_text(TRUE)
    _run(pytester, "--whitenoise-claims", "proofs/*.toml").assert_outcomes(passed=1)
    _run(pytester, "--whitenoise-claims", "**/zero.toml").assert_outcomes(passed=1)
    _run(pytester).assert_outcomes()  # no pattern: the TOML file is not a test


def test_a_pattern_that_matches_nothing_is_a_usage_error(project):
    result = _run(project, "--whitenoise-claims", "proof/*.toml")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    result.stderr.fnmatch_lines(["ERROR: --whitenoise-claims 'proof/*.toml' matches no TOML file (relative to *)"])


def test_claims_outside_testpaths_are_added_unless_paths_are_given(pytester):
    pytester.makeini("[pytest]\ntestpaths = tests\nwhitenoise_claims = proofs/*.toml\n")
    (pytester.path / "proofs").mkdir()
    (pytester.path / "proofs" / "zero.toml").write_text(TRUE)
    (pytester.path / "tests").mkdir()
    (pytester.path / "tests" / "test_plain.py").write_text("def test_plain():\n    assert 1 + 1 == 2\n")
    _run(pytester).assert_outcomes(passed=2)
    _run(pytester, "tests").assert_outcomes(passed=1)


def test_a_claims_file_named_on_the_command_line_is_collected_without_a_pattern(pytester):
    pytester.makefile(".toml", claims=TRUE + "\n" + WRONG)
    _run(pytester, "claims.toml").assert_outcomes(passed=1, failed=1)


def test_a_malformed_file_is_a_one_line_collection_error(project):
    (project.path / "proofs" / "bad.toml").write_text('[[claim]]\nid = "x"\nstatement = "E[P] = 1"\ncolour = "red"\n')
    result = _run(project)
    result.assert_outcomes(errors=1)  # pytest's own rule: a collection error stops the run before any test
    result.stdout.fnmatch_lines(["*ERROR collecting proofs/bad.toml*",
                                 "proofs/bad.toml: claim 1: unknown key(s) colour; allowed: *"])
    assert "Traceback" not in result.stdout.str()
    (project.path / "proofs" / "bad.toml").write_text('[[claim]]\nid = "x"\nstatement = "E[P] = 1"\n'
                                                       'expected_verdict = "exactly"\n')
    _run(project).stdout.fnmatch_lines(["*expected_verdict='exactly' is not a verdict; allowed: 'exact', *"])


def test_an_unreadable_statement_fails_its_claim_in_one_line_and_the_others_run(project):
    (project.path / "proofs" / "evil.toml").write_text('[[claim]]\nid = "evil"\nstatement = "__import__(\'os\') = 1"\n'
                                                        'expected_verdict = "exact"\n')
    result = _run(project)
    result.assert_outcomes(passed=1, failed=2)
    result.stdout.fnmatch_lines(["evil.toml: claim 'evil': *"])
    assert "Traceback" not in result.stdout.str()


def test_a_claim_without_an_expectation_is_skipped_saying_so(pytester):
    pytester.makefile(".toml", claims='[[claim]]\nid = "open"\nstatement = "E[P] = 2"\n')
    result = _run(pytester, "claims.toml", "-rs")
    result.assert_outcomes(skipped=1)
    result.stdout.fnmatch_lines(["*claim 'open' records no expectation (pytest --whitenoise-record writes them)"])


def test_the_plugin_loads_no_sympy_or_numpy_where_no_claims_file_is_collected(tmp_path):
    # A project's own test run (this suite's too) loads the plugin through the entry point.
    (tmp_path / "test_light.py").write_text(
        "import sys\n"
        "def test_light():\n"
        "    assert 'whitenoise_verify.pytest_plugin' in sys.modules\n"
        "    assert [m for m in ('sympy', 'numpy', 'whitenoise_verify.derivations') if m in sys.modules] == []\n")
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_light.py"],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
