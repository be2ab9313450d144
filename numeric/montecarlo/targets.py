"""Targeted runs: only the checks that decide one statement, or one closed form, at a given N.

A target is a document statement with numeric content (``campaign.DOCUMENT``: eq6,
eq8, ..., eq19, abstract_same_mean) or a closed form ``quantity:basis`` (``variance:real``).
Where it is checked (its places):

- a statement about E[P], E[P^2] or Var P whose value is the same at every pooled
  frequency (decided from its derived form: substituted at a nonzero integer, and for
  the real basis at a half-integer too, it must not depend on which one) is decided on
  the pooled set (``control_variates``), where every residual term the document drops
  vanishes exactly: that is where its 1/N terms are tested (Eq. 12's 0.1 % at N = 1024).
  Below N = 8 the campaign does not pool, and neither does a target;
- any other statement at the campaign's frequencies ``campaign.OMEGAS`` (point checks,
  ``simulation.simulate``, the campaign's streams), or at ``omegas`` when given;
- a closed form on the pooled set and at the campaign's frequencies off it.

How many runs: a pilot with a stream of its own (``numeric.streams``, tag 13) measures
the per-run standard deviation of each estimate (and fits the pooled estimator's control
coefficients).  A false statement is sized so that its gap from the exact value is
``campaign.POWER_MARGIN`` standard errors beyond the family's first critical z (at its
cheapest place, when there are several); a true one gets ``MIN_RUNS``, or, with
``resolution``, enough to resolve that relative deviation (absolute where the exact
value is 0) on the pooled set, else where its exact value is largest; times
``campaign.SAFETY`` for the pilot's own uncertainty, and at least ``MIN_RUNS``.  The run
counts depend on the pilot's numbers only, never on timings, so a plan is reproducible;
its cost in CPU-seconds (from the timed pilots) is compared with ``max_cost`` before
anything else runs (``TooCostly``).

The checks are those of the campaign (``campaign.Check``, the same JSON): each
statement at each place with the exact form beside it, one control per target that
must be rejected (the statement mirrored about the exact value, or for a true target
the exact value moved by twice the resolution the plan expects), and the known means
E[P^m] the pooled estimator's controls rest on.  They form one Holm-Bonferroni family
at the campaign's ``ALPHA``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import cache

import numpy as np

from whitenoise_verify import derivations
from whitenoise_verify.numeric import validation
from whitenoise_verify.numeric.exact import QUANTITIES as EXACT_QUANTITIES, exact_expression
from whitenoise_verify.numeric.montecarlo import campaign, cluster
from whitenoise_verify.numeric.montecarlo import control_variates as cv
from whitenoise_verify.numeric.montecarlo.campaign import Check, critical_z, holm
from whitenoise_verify.numeric.montecarlo.simulation import result_from_moments, simulate

POOLABLE = ("mean", "second_moment", "variance")
POOL_FROM_N = min(campaign.POOLED_N)
MIN_RUNS = 2000  # a z-test's standard error is itself estimated: below this it is too uncertain
DEFAULT_MAX_COST = 600.0  # CPU-seconds: 5 minutes on 2 cores
MAX_RUNS = 10**12
POINT_PILOT_TAG = (cv.STREAM_TAG, 2)
_PILOT_WORK = 2e8  # values a pilot may touch (runs x (N + 2k)); it has 200 to 1000 runs


class TooCostly(validation.InvalidArgument):
    """The plan costs more than was allowed; the message says how much, and how to go on."""


@dataclass(frozen=True)
class Target:
    text: str  # as asked: 'eq12' or 'variance:complex'
    claim_id: str | None  # None for a closed form
    basis: str
    quantity: str
    N: int

    @property
    def label(self) -> str:
        return self.claim_id or f"{campaign.QUANTITIES[self.quantity][2]} ({self.basis})"


def target_names() -> tuple[str, ...]:
    """Every target that can be asked for: the statement ids, then the closed forms."""
    return (tuple(d[0] for d in campaign.DOCUMENT)
            + tuple(f"{q}:{b}" for q in EXACT_QUANTITIES for b in derivations.BASES))


def parse_target(text: object, n_samples: object) -> Target:
    """A target by name at N; InvalidArgument naming the value and what is allowed otherwise."""
    n_samples = validation.check_samples_count(n_samples)
    for claim_id, basis, quantity in campaign.DOCUMENT:
        if text == claim_id:
            return Target(claim_id, claim_id, basis, quantity, n_samples)
    if isinstance(text, str) and text.count(":") == 1:
        quantity, basis = text.split(":")
        if quantity in EXACT_QUANTITIES and basis in derivations.BASES:
            return Target(text, None, basis, quantity, n_samples)
    raise validation.InvalidArgument(f"target={text!r} is not known; allowed: {', '.join(target_names())}")


def _tested_expression(target: Target):
    return campaign._printed(target.claim_id) if target.claim_id else exact_expression(target.quantity, target.basis)


@cache
def _constant_on_pooled_set(expr, basis: str) -> bool:
    import sympy as sp

    forms = [derivations.at_integer_omega(expr)]
    if basis == "real":
        forms.append(derivations.at_half_integer_omega(expr))
    if any(f.free_symbols - {derivations.N} for f in forms):
        return False
    return all(sp.simplify(f - forms[0]) == 0 for f in forms[1:])


def poolable(target: Target) -> bool:
    """Whether the target is decided on the pooled set: see the module's docstring."""
    if target.quantity not in POOLABLE or target.N < POOL_FROM_N:
        return False
    exprs = (_tested_expression(target), exact_expression(target.quantity, target.basis))
    return all(_constant_on_pooled_set(e, target.basis) for e in exprs)


def in_pooled_set(basis: str, omega: float) -> bool:
    scaled = omega if basis == "complex" else 2 * omega
    return omega != 0 and float(scaled).is_integer()


@dataclass(frozen=True)
class Place:
    pooled: bool
    omega: float | None = None


def places(target: Target, omegas: tuple[float, ...] | None = None) -> list[Place]:
    if omegas is not None:
        return [Place(False, float(w)) for w in omegas]
    if poolable(target):
        if target.claim_id:
            return [Place(True)]
        off = [w for w in campaign.OMEGAS if not in_pooled_set(target.basis, w)]
        return [Place(True)] + [Place(False, w) for w in off]
    return [Place(False, w) for w in campaign.OMEGAS]


def _values(target: Target, place: Place) -> tuple[float, float]:
    """The exact value and the value under test at the place (the pooled set: at omega = 1)."""
    omega = 1.0 if place.pooled else place.omega
    exact = campaign._value(exact_expression(target.quantity, target.basis), target.N, omega)
    return exact, campaign._value(_tested_expression(target), target.N, omega)


def _is_zero(gap: float, exact: float) -> bool:
    return abs(gap) <= 1e-12 * (1 + abs(exact))


@dataclass
class Simulation:
    """One simulation a plan runs: pooled (one basis) or point checks (the bases and frequencies asked for)."""

    pooled: bool
    N: int
    bases: tuple[str, ...]
    omegas: tuple[float, ...] = ()
    k: int = 0
    estimator: cv.Estimator = cv.DEFAULT
    pilot_runs: int = 0
    runs: int = MIN_RUNS
    cpu_per_run: float = 0.0
    pilot_cpu: float = 0.0
    coefficients: np.ndarray | None = None
    means: np.ndarray | None = None
    pilot: object = None
    decides: list = field(default_factory=list)  # what each target asked of ``runs``, for the plan's lines

    @property
    def label(self) -> str:
        if self.pooled:
            return f"N = {self.N}, {cv.where(self.bases[0], self.k)}, {self.estimator.label}"
        at = ", ".join(f"{w:g}" for w in self.omegas)
        return f"N = {self.N}, point checks ({', '.join(self.bases)}) at omega = {at}"


def _pilot_runs(values_per_run: float) -> int:
    return int(max(200, min(1000, _PILOT_WORK / values_per_run)))


def _sd(sim: Simulation, target: Target, place: Place) -> float:
    """Per-run standard deviation of the target's estimate at the place, from the pilot."""
    if sim.pooled:
        if target.quantity == "mean":
            return math.sqrt(float(sim.pilot.covariance[0, 0]))
        return cv.per_run_sd(sim.pilot, sim.estimator, sim.means, sim.coefficients)
    result = sim.pilot[target.basis]
    i = sim.omegas.index(place.omega)
    field_name = campaign.QUANTITIES[target.quantity][1]
    return float(getattr(result, field_name)[i]) * math.sqrt(result.runs)


@dataclass(frozen=True)
class Plan:
    targets: tuple[Target, ...]
    places: dict
    simulations: tuple[Simulation, ...]
    decisive: dict  # target -> the place its control sits at
    controls: dict  # target -> (name, value under test) of the control that must be rejected
    family: int
    z_crit: float
    seed: int

    @property
    def cpu_seconds(self) -> float:
        return sum(s.runs * s.cpu_per_run for s in self.simulations)


def _family_size(targets, target_places, pooled_sims) -> int:
    size = 0
    for t in targets:
        size += len(target_places[t]) * (2 if t.claim_id else 1) + 1
    for sim in pooled_sims:
        size += len(sim.estimator.controls) if sim.estimator.fitted else 0
    return size


def _run_pilot(sim: Simulation, seed: int) -> None:
    """The pilot's runs, timed (the known means are derived first, so their SymPy time is not counted per run)."""
    if sim.pooled:
        sim.means = cv.power_means(sim.bases[0], sim.N)
    start = time.process_time()
    if sim.pooled:
        sim.pilot = cv.simulate_powers(sim.bases[0], sim.N, sim.pilot_runs, seed, sim.k, role=cv.PILOT)
        sim.coefficients = cv.fit_coefficients(sim.pilot, sim.estimator)
    else:
        moments = simulate(sim.bases, sim.N, np.array(sim.omegas), sim.pilot_runs, seed, tag=POINT_PILOT_TAG)
        sim.pilot = {b: result_from_moments(b, sim.N, np.array(sim.omegas), sim.pilot_runs, seed, m)
                     for b, m in moments.items()}
    sim.pilot_cpu = time.process_time() - start
    sim.cpu_per_run = sim.pilot_cpu / sim.pilot_runs


def _requirements(t: Target, ps: list[Place], sims: dict, z_crit: float, resolution: float | None):
    """(runs needed, place, why) that sizes the target, and the place its control sits at."""
    rows = []
    for p in ps:
        sim = sims[_sim_key(t, p)]
        exact, tested = _values(t, p)
        rows.append((p, sim, exact, exact - tested, _sd(sim, t, p)))
    false = [r for r in rows if not _is_zero(r[3], r[2])]
    if false:  # decided where rejecting it is cheapest
        need = {r[0]: ((z_crit + campaign.POWER_MARGIN) * r[4] / abs(r[3])) ** 2 for r in false}
        place = min(need, key=need.get)
        return need[place], place, "rejects it"
    # holds at every place: the pooled set, else where the exact value is largest, carries the resolution
    main = next((r for r in rows if r[0].pooled), None) or max(rows, key=lambda r: abs(r[2]))
    if resolution is None:
        return 0.0, main[0], "holds"
    return (z_crit * main[4] / (resolution * _scale(main[2]))) ** 2, main[0], f"resolves {resolution:g}"


def _scale(exact: float) -> float:
    """What a relative resolution is relative to: |exact|, or 1 where the exact value is 0."""
    return abs(exact) if abs(exact) >= 1e-12 else 1.0


def _sim_key(t: Target, p: Place) -> tuple:
    return ("pooled", t.N, t.basis) if p.pooled else ("point", t.N)


def _simulations(target_places: dict, omegas) -> dict[tuple, Simulation]:
    sims: dict[tuple, Simulation] = {}
    for t, ps in target_places.items():
        for p in ps:
            if p.pooled:
                sims.setdefault(_sim_key(t, p), Simulation(True, t.N, (t.basis,), k=cv.values_per_run(t.N)))
                continue
            sim = sims.setdefault(_sim_key(t, p), Simulation(False, t.N, ()))
            sim.bases = tuple(b for b in derivations.BASES if b in sim.bases or b == t.basis)
            sim.omegas = tuple(w for w in (omegas or campaign.OMEGAS) if w in sim.omegas or w == p.omega)
    for key, sim in sims.items():
        if sim.pooled:
            # E[P] alone needs no controls: its plain pooled mean (the known-mean estimator's A_1) decides it
            estimated = {t.quantity for t, ps in target_places.items() if any(_sim_key(t, p) == key for p in ps)}
            sim.estimator = cv.KNOWN_MEAN if estimated == {"mean"} else cv.DEFAULT
            sim.pilot_runs = _pilot_runs(sim.N + 2 * sim.k)
        else:
            sim.pilot_runs = _pilot_runs(sim.N * len(sim.omegas) * len(sim.bases) * 4)
    return sims


def plan(targets: list[Target], seed: int = 0, omegas=None, resolution: float | None = None) -> Plan:
    """The simulations, their runs (from pilots), each target's control and the family for ``targets``."""
    seed = validation.check_seed(seed)
    if resolution is not None and not 0 < resolution < 1:
        raise validation.InvalidArgument(f"resolution={resolution!r} must be a number between 0 and 1 (relative)")
    omegas = None if omegas is None else tuple(float(w) for w in validation.check_omegas(omegas))
    target_places = {t: places(t, omegas) for t in targets}
    sims = _simulations(target_places, omegas)
    family = _family_size(targets, target_places, [s for s in sims.values() if s.pooled])
    z_crit = critical_z(family)
    for sim in sims.values():
        _run_pilot(sim, seed)
    decisive = {}
    for t, ps in target_places.items():
        need, place, why = _requirements(t, ps, sims, z_crit, resolution)
        sim = sims[_sim_key(t, place)]
        runs = int(min(MAX_RUNS, max(MIN_RUNS, math.ceil(campaign.SAFETY * need))))
        sim.runs = max(sim.runs, runs)
        sim.decides.append(f"{t.label}: {why} ({runs} runs)")
        decisive[t] = place
    controls = {}
    for t, place in decisive.items():
        exact, tested = _values(t, place)
        if not _is_zero(exact - tested, exact):
            controls[t] = (f"{t.label} mirrored about the exact value", 2 * exact - tested)
            continue
        sim = sims[_sim_key(t, place)]
        resolves = z_crit * _sd(sim, t, place) / math.sqrt(sim.runs)  # what the runs are expected to resolve
        controls[t] = (f"{t.label} moved by twice the planned resolution", exact + 2 * resolves)
    return Plan(tuple(targets), target_places, tuple(sims.values()), decisive, controls, family, z_crit, seed)


def cost_message(p: Plan, workers: int) -> list[str]:
    """What the plan will run and cost, one line per simulation (said before it runs)."""
    lines = []
    for sim in p.simulations:
        cpu = sim.runs * sim.cpu_per_run
        lines.append(f"plan: {sim.label}: {sim.runs} runs (pilot {sim.pilot_runs} runs), "
                     f"about {cpu:.3g} CPU-s ({cpu / max(workers, 1):.3g} s on {workers} worker"
                     f"{'s' if workers != 1 else ''})")
    return lines


def check_cost(p: Plan, max_cost: float, workers: int) -> None:
    total = p.cpu_seconds
    if not total <= max_cost:
        raise TooCostly(f"the plan needs about {total:.3g} CPU-s ({total / max(workers, 1) / 60:.3g} min on "
                        f"{workers} worker{'s' if workers != 1 else ''}), more than --max-cost {max_cost:g}; "
                        f"pass --max-cost {math.ceil(total * 1.2)} to run it")


@dataclass(frozen=True)
class TargetResult:
    checks: tuple[Check, ...]
    z_crit: float
    seed: int
    plan: Plan
    outcomes: tuple[tuple[str, int, str], ...]  # (target label, N, outcome)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)


def _run_simulation(sim: Simulation, seed: int, pool, progress) -> dict:
    if sim.pooled:
        main = cv.simulate_powers(sim.bases[0], sim.N, sim.runs, seed, sim.k, pool=pool, progress=progress)
        return {sim.bases[0]: cv.estimate(main, sim.estimator, sim.means, sim.coefficients, sim.bases[0], sim.N,
                                          sim.k, seed)}
    moments = simulate(sim.bases, sim.N, np.array(sim.omegas), sim.runs, seed, pool=pool, progress=progress)
    return {b: result_from_moments(b, sim.N, np.array(sim.omegas), sim.runs, seed, m) for b, m in moments.items()}


def _estimate(result, target: Target, place: Place) -> tuple[float, float]:
    field_name, se_name, _ = campaign.QUANTITIES[target.quantity]
    if place.pooled:
        return getattr(result, field_name), getattr(result, se_name)
    i = int(np.flatnonzero(result.omegas == place.omega)[0])
    return float(getattr(result, field_name)[i]), float(getattr(result, se_name)[i])


def _target_checks(t: Target, p: Plan, results: dict) -> list[Check]:
    checks = []
    label = campaign.QUANTITIES[t.quantity][2]
    for place in p.places[t]:
        result = results[_sim_key(t, place)][t.basis]
        exact, tested = _values(t, place)
        est, se = _estimate(result, t, place)
        se = campaign._se(se, exact)
        common = dict(quantity=t.quantity, basis=t.basis, N=t.N, omega=place.omega, exact=exact, estimate=est,
                      se=se, runs=result.runs, where=result.where if place.pooled else "")
        checks.append(Check("pooled" if place.pooled else "exact", label, tested=exact, **common))
        if t.claim_id:
            checks.append(Check("document", t.claim_id, tested=tested, expect="decide", **common))
        if place == p.decisive[t]:
            name, control = p.controls[t]
            checks.append(Check("control", name, tested=control, expect="fails", **common))
    return checks


def _control_mean_checks(sim: Simulation, result: cv.ControlVariateResult) -> list[Check]:
    """The known means the pooled estimator rests on, each against the run's plain mean of P^m."""
    checks = []
    for m in sim.estimator.controls if sim.estimator.fitted else ():
        exact = result.power_exact[m - 1]
        label = "E[P] (a control's known mean)" if m == 1 else f"E[P^{m}] (a control's known mean)"
        checks.append(Check("pooled", label, "mean" if m == 1 else f"moment_{m}", sim.bases[0], sim.N, None, exact,
                            exact, result.power_estimates[m - 1], campaign._se(result.power_se[m - 1], exact),
                            runs=result.runs, where=cv.where(sim.bases[0], sim.k)))
    return checks


def target_checks(t: Target, checks) -> list[Check]:
    """The checks of the target itself: the statement's (document group), or the closed form's."""
    return [c for c in checks if c.N == t.N and c.basis == t.basis and c.quantity == t.quantity
            and c.group in (("document",) if t.claim_id else ("pooled", "exact"))
            and c.label == (t.claim_id or campaign.QUANTITIES[t.quantity][2])]


def deciding_check(t: Target, p: Plan, checks) -> Check:
    """The target's check at the place that sized it (where its control sits)."""
    place = p.decisive[t]
    return next(c for c in target_checks(t, checks) if c.omega == place.omega and bool(c.where) == place.pooled)


def outcome(t: Target, checks: list[Check]) -> str:
    mine = target_checks(t, checks)
    if not all(c.ok for c in mine):
        return "NOT as expected"
    if any(c.rejected for c in mine):
        where = sorted({"pooled" if c.where else f"omega = {c.omega:g}" for c in mine if c.rejected})
        return "rejected (" + ", ".join(where) + ")"
    if any(c.expect == "unresolved" for c in mine):
        return "unresolved"
    return "holds"


def run_targets(targets: list[Target], seed: int = 0, omegas=None, resolution: float | None = None,
                workers: int = 1, scheduler: str | None = None, max_cost: float = DEFAULT_MAX_COST,
                on_plan=None, progress_for=None) -> TargetResult:
    """Plan ``targets`` from pilots, refuse a plan over ``max_cost`` CPU-seconds, run it, decide each check.

    ``on_plan(plan)`` is called before anything but the pilots runs; ``progress_for(simulation)`` may return
    a callable taking the runs done so far (a progress bar).  The result depends on neither, nor on
    ``workers`` or ``scheduler``.
    """
    workers = validation.check_workers(workers)
    p = plan(targets, seed, omegas, resolution)
    if on_plan is not None:
        on_plan(p)
    check_cost(p, max_cost, workers if scheduler is None else max(workers, 1))
    results = {}
    with cluster.executor(workers, scheduler) as pool:
        for sim in p.simulations:
            key = ("pooled", sim.N, sim.bases[0]) if sim.pooled else ("point", sim.N)
            results[key] = _run_simulation(sim, seed, pool, progress_for(sim) if progress_for else None)
    checks = [c for t in targets for c in _target_checks(t, p, results)]
    for sim in p.simulations:
        if sim.pooled:
            checks += _control_mean_checks(sim, results[("pooled", sim.N, sim.bases[0])][sim.bases[0]])
    assert len(checks) == p.family, (len(checks), p.family)
    checks = holm([campaign._decide(c, p.z_crit) for c in checks])
    return TargetResult(tuple(checks), p.z_crit, seed, p,
                        tuple((t.label, t.N, outcome(t, checks)) for t in targets))
