"""The command line: output, exit codes, usage errors."""

import json
import subprocess
import sys

import pytest

from whitenoise_verify import derivations
from whitenoise_verify.derivations import report
from whitenoise_verify.commands.cli import main


@pytest.fixture(scope="module")
def computed_rows():
    return report.rows()


@pytest.fixture
def rows_once(computed_rows, monkeypatch):
    """The checked rows computed once for the module (each computation takes seconds)."""
    monkeypatch.setattr(report, "rows", lambda **kwargs: list(computed_rows))
    return computed_rows


def test_symbolic_json_lists_every_claim_with_matching_verdicts(capsys):
    assert main(["symbolic", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    rows = payload["claims"]
    assert payload["versions"]["sympy"] == __import__("sympy").__version__
    assert {r["id"] for r in rows} == {c.id for c in derivations.claims()}
    assert all(r["matches"] for r in rows)
    eq6 = next(r for r in rows if r["id"] == "eq6")
    assert "sinc(pi*omega)" in eq6["rebuilt"] and "sin(pi*omega)" in eq6["statement"]
    assert "\\operatorname{sinc}" in eq6["rebuilt_latex"] and "\\sin" in eq6["statement_latex"]


def test_symbolic_prints_the_summary_table_and_the_verdict_line(capsys, rows_once):
    assert main(["symbolic"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split() == ["id", "eq.", "verdict", "holds", "for", "as", "recorded"]
    eq5 = next(line for line in lines if line.startswith("eq5 "))
    assert eq5.split()[1:] == ["5", "exact", "under", "condition", "omega", "!=", "0", "ok"]
    assert lines[-1] == f"{len(derivations.claims())} of {len(derivations.claims())} verdicts as recorded"
    assert lines[-3].startswith("1 false statement that matters") or lines[-4].startswith("1 false statement")
    assert max(len(line) for line in lines) <= 100  # the table's long cells wrap (--wide: one line each)
    assert not any(line.strip().startswith("rebuilt") for line in lines)


def test_symbolic_verbose_adds_statement_rebuilt_and_reason(capsys, rows_once):
    assert main(["symbolic", "--verbose"]) == 0
    out = capsys.readouterr().out
    for needle in ("eq17", "  document", "  rebuilt", "  reason", "false as written", "verdicts as recorded"):
        assert needle in out


def test_holds_for_column_comes_from_one_place(monkeypatch, capsys, rows_once):
    from whitenoise_verify.commands import symbolic_report

    monkeypatch.setattr(symbolic_report, "holds_for", lambda row: f"<{row.id}>")
    assert main(["symbolic"]) == 0
    assert "<eq12>" in capsys.readouterr().out


def test_changed_verdict_fails_with_exit_1(monkeypatch, capsys, computed_rows):
    import dataclasses

    tampered = [dataclasses.replace(r, expected_verdict="exact", expected_condition="every real omega")
                if r.id == "eq12" else r for r in computed_rows]
    monkeypatch.setattr(report, "rows", lambda **kwargs: tampered)
    assert main(["symbolic"]) == 1
    out = capsys.readouterr().out
    lines = out.splitlines()
    (header,) = [line for line in lines if line.startswith("id ") and line.endswith("as recorded")]
    column = header.index("as recorded")
    start = next(k for k, line in enumerate(lines) if line.startswith("eq12 "))
    end = next(k for k in range(start + 1, len(lines)) if lines[k][:1].strip())  # the next row
    record = " ".join(line[column:].strip() for line in lines[start:end]).strip()  # it wraps within 100 columns
    assert record == "DIFFERS (recorded: exact, every real omega)" and "differ: eq12" in out


def test_the_record_is_what_a_row_is_compared_with(monkeypatch):
    recorded = report.expected_verdicts()
    tampered = {**recorded, "eq12": {"verdict": "exact", "condition": "every real omega"}}
    monkeypatch.setattr(report, "expected_verdicts", lambda: tampered)
    eq12 = next(c for c in derivations.claims() if c.id == "eq12")
    assert not report.row(eq12, tampered).matches
    assert report.row(eq12, recorded).matches


def test_no_subcommand_prints_the_short_report_and_a_two_line_verdict(capsys, rows_once, monkeypatch):
    from whitenoise_verify.commands import montecarlo as montecarlo_command

    # The plumbing of the main command, at the campaign's derived minimum (the full default
    # campaign runs once in the suite, in test_campaign.py).
    from whitenoise_verify.numeric.montecarlo.campaign import minimum_runs

    minimum = minimum_runs()
    monkeypatch.setattr(montecarlo_command, "DEFAULT_RUNS", minimum)
    assert main([]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split()[:3] == ["id", "eq.", "verdict"]
    n = len(derivations.claims())
    assert lines[-2] == f"symbolic:    {n} of {n} verdicts as recorded"
    science = " ".join(" ".join(lines[-7:-2]).split())  # the scientific verdict, then the regression lines
    assert "The document's 37 statements: 10 exact, 16 exact under condition" in science
    assert "1 false statement that matters: Eq. 13" in science
    assert lines[-1].startswith("Monte Carlo: ") and f"checks as expected (seed 0, --runs {minimum})" in lines[-1]
    assert "NOT as expected" not in lines[-1]
    assert not any(line.strip().startswith("rebuilt") for line in lines)  # details only with --verbose


def test_main_command_fails_with_exit_1_when_a_monte_carlo_check_differs(monkeypatch, capsys, rows_once):
    from types import SimpleNamespace

    from whitenoise_verify.commands import cli, montecarlo as montecarlo_command

    checks = [SimpleNamespace(ok=True, label="E[P]", basis="real", N=4)] * 9
    checks.append(SimpleNamespace(ok=False, label="Var P = 1 (control)", basis="complex", N=4))
    result = SimpleNamespace(checks=checks, ok=False, seed=0, base_runs=20000)
    monkeypatch.setattr(montecarlo_command, "campaign", lambda seed, runs, workers, scheduler=None: result)
    monkeypatch.setattr(cli, "_montecarlo_text", lambda result, verbose, width=None: "(report)")
    assert main([]) == 1
    assert " ".join(capsys.readouterr().out.split()).endswith(  # the line wraps within 100 columns
        "Monte Carlo: 9 of 10 checks as expected (seed 0, --runs 20000); "
        "NOT as expected: Var P = 1 (control) (complex, N = 4)")


@pytest.mark.parametrize("argv,needle", [
    (["bogus"], "invalid choice: 'bogus'"),
    (["symbolic", "--jsn"], "unrecognized arguments: --jsn"),
    (["bench", "--repeat", "0"], "repeat=0 must be from 1 to 20"),
    (["bench", "--repeat", "two"], "'two' is not an integer"),
])
def test_usage_errors_are_one_line_exit_2(argv, needle):
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", *argv], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in done.stderr


def test_version_comes_from_the_package_metadata(capsys):
    from importlib import metadata

    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out.strip() == f"whitenoise-verify {metadata.version('whitenoise-verify')}"
