"""The Monte Carlo campaign: every check, the controls, one multiple-testing correction.

Three kinds of check, all z-tests of an estimate against a value under test:
- ``exact``: the rebuilt closed forms (E[P], E[P^2], Var P, Delta_R, Delta_S) at
  every point; they must hold.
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

import derivations
from derivations.claims.complex_basis import EQ6_RESIDUAL
from derivations.claims.notation import Delta_rem

from .exact import exact_expression
from .montecarlo import result_from_moments, simulate
from .radial import band_measurements

ALPHA = 1e-6
CAMPAIGN_N = (1, 2, 3, 4, 8, 64, 1024)
OMEGAS = (0.3, 0.5, 1.5, 2.7, 40.25, 1000.5, 1.0, 7.0, 1000.0)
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
)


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
    """Runs at N: base_runs at N >= 1024, up to 16 times more for small N (cheap, and sharper)."""
    return int(base_runs * 1024 // max(n_samples, 64))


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
                                    _se(se, exact)))
            for claim_id, claim_basis, quantity in DOCUMENT:
                if claim_basis != basis:
                    continue
                field, se_field, label = QUANTITIES[quantity]
                exact = _value(exact_expression(quantity, basis), n_samples, omega)
                tested = _value(_printed(claim_id), n_samples, omega)
                est, se = float(getattr(result, field)[i]), float(getattr(result, se_field)[i])
                checks.append(Check("document", claim_id, quantity, basis, n_samples, float(omega), exact, tested,
                                    est, _se(se, exact), expect="decide"))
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
                            _se(float(getattr(result, se_field)[i]), exact), expect="fails"))
    return checks


SPHERE_MODES = tuple((l, m) for l in range(1, 9) for m in sorted({-l, 0, l} | ({-1, 1} if l == 2 else set())))
SPHERE_N = (2, 16)
SPHERE_RING = dict(degrees=(1, 2, 3, 4), N=16, K=10, repetitions=1000)
# The Gaussian value kappa = 3 (what a "generic" basis would give) in place of E Y_10^4 = 9/5.
SPHERE_CONTROL = dict(l=1, m=0, N=2, kappa=3)


def _sphere_checks(seed: int, base_runs: int) -> list[Check]:
    from .sphere import degree_rings, exact_mean, exact_variance, simulate_modes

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


TORUS = dict(N=64, K=10, repetitions=4000, rings=tuple((float(r), 1.0) for r in range(1, 9)))


def _torus_checks(seed: int) -> list[Check]:
    from .torus import RING_BASES, measure_rings

    checks = []
    for basis in RING_BASES:
        measured = measure_rings(basis, TORUS["N"], TORUS["K"], TORUS["repetitions"], TORUS["rings"], seed)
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
        from derivations.torus import omega1, omega2, torus_variance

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


def run_campaign(seed: int = 0, base_runs: int = 20000, band_repetitions: int = 1000, workers: int = 1,
                 progress=None) -> CampaignResult:
    omegas = np.array(OMEGAS)
    results_by_n = {}
    for n_samples in CAMPAIGN_N:
        runs = default_runs(n_samples, base_runs)
        moments = simulate(derivations.BASES, n_samples, omegas, runs, seed, workers=workers,
                           progress=(lambda done, n=n_samples: progress(n, done)) if progress else None)
        results_by_n[n_samples] = {b: result_from_moments(b, n_samples, omegas, runs, seed, m)
                                   for b, m in moments.items()}
    checks = [c for n in CAMPAIGN_N for c in _point_checks(results_by_n[n], n)]
    checks += _control_checks(results_by_n)
    checks += _band_checks(seed, band_repetitions)
    checks += _sphere_checks(seed, base_runs)
    checks += _torus_checks(seed)
    z_crit = -NormalDist().inv_cdf(ALPHA / len(checks) / 2)
    checks = holm([_decide(c, z_crit) for c in checks])
    return CampaignResult(tuple(checks), z_crit, seed, base_runs, dict(BAND, repetitions=band_repetitions))


def work_units(base_runs: int) -> int:
    """Sample draws the campaign makes: the measure its budget is planned in."""
    return sum(default_runs(n, base_runs) * n for n in CAMPAIGN_N)
