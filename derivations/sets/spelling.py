"""The words, names and numbers a set in words is written with (``reader`` reads them into a set).

A whitelist: a text is cut into numbers, the names omega, omega_1, omega_2, m, n (w, w1,
w2 and the Greek letter too), N, a fixed vocabulary and a few symbols, or refused; a
parenthesis is one token holding its text (a roots note keeps its equation as text,
never evaluated).  A number in a list of roots stands for what it was printed from
(``interval``); a class is built exactly from its offsets and step (``lattice``).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

from whitenoise_verify.derivations.sets.elements import classes

MAX_TOKENS = 600
MAX_DIGITS = 30  # in one number
MAX_MODULUS = 2000  # q * period of a class: the suite's are below 100
_SYMBOLS = {"≠": "!=", "≥": ">=", "≤": "<=", "∖": "\\", "…": "...", "ℤ": "Z", "ℝ": "R"}
_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<dots>\.\.\.|…)
  | (?P<num>-?(?:[0-9]+/[0-9]+|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?))
  | (?P<name>(?:[Oo]mega|ω|w)(?:_?\{?[12]\}?)?(?![A-Za-z0-9_])|[mn](?![A-Za-z0-9_]))
  | (?P<N>N(?![A-Za-z0-9_]))
  | (?P<sym>!=|>=|<=|[≠≥≤∖ℤℝ=<>,;+*{}\\]|[ZR](?![A-Za-z0-9_]))
  | (?P<word>[A-Za-z]+(?:-[A-Za-z]+)?|[∈∉])
""", re.VERBOSE)
_WORDS = {"a", "an", "all", "and", "any", "at", "between", "but", "different", "each", "even", "every",
          "everywhere", "except", "for", "found", "from", "holds", "in", "integer", "is", "isolated", "multiple", "no",
          "nonnegative", "nonzero", "not", "nowhere", "number", "odd", "of", "or", "other", "point", "positive",
          "possibly", "prime", "real", "relation", "than", "theta", "to", "where"}
ADJECTIVES = ("nonzero", "positive", "nonnegative", "even", "odd")


@dataclass(frozen=True)
class Token:
    kind: str  # num, name, N, sym, word, dots, paren, end
    value: str
    at: int  # 0-based character of the whole text


class Unreadable(Exception):
    def __init__(self, problem: str, at: int) -> None:
        super().__init__(problem)
        self.problem, self.at = problem, at


def _closing(text: str, start: int) -> int:
    """The index of the ')' that closes the '(' at ``start`` ('[0, 1)' inside counts as one bracket)."""
    stack = []
    for k in range(start, len(text)):
        char = text[k]
        if char in "([{":
            stack.append(char)
            if len(stack) > 8:
                raise Unreadable("brackets nested too deeply", k)
        elif char in ")]}":
            if not stack or (char == "}") != (stack[-1] == "{"):
                raise Unreadable(f"unbalanced {char!r}", k)
            stack.pop()
            if not stack:
                return k
    raise Unreadable("'(' is never closed", start)


def tokens(text: str, offset: int) -> list[Token]:
    out, k = [], 0
    while k < len(text):
        if text[k] == "(":
            end = _closing(text, k)
            out.append(Token("paren", text[k + 1:end], offset + k + 1))
            k = end + 1
            continue
        match = _TOKEN.match(text, k)
        if match is None:
            raise Unreadable(f"unexpected character {text[k]!r}", offset + k)
        kind, value = match.lastgroup, match.group()
        if kind == "word":
            value = {"∈": "in", "∉": "notin"}.get(value, value.lower().replace("-", ""))
            if value not in _WORDS and value != "notin":
                raise Unreadable(f"unknown word {match.group()!r}", offset + k)
        elif kind == "name":
            value = _canonical_name(value)
        elif kind == "num" and len(value) > MAX_DIGITS:
            raise Unreadable(f"a number of more than {MAX_DIGITS} characters", offset + k)
        if kind != "space":
            out.append(Token(kind, _SYMBOLS.get(value, value), offset + k))
        k = match.end()
        if len(out) > MAX_TOKENS:
            raise Unreadable(f"more than {MAX_TOKENS} words and symbols", offset + k)
    out.append(Token("end", "", offset + len(text)))
    return out


def _canonical_name(text: str) -> str:
    if text in ("m", "n"):
        return text
    index = re.sub(r"\D", "", text)
    return f"omega_{index}" if index else "omega"


# --- numbers ----------------------------------------------------------------------------------


def exact(token: Token) -> Fraction:
    """A number written exactly (an integer or p/q); a decimal is refused where a set of classes needs one."""
    if "." in token.value or "e" in token.value.lower():
        raise Unreadable(f"{token.value} is a decimal; a class needs an exact number (an integer or p/q)", token.at)
    value = Fraction(token.value)
    if value.denominator > MAX_MODULUS:
        raise Unreadable(f"{token.value} has a denominator above {MAX_MODULUS}", token.at)
    return value


def whole(token: Token, low: int, high: int, what: str) -> int:
    value = exact(token)
    if value.denominator != 1 or not low <= value <= high:
        raise Unreadable(f"{what} must be an integer from {low} to {high}, not {token.value}", token.at)
    return int(value)


def _decade(x: Fraction) -> int:
    """floor(log10 |x|) for x != 0, exactly."""
    x, e = abs(x), 0
    while x >= 10:
        x, e = x / 10, e + 1
    while x < 1:
        x, e = x * 10, e - 1
    return e


def interval(token: Token) -> tuple[Fraction, Fraction]:
    """The reals a printed root stands for (see the module's docstring)."""
    text = token.value
    value = Fraction(text)
    if "/" in text or value == 0:
        return value, value
    mantissa, _, exponent = text.lower().partition("e")
    if "." in mantissa or exponent:
        half = Fraction(10) ** (int(exponent or 0) - len(mantissa.partition(".")[2])) / 2
    else:
        half = Fraction(10) ** (_decade(value) - 5) / 2
    return value - half, value + half


def lattice(offsets, step: Fraction, scale: int, at: int, zero: bool | None = None, sign: str | None = None):
    """The Classes element of scale * omega in the union of offset + step Z (0 in it unless ``zero`` says).

    omega = n / q over q the common denominator; step = a/b repeats with the integer period a
    (b steps), so the class is the numerators o q + t step q, t < b, modulo q a.
    """
    offsets = [Fraction(o) / scale for o in offsets]
    step = Fraction(step) / scale
    q, period = math.lcm(step.denominator, *(o.denominator for o in offsets)), step.numerator
    if q * period > MAX_MODULUS:
        raise Unreadable(f"classes finer than q * period = {MAX_MODULUS}", at)
    residues = {int((o + step * t) * q) % (q * period) for o in offsets for t in range(step.denominator)}
    if zero is None:
        zero = any((o / step).denominator == 1 for o in offsets)
    return classes(q, residues, zero, period, sign if residues else None)


def note(paren: Token) -> tuple[str, bool, str, int | None]:
    """A roots note: (equation, complete, pattern, period or None); the equation is kept as text."""
    text = " ".join(paren.value.split())
    if text.startswith("every real root of "):
        return text.removeprefix("every real root of "), True, "", None
    if text.startswith("roots of "):
        equation, _, pattern = text.removeprefix("roots of ").partition("; ")
        return equation, False, pattern, None
    periodic = re.fullmatch(r"the roots in \[0, ([0-9]{1,4})\) of (.+)", text)
    if periodic:
        return periodic.group(2), True, "", int(periodic.group(1))
    raise Unreadable("a roots note reads '(every real root of EQUATION)', '(roots of EQUATION; what is left "
                     "out)' or '(the roots in [0, p) of EQUATION)'", paren.at)


__all__ = ["ADJECTIVES", "MAX_DIGITS", "MAX_MODULUS", "MAX_TOKENS", "Token", "Unreadable", "exact", "interval",
           "lattice", "note", "tokens", "whole"]
