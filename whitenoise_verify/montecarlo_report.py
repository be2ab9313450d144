"""Text and JSON forms of a Monte Carlo campaign."""

from __future__ import annotations

import math

from numeric.campaign import ALPHA, CampaignResult, Check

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


def _row(c: Check, z_crit: float) -> str:
    where = f"{c.basis:<7} {c.N:>5} {_g(c.omega):>8}"
    tested = "" if c.tested == c.exact else f"  tested {_g(c.tested)}"
    return (f"  {c.label:<34} {where}  exact {_g(c.exact):<12} est {c.estimate:.6g} +- {c.se:.2g}"
            f"  z {c.z:+8.2f}  {_resolves(c, z_crit)}{tested}  {outcome(c)}")


_SECTIONS = (
    ("exact", "The rebuilt closed forms (each must hold)"),
    ("document", "The document's statements (hold where exact, rejected where resolvably false)"),
    ("control", "Negative controls (each must be rejected)"),
    ("band", "Radial mean and anisotropy over a band, as measured in practice"),
    ("sphere", "The sphere: real spherical harmonics Y_l,m (Var P = 2 - (3 - kappa_lm)/N) and each degree's ring"),
    ("torus", "The 2D torus: rings of integer frequency vectors, K = 10 averaged periodograms"),
)


def text(result: CampaignResult) -> str:
    lines = [f"Monte Carlo campaign: seed {result.seed}, {result.base_runs} runs at N >= 1024 (more at small N), "
             f"{len(result.checks)} checks, Holm-Bonferroni at family-wise error {ALPHA:g} "
             f"(first critical |z| = {result.z_crit:.2f}); 'resolves' is the smallest relative deviation "
             f"from the exact value that the check would detect."]
    for group, title in _SECTIONS:
        rows = [c for c in result.checks if c.group == group]
        lines += ["", f"{title}:"]
        lines += [_row(c, result.z_crit) for c in rows]
    band = result.band
    lines += ["", f"Band: N = {band['N']}, K = {band['K']}, integer frequencies {band['k_low']}..{band['k_high']}, "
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
    bad = [c for c in result.checks if not c.ok]
    counts = {e: sum(1 for c in result.checks if c.expect == e) for e in ("holds", "fails", "unresolved")}
    lines += ["", f"{counts['holds']} statements that must hold, {counts['fails']} that must be rejected, "
                  f"{counts['unresolved']} unresolved: " + ("all as expected" if not bad else
                                                              f"{len(bad)} NOT as expected")]
    return "\n".join(lines)


def as_json(result: CampaignResult) -> dict:
    return {
        "ok": result.ok, "seed": result.seed, "runs": result.base_runs, "alpha": ALPHA,
        "z_crit": result.z_crit, "band": result.band,
        "checks": [
            {"group": c.group, "label": c.label, "quantity": c.quantity, "basis": c.basis, "N": c.N,
             "omega": c.omega, "exact": c.exact, "tested": c.tested, "estimate": c.estimate, "se": c.se,
             "z": c.z, "p": c.p, "expect": c.expect, "rejected": c.rejected, "ok": c.ok,
             "resolution": c.resolution(result.z_crit), "outcome": outcome(c)}
            for c in result.checks
        ],
    }
