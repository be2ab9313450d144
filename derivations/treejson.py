"""SymPy expression trees as JSON, and back, through a whitelist: data in, data out, nothing executed.

``dump`` turns a value made of SymPy expressions, strings, numbers, ``None``, lists,
tuples and dicts into plain JSON data; ``load`` rebuilds it.  Every node of a tree is
written as ``[class name, arguments...]`` and read back through a fixed table of
SymPy classes (``NODES``): no ``eval``, no ``sympify``, no ``pickle``, no import by
name, so a file can name only what the table holds.  Numbers are written as decimal
strings and read back with a bound on their length; symbols keep their assumptions
(``N`` is an integer >= 1), so a loaded ``N`` is the model's ``N``.  Trees are rebuilt
without evaluation (``evaluate=False``, ``_from_args``): what was written is what is
read, node for node.

Anything else (an unknown class, a malformed node, an over-long number, a tree nested
deeper than ``MAX_DEPTH``) raises ``Unreadable``.

>>> import sympy as sp
>>> from whitenoise_verify.derivations.model import N, omega
>>> e = 1 + (N - 1) * sp.sinc(sp.pi * omega) ** 2
>>> load(dump(e)) == e
True
"""

from __future__ import annotations

import re
import sys

import sympy as sp
from mpmath.libmp import from_man_exp
from sympy.core.function import AppliedUndef

from whitenoise_verify.derivations import forms

MAX_DEPTH = 400  # nested nodes; the derivation's deepest tree is about 20
MAX_DIGITS = 4000  # decimal digits of one number (below Python's 4300-digit conversion limit)
MAX_FLOAT_EXPONENT = 10**6  # binary exponent of a float
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_{}\\^,\- ]{0,99}")  # a symbol's or an undefined function's name


class Unreadable(ValueError):
    """A value that is not one ``dump`` writes: refused, never guessed at."""


def _function(cls):
    return cls, lambda args: cls(*args, evaluate=False)


def _plain(cls):
    return cls, lambda args: cls(*args)


_TABLE = (
    (sp.Add, lambda args: sp.Add._from_args(args)),
    (sp.Mul, lambda args: sp.Mul._from_args(args)),
    (sp.Pow, lambda args: sp.Pow(*args, evaluate=False)),
    *(_function(cls) for cls in (sp.Eq, sp.Ne, sp.Lt, sp.Le, sp.Gt, sp.Ge)),
    *(_function(getattr(sp, name)) for name in (
        "sinc", "sin", "cos", "tan", "exp", "log", "Abs", "re", "im", "conjugate", "sign", "KroneckerDelta",
        "factorial", "binomial", "floor", "ceiling", "Mod")),
    (sp.Piecewise, lambda args: sp.Piecewise(*args, evaluate=False)),
    *(_plain(cls) for cls in (sp.Tuple, sp.And, sp.Or, sp.Not, sp.functions.elementary.piecewise.ExprCondPair,
                              sp.Min, sp.Max, sp.Sum, sp.Product, sp.Integral, sp.Indexed, sp.IndexedBase)),
)
NODES = {cls.__name__: build for cls, build in _TABLE}
"""class name -> how to rebuild a node of that class from its (already rebuilt) arguments."""
_WRITTEN = frozenset(cls for cls, _ in _TABLE)

CONSTANTS = {
    "pi": sp.pi, "E": sp.E, "I": sp.I, "oo": sp.oo, "-oo": -sp.oo, "zoo": sp.zoo, "nan": sp.nan,
    "true": sp.true, "false": sp.false, "EulerGamma": sp.EulerGamma,
}
_CONSTANT_NAMES = {value: name for name, value in CONSTANTS.items()}
FORMS = {f"form:{cls.__name__}": cls for cls in forms.NODES}
"""The printed forms' nodes (tuples of a class of their own, ``forms.Terms``, ...): kept as what they are."""
_ASSUMPTIONS = frozenset(sys.modules["sympy.core.assumptions"]._assume_defined)  # (sp.core.assumptions is shadowed)


# --- writing -------------------------------------------------------------------------


def _node(expr: sp.Basic) -> list:
    if expr in _CONSTANT_NAMES:
        return ["const", _CONSTANT_NAMES[expr]]
    if isinstance(expr, sp.Integer):
        return ["Integer", str(expr.p)]
    if isinstance(expr, sp.Rational):
        return ["Rational", str(expr.p), str(expr.q)]
    if isinstance(expr, sp.Float):
        sign, mantissa, exponent, _ = expr._mpf_  # exactly: (-1)^sign mantissa 2^exponent, at prec bits
        return ["Float", str(-mantissa if sign else mantissa), str(exponent), expr._prec]
    if isinstance(expr, sp.Dummy):
        return ["Dummy", expr.name, expr.dummy_index, dict(expr._assumptions_orig)]
    if isinstance(expr, sp.Symbol):
        return ["Symbol", expr.name, dict(expr._assumptions_orig)]
    if isinstance(expr, AppliedUndef):
        return ["Undefined", expr.func.__name__, *(_node(a) for a in expr.args)]
    if type(expr) not in _WRITTEN:
        raise Unreadable(f"{type(expr).__name__} is not a node the forms cache writes (add it to treejson._TABLE)")
    return [type(expr).__name__, *(_node(a) for a in expr.args)]


def dump(value):
    """``value`` as JSON data: bare strings, numbers, booleans and null; ``[tag, payload]`` for the rest."""
    if value is None or isinstance(value, (str, bool, int, float)):
        return value
    if isinstance(value, sp.Basic):
        return ["expr", _node(value)]
    if isinstance(value, list):
        return ["list", [dump(v) for v in value]]
    if isinstance(value, forms.NODES):  # before plain tuples: a Terms read back as a tuple prints as one
        return [f"form:{type(value).__name__}", [dump(v) for v in value]]
    if isinstance(value, tuple):
        return ["tuple", [dump(v) for v in value]]
    if isinstance(value, dict):
        if not all(isinstance(k, str) for k in value):
            raise Unreadable("only dicts with string keys are written")
        return ["dict", {k: dump(v) for k, v in value.items()}]
    raise Unreadable(f"a {type(value).__name__} is not written to the forms cache")


# --- reading -------------------------------------------------------------------------


def _digits(text: object, signed: bool = True) -> int:
    if not isinstance(text, str) or not re.fullmatch(r"-?[0-9]{1,%d}" % MAX_DIGITS if signed
                                                     else r"[0-9]{1,%d}" % MAX_DIGITS, text):
        raise Unreadable(f"{str(text)[:40]!r} is not a decimal integer of at most {MAX_DIGITS} digits")
    return int(text)


def _name(text: object) -> str:
    if not isinstance(text, str) or not _NAME.fullmatch(text):
        raise Unreadable(f"{str(text)[:40]!r} is not a symbol name")
    return text


def _assumptions(value: object) -> dict:
    if not isinstance(value, dict) or not all(k in _ASSUMPTIONS and isinstance(v, bool) for k, v in value.items()):
        raise Unreadable(f"{str(value)[:60]} is not a set of SymPy assumptions")
    return value


class _Reader:
    def __init__(self):
        self.dummies: dict[tuple[str, int], sp.Dummy] = {}  # one Dummy per (name, index) within one file

    def node(self, data: object, depth: int) -> sp.Basic:
        if depth > MAX_DEPTH:
            raise Unreadable(f"a tree nested deeper than {MAX_DEPTH}")
        if not isinstance(data, list) or not data or not isinstance(data[0], str):
            raise Unreadable(f"{str(data)[:40]} is not a node [class, arguments...]")
        tag, rest = data[0], data[1:]
        if tag == "const" and len(rest) == 1 and rest[0] in CONSTANTS:
            return CONSTANTS[rest[0]]
        if tag == "Integer" and len(rest) == 1:
            return sp.Integer(_digits(rest[0]))
        if tag == "Rational" and len(rest) == 2:
            p, q = _digits(rest[0]), _digits(rest[1], signed=False)
            if q == 0:
                raise Unreadable("a rational with denominator 0")
            return sp.Rational(p, q)
        if tag == "Float" and len(rest) == 3 and isinstance(rest[2], int) and 1 <= rest[2] <= 4 * MAX_DIGITS:
            mantissa, exponent = _digits(rest[0]), _digits(rest[1])
            if abs(exponent) > MAX_FLOAT_EXPONENT or mantissa == 0 and rest[1] != "0":
                raise Unreadable(f"a float of binary exponent {rest[1][:20]} is refused")
            if mantissa == 0:  # (Float._new turns an exact zero into the Integer 0)
                return sp.Float(0, precision=rest[2])
            return sp.Float._new(from_man_exp(mantissa, exponent), rest[2])
        if tag == "Symbol" and len(rest) == 2:
            return sp.Symbol(_name(rest[0]), **_assumptions(rest[1]))
        if tag == "Dummy" and len(rest) == 3 and isinstance(rest[1], int):
            key = (_name(rest[0]), rest[1])
            if key not in self.dummies:
                self.dummies[key] = sp.Dummy(key[0], **_assumptions(rest[2]))
            return self.dummies[key]
        if tag == "Undefined" and rest:
            return sp.Function(_name(rest[0]))(*(self.node(a, depth + 1) for a in rest[1:]))
        build = NODES.get(tag)
        if build is None:
            raise Unreadable(f"{tag[:40]!r} is not a node the forms cache reads")
        try:
            return build([self.node(a, depth + 1) for a in rest])
        except (TypeError, ValueError, AttributeError) as error:  # arguments of the wrong kind or number
            raise Unreadable(f"{tag} cannot be built from its arguments ({type(error).__name__})") from None

    def value(self, data: object, depth: int = 0):
        if depth > MAX_DEPTH:
            raise Unreadable(f"a value nested deeper than {MAX_DEPTH}")
        if data is None or isinstance(data, (str, bool, int, float)):
            return data
        if not (isinstance(data, list) and len(data) == 2 and isinstance(data[0], str)):
            raise Unreadable(f"{str(data)[:40]} is not a tagged value [tag, payload]")
        tag, payload = data
        if tag == "expr":
            return self.node(payload, depth + 1)
        if tag in ("list", "tuple") and isinstance(payload, list):
            items = [self.value(v, depth + 1) for v in payload]
            return items if tag == "list" else tuple(items)
        if tag in FORMS and isinstance(payload, list):
            return FORMS[tag](self.value(v, depth + 1) for v in payload)
        if tag == "dict" and isinstance(payload, dict):
            return {k: self.value(v, depth + 1) for k, v in payload.items()}
        raise Unreadable(f"{tag[:40]!r} is not a value tag")


def load(data: object):
    """The value ``dump`` wrote; ``Unreadable`` for anything that is not exactly such a value."""
    try:
        return _Reader().value(data)
    except RecursionError:  # SymPy's own constructors recursing on a pathological tree
        raise Unreadable("a tree too deep to rebuild") from None


__all__ = ["MAX_DEPTH", "MAX_DIGITS", "NODES", "Unreadable", "dump", "load"]
