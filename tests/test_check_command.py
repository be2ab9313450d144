"""whitenoise-verify check: one statement, a file of claims for CI, and every bad input a one-line error."""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from whitenoise_verify.commands.cli import main

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples" / "claims.toml"


def _run(capsys, *argv):
    code = main(["check", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_issue_example_is_exact_under_the_condition_omega_a_nonzero_integer(capsys):
    code, out, _ = _run(capsys, "Var[P] = 1 - 1/N", "--basis", "complex", "--json")
    result = json.loads(out)
    assert code == 0 and result["verdict"] == "exact under condition"
    assert result["understood"] == "Var[P] = 1 - 1/N"
    # For every N at omega a nonzero integer, at N = 1 for every omega (Var P = 0 = 1 - 1/1 there), and a
    # relation between omega and N left unsolved (said so, not dropped).
    assert result["holds_exactly_on"][:2] == [{"omega": ["any"], "N": {"only": [1]}}, [{"q": 1, "r": [0], "zero": False}]]
    assert result["holds_exactly_on"][2][0]["complete"] is False
    assert result["holds_on_text"].startswith("N = 1 (omega any real); or omega a nonzero integer; or at each N")
    assert result["versions"]["whitenoise-verify"]
    assert "fails at omega = 3/10" in result["reason"]  # the witness
    assert result["latex"]["statement"] == r"\operatorname{Var}P(\omega)^{\mathrm{c}} = 1 - \frac{1}{N}"


def test_the_text_output_shows_how_the_statement_was_read(capsys):
    code, out, _ = _run(capsys, r"\operatorname{Var}[P(\omega)] = 2 - \frac{3}{2N}", "--basis", "real")
    assert code == 0
    assert "statement   Var[P] = 2 - 3/(2*N)" in out and "read from LaTeX" in out
    assert "verdict     exact under condition" in out and "exact lhs" in out


def test_a_torus_statement(capsys):
    code, out, _ = _run(capsys, "E[P] = 1", "--torus", "--json")
    result = json.loads(out)
    assert code == 0 and result["verdict"] == "exact under condition" and result["torus"]
    assert "omega_1" in result["reason"]


def test_the_examples_file_matches_its_record_and_reports_junit(capsys, tmp_path):
    report = tmp_path / "report.xml"
    code, out, _ = _run(capsys, str(EXAMPLES), "--junit-xml", str(report))
    assert code == 0, out
    cases = ET.parse(report).getroot().find("testsuite").findall("testcase")
    assert len(cases) == out.count("  ok") >= 10
    assert not any(case.find("failure") is not None for case in cases)


def test_an_edited_expectation_exits_1_with_a_line_saying_old_and_new(capsys, tmp_path):
    edited = tmp_path / "claims.toml"
    text = EXAMPLES.read_text()
    assert 'id = "mean_complex_exact"' in text
    head, tail = text.split('id = "mean_complex_exact"')
    edited.write_text(head + 'id = "mean_complex_exact"' + tail.replace('expected_verdict = "exact"',
                                                                        'expected_verdict = "false as written"', 1))
    report = tmp_path / "report.xml"
    code, out, _ = _run(capsys, str(edited), "--junit-xml", str(report))
    assert code == 1
    line = next(l for l in out.splitlines() if l.startswith("mean_complex_exact: CHANGED"))
    assert "recorded 'false as written', now 'exact'" in line
    failures = [c for c in ET.parse(report).getroot().iter("testcase") if c.find("failure") is not None]
    assert [c.get("name") for c in failures] == ["mean_complex_exact"]


def test_record_rewrites_the_expectations_and_the_file_then_matches(capsys, tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text('# my comment\n[[claim]]\nid = "a"\nstatement = "E[P] = 2"\n\n'
                    '[[claim]]\nid = "b"\nstatement = "Var[P] = 2 - 3/(2N)"\nbasis = "real"\n'
                    'expected_verdict = "exact"\n')
    code, out, _ = _run(capsys, str(path))
    assert code == 1 and "b: CHANGED" in out and "not recorded" in out
    code, out, _ = _run(capsys, "--record", str(path))
    assert code == 0 and "comments are not kept" in out
    text = path.read_text()
    # E[P] = 2 holds at omega = 0 for N = 2 (E[P] = N there): exact under that condition
    assert "# my comment" not in text and 'expected_verdict = "exact under condition"' in text
    assert 'expected_condition = "omega = 0, N = 2; or at each N' in text
    assert _run(capsys, str(path))[0] == 0


def _one_line_error(code, out, err):
    assert code == 2 and out == ""
    assert err.startswith("whitenoise-verify: error: ") and err.count("\n") == 1, err


@pytest.mark.parametrize("statement", [
    "__import__('os').system('touch X')", "__import__('os').system('touch X') = 1", "lambda: 0", "lambda: 0 = 1",
    "N = (1).__class__", "E[P] = N.real", "N" * 10**6 + " = 1", "(" * 200 + "N" + ")" * 200 + " = 1",
    "E[P] = exec('touch X')", "E[P] = sinc(x)", "E[P] = 1 + {N", "E[P] 1", "E[P] = w1",
])
def test_bad_input_is_a_one_line_error_and_nothing_runs(capsys, tmp_path, monkeypatch, statement):
    monkeypatch.chdir(tmp_path)
    _one_line_error(*_run(capsys, statement))
    assert not (tmp_path / "X").exists()


@pytest.mark.parametrize("argv", [
    ["Delta_R = 0", "--torus"], ["E[P] = 1", "--basis", "cos-cos"], ["E[P] = 1", "--basis", "sphere"],
    ["E[P] = 1", "--junit-xml", "out.xml"], ["missing.toml"], ["E[P] = 1", "--montecarlo", "--N", "0"],
    ["E[P] = 1", "--precision", "-1"],
])
def test_usage_errors(capsys, tmp_path, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    _one_line_error(*_run(capsys, *argv))


def test_a_bad_claim_in_a_file_stops_before_anything_is_checked(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "claims.toml"
    path.write_text('[[claim]]\nid = "fine"\nstatement = "E[P] = 1"\n\n'
                    '[[claim]]\nid = "evil"\nstatement = "__import__(\'os\').system(\'touch X\') = 1"\n')
    code, out, err = _run(capsys, str(path), "--junit-xml", "report.xml")
    _one_line_error(code, out, err)
    assert "claim 'evil'" in err and not (tmp_path / "X").exists() and not (tmp_path / "report.xml").exists()
    path.write_text('[[claim]]\nid = "x"\nstatement = "E[P] = 1"\ncolour = "red"\n')
    _one_line_error(*_run(capsys, str(path)))
    path.write_text('[[claim]\n')
    _one_line_error(*_run(capsys, str(path)))


def test_montecarlo_accepts_inside_the_set_and_rejects_outside(capsys):
    code, out, _ = _run(capsys, "Delta_R = 2*(N-1)*sin(pi*omega)^2/(N*pi^2*omega^2)", "--basis", "real",
                        "--montecarlo", "--runs", "4000", "--seed", "1", "--json")
    tests = json.loads(out)["montecarlo"]
    assert code == 0 and tests["ok"]
    by_omega = {c["omega"]: c for c in tests["checks"]}
    assert by_omega[0.3]["expect"] == "fails" and by_omega[0.3]["rejected"]  # Eq. 6 is not the real residual
    inside = [c for c in tests["checks"] if c["expect"] == "holds"]
    assert inside and not any(c["rejected"] for c in inside)


def test_montecarlo_of_a_true_statement_rejects_nothing(capsys):
    code, out, _ = _run(capsys, "E[P^2] = Var[P] + E[P]^2", "--montecarlo-optional", "--runs", "2000")
    assert code == 0 and "verdict     exact" in out and "not run" in out  # three quantities: no single value to test
    code, out, _ = _run(capsys, "E[P] = 1 + (N-1)*sinc(pi*omega)^2", "--montecarlo", "--runs", "2000", "--json")
    tests = json.loads(out)["montecarlo"]
    assert code == 0 and tests["checks"] and all(c["expect"] == "holds" and not c["rejected"] for c in tests["checks"])


def test_check_runs_without_the_numeric_layer():
    import subprocess
    import sys

    code = ("import sys; from whitenoise_verify.commands.cli import main; main(['check', 'E[P] = 1']); "
            "print(sorted(m for m in ('numpy', 'whitenoise_verify.numeric', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_the_text_output_says_what_s_k_stands_for_where_it_uses_it(capsys):
    from whitenoise_verify.commands.cli import main

    assert main(["check", "Var[P] = 1 - 1/N"]) == 0
    out = capsys.readouterr().out
    assert "s_{1}" in out and "where s_{k} = sinc(k pi omega)" in out
    assert main(["check", "E[P] = 1", "--torus"]) == 0
    assert "where s_{k}^{(i)} = sinc(k pi omega_i)" in capsys.readouterr().out
    assert main(["check", "E[P] = N"]) == 0  # E[P] = 1 + (N-1) s_1^2: uses it too; a statement without s_k:
    assert main(["check", "R(1) = R(0) + 1/N"]) == 0
    assert "where s_{k}" not in capsys.readouterr().out.split("statement   R(1)")[-1]
