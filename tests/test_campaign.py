"""The default Monte Carlo campaign, run once through the command line."""

import dataclasses
import io
import json
import subprocess
import sys
from contextlib import redirect_stdout

import pytest

from numeric.campaign import holm
from whitenoise_verify.cli import main


@pytest.fixture(scope="module")
def campaign():
    buffer = io.StringIO()
    with redirect_stdout(buffer):
        code = main(["montecarlo", "--json", "--seed", "0"])
    return code, json.loads(buffer.getvalue())


def test_default_campaign_passes(campaign):
    code, report = campaign
    assert code == 0 and report["ok"]
    assert all(c["ok"] for c in report["checks"])


def test_every_control_is_rejected(campaign):
    _, report = campaign
    controls = [c for c in report["checks"] if c["group"] == "control"]
    assert len(controls) >= 7 and all(c["rejected"] for c in controls)
    for name in ("Var = 1", "Var = 2", "E[P] = 1", "Eq. 6's residual", "sign", "2/N", "factor 2"):
        assert any(name in c["label"] for c in controls), name


def test_document_statements_hold_where_exact_and_fail_where_false(campaign):
    _, report = campaign
    doc = [c for c in report["checks"] if c["group"] == "document"]
    by = lambda label, basis, N, omega: next(  # noqa: E731
        c for c in doc if (c["label"], c["basis"], c["N"], c["omega"]) == (label, basis, N, omega))
    assert by("eq8", "complex", 64, 7.0)["expect"] == "holds" and not by("eq8", "complex", 64, 7.0)["rejected"]
    assert by("eq8", "complex", 64, 0.3)["expect"] == "fails" and by("eq8", "complex", 64, 0.3)["rejected"]
    assert by("eq16", "real", 8, 0.3)["rejected"]          # "the same with Eq. 5" is false off integers
    assert not by("eq18", "real", 8, 1.5)["rejected"]     # S = 3 - 3/(2N) holds at half-integers
    assert by("eq12", "complex", 4, 7.0)["rejected"]      # Var = 1 only as N -> oo


def test_band_levels_are_the_exact_ones_not_the_documents(campaign):
    _, report = campaign
    band = [c for c in report["checks"] if c["group"] == "band"]
    exact = [c for c in band if c["label"].startswith("anisotropy")]
    assert len(exact) == 2 and not any(c["rejected"] for c in exact)
    assert all(c["rejected"] for c in band if c["label"].startswith("the document"))


def test_every_check_reports_estimate_se_z_and_resolution(campaign):
    _, report = campaign
    for c in report["checks"]:
        assert c["se"] > 0 and c["resolution"] > 0
        assert abs(c["z"] - (c["estimate"] - c["tested"]) / c["se"]) < 1e-9 * max(1, abs(c["z"]))


def test_a_wrong_exact_value_would_be_rejected():
    """The family test can fail: shift one true check's value by 20 standard errors."""
    from numeric.campaign import Check

    true = [Check("exact", "E[P]", "mean", "complex", 64, 0.3, 1.0, 1.0, 1.0 + 0.001 * i, 0.01) for i in range(50)]
    shifted = dataclasses.replace(true[0], tested=true[0].tested + 20 * true[0].se)
    marked = holm(true[1:] + [shifted], alpha=1e-6)
    assert marked[-1].rejected and not any(c.rejected for c in marked[:-1])


@pytest.mark.parametrize("argv,needle", [
    (["montecarlo", "--seed", "-1"], "seed=-1 must be an integer from 0"),
    (["montecarlo", "--seed", "x"], "seed='x' is not an integer"),
    (["montecarlo", "--budget", "-3"], "budget=-3.0 must be a positive"),
    (["montecarlo", "--budget", "nan"], "budget=nan must be a positive"),
    (["montecarlo", "--runs", "0"], "runs=0 must be from 100"),
    (["montecarlo", "--runs", "5"], "runs=5 must be from 100"),
    (["montecarlo", "--runs", "100", "--budget", "5"], "not allowed with argument"),
    (["montecarlo", "--workers", "0"], "0 must be an integer >= 1"),
])
def test_montecarlo_usage_errors(argv, needle):
    done = subprocess.run([sys.executable, "-m", "whitenoise_verify", *argv], capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], done.stderr


def test_budget_plans_more_runs_for_more_seconds():
    from whitenoise_verify.bench import plan_runs

    small, large = plan_runs(10, 1), plan_runs(100, 1)
    assert 100 <= small < large
