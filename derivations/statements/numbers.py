"""An exact real number from text (``1/4``, ``0.25``, ``1e-3``, ``sqrt(2)``, ``pi/7``), never evaluated.

What ``whitenoise-verify value --omega`` and ``whitenoise_verify.exact`` take as a
frequency.  A decimal or scientific literal is read by ``fractions.Fraction`` (so
``0.25`` is 1/4 exactly, not the float nearest it); anything else goes through the
statement grammar (``grammar``, ``vocabulary``) as the right side of ``omega = ...``,
so the same whitelist applies: numbers, ``pi``, ``e``, ``sqrt``, ``sin``, ``cos``,
``exp``, ``log``, ``+ - * / ^``.  The result must be a finite real number with no
symbol in it.
"""

from __future__ import annotations

import re
from fractions import Fraction

import sympy as sp

from whitenoise_verify.derivations.errors import InvalidArgument

MAX_TEXT = 100  # characters: a frequency is short
MAX_EXPONENT = 400  # |e| in 1e400: beyond it a literal's digits alone would be a burden
_LITERAL = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?(/\d+)?")
_COLUMN = re.compile(r"column (\d+)")
_NOT_FINITE = re.compile(r"[+-]?(inf|infinity|nan|oo)", re.IGNORECASE)
ALLOWED = "an integer, a fraction (1/4), a decimal (0.25, read exactly), 1e-3, or an expression like sqrt(2), pi/7"


def _literal(text: str, who: str) -> sp.Rational | None:
    match = _LITERAL.fullmatch(text)
    if match is None:
        return None
    exponent = match.group(3)
    if exponent and abs(int(exponent[1:])) > MAX_EXPONENT:
        raise InvalidArgument(f"{who} is out of range: the exponent must be within +-{MAX_EXPONENT}")
    mantissa, _, denominator = text.partition("/")
    divisor = int(denominator) if denominator else 1
    if divisor == 0:
        raise InvalidArgument(f"{who} divides by zero")
    value = Fraction(mantissa) / divisor
    return sp.Rational(value.numerator, value.denominator)


def _expression(text: str, who: str) -> sp.Expr:
    import lark

    from whitenoise_verify.derivations.statements.vocabulary import Context, statement_of

    if "=" in text:
        raise InvalidArgument(f"{who} is not a number: it has '='; allowed: {ALLOWED}")
    prefix = "omega = "
    try:
        value = statement_of(prefix + text, Context("complex")).rhs
    except (InvalidArgument, lark.exceptions.LarkError) as error:
        reason = str(error).split("; the vocabulary:")[0].replace(" in the statement", "")
        reason = _COLUMN.sub(lambda m: f"column {int(m.group(1)) - len(prefix)}", reason)
        raise InvalidArgument(f"{who} is not a number ({reason}); allowed: {ALLOWED}") from None
    if not value.is_number:
        raise InvalidArgument(f"{who} is not a number: quantities and symbols (E[P], N, omega) have no value here; "
                              f"allowed: {ALLOWED}")
    return value


def _who(name: str, text: object) -> str:
    """How a message names the value: omega='1/4', or, for a descriptive name, omega component '1/4'."""
    return f"{name} {text!r}" if " " in name else f"{name}={text!r}"


def real_number(text: object, name: str = "omega") -> sp.Expr:
    """The exact real number the text spells: a SymPy Rational or an exact expression (``sqrt(2)``, ``pi/7``).

    Anything that is not a finite real number (``inf``, ``nan``, ``1j``, ``sqrt(-1)``,
    a name) raises InvalidArgument naming ``name`` and the text.

    Examples
    --------
    >>> real_number("0.25"), real_number("1/4"), real_number("-3"), real_number("2.5e-1")
    (1/4, 1/4, -3, 1/4)
    >>> real_number("pi/7"), real_number("sqrt(2)")
    (pi/7, sqrt(2))
    """
    who = _who(name, text)
    if not isinstance(text, str):
        raise InvalidArgument(f"{who} must be text, such as '1/4'")
    stripped = text.strip()
    if not stripped:
        raise InvalidArgument(f"{who} is empty; allowed: {ALLOWED}")
    if len(stripped) > MAX_TEXT:
        raise InvalidArgument(f"{_who(name, stripped[:20] + '...')} is longer than {MAX_TEXT} characters")
    if _NOT_FINITE.fullmatch(stripped):
        raise InvalidArgument(f"{who} must be a finite real number")
    value = _literal(stripped, who)
    if value is None:
        value = _expression(stripped, who)
    return check_real(value, who)


def check_real(value: sp.Expr, who: str) -> sp.Expr:
    """``value`` if it is a finite real number, decided exactly; else InvalidArgument starting with ``who``."""
    if value.has(sp.zoo, sp.nan, sp.oo, -sp.oo) or value.is_finite is False:
        raise InvalidArgument(f"{who} must be a finite real number")
    if value.is_extended_real is False:
        raise InvalidArgument(f"{who} is not real: {sp.sstr(value)}; a frequency is a real number")
    if value.is_extended_real is None:
        raise InvalidArgument(f"{who}: cannot decide that {sp.sstr(value)} is real")
    return value


__all__ = ["ALLOWED", "check_real", "real_number"]
