"""The Monte Carlo campaign: every check, the controls, one multiple-testing correction.

Kinds of check, all z-tests of an estimate against a value under test:
- ``exact``: the rebuilt closed forms (E[P], E[P^2], Var P, Delta_R, Delta_S) at
  every point; they must hold.
- ``pooled``: E[P], E[P^2] and Var P where they are the same at many frequencies
  (every nonzero integer omega, complex; every nonzero half-integer, real), pooled
  over 1024 (2048) of them per run with batch-means standard errors
  (``numeric.montecarlo.pooled``): the checks that resolve the document's 1/N terms; the
  document's statements are decided there too.
- ``document``: each numbered statement with numeric content, at every point; it
  must hold where its exact difference is 0 and be rejected where the difference is
  resolvable (larger than the critical z plus a 5-sigma power margin); elsewhere
  it is reported as unresolved.
- ``control``: statements known to be false (the document's asymptotic values taken
  as exact, perturbed closed forms); they must be rejected.
All checks form one Holm-Bonferroni family with family-wise error rate ALPHA, which
holds for the true statements whatever the false ones do.  The run fails when a
statement that must hold is rejected or one that must fail is not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cache
from statistics import NormalDist

import mpmath
import numpy as np
import sympy as sp

from whitenoise_verify import derivations
from whitenoise_verify.derivations.claims.complex_basis import EQ6_RESIDUAL
from whitenoise_verify.derivations.claims.notation import Delta_rem

from whitenoise_verify.numeric.montecarlo import cluster
from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.exact import exact_expression
from whitenoise_verify.numeric.montecarlo.simulation import result_from_moments, simulate
from whitenoise_verify.numeric.montecarlo.pooled import simulate_pooled
from whitenoise_verify.numeric.montecarlo.radial import band_measurements

ALPHA = 1e-6
CAMPAIGN_N = (1, 2, 3, 4, 8, 64, 1024)
OMEGAS = (0.3, 0.5, 1.5, 2.7, 40.25, 1000.5, 0.25, 1.75, 1.0, 7.0, 1000.0)
POOLED_N = (8, 64, 1024)  # below N = 8 a run's pooled values hinge on a few sample gaps: skewed, not pooled
QUANTITIES = {  # quantity -> (estimate field, its standard error field, label)
    "mean": ("mean", "mean_se", "E[P]"),
    "second_moment": ("second_moment", "second_moment_se", "E[P^2]"),
    "variance": ("variance", "variance_se", "Var P"),
    "residual_R": ("residual_R", "residual_R_se", "Delta_R"),
    "residual_S": ("residual_S", "residual_S_se", "Delta_S"),
}
POWER_MARGIN = 5.0  # sigmas beyond the critical z for a difference to count as resolvable
BAND = dict(N=32, K=10, k_low=1, k_high=1024)


@dataclass(frozen=True)
class Check:
    group: str
    label: str
    quantity: str
    basis: str
    N: int
    omega: float | None
    exact: float
    tested: float
    estimate: float
    se: float
    expect: str = "holds"  # holds | fails | unresolved
    rejected: bool = False
    runs: int = 0  # runs behind the estimate (repetitions for band, sphere rings and torus rings)
    where: str = ""  # the frequencies, when not one omega (pooled checks)

    @property
    def z(self) -> float:
        return (self.estimate - self.tested) / self.se

    @property
    def p(self) -> float:
        return math.erfc(abs(self.z) / math.sqrt(2))

    @property
    def ok(self) -> bool:
        if self.expect == "holds":
            return not self.rejected
        if self.expect == "fails":
            return self.rejected
        return True

    def resolution(self, z_crit: float) -> float:
        """The smallest relative deviation from the exact value this check would detect."""
        return z_crit * self.se / max(abs(self.exact), 1e-300)

    def runs_to_resolve(self, z_crit: float) -> float | None:
        """Runs at which the gap between the exact and the tested value reaches (z_crit + margin) SEs."""
        gap = abs(self.exact - self.tested)
        if self.runs < 2 or gap <= 1e-12 * (1 + abs(self.exact)):
            return None
        return self.runs * ((z_crit + POWER_MARGIN) * self.se / gap) ** 2


@cache
def _compiled(expr: sp.Expr):
    return sp.lambdify((derivations.N, derivations.omega), expr, modules="mpmath")


def _value(expr: sp.Expr, n_samples: int, omega: float) -> float:
    f = _compiled(sp.sympify(expr))
    with mpmath.workdps(40):
        return float(f(mpmath.mpf(n_samples), mpmath.mpf(omega)))


def _se(se: float, exact: float) -> float:
    # float64 rounding in the per-run sums is ~1e-16 relative; 1e-12 keeps exact
    # cases (P = 1 for one complex sample, SE 0) from dividing by zero without hiding
    # any deviation a Monte Carlo run could resolve.
    return math.sqrt(se * se + (1e-12 * (1 + abs(exact))) ** 2)


@cache
def _printed(claim_id: str) -> sp.Expr:
    """The value a document statement gives its quantity: its right side, or its printed Delta."""
    if claim_id == "abstract_same_mean":  # "the same radial mean": the real estimate against the complex form
        return exact_expression("mean", "complex")
    claim = next(c for c in derivations.claims() if c.id == claim_id)
    if Delta_rem in claim.given:
        return sp.sympify(claim.given[Delta_rem])
    return sp.sympify(claim.statement.rhs)


# Statements with numeric content: (claim id, basis, quantity it is about).
DOCUMENT = (
    ("eq6", "complex", "residual_R"), ("eq8", "complex", "mean"), ("eq10", "complex", "residual_S"),
    ("eq11", "complex", "second_moment"), ("eq12", "complex", "variance"),
    ("eq16", "real", "residual_R"), ("eq16_mean", "real", "mean"), ("eq17", "real", "residual_S"),
    ("eq18", "real", "second_moment"), ("eq19", "real", "variance"),
    ("abstract_same_mean", "real", "mean"),
)
POOLED_DOCUMENT = tuple(d for d in DOCUMENT if d[2] in ("mean", "second_moment", "variance"))


def _flip_residual(expr: sp.Expr) -> sp.Expr:
    limit = derivations.large_omega_limit(expr)
    return limit - (expr - limit)


def _double_inverse_N(expr: sp.Expr) -> sp.Expr:
    return sp.expand(expr).replace(lambda e: e.is_Pow and e.base == derivations.N and e.exp == -1,
                                   lambda e: 2 / derivations.N)


# Statements known to be false at their point: name, basis, quantity, N, omega, value under test.
CONTROLS = (
    ("Var = 1 (Eq. 12) as exact at N = 4", "complex", "variance", 4, 7.0, lambda: _printed("eq12")),
    ("Var = 2 (Eq. 19) as exact at N = 4", "real", "variance", 4, 7.0, lambda: _printed("eq19")),
    ("E[P] = 1 (Eq. 8) at omega = 0.3", "complex", "mean", 4, 0.3, lambda: _printed("eq8")),
    ("Eq. 6's residual for the real basis", "real", "residual_R", 4, 0.3, lambda: EQ6_RESIDUAL),
    ("E[P] with the residual's sign flipped", "complex", "mean", 4, 0.3,
     lambda: _flip_residual(derivations.mean_power("complex"))),
    ("Var P with 1/N replaced by 2/N", "complex", "variance", 4, 7.0,
     lambda: _double_inverse_N(derivations.power_variance("complex"))),
    ("Delta_R with its factor 2 dropped", "complex", "residual_R", 4, 0.3,
     lambda: derivations.step_residual("complex", "R") / 2),
)


def default_runs(n_samples: int, base_runs: int) -> int:
    """Runs of the point checks at N: 16 base_runs up to N = 8 (cheap, and sharpest where the residuals
    matter), 4 base_runs at N = 64 and base_runs / 4 at N = 1024, where the pooled checks carry the resolution."""
    factor = 16 if n_samples <= 8 else 4 if n_samples <= 64 else 0.25
    return max(2, int(base_runs * factor))


@dataclass(frozen=True)
class CampaignResult:
    checks: tuple[Check, ...]
    z_crit: float
    seed: int
    base_runs: int
    band: dict

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)


def _point_checks(results, n_samples: int) -> list[Check]:
    checks = []
    for basis, result in results.items():
        for i, omega in enumerate(result.omegas):
            for quantity, (field, se_field, label) in QUANTITIES.items():
                exact = _value(exact_expression(quantity, basis), n_samples, omega)
                est, se = float(getattr(result, field)[i]), float(getattr(result, se_field)[i])
                checks.append(Check("exact", label, quantity, basis, n_samples, float(omega), exact, exact, est,
                                    _se(se, exact), runs=result.runs))
            for claim_id, claim_basis, quantity in DOCUMENT:
                if claim_basis != basis:
                    continue
                field, se_field, label = QUANTITIES[quantity]
                exact = _value(exact_expression(quantity, basis), n_samples, omega)
                tested = _value(_printed(claim_id), n_samples, omega)
                est, se = float(getattr(result, field)[i]), float(getattr(result, se_field)[i])
                checks.append(Check("document", claim_id, quantity, basis, n_samples, float(omega), exact, tested,
                                    est, _se(se, exact), expect="decide", runs=result.runs))
    return checks


def _control_checks(results_by_n) -> list[Check]:
    checks = []
    for name, basis, quantity, n_samples, omega, wrong in CONTROLS:
        result = results_by_n[n_samples][basis]
        i = int(np.flatnonzero(result.omegas == omega)[0])
        field, se_field, _ = QUANTITIES[quantity]
        exact = _value(exact_expression(quantity, basis), n_samples, omega)
        checks.append(Check("control", name, quantity, basis, n_samples, omega, exact,
                            _value(wrong(), n_samples, omega), float(getattr(result, field)[i]),
                            _se(float(getattr(result, se_field)[i]), exact), expect="fails", runs=result.runs))
    return checks


SPHERE_MODES = tuple((l, m) for l in range(1, 9) for m in sorted({-l, 0, l} | ({-1, 1} if l == 2 else set())))
SPHERE_N = (2, 16)
SPHERE_RING = dict(degrees=(1, 2, 3, 4), N=16, K=10, repetitions=1000)
# The Gaussian value kappa = 3 (what a "generic" basis would give) in place of E Y_10^4 = 9/5.
SPHERE_CONTROL = dict(l=1, m=0, N=2, kappa=3)


def _sphere_checks(seed: int, base_runs: int) -> list[Check]:
    from whitenoise_verify.numeric.pointsets.sphere import degree_rings, exact_mean, exact_variance, simulate_modes

    checks = []
    for n_samples in SPHERE_N:
        moments = simulate_modes(SPHERE_MODES, n_samples, 4 * base_runs, seed)
        for i, (l, m) in enumerate(SPHERE_MODES):
            where = f"Y_{l},{m}"
            mean, var = exact_mean(n_samples), exact_variance(l, m, n_samples)
            checks.append(Check("sphere", f"E[P], {where}", "mean", "sphere", n_samples, None, mean, mean,
                                float(moments.mean[2 * i]), _se(float(moments.mean_se[2 * i]), mean)))
            checks.append(Check("sphere", f"Var P, {where}", "variance", "sphere", n_samples, None, var, var,
                                float(moments.variance[2 * i]), _se(float(moments.variance_se[2 * i]), var)))
            if (l, m, n_samples) == (SPHERE_CONTROL["l"], SPHERE_CONTROL["m"], SPHERE_CONTROL["N"]):
                wrong = exact_variance(l, m, n_samples, kappa_value=SPHERE_CONTROL["kappa"])
                checks.append(Check("control", f"Var P of {where} with kappa = 3", "variance", "sphere", n_samples,
                                    None, var, wrong, float(moments.variance[2 * i]),
                                    _se(float(moments.variance_se[2 * i]), var), expect="fails"))
    ring = SPHERE_RING
    for r in degree_rings(ring["degrees"], ring["N"], ring["K"], ring["repetitions"], seed):
        expected = r.expected_variance
        checks.append(Check("sphere", f"{r.label}: radial mean", "radial_mean", "sphere", r.N, None, 1.0, 1.0,
                            r.mean, _se(r.mean_se, 1.0)))
        checks.append(Check("sphere", f"{r.label}: variance over m, K = {r.K}", "ring_variance", "sphere", r.N,
                            None, expected, expected, r.ring_variance, _se(r.ring_variance_se, expected)))
    return checks


def _band_checks(seed: int, repetitions: int) -> list[Check]:
    n, k = BAND["N"], BAND["K"]
    measured = band_measurements(derivations.BASES, n, k, BAND["k_low"], BAND["k_high"], repetitions, seed)
    checks = []
    for basis, m in measured.items():
        exact_a = float(derivations.at_integer_omega(derivations.anisotropy(basis, k)).subs(derivations.N, n))
        document_a = float(derivations.large_N_limit(derivations.at_integer_omega(derivations.anisotropy(basis, k))))
        checks += [
            Check("band", "radial mean", "radial_mean", basis, n, None, 1.0, 1.0, m.radial_mean, m.radial_mean_se),
            Check("band", f"anisotropy, K = {k}", "anisotropy", basis, n, None, exact_a, exact_a, m.anisotropy,
                  m.anisotropy_se),
            Check("band", f"the document's level {document_a:g}", "anisotropy", basis, n, None,
                  exact_a, document_a, m.anisotropy, m.anisotropy_se, expect="decide"),
        ]
    return checks


TORUS = dict(N=64, K=10, repetitions=2000, rings=tuple((float(r), 1.0) for r in range(1, 9)))


def _torus_checks(seed: int, repetitions: int = TORUS["repetitions"]) -> list[Check]:
    from whitenoise_verify.numeric.pointsets.torus import RING_BASES, measure_rings

    checks = []
    for basis in RING_BASES:
        measured = measure_rings(basis, TORUS["N"], TORUS["K"], repetitions, TORUS["rings"], seed)
        for m in measured:
            where = f"ring {m.label} ({m.size} vectors)"
            checks.append(Check("torus", f"{where}: radial mean", "radial_mean", basis, m.N, None, 1.0, 1.0,
                                m.mean, _se(m.mean_se, 1.0)))
            checks.append(Check("torus", f"{where}: ring variance", "ring_variance", basis, m.N, None,
                                m.expected_variance, m.expected_variance, m.ring_variance,
                                _se(m.ring_variance_se, m.expected_variance)))
        # Control: the smallest ring's variance taken as Var P / K, as if its values were distinct
        # and uncorrelated (they repeat: P(k) = P(-k), and cos-cos values share their components).
        first = measured[0]
        from whitenoise_verify.derivations.torus import omega1, omega2, torus_variance

        single = torus_variance(basis).subs({omega1: 1, omega2: 1, derivations.N: TORUS["N"]})
        naive = float(single) / TORUS["K"]
        checks.append(Check("control", f"torus {basis}: ring 1 variance as Var/K (repeats ignored)", "ring_variance",
                            basis, first.N, None, first.expected_variance, naive, first.ring_variance,
                            _se(first.ring_variance_se, first.expected_variance),
                            expect="fails" if basis == "cos-cos" else "decide"))
    return checks


def _decide(check: Check, z_crit: float) -> Check:
    if check.expect != "decide":
        return check
    gap = abs(check.exact - check.tested)
    if gap <= 1e-12 * (1 + abs(check.exact)):
        return replace(check, expect="holds")
    if gap >= (z_crit + POWER_MARGIN) * check.se:
        return replace(check, expect="fails")
    return replace(check, expect="unresolved")


def holm(checks: list[Check], alpha: float = ALPHA) -> list[Check]:
    """Holm-Bonferroni step-down: mark the rejected checks, family-wise error rate alpha."""
    order = sorted(range(len(checks)), key=lambda i: checks[i].p)
    rejected = [False] * len(checks)
    m = len(checks)
    for rank, i in enumerate(order):
        if checks[i].p > alpha / (m - rank):
            break
        rejected[i] = True
    return [replace(c, rejected=r) for c, r in zip(checks, rejected)]


def _same_on_the_pool(claim_id: str, basis: str, n_samples: int) -> bool:
    """Whether the value a statement gives is one number on every pooled frequency, so that the pooled
    estimate tests it.  "The same radial mean" gives the complex mean, which is 1 at integers but not at
    the odd half-integers the real basis also pools: there it is checked at points only."""
    pool = (1.0, 2.0, 3.0) if basis == "complex" else (0.5, 1.0, 1.5, 2.0)
    values = [_value(_printed(claim_id), n_samples, w) for w in pool]
    return max(values) - min(values) <= 1e-12 * (1 + abs(values[0]))


def _pooled_checks(pooled, n_samples: int) -> list[Check]:
    """Exact forms and the document's statements where E[P], E[P^2], Var P are the same at every pooled omega."""
    checks = []
    for basis, result in pooled.items():
        # every nonzero integer omega (complex) or half-integer (real) gives these values: take omega = 1
        for quantity in ("mean", "second_moment", "variance"):
            field, se_field, label = QUANTITIES[quantity]
            exact = _value(exact_expression(quantity, basis), n_samples, 1.0)
            est, se = getattr(result, field), _se(getattr(result, se_field), exact)
            checks.append(Check("pooled", label, quantity, basis, n_samples, None, exact, exact, est, se,
                                runs=result.runs, where=result.where))
        for claim_id, claim_basis, quantity in POOLED_DOCUMENT:
            if claim_basis != basis or not _same_on_the_pool(claim_id, basis, n_samples):
                continue
            field, se_field, _ = QUANTITIES[quantity]
            exact = _value(exact_expression(quantity, basis), n_samples, 1.0)
            checks.append(Check("document", claim_id, quantity, basis, n_samples, None, exact,
                                _value(_printed(claim_id), n_samples, 1.0), getattr(result, field),
                                _se(getattr(result, se_field), exact), expect="decide", runs=result.runs,
                                where=result.where))
    return checks


TORUS_VECTOR_N = (4, 64)


def _torus_vector_checks(seed: int, runs: int) -> list[Check]:
    """E[P] and Var P at real frequency vectors, both ring bases, against derivations.torus."""
    from whitenoise_verify.numeric.montecarlo.torus_vectors import (BASES as VECTOR_BASES, VECTORS, exact_moments,
        simulate_vectors)

    checks = []
    for basis in VECTOR_BASES:
        for n_samples in TORUS_VECTOR_N:
            m = simulate_vectors(basis, n_samples, runs, seed)
            for i, (w1, w2) in enumerate(VECTORS):
                mean, var = exact_moments(basis, n_samples, w1, w2)
                where = f"omega = ({w1:.4g}, {w2:.4g})"
                checks.append(Check("torus", f"E[P] at {where}", "mean", basis, n_samples, None, mean, mean,
                                    float(m.mean[2 * i]), _se(float(m.mean_se[2 * i]), mean), runs=runs, where=where))
                checks.append(Check("torus", f"Var P at {where}", "variance", basis, n_samples, None, var, var,
                                    float(m.variance[2 * i]), _se(float(m.variance_se[2 * i]), var), runs=runs,
                                    where=where))
    return checks


def pooled_runs(base_runs: int) -> int:
    """Pooled runs at every N in POOLED_N: each gives 1024 (2048) values, so they cost little."""
    return max(2, base_runs)


def torus_vector_runs(base_runs: int) -> int:
    return max(2, 2 * base_runs)


def _side_tasks(seed: int, base_runs: int, band_repetitions: int, torus_repetitions: int):
    """The checks that do not merge blocks: one task each, run beside the blocks."""
    return ((_torus_checks, (seed, torus_repetitions)), (_sphere_checks, (seed, base_runs)), (_band_checks, (seed, band_repetitions)),
            (_torus_vector_checks, (seed, torus_vector_runs(base_runs))))


def run_campaign(seed: int = 0, base_runs: int = 8000, band_repetitions: int = 1000, workers: int = 1,
                 progress=None, scheduler: str | None = None,
                 torus_repetitions: int = TORUS["repetitions"], beyond: bool = True) -> CampaignResult:
    """Every check, on ``workers`` local processes or the Dask ``scheduler``; the result depends on neither.

    ``beyond=False`` leaves out the band, sphere and torus groups (for quick tests of the plumbing).
    """
    seed, base_runs = validation.check_seed(seed), validation.check_runs(base_runs)
    workers = validation.check_workers(workers)
    omegas = np.array(OMEGAS)
    results_by_n, pooled_by_n = {}, {}
    report = (lambda n: (lambda done: progress(n, done))) if progress else (lambda n: None)
    with cluster.executor(workers, scheduler) as pool:
        tasks = _side_tasks(seed, base_runs, band_repetitions, torus_repetitions) if beyond else ()
        side = [pool.submit(fn, *args) for fn, args in tasks]
        for n_samples in CAMPAIGN_N:
            runs = default_runs(n_samples, base_runs)
            moments = simulate(derivations.BASES, n_samples, omegas, runs, seed, pool=pool, progress=report(n_samples))
            results_by_n[n_samples] = {b: result_from_moments(b, n_samples, omegas, runs, seed, m)
                                       for b, m in moments.items()}
        for n_samples in POOLED_N:
            pooled_by_n[n_samples] = simulate_pooled(n_samples, pooled_runs(base_runs), seed, pool=pool,
                                                     progress=report(n_samples))
        side_checks = [task.result() for task in side]
    checks = [c for n in CAMPAIGN_N for c in _point_checks(results_by_n[n], n)]
    checks += [c for n in POOLED_N for c in _pooled_checks(pooled_by_n[n], n)]
    checks += _control_checks(results_by_n)
    for part in side_checks:
        checks += part
    assert len(checks) <= FAMILY_BOUND, len(checks)  # minimum_runs plans with this family size
    z_crit = critical_z(len(checks))
    checks = holm([_decide(c, z_crit) for c in checks])
    return CampaignResult(tuple(checks), z_crit, seed, base_runs, dict(BAND, repetitions=band_repetitions))


def work_units(base_runs: int) -> int:
    """Sample draws the campaign makes (the pooled runs counted too): what the progress bar counts."""
    return (sum(default_runs(n, base_runs) * n for n in CAMPAIGN_N)
            + sum(pooled_runs(base_runs) * n for n in POOLED_N))


FAMILY_BOUND = 2500
"""At most this many checks in the family; ``minimum_runs`` plans with its (slightly larger) critical z."""
PILOT = dict(seed=2**40 + 9, base_runs=256)
SAFETY = 1.25  # the pilot's standard errors are known to a few per cent; 25 % more runs covers that


def critical_z(family: int) -> float:
    """Holm's first (strictest) critical |z| for a family of this size at ALPHA."""
    return -NormalDist().inv_cdf(ALPHA / family / 2)


def _control_runs_needed(check: Check, z_crit: float) -> float:
    """Runs at which the control's gap is (z_crit + margin) standard errors."""
    per_run_sd = check.se * math.sqrt(check.runs)
    return ((z_crit + POWER_MARGIN) * per_run_sd / abs(check.exact - check.tested)) ** 2


@cache
def minimum_runs() -> int:
    """The smallest --runs at which every control that scales with --runs is rejected with the margin.

    Derived from a pilot with a seed of its own: each control's per-run standard deviation,
    the campaign's strictest critical z plus POWER_MARGIN, and the runs each control gets
    per unit of --runs (16 at N = 4, 4 for the sphere); times SAFETY, rounded up to 50.
    The torus and band controls have fixed sizes and are rejected at any --runs.
    """
    from whitenoise_verify.numeric.pointsets.sphere import simulate_modes

    z_crit = critical_z(FAMILY_BOUND)
    seed, base = PILOT["seed"], PILOT["base_runs"]
    n_control = {n for _, _, _, n, _, _ in CONTROLS}
    results = {}
    for n in n_control:
        runs = default_runs(n, base)
        moments = simulate(derivations.BASES, n, np.array(OMEGAS), runs, seed)
        results[n] = {b: result_from_moments(b, n, np.array(OMEGAS), runs, seed, m) for b, m in moments.items()}
    per_unit = [_control_runs_needed(c, z_crit) / (c.runs / base) for c in _control_checks(results)]
    sphere = SPHERE_CONTROL
    from whitenoise_verify.numeric.pointsets.sphere import exact_variance

    moments = simulate_modes(((sphere["l"], sphere["m"]),), sphere["N"], 4 * base, seed)
    var = exact_variance(sphere["l"], sphere["m"], sphere["N"])
    wrong = exact_variance(sphere["l"], sphere["m"], sphere["N"], kappa_value=sphere["kappa"])
    check = Check("control", "sphere", "variance", "sphere", sphere["N"], None, var, wrong,
                  float(moments.variance[0]), float(moments.variance_se[0]), runs=4 * base)
    per_unit.append(_control_runs_needed(check, z_crit) / 4)
    return int(math.ceil(SAFETY * max(per_unit) / 50) * 50)
