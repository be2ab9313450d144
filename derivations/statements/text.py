"""A statement as plain text in the statement vocabulary: what ``check`` prints as the statement understood."""

from __future__ import annotations

import sympy as sp
from sympy.printing.str import StrPrinter

from whitenoise_verify.derivations.claims.notation import A_r, E_P, E_P2, R_m, S_m, Var_P


class StatementPrinter(StrPrinter):
    """Plain text in the statement vocabulary: what ``check`` prints as the statement understood."""

    def _print_Function(self, expr):
        head = expr.func
        if head == E_P:
            return "E[P]"
        if head == E_P2:
            return "E[P^2]"
        if head == Var_P:
            return "Var[P]"
        if head == A_r:
            return f"A_{self._print(expr.args[1])}"
        if head in (R_m, S_m):
            return f"{'R' if head == R_m else 'S'}({self._print(expr.args[0])})"
        return super()._print_Function(expr)


def as_text(expr: sp.Basic) -> str:
    if isinstance(expr, sp.Eq):
        return f"{as_text(expr.lhs)} = {as_text(expr.rhs)}"
    return StatementPrinter().doprint(expr).replace("**", "^")
