"""Targeted runs (montecarlo --target) and the variance reduction behind them (issue 22).

The known means the control variates rest on, against an independent combinatorial
reference; every new estimator calibrated over 40 seeds (a Kolmogorov-Smirnov test of
the z's at level 1e-3) with controls that must fail it; the planning; Eq. 12 and Eq. 19
rejected at N = 1024; bitwise the same result on 1 process, 2 workers and a LocalCluster;
the command line, its JSON and its usage errors.
"""

import json
import sys
from fractions import Fraction
from math import comb, factorial, prod

import numpy as np
import pytest
import sympy as sp
from scipy import stats

from limits import run

from whitenoise_verify import derivations
from whitenoise_verify.numeric.estimators import CoMoments
from whitenoise_verify.numeric.montecarlo import control_variates as cv
from whitenoise_verify.numeric.montecarlo import targets as T
from whitenoise_verify.commands.montecarlo_report import check_json, target_json

KS_LEVEL = 1e-3  # a calibrated estimator fails with probability 1e-3; the seeds are fixed, so CI cannot flake


# --- the known means ----------------------------------------------------------------


def _partitions(m, largest=None):
    largest = m if largest is None else largest
    if m == 0:
        yield ()
        return
    for part in range(min(m, largest), 0, -1):
        for rest in _partitions(m - part, part):
            yield (part,) + rest


def _arrangements(parts, n):
    """Ways to give the parts to n distinct samples (the rest get 0)."""
    if len(parts) > n:
        return 0
    multiplicities = [parts.count(p) for p in set(parts)]
    return factorial(n) // factorial(n - len(parts)) // prod(factorial(c) for c in multiplicities)


def reference_power_moment(basis: str, n: int, m: int) -> Fraction:
    """E[P^m] at a pooled frequency, typed in independently of the induction engine.

    Complex: one term is a uniform unit phasor, and E|sum of n of them|^(2m) is the sum over
    compositions of m of the squared multinomial (m; k_1..k_n) (random walks in the plane).
    Real: sqrt 2 cos of a uniform phase has E X^(2p) = C(2p, p) / 2^p and odd moments 0; expand
    (sum X_j)^(2m) by the multinomial theorem over even compositions.
    """
    total = Fraction(0)
    if basis == "complex":
        for parts in _partitions(m):
            total += _arrangements(parts, n) * Fraction(factorial(m), prod(factorial(k) for k in parts)) ** 2
    else:
        for half in _partitions(m):
            parts = tuple(2 * h for h in half)
            term = Fraction(factorial(2 * m), prod(factorial(k) for k in parts))
            term *= prod(Fraction(comb(k, k // 2), 2 ** (k // 2)) for k in parts)
            total += _arrangements(parts, n) * term
    return total / n**m


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_known_means_are_the_independent_reference(basis):
    forms = cv.power_moment_forms(basis)
    assert len(forms) == cv.MAX_POWER
    for n in (1, 2, 3, 5, 64, 1024):
        for m, form in enumerate(forms, start=1):
            assert sp.Rational(form.subs(derivations.N, n)) == sp.Rational(reference_power_moment(basis, n, m)), (n, m)


def test_known_means_seams():
    """N = 1 (complex: |e^(i theta)|^2 = 1, so every moment is 1); E[P^2] is the derivation's own form;
    the real basis pools integers and half-integers, so its moments must agree at both (derived both ways)."""
    assert list(cv.power_means("complex", 1)) == [1.0] * cv.MAX_POWER
    for basis in ("complex", "real"):
        second = derivations.at_integer_omega(derivations.second_moment(basis))
        assert sp.simplify(cv.power_moment_forms(basis)[1] - second) == 0
    from whitenoise_verify.derivations.induction import moments_of_sum, term_moment

    one = term_moment("real")
    half = moments_of_sum((2 * cv.MAX_POWER,), lambda idx: derivations.at_half_integer_omega(one(idx)),
                          count=derivations.N)
    for m, form in enumerate(cv.power_moment_forms("real"), start=1):
        assert sp.simplify(half[(2 * m,)] / derivations.N**m - form) == 0, m


def test_comoments_merge_equals_the_comoments_of_all_rows():
    rows = np.random.default_rng(5).exponential(size=(900, 4)) ** 2
    parts = [CoMoments.of(rows[a:b]) for a, b in ((0, 1), (1, 300), (300, 301), (301, 900))]
    merged = parts[0]
    for p in parts[1:]:
        merged = merged.merge(p)
    assert np.allclose(merged.mean, rows.mean(axis=0), rtol=1e-13)
    assert np.allclose(merged.covariance, np.cov(rows, rowvar=False), rtol=1e-11)
    w = np.array([1.0, -2.0, 0.5, 0.0])
    value, se = merged.combination(w)
    assert np.isclose(value, (rows @ w).mean()) and np.isclose(se, (rows @ w).std(ddof=1) / np.sqrt(900))


# --- calibration of every estimator ----------------------------------------------------


def _limits(basis):
    """The control means with their 1/N terms dropped (what the document does): a wrong known mean."""
    return np.array([float(derivations.large_N_limit(f)) for f in cv.power_moment_forms(basis)])


def _z_over_seeds(basis, n, k, runs, means, tested_variance, seeds=range(40)):
    z = {e.label: [] for e in cv.LADDER}
    plain = {m: [] for m in range(1, cv.MAX_POWER + 1) if m != 2}
    exact = cv.power_means(basis, n)
    for seed in seeds:
        pilot = cv.simulate_powers(basis, n, runs, seed, k, role=cv.PILOT)
        main = cv.simulate_powers(basis, n, runs, seed, k)
        for e in cv.LADDER:
            r = cv.estimate(main, e, means, cv.fit_coefficients(pilot, e), basis, n, k, seed)
            z[e.label].append((r.variance - tested_variance) / r.variance_se)
        for m in plain:
            plain[m].append((r.power_estimates[m - 1] - exact[m - 1]) / r.power_se[m - 1])
    return z, plain


CALIBRATION_SIZES = [("complex", 16, 64, 200), ("real", 16, 64, 200), ("complex", 64, 1024, 200),
                     ("real", 64, 1024, 200)]


@pytest.mark.parametrize("basis,n,k,runs", CALIBRATION_SIZES)
def test_every_estimator_is_calibrated_over_40_seeds(basis, n, k, runs):
    """z = (estimate - exact) / SE is N(0, 1) over 40 seeds: Kolmogorov-Smirnov p above 1e-3 for Var P by
    each rung of the ladder (delta, known mean, control variates P; P, P^3; P, P^3, P^4) and for the plain
    pooled means of P, P^3, P^4 (the checks of the controls' known means).  Few values per run and few runs
    are the hard case: the power means are heavy-tailed, and P^5, P^6 as controls failed here (docs)."""
    means = cv.power_means(basis, n)
    z, plain = _z_over_seeds(basis, n, k, runs, means, means[1] - means[0] ** 2)
    for label, values in {**z, **{f"E[P^{m}]": v for m, v in plain.items()}}.items():
        p = stats.kstest(values, "norm").pvalue
        assert p > KS_LEVEL, (label, p, np.mean(values), np.std(values))


@pytest.mark.parametrize("basis", ["complex", "real"])
def test_calibration_controls_fail(basis):
    """The calibration test can fail: (1) every estimator against the document's Var (1, or 2: its 1/N term
    dropped) at N = 16; (2) the control-variate estimators with their control means' 1/N terms dropped."""
    n, k, runs = 16, 64, 200
    means = cv.power_means(basis, n)
    document = float(derivations.large_N_limit(derivations.at_integer_omega(derivations.power_variance(basis))))
    z, _ = _z_over_seeds(basis, n, k, runs, means, document)
    for label, values in z.items():
        assert stats.kstest(values, "norm").pvalue < KS_LEVEL, label
    z, _ = _z_over_seeds(basis, n, k, runs, _limits(basis), means[1] - means[0] ** 2)
    for e in cv.LADDER:
        if e.fitted and 3 in e.controls:  # E[P] = 1 has no 1/N term to drop
            assert stats.kstest(z[e.label], "norm").pvalue < KS_LEVEL, e.label


def test_control_variates_reduce_the_variance_and_stay_unbiased_for_any_fixed_coefficients():
    """Any fixed coefficients give an unbiased estimate (even bad ones, which only cost variance): the
    known-mean estimator and the fitted one at a few hundred runs both centre on the exact value, and the
    fitted one's per-run SD is far smaller than the delta method's."""
    n, k = 64, 256
    means = cv.power_means("complex", n)
    pilot = cv.simulate_powers("complex", n, 400, 3, k, role=cv.PILOT)
    sd = {e.label: cv.per_run_sd(pilot, e, means, cv.fit_coefficients(pilot, e)) for e in cv.LADDER}
    assert sd["control variates P, P^3, P^4"] < sd["delta"] / 5  # about 10 x here (docs: measured gains)
    bad = cv.Estimator("control variates", (1, 3, 4))
    main = cv.simulate_powers("complex", n, 3000, 4, k)
    r = cv.estimate(main, bad, means, np.array([7.0, 0.0, -0.5, 0.01]), "complex", n, k, 4)
    assert abs(r.variance - (means[1] - 1)) < 5 * r.variance_se


def test_pooled_values_of_the_real_basis_are_uncorrelated_exactly():
    """Why the batch-means error has no floor: Cov(P_j, P_l) = 0 at distinct half-integers (the general
    theorem with E f_j f_l and E f_j^2 f_l^2 integrated exactly), and = Var P at j = l (the contrast)."""
    from whitenoise_verify.derivations.general import cross, general_covariance, rho

    x = sp.Symbol("x", real=True)
    f = lambda j: sp.sqrt(2) * sp.cos(sp.pi * j * x)  # noqa: E731  (omega = j / 2)
    e = lambda expr: sp.integrate(sp.expand(expr), (x, 0, 1))  # noqa: E731
    for j, l in ((1, 2), (1, 3), (2, 4), (3, 6), (5, 7)):
        assert e(f(j) * f(l)) == 0
        assert sp.simplify(general_covariance().subs({rho: 0, cross: e(f(j) ** 2 * f(l) ** 2)})) == 0, (j, l)
    same = general_covariance().subs({rho: 1, cross: e(f(3) ** 4)})
    assert sp.simplify(same - derivations.at_half_integer_omega(derivations.power_variance("real"))) == 0


def test_p_at_pooled_frequencies_is_invariant_under_the_antithetic_maps():
    """Why antithetic draws are not used: the maps that keep a run i.i.d. uniform (x -> x + s mod 1,
    x -> 1 - x) leave P unchanged at integer omega (complex), and x -> 1 - x leaves it unchanged at
    half-integers (real): the pair would be perfectly correlated.  The real basis is not shift invariant."""
    from whitenoise_verify.numeric.spectra.direct import direct_periodogram

    x = np.random.default_rng(1).random((3, 50))
    integers, halves = np.arange(1.0, 9.0), np.arange(1, 17) / 2.0
    shifted, reflected = (x + 0.3137) % 1.0, 1.0 - x
    base = direct_periodogram("complex", x, integers)
    assert np.allclose(direct_periodogram("complex", shifted, integers), base, rtol=1e-9)
    assert np.allclose(direct_periodogram("complex", reflected, integers), base, rtol=1e-9)
    real = direct_periodogram("real", x, halves)
    assert np.allclose(direct_periodogram("real", reflected, halves), real, rtol=1e-9)
    assert not np.allclose(direct_periodogram("real", shifted, halves), real, rtol=1e-3)


# --- planning --------------------------------------------------------------------------


def test_pooled_set_is_derived_from_each_statement():
    pooled = {d[0] for d in derivations_document() if T.poolable(T.parse_target(d[0], 64))}
    assert pooled == {"eq8", "eq11", "eq12", "eq16_mean", "eq18", "eq19"}
    # "the same radial mean": the complex form is not constant over half-integers, so not pooled
    assert not T.poolable(T.parse_target("abstract_same_mean", 64))
    assert not any(T.poolable(T.parse_target(d[0], 4)) for d in derivations_document())  # below N = 8
    assert T.poolable(T.parse_target("variance:real", 8)) and not T.poolable(T.parse_target("residual_R:real", 8))


def derivations_document():
    from whitenoise_verify.numeric.montecarlo.campaign import DOCUMENT

    return DOCUMENT


@pytest.mark.parametrize("text,needle", [
    ("eq13", "target='eq13' is not known; allowed: eq6, eq8"),
    ("variance:imaginary", "target='variance:imaginary' is not known"),
    ("", "target='' is not known"),
])
def test_unknown_targets_name_the_value_and_what_is_allowed(text, needle):
    with pytest.raises(derivations.InvalidArgument, match=needle):
        T.parse_target(text, 64)


def test_plan_is_reproducible_and_sized_to_reject_with_the_margin():
    target = T.parse_target("eq12", 1024)
    first, second = T.plan([target], seed=3), T.plan([target], seed=3)
    (sim,) = first.simulations
    again = second.simulations[0]
    assert sim.runs == again.runs and np.array_equal(sim.coefficients, again.coefficients)
    sd = T._sd(sim, target, T.Place(True))
    gap = 1 / 1024
    assert (first.z_crit + 5) * sd / np.sqrt(sim.runs) <= gap  # resolvable on the pilot's own numbers
    assert sim.runs >= T.MIN_RUNS and first.cpu_seconds > 0


def test_a_plan_over_the_cost_limit_stops_before_running_and_says_how_to_go_on():
    with pytest.raises(T.TooCostly, match=r"more than --max-cost 1e-06; pass --max-cost \d+ to run it"):
        T.run_targets([T.parse_target("eq12", 64)], max_cost=1e-6)


@pytest.fixture(scope="module")
def at_1024():
    return T.run_targets([T.parse_target("eq12", 1024), T.parse_target("eq19", 1024)], seed=0)


def test_eq12_and_eq19_are_rejected_at_N_1024(at_1024):
    """The issue's goal as a functional test (its time is bench's): the 0.1 % terms resolved."""
    assert at_1024.ok
    outcomes = {label: o for label, _, o in at_1024.outcomes}
    assert outcomes == {"eq12": "rejected (pooled)", "eq19": "rejected (pooled)"}
    doc = {c.label: c for c in at_1024.checks if c.group == "document"}
    assert doc["eq12"].z < -(at_1024.z_crit + 4) and doc["eq19"].z < -(at_1024.z_crit + 4)
    assert all(c.rejected for c in at_1024.checks if c.group == "control")
    assert all(not c.rejected for c in at_1024.checks if c.expect == "holds")
    assert {c.label for c in at_1024.checks if c.group == "pooled"} >= {"Var P", "E[P^3] (a control's known mean)"}


def test_a_point_target_is_decided_where_rejecting_it_is_cheapest():
    """Eq. 16 (the real residual is Eq. 6's) at N = 64: false off the odd quarters, true at 0.25 and 1.75."""
    result = T.run_targets([T.parse_target("eq16", 64)], seed=1)
    assert result.ok and result.outcomes[0][2].startswith("rejected")
    doc = {c.omega: c for c in result.checks if c.group == "document"}
    assert doc[0.25].expect == "holds" and not doc[0.25].rejected
    assert doc[0.5].expect == "fails" and doc[0.5].rejected
    (control,) = [c for c in result.checks if c.group == "control"]
    assert control.rejected and control.omega == result.plan.decisive[result.plan.targets[0]].omega


def test_a_true_target_reaches_the_resolution_asked_for_and_its_control_fails():
    result = T.run_targets([T.parse_target("variance:complex", 256)], seed=2, resolution=2e-3)
    pooled = next(c for c in result.checks if c.group == "pooled" and c.label == "Var P")
    assert not pooled.rejected and pooled.resolution(result.z_crit) < 2e-3 * 1.1  # 1.1: the pilot's SD is an estimate
    (control,) = [c for c in result.checks if c.group == "control"]
    assert control.rejected and result.ok


def _targeted_json(**where):
    result = T.run_targets([T.parse_target("eq12", 64), T.parse_target("eq16", 16)], seed=5, **where)
    report = target_json(result, cost={})
    report.pop("cost")
    return json.dumps(report)


def test_targeted_json_is_bitwise_the_same_on_one_process_two_workers_and_a_dask_cluster():
    distributed = pytest.importorskip("dask.distributed", reason="the [dask] extra is not installed")
    one = _targeted_json(workers=1)
    assert _targeted_json(workers=2) == one
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        assert _targeted_json(scheduler=c.scheduler_address) == one


def test_checks_have_the_campaign_s_json_fields(at_1024):
    from whitenoise_verify.numeric.montecarlo.campaign import Check

    campaign_keys = set(check_json(Check("exact", "E[P]", "mean", "complex", 4, 0.3, 1, 1, 1, 0.1), 5.0))
    report = target_json(at_1024, cost={"wall_s": 1.0, "cpu_s": 1.0, "cpu_counted": "test"})
    assert all(set(c) == campaign_keys for c in report["checks"])
    assert [t["outcome"] for t in report["targets"]] == ["rejected (pooled)"] * 2
    assert report["plan"][0]["estimator"] == "control variates P, P^3, P^4"


# --- the command line -------------------------------------------------------------------


def _command(*argv):
    return run([sys.executable, "-m", "whitenoise_verify", "montecarlo", *argv], 600, capture_output=True, text=True)


def test_targeted_command_json_and_text():
    done = _command("--target", "eq12", "--target", "eq8", "--N", "64", "--json", "--seed", "1")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert [(t["target"], t["N"]) for t in report["targets"]] == [("eq12", 64), ("eq8", 64)]
    assert report["targets"][0]["outcome"] == "rejected (pooled)" and report["targets"][1]["outcome"] == "holds"
    assert "plan: N = 64, pooled over omega = 1..4096, control variates P, P^3, P^4" in done.stderr
    assert report["cost"]["cpu_s"] > 0 and report["versions"]
    text = _command("--target", "eq19", "--N", "64", "--verbose")
    assert text.returncode == 0 and "eq19 at N = 64: rejected (pooled)" in text.stdout
    assert "estimate +- SE" in text.stdout and "Controls: 1 of 1 rejected" in text.stdout


@pytest.mark.parametrize("argv,needle", [
    (["--target", "eq13", "--N", "64"], "target='eq13' is not known; allowed:"),
    (["--target", "eq12"], "--target needs --N"),
    (["--N", "64"], "go with --target"),
    (["--target", "eq12", "--N", "0"], "N=0 must be an integer >= 1"),
    (["--target", "eq12", "--N", "64x"], "N='64x' is not an integer"),
    (["--target", "eq12", "--N", "64", "--budget", "30"], "a --target run is sized from its pilot"),
    (["--target", "eq12", "--N", "64", "--resolution", "1.5"], "resolution=1.5 must be a number between 0 and 1"),
    (["--target", "eq12", "--N", "64", "--max-cost", "-1"], "must be a positive"),
    (["--target", "eq12", "--N", "64", "--omega", "nan"], "omega=nan must be a finite real number"),
])
def test_targeted_usage_errors(argv, needle, capsys):
    """In this process (the real process's exit and stderr: the too-costly test below, and test_bad_inputs)."""
    from whitenoise_verify.commands.cli import main

    assert main(["montecarlo", *argv]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and needle in lines[0], err


def test_a_too_costly_plan_exits_2_after_saying_what_it_would_cost():
    done = _command("--target", "eq12", "--N", "64", "--max-cost", "0.0001")
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert lines[0].startswith("whitenoise-verify: plan: N = 64, pooled")
    assert "more than --max-cost 0.0001; pass --max-cost" in lines[-1]
