"""The default Monte Carlo campaign, run once through the command line (the only full campaign of the suite)."""

import dataclasses
import io
import json
from contextlib import redirect_stdout

import pytest

from whitenoise_verify.numeric.montecarlo.campaign import holm
from whitenoise_verify.commands.cli import main


def test_montecarlo_text_summary_and_verbose_table(capsys):
    """Plumbing, at a tiny size through the report functions: a header row, the summary, --verbose."""
    from whitenoise_verify.numeric.montecarlo.campaign import run_campaign
    from whitenoise_verify.commands.montecarlo_report import text

    result = run_campaign(seed=1, base_runs=30, beyond=False)
    short, full = text(result), text(result, verbose=True)
    assert "Summary by group" in short and "estimate +- SE" not in short
    assert len(short.splitlines()) < 40 < len(full.splitlines())
    assert "  check  " in full and "estimate +- SE" in full and "outcome" in full


def test_workers_above_cpu_count_warn_and_cap():
    from whitenoise_verify.commands.montecarlo import _local_workers

    import whitenoise_verify.numeric.montecarlo.cluster as cluster
    assert _local_workers(cluster.cpu_count() + 3) == cluster.cpu_count()


@pytest.fixture(scope="module")
def campaign():
    buffer = io.StringIO()
    with redirect_stdout(buffer):
        code = main(["montecarlo", "--json", "--seed", "0"])
    return code, json.loads(buffer.getvalue(), parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))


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
    assert by("eq16", "real", 64, 0.25)["expect"] == "holds"  # the real residual is Eq. 6's at odd quarters
    assert by("eq16", "real", 8, 1.75)["expect"] == "holds" and not by("eq16", "real", 8, 1.75)["rejected"]


def test_pooled_checks_resolve_the_documents_1_over_N_terms(campaign):
    """Goals: Var P resolved to 1 % at N = 64; Eq. 12 and Eq. 19 rejected there at integer omega."""
    _, report = campaign
    pooled = [c for c in report["checks"] if c["group"] == "pooled"]
    assert len(pooled) == 18 and all(c["ok"] and c["where"] for c in pooled)
    assert all(v <= 0.01 for v in report["variance_resolution_N64"].values())
    doc = {(c["label"], c["N"]): c for c in report["checks"] if c["group"] == "document" and c["where"]}
    for claim in ("eq12", "eq19"):
        assert doc[(claim, 64)]["expect"] == "fails" and doc[(claim, 64)]["rejected"], claim
        assert doc[(claim, 1024)]["expect"] == "unresolved"
    assert report["document_rejected_at_N"]["eq12"] == 1
    need = report["eq12_runs_to_reject_at_N1024"]
    assert 1e5 < need < 1e8  # about 1e6 pooled runs: a cluster's job, not the default's


def test_torus_vectors_hold_for_both_bases(campaign):
    _, report = campaign
    vectors = [c for c in report["checks"] if c["group"] == "torus" and c["where"].startswith("omega = (")]
    assert len(vectors) == 40 and {c["basis"] for c in vectors} == {"complex", "cos-cos"}
    assert all(c["ok"] and not c["rejected"] for c in vectors)


def test_summary_by_group_counts_every_check(campaign):
    _, report = campaign
    assert sum(r["checks"] for r in report["summary"]) == len(report["checks"])
    assert all(r["true_rejected"] == 0 and r["false_rejected"] == r["must_fail"] for r in report["summary"])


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
    from whitenoise_verify.numeric.montecarlo.campaign import Check

    true = [Check("exact", "E[P]", "mean", "complex", 64, 0.3, 1.0, 1.0, 1.0 + 0.001 * i, 0.01) for i in range(50)]
    shifted = dataclasses.replace(true[0], tested=true[0].tested + 20 * true[0].se)
    marked = holm(true[1:] + [shifted], alpha=1e-6)
    assert marked[-1].rejected and not any(c.rejected for c in marked[:-1])


@pytest.mark.parametrize("argv,needle", [
    (["montecarlo", "--seed", "-1"], "seed=-1 must be an integer from 0"),
    (["montecarlo", "--seed", "x"], "seed='x' is not an integer"),
    (["montecarlo", "--budget", "-3"], "budget=-3.0 must be a positive"),
    (["montecarlo", "--budget", "nan"], "budget=nan must be a positive"),
    (["montecarlo", "--runs", "0"], "runs=0 must be from"),
    (["montecarlo", "--runs", "5"], "(the fewest at which every control is rejected"),
    (["montecarlo", "--runs", "1.5e3x"], "runs='1.5e3x' is not an integer"),
    (["montecarlo", "--runs", "2e9"], "to 1000000000"),
    (["montecarlo", "--scheduler", "not an address"], "must be a Dask scheduler address"),
    (["montecarlo", "--runs", "2000", "--budget", "5"], "not allowed with argument"),
    (["montecarlo", "--workers", "0"], "0 must be an integer >= 1"),
])
def test_montecarlo_usage_errors(argv, needle, capsys):
    assert main(argv) == 2  # in this process: the hostile-input table runs such lines as processes
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and needle in lines[0], err


def test_budget_plans_at_least_the_minimum_and_says_so():
    from whitenoise_verify.numeric.montecarlo.campaign import minimum_runs
    from whitenoise_verify.numeric.montecarlo.planning import plan_runs

    runs, note = plan_runs(1, 1)
    assert runs == minimum_runs() and "minimum" in note
    more, note = plan_runs(10**5, 2)
    assert more > runs and "--runs" in note


def test_minimum_runs_rejects_every_control_with_the_margin():
    """At the derived minimum each control that scales with --runs clears z_crit + margin (pilot seed)."""
    import numpy as np

    from whitenoise_verify import derivations
    from whitenoise_verify.numeric.montecarlo.campaign import (CONTROLS, FAMILY_BOUND, OMEGAS, POWER_MARGIN,
        _control_checks, critical_z, default_runs, minimum_runs, result_from_moments, simulate)

    base = minimum_runs()
    runs = default_runs(4, base)
    assert {c[3] for c in CONTROLS} == {4}  # every control that scales with --runs sits at N = 4
    moments = simulate(derivations.BASES, 4, np.array(OMEGAS), runs, seed=77)
    results = {4: {b: result_from_moments(b, 4, np.array(OMEGAS), runs, 77, m) for b, m in moments.items()}}
    for c in _control_checks(results):
        assert abs(c.z) > critical_z(FAMILY_BOUND) + POWER_MARGIN - 1, (c.label, c.z)  # 1: this seed's own noise
