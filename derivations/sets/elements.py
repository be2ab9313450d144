"""The elements a set of frequencies is made of, one per frequency component.

An element is ``ANY`` (every real), ``NONZERO`` (every real but 0), ``Classes``
(a union of residue classes r/q + pZ, omega = 0 included only if ``zero``, all of
them or only the nonnegative ones), ``Roots`` (the real solutions of one equation in
omega: an irrational class when it has a period, isolated roots when it has none,
each root in an interval certified to hold exactly one) or ``Relation`` (an equation
tying omega to N that is not solved: the set says it leaves it out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

ANY = "any"
NONZERO = "nonzero"
NONNEGATIVE = "nonnegative"
FLOAT_NEAR = 1e-12  # a float this close (relative) to a certified root is that root (floats carry ~1e-16)


@dataclass(frozen=True, order=True)
class Classes:
    """omega in the union of r/q + period Z over r in ``r`` (0 <= r < q period); 0 only if ``zero``.

    ``sign="nonnegative"`` keeps only omega >= 0 (Eq. 13's indices m, n = 0, 1, 2, ...).
    """

    q: int
    r: tuple[int, ...]
    zero: bool = False
    period: int = 1
    sign: str | None = None

    def __post_init__(self) -> None:
        assert self.q >= 1 and self.period >= 1 and all(0 <= r < self.q * self.period for r in self.r), self
        assert tuple(sorted(set(self.r))) == self.r and self.sign in (None, NONNEGATIVE), self

    @property
    def nowhere(self) -> bool:
        return not self.r and not self.zero

    def as_json(self) -> dict:
        out = {"q": self.q, "r": list(self.r), "zero": self.zero}
        if self.period != 1:
            out["period"] = self.period
        if self.sign:
            out["sign"] = self.sign
        return out

    def residues(self, q: int, period: int) -> set[int]:
        """The numerators of every class over the denominator q, modulo q * period (multiples of ours)."""
        assert q % self.q == 0 and period % self.period == 0, (self, q, period)
        scale = q // self.q
        return {(r * scale + k * self.period * q) % (q * period) for r in self.r for k in range(period // self.period)}

    def contains_value(self, value) -> bool:
        if value == 0:
            return self.zero
        if self.sign == NONNEGATIVE and value < 0:
            return False
        if isinstance(value, float):
            value = Fraction(value)  # a float is its exact binary value (0.25 is 1/4; 0.3 is not 3/10)
        if not isinstance(value, (int, Fraction)):
            return False  # a residue class holds only rationals
        scaled = Fraction(value) * self.q
        return scaled.denominator == 1 and int(scaled) % (self.q * self.period) in self.r


def classes(q: int, residues, zero: bool = False, period: int = 1, sign: str | None = None) -> Classes:
    """A Classes element in canonical form: the smallest period and denominator that say the same set."""
    full = q * period
    residues = {r % full for r in residues}
    for p in sorted(d for d in range(1, period + 1) if period % d == 0):
        if all((r + p * q) % full in residues for r in residues):
            period = p
            break
    full = q * period
    residues = {r % full for r in residues}
    lowest = math.lcm(1, *(q // math.gcd(r, q) for r in residues))
    return Classes(lowest, tuple(sorted({r * lowest // q for r in residues})), zero, period, sign)


def integers(zero: bool = False, period: int = 1, sign: str | None = None) -> Classes:
    """omega in period Z (0 left out unless ``zero``)."""
    return Classes(1, (0,), zero, period, sign)


ZERO = Classes(1, (), True)


@dataclass(frozen=True)
class Roots:
    """The real solutions of ``equation`` (SymPy text, '... = 0'), each in a certified interval.

    With a ``period`` p: omega in root + pZ for each listed root in [0, p) (an irrational
    class).  Without: the isolated roots listed; ``complete`` says whether they are all
    of them (a decay bound beyond ``bound`` and a certified count inside), else ``pattern``
    says what is left out.  An interval (lo, hi) with lo == hi is an exact rational root.
    """

    equation: str
    roots: tuple[tuple[Fraction, Fraction], ...]
    period: int | None = None
    complete: bool = True
    pattern: str = ""
    bound: Fraction | None = None  # complete: every root has |omega| <= bound; else the roots are listed there

    def as_json(self) -> dict:
        out = {"equation": self.equation, "roots": [list(_outward(lo, hi)) for lo, hi in self.roots],
               "period": self.period, "complete": self.complete}
        if self.pattern:
            out["pattern"] = self.pattern
        return out

    def contains_value(self, value) -> bool | None:
        """A float within FLOAT_NEAR (relative) of a root's certified interval is taken as that root; an
        exact rational only an exact rational root.  None where the set is not complete and no root is near."""
        exact = isinstance(value, (int, Fraction))
        x = Fraction(value) if exact else Fraction(float(value))  # a float or an exact SymPy irrational
        slack = Fraction(0) if exact else Fraction(FLOAT_NEAR) * max(1, abs(x))
        if self.period is not None:
            x = x % self.period
        for lo, hi in self.roots:
            if lo == hi:
                if abs(x - lo) <= slack:
                    return True
            elif not exact and lo - slack <= x <= hi + slack:
                return True
            elif self.period is not None and not exact and x + self.period <= hi + slack and x + self.period >= lo - slack:
                return True
        inside = self.complete or (self.period is None and self.bound is not None and abs(x) <= self.bound)
        return False if inside else None


@dataclass(frozen=True)
class Relation:
    """An equation between omega and N (and nothing simpler): at each N its own omega, not solved."""

    equation: str

    def as_json(self) -> dict:
        return {"equation": self.equation, "roots": [], "period": None, "complete": False,
                "pattern": "a relation between omega and N: for each N its own omega, not solved"}

    def contains_value(self, value) -> None:
        return None


Element = str | Classes | Roots | Relation


def _outward(lo: Fraction, hi: Fraction) -> tuple[float, float]:
    """Floats around [lo, hi], rounded outward so the float interval still holds the root."""
    a, b = float(lo), float(hi)
    if Fraction(a) > lo:
        a = math.nextafter(a, -math.inf)
    if Fraction(b) < hi:
        b = math.nextafter(b, math.inf)
    return a, b


def element_from_json(e) -> Element:
    if isinstance(e, str):
        if e not in (ANY, NONZERO):
            raise ValueError(f"element {e!r}: allowed strings are 'any' and 'nonzero'")
        return e
    if "equation" in e:
        roots = tuple((_fraction(lo), _fraction(hi)) for lo, hi in e.get("roots", []))
        if e.get("pattern", "").startswith("a relation"):
            return Relation(e["equation"])
        return Roots(e["equation"], roots, e.get("period"), bool(e.get("complete", False)), e.get("pattern", ""))
    q, period, residues = int(e["q"]), int(e.get("period", 1)), tuple(int(r) for r in e["r"])
    if q < 1 or period < 1 or not all(0 <= r < q * period for r in residues):  # as the output writes them
        raise ValueError(f"element {e!r}: q and period are integers >= 1 and each r in 0 .. q*period - 1")
    return classes(q, residues, bool(e.get("zero", False)), period, e.get("sign"))


def _fraction(value) -> Fraction:
    return Fraction(value) if isinstance(value, (int, str)) else Fraction(float(value))


def contains(big: Element, small: Element) -> bool:
    """small is a subset of big (decided for classes, ANY and NONZERO; equal equations for the rest)."""
    if big == ANY or big == small:
        return True
    if isinstance(small, Classes) and small.nowhere:
        return True
    if big == NONZERO:
        return small == NONZERO or (isinstance(small, (Classes, Roots)) and not _has_zero(small))
    if isinstance(big, Classes) and isinstance(small, Classes):
        if big.sign == NONNEGATIVE and small.sign != NONNEGATIVE and small.r:
            return False
        q, period = math.lcm(big.q, small.q), math.lcm(big.period, small.period)
        return small.residues(q, period) <= big.residues(q, period) and (big.zero or not small.zero)
    return False


def _has_zero(e: Element) -> bool:
    if isinstance(e, Classes):
        return e.zero
    if isinstance(e, Roots):
        return any(lo == hi == 0 for lo, hi in e.roots)
    return True


def union(a: Element, b: Element) -> Element | None:
    """One element for a | b when there is one, else None."""
    if contains(a, b):
        return a
    if contains(b, a):
        return b
    if NONZERO in (a, b):
        other = b if a == NONZERO else a
        return ANY if isinstance(other, Classes) and other.zero and not other.sign else None
    if isinstance(a, Classes) and isinstance(b, Classes) and (a.sign == b.sign or not a.r or not b.r):
        sign = a.sign if a.r else b.sign  # {0} alone has no sign to keep
        q, period = math.lcm(a.q, b.q), math.lcm(a.period, b.period)
        return classes(q, a.residues(q, period) | b.residues(q, period), a.zero or b.zero, period, sign)
    return None


def element_contains(e: Element, value) -> bool | None:
    """Whether the real ``value`` (a Fraction or int for rationals, a float otherwise) lies in e (None: unknown)."""
    if e == ANY:
        return True
    if e == NONZERO:
        return value != 0
    return e.contains_value(value)


def sort_key(e: Element):
    if e == ANY:
        return (0, "")
    if e == NONZERO:
        return (1, "")
    if isinstance(e, Classes):
        return (2, repr(e))
    return (3, repr(e))
