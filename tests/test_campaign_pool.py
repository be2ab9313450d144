"""A pooled check tests a statement only where the statement gives one value on every pooled frequency."""

import math

import pytest

from whitenoise_verify.numeric.montecarlo import campaign


def test_the_same_mean_is_not_pooled_over_half_integers_where_the_complex_mean_is_not_1():
    # independent reference: E[P] complex at omega = 1/2 is 1 + (N - 1) sinc^2(pi/2) = 1 + (N - 1) 4/pi^2
    n = 64
    assert campaign._value(campaign._printed("abstract_same_mean"), n, 0.5) == \
        pytest.approx(1 + (n - 1) * 4 / math.pi**2, rel=1e-12)
    assert not campaign._same_on_the_pool("abstract_same_mean", "real", n)


def test_the_statements_whose_value_is_one_number_on_the_pool_are_pooled():
    for claim_id, basis, _ in campaign.POOLED_DOCUMENT:
        if claim_id != "abstract_same_mean":
            assert campaign._same_on_the_pool(claim_id, basis, 64), claim_id


def test_pooled_document_checks_leave_out_what_the_pool_cannot_test():
    class Pooled:  # the fields the checks read, at the exact values (no runs needed)
        def __init__(self, basis, n):
            for q, (field, se_field, _) in campaign.QUANTITIES.items():
                setattr(self, field, campaign._value(campaign.exact_expression(q, basis), n, 1.0))
                setattr(self, se_field, 1e-3)
            self.runs, self.where = 10, "pooled"

    checks = campaign._pooled_checks({b: Pooled(b, 64) for b in ("complex", "real")}, 64)
    documents = {c.label for c in checks if c.group == "document"}
    assert "abstract_same_mean" not in documents and {"eq12", "eq19", "eq16_mean"} <= documents
