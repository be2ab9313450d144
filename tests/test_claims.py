"""Every claim gets its recorded verdict, and the checker rejects what is false."""

import dataclasses

import pytest
import sympy as sp

from whitenoise_verify.derivations import VERDICTS, N, check, claims, omega, sets
from whitenoise_verify.derivations.claims import DuplicateClaim, _registry
from whitenoise_verify.derivations.claims.notation import A_r, REAL, Var_P, COMPLEX
from whitenoise_verify.derivations.identities import vanishes_off_zero
from whitenoise_verify.derivations.report import expected_verdicts

CLAIMS = {c.id: c for c in claims()}
REQUIRED = ["eq1", "base_R1", "eq5", "eq6", "eq7", "eq8", "eq10", "eq11", "eq12", "eq13", "eq16",
            "eq17", "eq18", "eq19", "runs_inverse_K_complex", "runs_K10_real", "runs_K10_real_dB",
            "runs_K10_complex", "runs_K10_complex_dB", "abstract_twice"]


def test_every_required_claim_is_registered():
    assert set(REQUIRED) <= set(CLAIMS)


def test_expectations_cover_exactly_the_registry():
    assert set(expected_verdicts()) == set(CLAIMS)


@pytest.mark.parametrize("claim_id", list(CLAIMS))
def test_verdict_is_the_recorded_one(claim_id):
    verdict = check(CLAIMS[claim_id])
    record = expected_verdicts()[claim_id]
    assert verdict.verdict in VERDICTS
    assert verdict.verdict == record["verdict"], verdict.reason
    assert verdict.holds_on == record["condition"]
    assert sets.as_json(verdict.holds_exactly_on) == record["holds_exactly_on"]


@pytest.mark.parametrize("claim_id", [c for c in CLAIMS if CLAIMS[c].statement.has(omega) or c.startswith("eq")])
def test_rebuilt_statement_is_an_identity(claim_id):
    """What the table shows as the exact form must itself hold, for every omega != 0."""
    claim = CLAIMS[claim_id]
    rebuilt = claim.rebuilt()
    difference = claim.exact(rebuilt.lhs) - claim.exact(rebuilt.rhs)
    if claim_id == "eq13":
        assert sp.expand(difference) == 0
    else:
        assert vanishes_off_zero(difference)


def test_registry_refuses_a_repeated_id():
    with pytest.raises(DuplicateClaim, match="eq6"):
        _registry((CLAIMS["eq6"],), (CLAIMS["eq6"],))


def _mutated(claim_id, **changes):
    return dataclasses.replace(CLAIMS[claim_id], **changes)


# Statements the document does not make, each with the verdict the checker must give.
# They show that every verdict can be reached and that false statements are rejected.
MUTANTS = [
    ("eq1 with the sign right", _mutated("eq1", statement=sp.Eq(CLAIMS["eq1"].statement.lhs,
        sp.expand_complex(CLAIMS["eq1"].statement.lhs))), "exact"),
    # Both sides vanish at integer omega, so a wrong factor still holds there, and only there.
    ("Eq. 6 with N - 2", _mutated("eq6", statement=sp.Eq(CLAIMS["eq6"].statement.lhs,
        2 * (N - 2) * sp.sin(sp.pi * omega) ** 2 / (N * (sp.pi * omega) ** 2))), "exact under condition"),
    ("Eq. 6 with cos for sin", _mutated("eq6", statement=sp.Eq(CLAIMS["eq6"].statement.lhs,
        2 * (N - 1) * sp.cos(sp.pi * omega) ** 2 / (N * (sp.pi * omega) ** 2))), "exact under condition"),
    # At omega = 0 sinc is 1, so the decay-free residual holds there and nowhere else.
    ("Eq. 6 without its omega decay", _mutated("eq6", statement=sp.Eq(
        CLAIMS["eq6"].statement.lhs, 2 * (N - 1) / N)), "exact under condition"),
    # Eq. 11 is stated for sufficiently large omega: a value that is wrong even there is false as written.
    ("Eq. 11 with 2 + 1/N", _mutated("eq11", statement=sp.Eq(CLAIMS["eq11"].statement.lhs, 2 + 1 / N)),
     "false as written"),
    ("Eq. 11 with 2/N for 1/N", _mutated("eq11", statement=sp.Eq(CLAIMS["eq11"].statement.lhs, 2 - 2 / N)),
     "false as written"),
    ("Eq. 11 with 2 + 1/N, no stated domain", _mutated("eq11", stated_domain=None, statement=sp.Eq(
        CLAIMS["eq11"].statement.lhs, 2 + 1 / N)), "asymptotic only"),
    ("Eq. 12 corrected to 1 - 1/N", _mutated("eq12", statement=sp.Eq(Var_P(COMPLEX), 1 - 1 / N)),
     "exact under condition"),
    # Var P = 0 at omega = 0 (P = N there), so 1/N is right there as N -> oo, and nowhere exactly.
    ("Eq. 12 at 1/N", _mutated("eq12", statement=sp.Eq(Var_P(COMPLEX), 1 / N)), "asymptotic only"),
    ("Eq. 12 at 1 + 1/N", _mutated("eq12", statement=sp.Eq(Var_P(COMPLEX), 1 + 1 / N)), "asymptotic only"),
    ("Eq. 12 at 2", _mutated("eq12", statement=sp.Eq(Var_P(COMPLEX), 2)), "false as written"),
    ("Eq. 19 taken as 3", _mutated("eq19", statement=sp.Eq(Var_P(REAL), 3)), "false as written"),
    ("Eq. 13 with every inner product 1", _mutated("eq13", statement=sp.Eq(CLAIMS["eq13"].statement.lhs, 1)),
     "false as written"),
    ("-8 dB for the real basis", _mutated("runs_K10_real_dB", statement=sp.Eq(
        CLAIMS["runs_K10_real_dB"].statement.lhs, -8)), "false as written"),
    ("anisotropy ~ 1/K^2", _mutated("runs_inverse_K_real", statement=sp.Eq(
        A_r(REAL, sp.Symbol("K", integer=True, positive=True)),
        A_r(REAL, 1) / sp.Symbol("K", integer=True, positive=True) ** 2)), "exact under condition"),
    ("three times as much", _mutated("abstract_twice", statement=sp.Eq(
        CLAIMS["abstract_twice"].statement.lhs, 3 * CLAIMS["abstract_twice"].statement.rhs / 2)),
     "exact under condition"),  # both anisotropies are 0 at omega = 0, and only there do they agree exactly
]


@pytest.mark.parametrize("label,claim,verdict", MUTANTS, ids=[m[0] for m in MUTANTS])
def test_checker_gives_mutants_their_verdict(label, claim, verdict):
    assert check(claim).verdict == verdict, check(claim).reason


def test_every_verdict_is_reachable():
    reached = {check(c).verdict for c in CLAIMS.values()} | {v for _, _, v in MUTANTS}
    assert reached == set(VERDICTS)


def test_false_verdict_names_a_failing_point():
    assert "omega = 3/10" in check(CLAIMS["eq8"]).reason
    assert "undefined (0/0)" in check(CLAIMS["eq6"]).reason


def test_degenerate_mutants_hold_only_at_zero():
    """The mutants that survive at omega = 0 do so because both sides vanish there (P = N, Var 0).

    For every N at once they hold only there; Eq. 6 without its omega decay also holds at N = 1
    (its residual has the factor N - 1), at every omega.
    """
    for label, claim, verdict in MUTANTS:
        if label in ("anisotropy ~ 1/K^2", "three times as much", "Eq. 6 without its omega decay"):
            every_N = [a for a in check(claim).holds_exactly_on if a.n.kind == "all" and a.complete]
            assert [a.elements for a in every_N] == [(sets.ZERO,)], label
    decay = dict((m[0], m[1]) for m in MUTANTS)["Eq. 6 without its omega decay"]
    assert check(decay).holds_on == "N = 1 (omega any real); or omega = 0"
    assert check(dict((m[0], m[1]) for m in MUTANTS)["Eq. 6 with cos for sin"]).holds_on == (
        "omega != 0, N = 1; or 4 omega an odd integer")
