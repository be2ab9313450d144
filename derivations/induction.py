"""Route 1: the document's induction over samples, derived by SymPy.

One generic engine serves both bases and both moments.  For a sum G_m of m i.i.d.
terms f and a multi-index ``order`` (``(a, b)`` for E[G^a conj(G)^b] with the complex
basis, ``(p,)`` for E[G^p] with the real one), adding one term gives

    E[(G + f)^order] = sum_idx  binom(order, idx) E[f^(order - idx)] E[G^idx]

(the document's "integrating over dx_1").  The term idx = order is E[G^order] itself,
so the moment grows by a step made of strictly lower moments; solving lower orders
first and summing the steps from the base case E[G_0^order] = [order = 0] gives every
moment as a closed form in m.

The document's R^n and S^n are these moments with its fixed prefactors 1/N and 1/N^2:
R(n; N) = E|G_n|^2 / N, S(n; N) = E|G_n|^4 / N^2.  ``document_step`` splits each step
into the terms the document prints and a residual Delta, which is exact.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cache
from typing import Callable

import sympy as sp

from whitenoise_verify.derivations.errors import check_basis, check_moment
from whitenoise_verify.derivations.model import N, n, omega, one_sample_moment

Order = tuple[int, ...]
OneTermMoment = Callable[[Order], sp.Expr]

_k = sp.Dummy("k", integer=True, positive=True)


def _lower_indices(order: Order) -> list[Order]:
    """Every multi-index below ``order`` (componentwise), lowest total degree first."""
    indices = itertools.product(*(range(a + 1) for a in order))
    return sorted((idx for idx in indices if idx != order), key=lambda idx: (sum(idx), idx))


def step_coefficient(order: Order, idx: Order, term_moment: OneTermMoment) -> sp.Expr:
    """The coefficient of E[G^idx] in E[(G + f)^order]: binom(order, idx) E[f^(order - idx)]."""
    multiplicity = math.prod(math.comb(a, i) for a, i in zip(order, idx))
    return multiplicity * term_moment(tuple(a - i for a, i in zip(order, idx)))


def moment_step(order: Order, term_moment: OneTermMoment, lower: Callable[[Order], sp.Expr]) -> sp.Expr:
    """E[(G + f)^order] - E[G^order], with E[G^idx] supplied by ``lower(idx)``."""
    return sum((step_coefficient(order, idx, term_moment) * lower(idx) for idx in _lower_indices(order)),
               sp.Integer(0))


def moments_of_sum(order: Order, term_moment: OneTermMoment, count: sp.Symbol = n) -> dict[Order, sp.Expr]:
    """Closed forms of E[G_count^idx] for every idx <= order, G_count a sum of i.i.d. terms.

    Each moment is the sum of its steps from the base case G_0 = 0, the lower moments
    in each step having been solved already.
    """
    solved: dict[Order, sp.Expr] = {tuple(0 for _ in order): sp.Integer(1)}
    for idx in sorted(_lower_indices(order) + [order], key=lambda i: (sum(i), i)):
        if sum(idx) == 0:
            continue
        increment = moment_step(idx, term_moment, lambda j: solved[j].subs(count, _k - 1))
        solved[idx] = _sum_polynomial(increment, count)
    return solved


@cache
def _power_sum(power: int, count: sp.Symbol) -> sp.Expr:
    """sum_{k=1}^{count} k^power, by SymPy's summation (Faulhaber's formula)."""
    return sp.expand(sp.summation(_k**power, (_k, 1, count)))


def _sum_polynomial(increment: sp.Expr, count: sp.Symbol) -> sp.Expr:
    """sum_{k=1}^{count} increment(k) for a polynomial in k, one power sum at a time."""
    poly = sp.Poly(sp.expand(increment), _k)
    return sp.expand(sum(c * _power_sum(p, count) for (p,), c in poly.terms()))


# --- the document's quantities -------------------------------------------------

_ORDER = {
    ("complex", "R"): (1, 1),
    ("complex", "S"): (2, 2),
    ("real", "R"): (2,),
    ("real", "S"): (4,),
}
_PREFACTOR_POWER = {"R": 1, "S": 2}


def term_moment(basis: str) -> OneTermMoment:
    """E[f^a conj(f)^b] (complex) or E[f^p] (real) of one sample, keyed by multi-index."""
    check_basis(basis)
    if basis == "complex":
        return lambda idx: one_sample_moment("complex", idx[0], idx[1])
    return lambda idx: one_sample_moment("real", idx[0], 0)


@cache
def sum_moments(basis: str) -> dict[Order, sp.Expr]:
    """E[G_n^idx] for every multi-index up to the fourth-order one that S needs."""
    return moments_of_sum(_ORDER[(check_basis(basis), "S")], term_moment(basis))


def partial_moment(basis: str, moment: str) -> sp.Expr:
    """R(n; N) or S(n; N): the document's expectation with the sum over n sample terms."""
    order = _ORDER[(check_basis(basis), check_moment(moment))]
    return sp.expand(sum_moments(basis)[order] / N ** _PREFACTOR_POWER[moment])


def large_omega_limit(expr: sp.Expr) -> sp.Expr:
    """The limit omega -> oo of a polynomial in sinc(c omega): every sinc tends to 0.

    Also the exact value at every omega where each sinc(c omega) vanishes.
    """
    return sp.expand(expr.replace(sp.sinc, lambda arg: sp.Integer(0) if arg.has(omega) else sp.sinc(arg)))


@dataclass(frozen=True)
class DocumentStep:
    """One step n-1 -> n of Eq. 5/10/16/17 split the way the document prints it.

    moment(n) = constant / N^k + moment(n-1) + r_coefficient / N * R(n-1) + residual,
    where ``constant`` and ``r_coefficient`` are the document's printed numbers (the
    large-omega values of the exact coefficients) and ``residual`` is all the rest.
    """

    basis: str
    moment: str
    constant: sp.Expr
    r_coefficient: sp.Expr
    residual: sp.Expr  # in n, N, omega


@cache
def document_step(basis: str, moment: str) -> DocumentStep:
    """Integrate the newest sample out of R(n) or S(n) and split off the residual."""
    order = _ORDER[(check_basis(basis), check_moment(moment))]
    r_order = _ORDER[(basis, "R")]
    scale = N ** _PREFACTOR_POWER[moment]
    solved = sum_moments(basis)
    mu = term_moment(basis)
    step = moment_step(order, mu, lambda j: solved[j].subs(n, n - 1)) / scale
    constant = large_omega_limit(mu(order))
    r_coefficient = sp.Integer(0)
    if moment == "S":
        r_coefficient = large_omega_limit(step_coefficient(order, r_order, mu))
    r_previous = partial_moment(basis, "R").subs(n, n - 1)
    residual = step - constant / scale - r_coefficient / N * r_previous
    return DocumentStep(basis, moment, constant, r_coefficient, sp.expand(residual))


def step_residual(basis: str, moment: str) -> sp.Expr:
    """Delta of the last step N-1 -> N (Eq. 6, 10, 16, 17), exact, in N and omega."""
    return sp.factor(document_step(basis, moment).residual.subs(n, N))
