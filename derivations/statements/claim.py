"""A user's statement as a ``Claim``: the same data the document's claims are, for the same checker."""

from __future__ import annotations

from typing import Callable

import sympy as sp

from whitenoise_verify.derivations.claims.notation import E_P, E_P2, Var_P, difference, exact_forms
from whitenoise_verify.derivations.induction import step_residual
from whitenoise_verify.derivations.model import N, n, omega
from whitenoise_verify.derivations.torus import omega1, omega2, torus_moments
from whitenoise_verify.derivations.verdicts import PROBES, Claim
from whitenoise_verify.derivations.statements.budget import check_statement
from whitenoise_verify.derivations.statements.text import StatementPrinter, as_text  # noqa: F401 (re-exported)
from whitenoise_verify.derivations.statements.vocabulary import (DELTA_R, DELTA_S, TORUS_BASIS_SYMBOLS, Context,
    statement_of)

_TORUS_BASIS = {symbol: name for name, symbol in TORUS_BASIS_SYMBOLS.items()}
# Where a failing torus statement is shown failing (the 1D probes are the checker's own).
TORUS_PROBES = ({omega1: sp.Rational(3, 10), omega2: sp.Rational(1, 2), N: 4}, {omega1: 1, omega2: 2, N: 4})


def _exact_1d(basis: str) -> Callable[[sp.Expr], sp.Expr]:
    placeholders = exact_forms(basis)

    def exact(expr: sp.Expr) -> sp.Expr:
        residuals = {DELTA_R: step_residual(basis, "R"), DELTA_S: step_residual(basis, "S")}
        return placeholders(sp.sympify(expr).subs(residuals))

    return exact


def _exact_torus(expr: sp.Expr) -> sp.Expr:
    def moments(f) -> tuple[sp.Expr, sp.Expr]:
        return torus_moments(_TORUS_BASIS[f.args[0]])

    e = sp.sympify(expr)
    e = e.replace(lambda f: isinstance(f, E_P), lambda f: moments(f)[0])
    e = e.replace(lambda f: isinstance(f, E_P2), lambda f: moments(f)[1])
    return e.replace(lambda f: isinstance(f, Var_P), lambda f: sp.expand(moments(f)[1] - moments(f)[0] ** 2))


def user_claim(text: str, basis: str = "complex", torus: bool = False, id: str = "user") -> Claim:
    """The claim a user's statement makes: placeholders made exact by the suite's closed forms."""
    statement = statement_of(text, Context(basis, torus))
    exact = _exact_torus if torus else _exact_1d(basis)
    check_statement(statement, exact, (omega1, omega2) if torus else (omega,), placeholders=(DELTA_R, DELTA_S))
    if torus:
        probes = TORUS_PROBES
    elif statement.has(n):  # a partial sum's length: probe it at a fixed count too
        probes = tuple({**p, n: 3} for p in PROBES)
    else:
        probes = PROBES
    extra = {}
    if torus:
        extra.update(components=(omega1, omega2), names=("omega_1", "omega_2"))
    return Claim(id=id, equation="user", section="user", statement=statement,
                 conditions=f"stated by the user ({'torus, ' if torus else ''}{basis} basis)",
                 exact=exact, rebuilt=lambda: difference(statement, exact), probes=probes, **extra)


def frequencies(claim: Claim) -> tuple[sp.Symbol, ...]:
    """The frequency components the exact difference depends on (omega, or omega_1 and omega_2)."""
    free = claim.difference().free_symbols
    return tuple(s for s in (omega, omega1, omega2) if s in free)
