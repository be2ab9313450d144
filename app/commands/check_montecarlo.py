"""``check --montecarlo``: seeded z-tests of a user's statement inside and outside the set where it holds.

A statement about one quantity with a Monte Carlo estimate (E[P], E[P^2], Var P,
Delta_R, Delta_S), entering linearly (a Q + b = 0), fixes at each point the value Q
must take; that value is z-tested against the estimate from ``numeric.monte_carlo``
at N samples, as the campaign does: each test must not reject where the exact
statement holds, must reject where the difference is resolvable (more than the
critical z plus 5 standard errors), and is reported as unresolved in between; the
few tests form one Holm-Bonferroni family at the campaign's family-wise error rate.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from fractions import Fraction
from statistics import NormalDist

import sympy as sp

from whitenoise_verify.derivations import sets
from whitenoise_verify.derivations.claims.notation import A_r, E_P, E_P2, E_avg, R_m, S_m, Var_P
from whitenoise_verify.derivations.model import N, omega
from whitenoise_verify.derivations.statements.vocabulary import DELTA_R, DELTA_S

_FIELDS = {E_P: ("mean", "E[P]"), E_P2: ("second_moment", "E[P^2]"), Var_P: ("variance", "Var P"),
           DELTA_R: ("residual_R", "Delta_R"), DELTA_S: ("residual_S", "Delta_S")}
_PLACEHOLDERS = (E_P, E_P2, Var_P, A_r, E_avg, R_m, S_m)
# Points tried outside the set where the statement holds exactly (one inside it is picked too).
_OUTSIDE = (0.3, 0.5, 1.25, 2.0)


@dataclass(frozen=True)
class Tests:
    checks: tuple
    note: str
    z_crit: float | None = None
    not_run: str | None = None  # why there is no test for the statement; None when there are tests

    @classmethod
    def none(cls, why: str) -> "Tests":
        return cls((), f"not run: {why}", not_run=why)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks)

    def text(self) -> str:
        lines = [f"Monte Carlo {self.note}"]
        for c in self.checks:
            outcome = "rejected" if c.rejected else "not rejected"
            agrees = "as it must" if c.ok else "CONTRADICTS the verdict"
            lines.append(f"  {c.label}: exact {c.exact:.6g}, statement says {c.tested:.6g}, estimate "
                         f"{c.estimate:.6g} +- {c.se:.2g}, z = {c.z:+.2f}: {outcome} (expected: {c.expect}), {agrees}")
        return "\n".join(lines)

    def as_json(self) -> dict:
        checks = [{**asdict(c), "z": c.z, "p": c.p, "ok": c.ok} for c in self.checks]
        return {"note": self.note, "ran": self.not_run is None, "z_crit": self.z_crit, "ok": self.ok,
                "checks": checks}


def _quantity(claim) -> tuple[sp.Expr, sp.Expr, sp.Expr] | str:
    """(Q, a, b) with the printed difference a Q + b, Q the one estimable quantity; else why there is none."""
    d = sp.expand(claim.statement.lhs - claim.statement.rhs)
    found = {f for f in d.atoms(sp.Function) if f.func in _FIELDS} | {s for s in (DELTA_R, DELTA_S) if d.has(s)}
    others = {f for f in d.atoms(sp.Function) if f.func in _PLACEHOLDERS} - found
    if len(found) != 1 or others:
        return "needs exactly one of E[P], E[P^2], Var[P], Delta_R, Delta_S and no other quantity in the statement"
    q = found.pop()
    x = sp.Dummy("q")
    linear = d.subs(q, x)
    if sp.diff(linear, x, 2) != 0 or linear.free_symbols - {x, N, omega}:
        return "needs the quantity to enter linearly, in N and omega only"
    return q, sp.diff(linear, x), linear.subs(x, 0)


def _field(q) -> tuple[str, str]:
    return _FIELDS[q if isinstance(q, sp.Symbol) else q.func]


def _in_set(w: float, holds_exactly_on) -> bool:
    """Whether omega = w (read as the rational it is written as) lies in the machine-readable set."""
    return sets.member(sets.from_json(holds_exactly_on), (Fraction(str(w)),))


def _points(outcome) -> list[float]:
    inside = [w for w in (2.0, 1.5, 1.25, 0.3, 1.75) if _in_set(w, outcome.holds_exactly_on)][:1]
    outside = [w for w in _OUTSIDE if not _in_set(w, outcome.holds_exactly_on)][:2]
    return sorted(set(inside + outside))


ANNOUNCE_SECONDS = 10.0  # a run expected to take longer says so, with its estimate, before going on


def _simulated(basis: str, n_samples: int, omegas, runs: int, seed: int):
    """monte_carlo's result, with a progress bar (stderr) and, for a long run, its estimated time said first."""
    import sys
    import time

    from tqdm import tqdm

    from whitenoise_verify.numeric.montecarlo.cluster import cpu_count
    from whitenoise_verify.numeric.montecarlo.simulation import result_from_moments, simulate

    start, done, first, said = time.perf_counter(), [0], [], []

    def progress(runs_done: int) -> None:
        bar.update(runs_done)  # (a disabled bar, off a terminal, counts nothing)
        done[0] += runs_done
        now = time.perf_counter()
        if not first:  # the rate is measured from the first result on, past the workers' start-up
            first.append((now, done[0]))
            return
        (_, d0), elapsed = first[0], now - first[0][0]
        if not said and done[0] < runs and elapsed > 0.5:
            estimate = now - start + (runs - done[0]) * elapsed / (done[0] - d0)
            said.append(estimate)
            if estimate > ANNOUNCE_SECONDS:
                print(f"whitenoise-verify: --montecarlo with --runs {runs} at N = {n_samples}: about "
                      f"{estimate:.0f} s in all (from the rate of the first {done[0]} runs)", file=sys.stderr,
                      flush=True)

    with tqdm(total=runs, unit="run", unit_scale=True, file=sys.stderr, desc="check --montecarlo", delay=1.0,
              disable=None) as bar:
        moments = simulate((basis,), n_samples, omegas, runs, seed, workers=min(2, cpu_count()),
                           progress=progress)[basis]
    return result_from_moments(basis, n_samples, omegas, runs, seed, moments)


def montecarlo_tests(claim, outcome, basis: str, n_samples: int, runs: int, seed: int) -> Tests:
    import numpy as np

    from whitenoise_verify.numeric.montecarlo.campaign import ALPHA, POWER_MARGIN, Check, holm

    if outcome.torus:
        return Tests.none("torus statements have no Monte Carlo test here (the campaign tests the torus)")
    found = _quantity(claim)
    if isinstance(found, str):
        return Tests.none(f"the Monte Carlo test {found}")
    q, a, b = found
    field, label = _field(q)
    points = _points(outcome)
    result = _simulated(basis, n_samples, np.array(points), runs, seed)
    z_crit = -NormalDist().inv_cdf(ALPHA / len(points) / 2)
    exact_q = claim.exact(q)
    checks = []
    for i, w in enumerate(points):
        at = {N: n_samples, omega: sp.Rational(str(w))}
        a0 = float(sp.N(a.subs(at), 30))
        if a0 == 0:
            continue
        tested = -float(sp.N(b.subs(at), 30)) / a0
        exact = float(sp.N(exact_q.subs(at), 30))
        se = float(np.hypot(getattr(result, field + "_se")[i], 1e-12 * (1 + abs(exact))))
        gap = abs(exact - tested)
        expect = ("holds" if gap <= 1e-12 * (1 + abs(exact))
                  else "fails" if gap >= (z_crit + POWER_MARGIN) * se else "unresolved")
        checks.append(Check("check", f"{label} at N = {n_samples}, omega = {w:g}", field, basis, n_samples,
                            w, exact, tested, float(getattr(result, field)[i]), se, expect=expect))
    if not checks:
        return Tests.none(f"the statement fixes {label} at none of the points tried (omega = "
                          f"{', '.join(f'{w:g}' for w in points)})")
    checks = holm(checks)
    note = (f"({runs} runs of N = {n_samples}, {basis} basis, seed {seed}; {label} z-tested against the value "
            f"the statement gives it; Holm-Bonferroni over {len(checks)} tests at family-wise error rate "
            f"{ALPHA:g}, critical |z| {z_crit:.2f}):")
    return Tests(tuple(checks), note, z_crit)
