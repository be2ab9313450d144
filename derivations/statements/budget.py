"""The work a statement asks of the checker, bounded before the checker starts.

The checker (``derivations.verdicts.check``) expands the exact difference, screens it
at floating-point points, and proves each surviving rational class with polynomials
in z = exp(i pi omega / Q), Q the lcm of the denominators of every rate a in
sinc(a pi omega), sin, cos and exp(i a pi omega): a phase of rate a becomes z^(a Q).
What it costs follows from the statement: its exponents, its rates, its degrees in
N and omega, the number of terms its expansion has, the nesting of transcendental
functions and the size of its integers.  Each is bounded here, on the tree the
grammar built (``check_statement``), or while it is being built when building it is
the cost (``check_power``: (2 N)^(10^9) would compute 2^(10^9)).  Over a limit the
statement is refused with one line naming the term and the limit (an
``InvalidArgument``, exit 2), in milliseconds.  The limits are generous for anything
a person writes about these quantities (the document's statements use rates 1, 2, 4,
degree 2 in N, integers below 100) and are listed in ``docs/limits.md``; within them
a wall-clock and memory guard around the checker (``check --time-limit``) is the
last line.

Placeholders (E[P], Var[P], R(n), Delta_R, ...) are costed by their exact closed
forms, which are what the checker sees.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field
from math import comb

import sympy as sp
from sympy.core.function import AppliedUndef

from whitenoise_verify.derivations.errors import InvalidArgument

MAX_EXPONENT = 64
"""|k| of a numeric power x^k of anything but a number, and of each number in a symbolic exponent."""
MAX_INTEGER_DIGITS = 300
"""Decimal digits of any integer (numerator or denominator) the statement holds or builds, 2^996 included."""
MAX_RATE = 64
"""|numerator| and denominator of a rate a in sinc(a pi omega), sin, cos, exp(i a pi omega)."""
MAX_PERIOD = 32
"""Q, the lcm of the rates' denominators of one frequency: the checker's classes r/q + Z have q | Q (or q <= 8)."""
MAX_Z_DEGREE = 512
"""Degree of the polynomial in z = exp(i pi omega / Q): sum over a term's phases of |a| Q times their power."""
MAX_DEGREE = 64
"""Degree in N, n, K, omega (each) of the statement's exact difference, counted as a polynomial."""
MAX_DEPTH = 2
"""Transcendental functions (sin, cos, sinc, exp, log, a symbolic power) nested in one another: sin(exp(omega))."""
MAX_ARGUMENT = 10**4
"""|value| of a constant argument of exp, sin, cos, sinc (exp(710) is fine, exp(exp(10^4)) is not), and of
each number in a symbolic one."""
MAX_TERMS = 1000
"""Terms the expansion of the exact difference may have (an estimate: a power of a sum counts its multinomials)."""

_PHASES = (sp.sinc, sp.sin, sp.cos, sp.exp)
_TRANSCENDENTAL = (*_PHASES, sp.log)


def _digits(value: int) -> int:
    """Decimal digits of an integer, without str() (which refuses beyond 4300 digits)."""
    value = abs(value)
    if value < 10:
        return 1
    digits = int(math.log10(value)) + 1
    if digits < 4000:  # log10 rounds near powers of ten: settle it exactly
        digits += (value >= 10**digits) - (value < 10 ** (digits - 1))
    return digits


def _short(expr: sp.Basic, width: int = 60) -> str:
    from whitenoise_verify.derivations.statements.text import as_text

    text = as_text(expr) if _small(expr) else type(expr).__name__
    return text if len(text) <= width else text[: width - 3] + "..."


def _small(expr: sp.Basic) -> bool:
    """Cheap to print: no integer near the printing limit (str of a 5000-digit integer raises)."""
    return all(_digits(a.p) <= MAX_INTEGER_DIGITS and _digits(a.q) <= MAX_INTEGER_DIGITS
               for a in expr.atoms(sp.Rational))


def _refuse(what: str, limit: str) -> InvalidArgument:
    return InvalidArgument(f"{what}; {limit} (docs/limits.md)")


def _base(expr: sp.Expr) -> str:
    return _short(expr) if expr.is_Atom or isinstance(expr, sp.Function) else f"({_short(expr)})"


# --- while the tree is built ----------------------------------------------------------------


def _bits(value: sp.Rational) -> int:
    return max(abs(value.p).bit_length(), abs(value.q).bit_length(), 1)


def _merging(base: sp.Expr) -> tuple[int, int]:
    """What a power of ``base`` distributes over and merges with: (bits of its numbers, its |exponents|).

    (c x^a y^b)^k becomes c^k x^(a k) y^(b k); a sum is left alone ((x + 1)^k stays a power).
    """
    bits, exponent = 1, 1
    for factor in sp.Mul.make_args(base):
        if factor.is_Rational:
            bits = max(bits, _bits(factor))
        elif factor.is_Pow and factor.exp.is_Rational:
            exponent = max(exponent, int(math.ceil(abs(factor.exp))))
            if factor.base.is_Rational:
                bits = max(bits, _bits(factor.base) * exponent)
    return bits, exponent


MAX_INTEGER_BITS = int(MAX_INTEGER_DIGITS / math.log10(2)) + 1


def check_power(base: sp.Expr, exponent: sp.Expr) -> None:
    """Before SymPy builds base^exponent: refuse a power whose result, or whose building, is too large.

    A power of numbers is computed by SymPy at once (2^14000); a power of a product
    distributes over its numbers ((2 N)^k computes 2^k) and merges with inner powers
    ((N^64)^64 is N^4096): both are bounded before they happen.
    """
    if not exponent.is_Rational:
        return
    k = abs(exponent)
    if base.is_Rational:
        largest = max(abs(base.p), base.q)
        digits = int(k * math.log10(largest)) + 1 if largest > 1 else 1
        if digits > MAX_INTEGER_DIGITS:
            raise _refuse(f"the power {base}^{exponent} is too large: about {digits} digits",
                          f"numbers are limited to {MAX_INTEGER_DIGITS} digits")
        return
    if not base.free_symbols:  # a constant like pi or sqrt(2): its powers are symbolic, but bound them too
        if k > MAX_EXPONENT * MAX_EXPONENT:
            raise _refuse(f"the power {_base(base)}^{exponent} has exponent {exponent}",
                          f"|exponent| <= {MAX_EXPONENT ** 2} for constants")
        return
    if k > MAX_EXPONENT:
        raise _refuse(f"the power {_base(base)}^{exponent} has exponent {exponent}",
                      f"|exponent| <= {MAX_EXPONENT} for anything but a number")
    bits, inner = _merging(base)
    if k * bits > MAX_INTEGER_BITS or k * inner > MAX_EXPONENT:
        raise _refuse(f"the power {_base(base)}^{exponent} would build exponents or numbers beyond the limits",
                      f"|exponent| <= {MAX_EXPONENT} after nested powers merge, numbers <= {MAX_INTEGER_DIGITS} "
                      f"digits")


# --- on the built tree ------------------------------------------------------------------------


@dataclass(frozen=True)
class Cost:
    """What a subexpression asks of the checker: degrees, phase sizes, nesting and expanded terms."""

    degree: dict = field(default_factory=dict)  # symbol -> polynomial degree
    z: dict = field(default_factory=dict)  # frequency -> sum of |rate| x power over the phases of one term
    depth: int = 0  # transcendental functions nested
    terms: int = 1  # terms of the expansion


def _merge(costs, combine) -> dict:
    out: dict = {}
    for cost in costs:
        for key, value in cost.items():
            out[key] = combine(out[key], value) if key in out else value
    return out


def _scale(cost: Cost, k: int) -> Cost:
    return Cost({s: d * k for s, d in cost.degree.items()}, {c: a * k for c, a in cost.z.items()}, cost.depth,
                comb(cost.terms + k - 1, k))  # the monomials of a power of a sum of `terms` terms


def _rate(f: sp.Function, component: sp.Symbol) -> sp.Rational | None:
    """a in f(a pi omega + ...) (or exp(i a pi omega + ...)) when it is a rational number."""
    unit = sp.I * sp.pi if isinstance(f, sp.exp) else sp.pi
    a = sp.expand(f.args[0]).coeff(component) / unit
    return a if a.is_Rational and a != 0 else None


class _Walk:
    def __init__(self, forms: dict, frequencies: tuple[sp.Symbol, ...]):
        self.forms = forms  # placeholder -> its closed form
        self.frequencies = frequencies
        self.periods = {c: 1 for c in frequencies}
        self.memo: dict = {}

    def rates(self, expr: sp.Expr) -> None:
        """Every phase's rate within bounds, and Q (the lcm of their denominators) per frequency."""
        for f in expr.atoms(*_PHASES):
            for c in self.frequencies:
                a = _rate(f, c)
                if a is None:
                    continue
                if abs(a.p) > MAX_RATE or a.q > MAX_RATE:
                    raise _refuse(f"the term {_short(f)} has the rate {a} in {c}",
                                  f"rates a in sinc(a pi omega), sin, cos, exp(i a pi omega) are limited to "
                                  f"|numerator| and denominator <= {MAX_RATE}")
                self.periods[c] = math.lcm(self.periods[c], int(a.q))
                if self.periods[c] > MAX_PERIOD:
                    raise _refuse(f"the rates' denominators of {c} reach Q = {self.periods[c]} at {_short(f)}",
                                  f"their lcm is limited to {MAX_PERIOD}")

    def cost(self, expr: sp.Expr) -> Cost:
        """The cost of expr, each subexpression checked against the limits as it is met (smallest first)."""
        if expr in self.memo:
            return self.memo[expr]
        result = self._cost(expr)
        self._check(expr, result)
        self.memo[expr] = result
        return result

    def _cost(self, expr: sp.Expr) -> Cost:
        if expr.is_Rational:
            if _digits(expr.p) > MAX_INTEGER_DIGITS or _digits(expr.q) > MAX_INTEGER_DIGITS:
                raise _refuse(f"a number of {max(_digits(expr.p), _digits(expr.q))} digits",
                              f"numbers are limited to {MAX_INTEGER_DIGITS} digits")
            return Cost()
        if expr.is_Symbol:
            return Cost({expr: 1})
        if not expr.free_symbols and not isinstance(expr, AppliedUndef):
            self.constant(expr)
            return Cost()  # pi, sqrt(2), sinc(1): constants
        if expr in self.forms:  # E[P], Var[P], R(n), Delta_R, ...: the closed form they stand for
            return self.cost(self.forms[expr])
        if expr.is_Add:
            parts = [self.cost(a) for a in expr.args]
            return Cost(_merge((p.degree for p in parts), max), _merge((p.z for p in parts), max),
                        max(p.depth for p in parts), sum(p.terms for p in parts))
        if expr.is_Mul:
            parts = [self.cost(a) for a in expr.args]
            return Cost(_merge((p.degree for p in parts), operator.add), _merge((p.z for p in parts), operator.add),
                        max(p.depth for p in parts), math.prod(p.terms for p in parts))
        if expr.is_Pow:
            return self.power(expr)
        if isinstance(expr, _TRANSCENDENTAL):
            return self.transcendental(expr)
        parts = [self.cost(a) for a in expr.args if isinstance(a, sp.Expr)]  # sqrt, Abs, ...: the arguments'
        return Cost(_merge((p.degree for p in parts), max), _merge((p.z for p in parts), max),
                    max((p.depth for p in parts), default=0), max((p.terms for p in parts), default=1))

    def power(self, expr: sp.Pow) -> Cost:
        base, exponent = expr.args
        inner = self.cost(base)
        if exponent.is_Rational:
            check_power(base, exponent)
            return _scale(inner, int(math.ceil(abs(exponent))))
        # a symbolic exponent (2^N, (1 - 1/N)^N): transcendental in it; its numbers and nesting bounded
        for number in exponent.atoms(sp.Rational):
            if abs(number) > MAX_EXPONENT:
                raise _refuse(f"the power {_short(expr)} has {number} in its exponent",
                              f"numbers in a symbolic exponent are limited to {MAX_EXPONENT}")
        outer = self.cost(exponent)
        return Cost(_merge((inner.degree, outer.degree), max), _merge((inner.z, outer.z), max),
                    max(inner.depth, outer.depth) + 1, inner.terms)

    def constant(self, expr: sp.Expr) -> None:
        """A constant's functions, innermost first, have arguments of a size that evaluates (exp(10^299) does not)."""
        for node in sp.postorder_traversal(expr):
            if isinstance(node, _PHASES):
                size = abs(complex(sp.N(node.args[0], 15)))
                if not size <= MAX_ARGUMENT:
                    raise _refuse(f"the term {_short(node)} has an argument of size {size:.3g}",
                                  f"constant arguments of exp, sin, cos and sinc are limited to {MAX_ARGUMENT:g}")

    def transcendental(self, expr: sp.Function) -> Cost:
        if isinstance(expr, _PHASES):
            for number in expr.args[0].atoms(sp.Rational):
                if abs(number) > MAX_ARGUMENT:
                    raise _refuse(f"the term {_short(expr)} has {_short(number)} in its argument",
                                  f"numbers in the argument of exp, sin, cos and sinc are limited to "
                                  f"{MAX_ARGUMENT:g}")
        inner = self.cost(expr.args[0])
        z = dict(inner.z)
        if isinstance(expr, _PHASES):
            for c in self.frequencies:
                a = _rate(expr, c)
                if a is not None:
                    z[c] = z.get(c, 0) + abs(a)
        return Cost(dict(inner.degree), z, inner.depth + 1, 1)

    def _check(self, expr: sp.Expr, cost: Cost) -> None:
        for symbol, degree in cost.degree.items():
            if degree > MAX_DEGREE:
                raise _refuse(f"the term {_short(expr)} has degree {degree} in {symbol}",
                              f"degrees are limited to {MAX_DEGREE}")
        for c, size in cost.z.items():
            degree = size * self.periods.get(c, 1)
            if degree > MAX_Z_DEGREE:
                raise _refuse(f"the term {_short(expr)} is a polynomial of degree {degree} in "
                              f"z = exp(i pi {c} / {self.periods.get(c, 1)})",
                              f"the limit is {MAX_Z_DEGREE} (rates times powers, summed over a product)")
        if cost.depth > MAX_DEPTH:
            raise _refuse(f"the term {_short(expr)} nests {cost.depth} transcendental functions",
                          f"at most {MAX_DEPTH} (sin, cos, sinc, exp, log or a symbolic power in one another)")
        if cost.terms > MAX_TERMS:
            raise _refuse(f"the term {_short(expr)} expands to about {cost.terms:.3g} terms",
                          f"the limit is {MAX_TERMS}")


def check_statement(statement: sp.Eq, exact, frequencies: tuple[sp.Symbol, ...], placeholders=()) -> None:
    """Refuse, with one line naming the term and the limit, a statement beyond the checker's budget.

    ``exact`` maps a placeholder (E[P], R(n), ...: an undefined function applied, or one of the symbols
    ``placeholders``, Delta_R and Delta_S) to its closed form, as the claim's own ``exact`` does;
    ``frequencies`` are the symbols whose phases the checker turns into powers of z.
    """
    found = {f for f in statement.atoms(AppliedUndef)} | {s for s in placeholders if statement.has(s)}
    forms = {p: exact(p) for p in found}
    walk = _Walk({p: form for p, form in forms.items() if form != p}, frequencies)
    for expr in (statement.lhs, statement.rhs, *walk.forms.values()):
        walk.rates(expr)  # Q of every frequency first: a term's degree in z is its rates times Q
    walk.cost(sp.Add(statement.lhs, -statement.rhs, evaluate=False))


__all__ = ["MAX_ARGUMENT", "MAX_DEGREE", "MAX_DEPTH", "MAX_EXPONENT", "MAX_INTEGER_DIGITS", "MAX_PERIOD", "MAX_RATE",
           "MAX_TERMS", "MAX_Z_DEGREE", "Cost", "check_power", "check_statement"]
