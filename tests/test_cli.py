"""The command line: output, exit codes, usage errors."""

import json
import subprocess
import sys

import pytest

import derivations.report
from whitenoise_verify.cli import main


def test_symbolic_json_lists_every_claim_with_matching_verdicts(capsys):
    assert main(["symbolic", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {r["id"] for r in rows} == {c.id for c in derivations.claims()}
    assert all(r["matches"] for r in rows)
    eq6 = next(r for r in rows if r["id"] == "eq6")
    assert "sinc(pi*omega)" in eq6["rebuilt"] and "sin(pi*omega)" in eq6["statement"]
    assert "\\operatorname{sinc}" in eq6["rebuilt_latex"] and "\\sin" in eq6["statement_latex"]


def test_symbolic_table_prints_statement_rebuilt_verdict_reason(capsys):
    assert main(["symbolic"]) == 0
    out = capsys.readouterr().out
    for needle in ("eq17", "document", "rebuilt", "reason", "false as written", "verdicts as recorded"):
        assert needle in out


def test_changed_verdict_fails_with_exit_1(monkeypatch, capsys):
    recorded = derivations.report.expected_verdicts()
    tampered = {**recorded, "eq12": {"verdict": "exact", "condition": "every real omega"}}
    monkeypatch.setattr(derivations.report, "expected_verdicts", lambda: tampered)
    assert main(["symbolic"]) == 1
    out = capsys.readouterr().out
    assert "DIFFERS" in out and "differ: eq12" in out


def test_no_subcommand_runs_every_check(capsys):
    assert main([]) == 0
    assert "verdicts as recorded" in capsys.readouterr().out


@pytest.mark.parametrize("argv,needle", [
    (["bogus"], "invalid choice: 'bogus'"),
    (["symbolic", "--jsn"], "unrecognized arguments: --jsn"),
    (["bench", "--repeat", "0"], "0 must be an integer >= 1"),
    (["bench", "--repeat", "two"], "'two' is not an integer"),
])
def test_usage_errors_are_one_line_exit_2(argv, needle):
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", *argv], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in done.stderr
