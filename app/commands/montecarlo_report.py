"""Text and JSON forms of a Monte Carlo campaign."""

from __future__ import annotations

import math

from whitenoise_verify.commands import columns
from whitenoise_verify.numeric.montecarlo.campaign import ALPHA, CampaignResult, Check

_OUTCOME = {
    ("holds", False): "ok",
    ("holds", True): "REJECTED",
    ("fails", True): "rejected, as it must be",
    ("fails", False): "NOT REJECTED",
    ("unresolved", False): "unresolved (too close to resolve)",
    ("unresolved", True): "rejected (more than was required)",
}


def outcome(check: Check) -> str:
    return _OUTCOME[(check.expect, check.rejected)]


_ZERO = 1e-30  # exact values this small are float64 images of an exact 0 (e.g. sinc(pi k) at k = 1000.0)


def _g(value: float | None) -> str:
    return "-" if value is None else "0" if abs(value) < _ZERO else f"{value:.6g}"


def _resolves(c: Check, z_crit: float) -> str:
    if abs(c.exact) < _ZERO:
        return f"resolves +-{z_crit * c.se:.2g}"
    return f"resolves {100 * c.resolution(z_crit):.2g}%"


def _omega(c: Check) -> str:
    return c.where if c.where else _g(c.omega)


_HEADER = (f"  {'check':<34} {'basis':<7} {'N':>5} {'omega':>8}  {'exact':<12} {'estimate +- SE':<24}"
           f"  {'z':>8}  {'resolves':<16} {'tested':<14} outcome")


def _row(c: Check, z_crit: float) -> str:
    tested = "" if c.tested == c.exact else _g(c.tested)
    estimate = f"{c.estimate:.6g} +- {c.se:.2g}"
    return (f"  {c.label:<34} {c.basis:<7} {c.N:>5} {_omega(c):>8}  {_g(c.exact):<12} {estimate:<24}"
            f"  {c.z:+8.2f}  {_resolves(c, z_crit):<16} {tested:<14} {outcome(c)}")


# Within columns.WIDTH a check takes two lines: where it is, then what was found.
_NARROW_HEADER = (f"  {'check':<34} {'basis':<7} {'N':>5} {'omega':>8}  exact\n"
                  f"      estimate +- SE, z, resolves, tested: outcome")


def _narrow_row(c: Check, z_crit: float, width: int) -> str:
    tested = "" if c.tested == c.exact else f", tested {_g(c.tested)}"
    where = f"  {c.label:<34} {c.basis:<7} {c.N:>5} {_omega(c):>8}  {_g(c.exact)}"
    found = (f"      {c.estimate:.6g} +- {c.se:.2g}, z = {c.z:+.2f}, {_resolves(c, z_crit)}{tested}: "
             f"{outcome(c)}")
    return f"{where}\n{found}"


_SECTIONS = (
    ("exact", "The rebuilt closed forms (each must hold)"),
    ("pooled", "Pooled over the frequencies where the value is the same (each must hold)"),
    ("document", "The document's statements (hold where exact, rejected where resolvably false)"),
    ("control", "Negative controls (each must be rejected)"),
    ("band", "Radial mean and anisotropy over a band, as measured in practice"),
    ("sphere", "The sphere: real spherical harmonics Y_l,m (Var P = 2 - (3 - kappa_lm)/N) and each degree's ring"),
    ("torus", "The 2D torus: rings of integer frequency vectors, K = 10 averaged periodograms"),
)


def text(result: CampaignResult, verbose: bool = False, width: int | None = columns.WIDTH) -> str:
    """The summary by group (and what stays unresolved); with ``verbose``, every check as a table too.

    Within ``width`` columns (None: one line per sentence and per check, however long).
    """
    lines = [_title(result)]
    if verbose:
        lines += _tables(result, width)
    lines += _levels(result)
    lines += ["", *summary_lines(result)]
    return "\n".join(columns.wrapped(part, width) for line in lines for part in line.split("\n"))


def _title(result: CampaignResult) -> str:
    return (f"Monte Carlo campaign: seed {result.seed}, --runs {result.base_runs} (pooled runs at N = 8, 64, 1024; "
            f"point checks at 16x that up to N = 8, 4x at N = 64, 1/4 at N = 1024), "
             f"{len(result.checks)} checks, Holm-Bonferroni at family-wise error {ALPHA:g} "
             f"(first critical |z| = {result.z_crit:.2f}); 'resolves' is the smallest relative deviation "
             f"from the exact value that the check would detect.")


def _tables(result: CampaignResult, width: int | None) -> list[str]:
    lines = []
    narrow = width is not None and len(_HEADER) > width
    for group, title in _SECTIONS:
        rows = [c for c in result.checks if c.group == group]
        lines += ["", f"{title}:", _NARROW_HEADER if narrow else _HEADER]
        lines += [_narrow_row(c, result.z_crit, width) if narrow else _row(c, result.z_crit) for c in rows]
    return lines


def _levels(result: CampaignResult) -> list[str]:
    band = result.band
    lines = ["", f"Band: N = {band['N']}, K = {band['K']}, integer frequencies {band['k_low']}..{band['k_high']}, "
                  f"{band['repetitions']} repetitions; anisotropy in dB:"]
    for c in (c for c in result.checks if c.group == "band" and c.label.startswith("anisotropy")):
        db = 10 * math.log10(c.estimate)
        se_db = 10 / math.log(10) * c.se / c.estimate
        lines.append(f"  {c.basis:<7} measured {db:.3f} +- {se_db:.3f} dB, exact {10 * math.log10(c.exact):.3f} dB, "
                     f"document {'-10' if c.basis == 'complex' else '-7'} dB")
    rings = {c.label.split(":")[0]: c for c in result.checks if c.group == "sphere" and "variance over m" in c.label}
    means = {c.label.split(":")[0]: c for c in result.checks if c.group == "sphere" and "radial mean" in c.label}
    if rings:
        lines += ["", "Sphere, per degree (ring of the 2l+1 modes), anisotropy = mean ring variance / mean^2 in dB:"]
        for degree, c in rings.items():
            measured = 10 * math.log10(c.estimate / means[degree].estimate ** 2)
            lines.append(f"  {degree}: measured {measured:.3f} dB, exact {10 * math.log10(c.exact):.3f} dB "
                         f"(K = 10; the 1D real basis' N -> oo level is -6.99 dB)")
    torus = [c for c in result.checks if c.group == "torus" and c.label.endswith("ring variance")]
    if torus:
        lines += ["", "Torus, per ring, anisotropy = mean ring variance / mean^2 in dB (document: -10 dB complex, "
                      "-7 dB real):"]
        means = {(c.basis, c.label.split(":")[0]): c for c in result.checks
                 if c.group == "torus" and c.label.endswith("radial mean")}
        for c in torus:
            m = means[(c.basis, c.label.split(":")[0])]
            lines.append(f"  {c.basis:<8} {c.label.split(':')[0]:<34} measured "
                         f"{10 * math.log10(c.estimate / m.estimate ** 2):.3f} dB, exact {10 * math.log10(c.exact):.3f} dB")
    return lines


_GROUP_ORDER = ("exact", "pooled", "document", "control", "band", "sphere", "torus")


def group_summary(result: CampaignResult) -> list[dict]:
    """Per group: checks, how many must hold, the worst |z| among them, must fail / rejected, unresolved."""
    rows = []
    for group in _GROUP_ORDER:
        checks = [c for c in result.checks if c.group == group]
        if not checks:
            continue
        true = [c for c in checks if c.expect == "holds"]
        false = [c for c in checks if c.expect == "fails"]
        rows.append({
            "group": group, "checks": len(checks), "must_hold": len(true),
            "worst_abs_z_of_true": max((abs(c.z) for c in true), default=None),
            "true_rejected": sum(c.rejected for c in true),
            "must_fail": len(false), "false_rejected": sum(c.rejected for c in false),
            "unresolved": sum(c.expect == "unresolved" for c in checks),
        })
    return rows


def _at_integer_omega(c: Check) -> bool:
    return bool(c.where) or (c.omega is not None and c.omega != 0 and float(c.omega).is_integer())


def document_rejected_at(result: CampaignResult, integer_omega: bool = False) -> dict[str, int | None]:
    """For each document statement: the smallest N at which a check of it is rejected (None: never);
    with ``integer_omega``, among its checks at nonzero integer omega (pooled ones included) only."""
    out: dict[str, int | None] = {}
    for c in result.checks:
        if c.group != "document" or (integer_omega and not _at_integer_omega(c)):
            continue
        out.setdefault(c.label, None)
        if c.rejected and (out[c.label] is None or c.N < out[c.label]):
            out[c.label] = c.N
    return out


def rejected_integer_N(result: CampaignResult) -> dict[str, list[int]]:
    """For each document statement, every N at which a check of it at nonzero integer omega is rejected."""
    out: dict[str, set] = {}
    for c in result.checks:
        if c.group == "document" and _at_integer_omega(c):
            out.setdefault(c.label, set())
            if c.rejected:
                out[c.label].add(c.N)
    return {k: sorted(v) for k, v in out.items()}


def runs_to_reject(result: CampaignResult, claim: str, n_samples: int) -> float | None:
    """Runs the pooled check of ``claim`` at N would need to be rejected with the campaign's margin."""
    for c in result.checks:
        if c.group == "document" and c.label == claim and c.N == n_samples and c.where:
            return c.runs_to_resolve(result.z_crit)
    return None


def variance_resolution(result: CampaignResult, n_samples: int = 64) -> dict[str, float]:
    """The relative resolution of the pooled Var P at N, per basis."""
    return {c.basis: c.resolution(result.z_crit) for c in result.checks
            if c.group == "pooled" and c.quantity == "variance" and c.N == n_samples}


def summary_lines(result: CampaignResult) -> list[str]:
    head = (f"  {'group':<9} {'checks':>6} {'must hold':>9} {'worst |z|':>9} {'must fail':>9} "
            f"{'rejected':>8} {'unresolved':>10}")
    lines = ["Summary by group (worst |z| among the statements that must hold; rejected among those that must "
             "fail):", head]
    for r in group_summary(result):
        worst = "-" if r["worst_abs_z_of_true"] is None else f"{r['worst_abs_z_of_true']:.2f}"
        lines.append(f"  {r['group']:<9} {r['checks']:>6} {r['must_hold']:>9} {worst:>9} {r['must_fail']:>9} "
                     f"{r['false_rejected']:>8} {r['unresolved']:>10}")
    controls = [c for c in result.checks if c.group == "control"]
    lines.append(f"Controls: {sum(c.rejected for c in controls)} of {len(controls)} rejected"
                 + ("" if all(c.rejected for c in controls) else
                    "; NOT rejected: " + ", ".join(c.label for c in controls if not c.rejected)))
    at = document_rejected_at(result)
    rejected = ", ".join(f"{k} at N = {n}" for k, n in at.items() if n is not None)
    never = ", ".join(k for k, n in at.items() if n is None)
    lines.append(f"Document statements, smallest N where rejected: {rejected}" + (f"; never: {never}" if never else ""))
    every = rejected_integer_N(result)
    lines.append("  at nonzero integer omega (pooled included), rejected at: " + "; ".join(
        f"{k} N = {', '.join(map(str, ns))}" for k, ns in every.items() if ns))
    resolution = variance_resolution(result)
    if resolution:
        lines.append("Var P at N = 64 (pooled) resolved to " + ", ".join(
            f"{100 * v:.2g} % ({b})" for b, v in sorted(resolution.items())))
    unresolved = [c for c in result.checks if c.expect == "unresolved"]
    if unresolved:
        where = {}
        for c in unresolved:
            where.setdefault(c.label, set()).add(c.N)
        lines.append(f"Unresolved ({len(unresolved)} checks whose gap is below what these runs resolve; "
                     "--verbose lists them): " + ", ".join(f"{k} at N = {', '.join(map(str, sorted(v)))}"
                                                          for k, v in where.items() if not k.startswith("the ")))
    need = runs_to_reject(result, "eq12", 1024)
    if need is not None:
        lines.append(f"Eq. 12 (Var = 1) at N = 1024, integer omega: its 1/N = 0.1 % gap needs about {need:.3g} "
                     f"pooled runs to be rejected (this run: {pooled_runs_of(result)}; see --scheduler)")
    bad = [c for c in result.checks if not c.ok]
    counts = {e: sum(1 for c in result.checks if c.expect == e) for e in ("holds", "fails", "unresolved")}
    lines.append(f"{counts['holds']} statements that must hold, {counts['fails']} that must be rejected, "
                 f"{counts['unresolved']} unresolved: " + ("all as expected" if not bad else
                                                         f"{len(bad)} NOT as expected"))
    return lines


def pooled_runs_of(result: CampaignResult) -> int:
    return max((c.runs for c in result.checks if c.group == "pooled"), default=0)


def as_json(result: CampaignResult) -> dict:
    return {
        "ok": result.ok, "seed": result.seed, "runs": result.base_runs, "alpha": ALPHA,
        "z_crit": result.z_crit, "band": result.band,
        "summary": group_summary(result),
        "document_rejected_at_N": document_rejected_at(result),
        "document_rejected_at_N_integer_omega": document_rejected_at(result, integer_omega=True),
        "document_rejected_N_integer_omega": rejected_integer_N(result),
        "variance_resolution_N64": variance_resolution(result),
        "eq12_runs_to_reject_at_N1024": runs_to_reject(result, "eq12", 1024),
        "checks": [check_json(c, result.z_crit) for c in result.checks],
    }


def check_json(c: Check, z_crit: float) -> dict:
    """One check as JSON: the same fields in the full campaign and in a targeted run."""
    return {"group": c.group, "label": c.label, "quantity": c.quantity, "basis": c.basis, "N": c.N,
            "omega": c.omega, "where": c.where, "runs": c.runs, "exact": c.exact, "tested": c.tested,
            "estimate": c.estimate, "se": c.se, "z": c.z, "p": c.p, "expect": c.expect, "rejected": c.rejected,
            "ok": c.ok, "resolution": c.resolution(z_crit), "runs_to_resolve": c.runs_to_resolve(z_crit),
            "outcome": outcome(c)}


# --- targeted runs (montecarlo --target) --------------------------------------------


def _plan_json(sim) -> dict:
    return {"kind": "pooled" if sim.pooled else "point", "N": sim.N, "bases": list(sim.bases),
            "omegas": list(sim.omegas), "k": sim.k if sim.pooled else None,
            "where": sim.label, "estimator": sim.estimator.label if sim.pooled else None,
            "coefficients": ([float(c) for c in sim.coefficients] if sim.pooled else None),
            "pilot_runs": sim.pilot_runs, "runs": sim.runs, "sized_by": list(sim.decides)}


def target_json(result, cost: dict) -> dict:
    """A targeted run: its targets and outcomes, the plan, what it cost, and every check as in the campaign."""
    plan = result.plan
    return {
        "ok": result.ok, "seed": result.seed, "alpha": ALPHA, "z_crit": result.z_crit, "family": plan.family,
        "targets": [{"target": t.text, "label": t.label, "N": t.N, "basis": t.basis, "quantity": t.quantity,
                     "outcome": o, "places": ["pooled" if p.pooled else p.omega for p in plan.places[t]]}
                    for t, (_, _, o) in zip(plan.targets, result.outcomes)],
        "plan": [_plan_json(s) for s in plan.simulations],
        "summary": group_summary(result),
        "cost": {**cost, "predicted_cpu_s": plan.cpu_seconds,
                 "pilot_cpu_s": sum(s.pilot_cpu for s in plan.simulations)},
        "checks": [check_json(c, result.z_crit) for c in result.checks],
    }


def target_text(result, cost: dict, verbose: bool = False) -> str:
    """One line per target (its outcome and the check that decided it); ``verbose``: every check."""
    from whitenoise_verify.numeric.montecarlo.targets import deciding_check

    plan = result.plan
    lines = [f"Targeted Monte Carlo run: seed {result.seed}, {len(result.checks)} checks, Holm-Bonferroni at "
             f"family-wise error {ALPHA:g} (first critical |z| = {result.z_crit:.2f})."]
    for t, (label, n, o) in zip(plan.targets, result.outcomes):
        c = deciding_check(t, plan, result.checks)
        lines.append(f"  {label} at N = {n}: {o}")
        lines.append(f"    {c.where or f'omega = {c.omega:g}'}: exact {_g(c.exact)}, tested {_g(c.tested)}, "
                     f"estimate {c.estimate:.7g} +- {c.se:.2g} ({c.runs} runs), z = {c.z:+.2f}, "
                     f"{_resolves(c, result.z_crit)}")
    if verbose:
        lines += ["", _HEADER] + [_row(c, result.z_crit) for c in result.checks]
    controls = [c for c in result.checks if c.group == "control"]
    bad = [c for c in result.checks if not c.ok]
    lines.append(f"Controls: {sum(c.rejected for c in controls)} of {len(controls)} rejected; "
                 + ("all checks as expected" if not bad else f"{len(bad)} NOT as expected: "
                    + ", ".join(f"{c.label} ({c.basis}, N = {c.N})" for c in bad[:3])))
    lines.append(f"Cost: {cost['cpu_s']:.1f} CPU-s ({cost['cpu_counted']}), {cost['wall_s']:.1f} s wall; "
                 f"predicted {plan.cpu_seconds:.3g} CPU-s for the runs, after pilots of "
                 f"{sum(s.pilot_cpu for s in plan.simulations):.3g} CPU-s")
    return "\n".join(lines)
