"""The whitelist: which names a statement may use, and the SymPy object each one becomes.

A parse tree from ``grammar`` is turned into SymPy objects here, node by node; a
name outside the whitelist is an error that names it and lists the vocabulary.
Quantities become the placeholders the document's claims use (``E_P``, ``Var_P``,
``R_m``, ``A_r``, ... of ``claims.notation``), so a user's statement is a claim like
any other.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import lark
import sympy as sp
from lark.visitors import Transformer_NonRecursive

from whitenoise_verify.derivations.claims.notation import COMPLEX, REAL, A_r, E_P, E_P2, R_m, S_m, Var_P
from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.model import K, N, n, omega
from whitenoise_verify.derivations.torus import omega1, omega2
from whitenoise_verify.derivations.statements.budget import MAX_INTEGER_DIGITS, check_power
from whitenoise_verify.derivations.statements.grammar import (MAX_NUMBER_DIGITS, check_bounds, parse_tree,
    suite_marks)

DELTA_R, DELTA_S = sp.Symbol("Delta_R"), sp.Symbol("Delta_S")
"""The last step's residuals of R and of S (Eq. 6, 10, 16, 17): step_residual(basis, moment)."""
TORUS_COMPLEX, TORUS_COS_COS = sp.Symbol("torus complex"), sp.Symbol("torus cos-cos")
BASIS_SYMBOLS = {"complex": COMPLEX, "real": REAL}
TORUS_BASIS_SYMBOLS = {"complex": TORUS_COMPLEX, "cos-cos": TORUS_COS_COS}

_SPELLINGS = {  # spelling -> canonical name
    "N": "N", "n": "n", "K": "K",
    "omega": "omega", "w": "omega", r"\omega": "omega",
    "pi": "pi", r"\pi": "pi", "e": "e",
    "Delta_R": "Delta_R", r"\Delta_R": "Delta_R", r"\Delta_{R}": "Delta_R",
    "Delta_S": "Delta_S", r"\Delta_S": "Delta_S", r"\Delta_{S}": "Delta_S",
    **{f"{w}{sep}{i}": f"omega_{i}" for w in ("w", "omega", r"\omega") for i in (1, 2)
       for sep in ("", "_")},
    **{f"{w}_{{{i}}}": f"omega_{i}" for w in ("w", "omega", r"\omega") for i in (1, 2)},
}
_ONE_D = {"omega": omega, "Delta_R": DELTA_R, "Delta_S": DELTA_S, "n": n}
_TORUS = {"omega_1": omega1, "omega_2": omega2}
_EVERYWHERE = {"N": N, "K": K, "pi": sp.pi, "e": sp.E}
_FUNCTIONS = {
    "sinc": sp.sinc, "sin": sp.sin, "cos": sp.cos, "exp": sp.exp, "sqrt": sp.sqrt,
    "log10": lambda a: sp.log(a, 10), "log": sp.log, "ln": sp.log,
}

VOCABULARY = (
    "E[P], E[P^2], Var[P] (also E[P(omega)], \\mathbb{E}, \\operatorname{Var}), R(n), S(n) (R^n, S^n), "
    "Delta_R, Delta_S, A_K (A_10, ...), N, n, K, omega (w, \\omega), w1, w2 (--torus), pi, e, "
    "sinc, sin, cos, exp, sqrt, log10, log, numbers, + - * / ^ ( ), \\frac, \\cdot, \\left( \\right)"
)


@dataclass(frozen=True)
class Context:
    """What the names mean: the basis, and whether the statement is about the torus."""

    basis: str
    torus: bool = False

    def basis_symbol(self) -> sp.Symbol:
        return (TORUS_BASIS_SYMBOLS if self.torus else BASIS_SYMBOLS)[self.basis]


def _unknown(name: str) -> InvalidArgument:
    return InvalidArgument(f"unknown name {name!r} in the statement; the vocabulary: {VOCABULARY}")


def _values(children) -> list:
    return [c for c in children if not isinstance(c, lark.Token)]


def _number(text: str) -> sp.Rational:
    # 1e-3 is one number, 1/1000 (not 1 e - 3 by implicit multiplication); 2e alone is 2 e.
    mantissa, _, exponent = text.lower().partition("e")
    if len(mantissa.replace(".", "")) > MAX_NUMBER_DIGITS:
        raise InvalidArgument(f"number {text[:20]}... has more than {MAX_NUMBER_DIGITS} digits")
    if exponent and (len(exponent.lstrip("+-")) > 3 or abs(int(exponent)) > MAX_INTEGER_DIGITS):
        raise InvalidArgument(f"number {text[:20]} is out of range: its exponent must be within "
                              f"+-{MAX_INTEGER_DIGITS} (numbers are limited to {MAX_INTEGER_DIGITS} digits)")
    value = Fraction(text)  # exact: 0.25 is 1/4, 1e-3 is 1/1000
    return sp.Rational(value.numerator, value.denominator)


def _power(base: sp.Expr, exponent: sp.Expr) -> sp.Expr:
    check_power(base, exponent)  # before SymPy computes 2^14000 or distributes (2 N)^(10^9)
    return sp.Pow(base, exponent)


class _ToSymPy(Transformer_NonRecursive):
    """Parse tree -> SymPy, every leaf through the whitelist."""

    def __init__(self, context: Context):
        super().__init__()
        self.context = context

    def start(self, children):
        lhs, rhs = _values(children)
        return sp.Eq(lhs, rhs, evaluate=False)

    def add(self, children):
        a, b = _values(children)
        return a + b

    def sub(self, children):
        a, b = _values(children)
        return a - b

    def mul(self, children):
        a, b = _values(children)
        return a * b

    def div(self, children):
        a, b = _values(children)
        if b == 0:
            raise InvalidArgument("the statement divides by zero")
        return a / b

    def neg(self, children):
        return -_values(children)[0]

    def pos(self, children):
        return _values(children)[0]

    def pow(self, children):
        return _power(*_values(children))

    def group(self, children):
        return _values(children)[0]

    def frac(self, children):
        return self.div(children)

    def number(self, children):
        return _number(str(children[0]))

    def name(self, children):
        return self._symbol(str(children[0]))

    def call(self, children):
        head = children[0]
        (argument,) = _values(children)
        return _function(str(head))(argument)

    def call_power(self, children):
        head = children[0]
        exponent, argument = _values(children)
        return _power(_function(str(head))(argument), exponent)

    def expect(self, children):
        order = _values(children)[0]
        return (E_P if order == 1 else E_P2)(self.context.basis_symbol())

    def variance(self, children):
        order = _values(children)[0]
        if order != 1:
            raise InvalidArgument("Var[P^2] is not in the vocabulary; Var[P] is the variance of P")
        return Var_P(self.context.basis_symbol())

    def moment(self, children):
        """P, P(omega), P^2, P(omega)^2, P^2(omega): the power of P (1 or 2)."""
        values = _values(children)
        exponents = [v for v in values if not isinstance(v, tuple)]
        for frequency in (v for v in values if isinstance(v, tuple)):
            self._check_frequency(frequency)
        order = exponents[0] if exponents else sp.Integer(1)
        if order not in (1, 2):
            raise InvalidArgument(f"P^{order}: only E[P] and E[P^2] are in the vocabulary")
        return order

    def frequency(self, children):
        return tuple(self._symbol(str(c)) for c in children if c.type == "NAME")

    def partial(self, children):
        head = str(children[0])[0]
        if self.context.torus:
            raise InvalidArgument(f"{head}(n) is the 1D induction's partial moment: not defined with --torus")
        (argument,) = _values(children)
        return (R_m if head == "R" else S_m)(_check_count(argument, head))

    def _check_frequency(self, frequency: tuple) -> None:
        wanted = (omega1, omega2) if self.context.torus else (omega,)
        if frequency != wanted:
            shown = ", ".join(map(str, wanted))
            raise InvalidArgument(f"P({', '.join(map(str, frequency))}): P is taken at the frequency ({shown})")

    def _symbol(self, spelling: str) -> sp.Expr:
        if spelling.startswith("A_"):
            return self._anisotropy(spelling)
        name = _SPELLINGS.get(spelling)
        if name is None:
            raise _unknown(spelling)
        if name in _EVERYWHERE:
            return _EVERYWHERE[name]
        if self.context.torus and name in _ONE_D:
            hint = "; on the torus the frequencies are w1, w2" if name == "omega" else ""
            raise InvalidArgument(f"{spelling} is a 1D quantity, not defined with --torus{hint}")
        if not self.context.torus and name in _TORUS:
            raise InvalidArgument(f"{spelling} is a torus frequency: add --torus (the 1D frequency is omega)")
        return {**_ONE_D, **_TORUS}[name]

    def _anisotropy(self, spelling: str) -> sp.Expr:
        runs = spelling[2:].strip("{}")
        if self.context.torus:
            raise InvalidArgument(f"{spelling}: the anisotropy of averaged runs is a 1D quantity, not with --torus")
        if runs == "K":
            return A_r(self.context.basis_symbol(), K)
        if runs.isdigit() and len(runs) <= 9 and int(runs) >= 1:
            return A_r(self.context.basis_symbol(), int(runs))
        raise InvalidArgument(f"{spelling}: A_K takes K runs, the symbol K or an integer >= 1 (A_10)")


def _function(spelling: str):
    bare = spelling.lstrip("\\")
    for prefix in ("operatorname{", "mathrm{", "text{", "mathit{"):
        if bare.startswith(prefix):
            bare = bare[len(prefix):-1]
    bare = bare.replace("_", "").replace("{", "").replace("}", "")
    if bare not in _FUNCTIONS:
        raise _unknown(spelling)
    return _FUNCTIONS[bare]


def _check_count(argument: sp.Expr, head: str) -> sp.Expr:
    """R(a), S(a): a is a count of sample terms, an integer >= 0 or a + b N, a + b n with integers."""
    if argument.is_Integer and argument >= 0:
        return argument
    poly = sp.Poly(argument, n, N) if argument.free_symbols <= {n, N} and argument.is_polynomial(n, N) else None
    if poly is None or poly.total_degree() != 1 or not all(c.is_Integer for c in poly.coeffs()):
        raise InvalidArgument(f"{head}({sp.sstr(argument)}): the argument must count sample terms, "
                              f"like n, n-1, N, N-1 or 2")
    return argument


def _check_marks(marks: set[str], context: Context) -> None:
    """A basis mark copied from the suite's LaTeX must be the basis the statement is checked in."""
    wanted = "t" if context.torus else context.basis[0]
    wrong = marks - {wanted}
    if wrong:
        names = {"c": "complex", "r": "real", "t": "torus"}
        raise InvalidArgument(f"the statement's ^{{\\mathrm{{{min(wrong)}}}}} marks the {names[min(wrong)]} basis, "
                              f"but it is checked in the {context.basis} basis{' (torus)' if context.torus else ''}")


def statement_of(text: str, context: Context) -> sp.Eq:
    """The user's text as an unevaluated SymPy equation of placeholders and symbols."""
    if context.torus and context.basis not in TORUS_BASIS_SYMBOLS:
        raise InvalidArgument(f"basis={context.basis!r} is not a torus basis here; with --torus: "
                              f"{', '.join(map(repr, TORUS_BASIS_SYMBOLS))}")
    if not context.torus and context.basis not in BASIS_SYMBOLS:
        hint = " (cos-cos is a torus basis: add --torus)" if context.basis == "cos-cos" else ""
        raise InvalidArgument(f"basis={context.basis!r} is not a basis of the 1D statements; allowed: "
                              f"{', '.join(map(repr, BASIS_SYMBOLS))}{hint}")
    text, marks = suite_marks(check_bounds(text))
    _check_marks(marks, context)
    tree = parse_tree(text)
    try:
        equation = _ToSymPy(context).transform(tree)
    except lark.exceptions.VisitError as error:  # lark wraps what a node raised
        if isinstance(error.orig_exc, InvalidArgument):
            raise error.orig_exc from None
        raise
    if any(side.has(sp.zoo, sp.nan, sp.oo, -sp.oo) for side in equation.args):
        raise InvalidArgument("the statement has an undefined or infinite term (a division by zero?)")
    return equation
