"""The document's notation as SymPy placeholders, and how to make them exact.

A claim's statement is written with these placeholders, exactly as the document
prints it; ``exact_forms`` replaces them with the rebuilt closed forms.
"""

from __future__ import annotations

from typing import Callable

import sympy as sp

from whitenoise_verify.derivations.induction import large_omega_limit, partial_moment, step_residual
from whitenoise_verify.derivations.model import n
from whitenoise_verify.derivations.quantities import (anisotropy, averaged_mean, mean_power, power_variance,
    second_moment)
from whitenoise_verify.derivations.sets import ANY

EVERY_OMEGA = ((ANY,),)
"""A stated domain: the document states the equation for every real omega."""

R_m = sp.Function("R_m")
"""R_m^n: E of Eq. 3 with the sum over n sample terms, prefactor 1/N kept."""
S_m = sp.Function("S_m")
"""S_m^n: E of Eq. 9 likewise, prefactor 1/N^2 kept."""
Delta_rem = sp.Symbol("Delta_rem")
"""The residual of one induction step, of R or of S as the claim says."""

COMPLEX, REAL = sp.Symbol("complex"), sp.Symbol("real")
E_P = sp.Function("E_P")
"""E[P(omega)] for the basis given as its argument."""
E_P2 = sp.Function("E_P2")
Var_P = sp.Function("Var_P")
A_r = sp.Function("A_r")
"""A_r(basis, K): anisotropy of the average of K periodograms."""
E_avg = sp.Function("E_Pbar")
"""E of the average of K periodograms: E_avg(basis, K)."""


def split_at_large_omega(expr: sp.Expr) -> sp.Expr:
    """expr shown as its large-omega value plus the rest (the accumulated residual), unevaluated."""
    limit = large_omega_limit(expr)
    return sp.Add(limit, sp.factor(sp.expand(expr - limit)), evaluate=False)


def difference(statement: sp.Eq, exact: Callable[[sp.Expr], sp.Expr]) -> sp.Eq:
    """The exact form of a comparison lhs = rhs: lhs - rhs as the closed forms give it."""
    return sp.Eq(statement.lhs - statement.rhs, sp.factor(sp.expand(exact(statement.lhs) - exact(statement.rhs))))


def exact_forms(basis: str | None, moment: str | None = None) -> Callable[[sp.Expr], sp.Expr]:
    """The map that replaces every placeholder in an expression by its exact closed form."""

    def substitute(expr: sp.Expr) -> sp.Expr:
        e = sp.sympify(expr)
        if basis is not None:
            e = e.replace(R_m, lambda a: partial_moment(basis, "R").subs(n, a))
            e = e.replace(S_m, lambda a: partial_moment(basis, "S").subs(n, a))
        if moment is not None:
            e = e.subs(Delta_rem, step_residual(basis, moment))
        e = e.replace(E_P, lambda b: mean_power(str(b)))
        e = e.replace(E_P2, lambda b: second_moment(str(b)))
        e = e.replace(Var_P, lambda b: power_variance(str(b)))
        e = e.replace(A_r, lambda b, k: anisotropy(str(b), k))
        e = e.replace(E_avg, lambda b, k: averaged_mean(str(b), k))
        return e

    return substitute
