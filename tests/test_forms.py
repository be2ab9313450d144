"""The rebuilt statements as people write them: proved equal to the expanded forms, and short."""

import re
from pathlib import Path

import pytest
import sympy as sp

from whitenoise_verify.derivations import N, claims, forms, omega, power_variance
from whitenoise_verify.derivations.latex_document import term_count_table, written_forms
from whitenoise_verify.derivations.torus import omega1

DOCS = Path(__file__).resolve().parent.parent / "docs" / "latex.md"


@pytest.fixture(scope="module")
def written():
    return written_forms()


def _s(k, w=omega):
    return sp.sinc(k * sp.pi * w)


def test_the_derived_relations_are_identities_and_hold_the_double_angle_one():
    atoms = tuple(_s(k) for k in (1, 2, 4, 6, 8))
    found = forms.relations(atoms)
    assert found and all(forms.relation_proved(r) for r in found)
    # An independent reference, by hand: sin 2a sin 6a = (cos 4a - cos 8a)/2 and cos 2x = 1 - 2 sin^2 x
    # give 3 s_2 s_6 = 4 s_4^2 - s_2^2; it lies in the ideal the elimination found.
    reference = 3 * _s(2) * _s(6) - 4 * _s(4) ** 2 + _s(2) ** 2
    basis = sp.groebner(found, *atoms, order="grevlex")
    assert basis.reduce(sp.expand(reference))[1] == 0
    assert basis.reduce(sp.expand(reference + _s(8)))[1] != 0
    # The complex basis' s_1, s_2 are algebraically independent: no relation may be invented.
    assert forms.relations((_s(1), _s(2))) == ()


def test_a_wrong_relation_or_form_is_not_proved():
    assert not forms.relation_proved(3 * _s(2) * _s(6) - 4 * _s(4) ** 2)
    form = forms.written(power_variance("real"))
    assert not forms.proved_equal(form, power_variance("real") + _s(8) / N)
    assert not forms.proved_equal(form, power_variance("real").subs(N, N + 1))


@pytest.mark.slow
def test_every_printed_form_is_proved_equal_to_the_rebuilt_one(written):
    """The printed forms (the cached ones that `latex` prints), each proved by identities' decision procedure."""
    for claim in claims():
        rebuilt = claim.rebuilt()
        lhs, rhs = written[claim.id]
        assert forms.proved_equal(rhs, rebuilt.rhs, claim.components), claim.id
        assert forms.proved_equal(lhs, rebuilt.lhs, claim.components), claim.id


def test_eq19_is_the_documents_terms_plus_the_residual_grouped_by_N(written):
    _, rhs = written["eq19"]
    terms = forms.form_terms(rhs)
    assert len(terms) <= 8
    head = [t for t in terms if not forms.sinc_atoms(forms.value(t))]
    assert sp.expand(sum(head) - (2 - sp.Rational(3, 2) / N)) == 0
    powers = []
    for t in terms:
        if t in head:
            continue
        coefficient, power = forms.value(t).as_independent(N, as_Add=False)
        assert not coefficient.has(N), t
        powers.append(sp.degree(power, N) if power.is_polynomial(N) else -sp.degree(1 / power, N))
    assert len(powers) == len(set(powers)) == 3  # one term per power: N, 1, 1/N
    assert forms.form_size(rhs) < forms.expanded_terms(power_variance("real")) == 18


def test_no_printed_form_is_longer_than_the_expanded_one(written):
    for claim in claims():
        expanded = forms.expanded_terms(claim.rebuilt().rhs)
        assert forms.form_size(written[claim.id][1]) <= expanded + 2, claim.id  # +2: a factor such as (N - 1)


def test_seams_omega_zero_and_N_one_keep_their_values(written):
    for claim_id in ("eq19", "eq12", "eq16_mean", "torus_cos_cos_is_the_theorem"):
        claim = next(c for c in claims() if c.id == claim_id)
        rebuilt, (_, rhs) = claim.rebuilt().rhs, written[claim_id]
        for point in ({N: 1}, {N: 3}):
            at = {**point, **{c: 0 for c in claim.components}}
            assert sp.simplify(forms.value(rhs).subs(at) - rebuilt.subs(at)) == 0, (claim_id, point)
            half = {**point, **{c: sp.Rational(1, 2) for c in claim.components}}
            assert abs(sp.N(forms.value(rhs).subs(half) - rebuilt.subs(half), 30)) < 1e-25


def test_the_torus_proof_splits_by_the_second_frequency():
    d_ok = _s(2, omega1) ** 2 * _s(2) - _s(2) * _s(2, omega1) ** 2
    assert forms.proved_equal(d_ok, 0, (omega1, omega)) is True
    assert not forms.proved_equal(_s(2, omega1) * _s(4), 0, (omega1, omega))


def test_the_docs_term_count_table_is_the_computed_one(written):
    table = term_count_table(written)
    assert table in DOCS.read_text(), "docs/latex.md: paste the output of latex_document.term_count_table()"
    row = next(line for line in table.splitlines() if line.startswith("| `eq19` "))
    before, top, after = (int(x) for x in re.findall(r"\| (\d+) ", row)[:3])
    assert before == 18 and top <= 8 and after < before
