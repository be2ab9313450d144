"""Sets of frequencies built from rational residue classes: the exact set where a statement holds.

A set is a union of alternatives; an alternative has one element per frequency
component; an element is ``ANY`` (every real), ``NONZERO`` (every real but 0) or
``Classes(q, r, zero)``: omega in the union of r_i/q + Z, with omega = 0 left out
unless ``zero`` (so ``Classes(1, (0,))`` is "omega a nonzero integer" and
``Classes(1, (), True)`` is "omega = 0").  This module only represents, simplifies
and describes sets (in words, LaTeX and JSON); ``zeros`` computes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations

from whitenoise_verify.derivations.errors import InvalidArgument

ANY = "any"
NONZERO = "nonzero"


@dataclass(frozen=True, order=True)
class Classes:
    """omega in the union of r/q + Z over r in ``r``; omega = 0 included only if ``zero``."""

    q: int
    r: tuple[int, ...]
    zero: bool = False

    def __post_init__(self) -> None:
        assert self.q >= 1 and all(0 <= r < self.q for r in self.r), self
        assert tuple(sorted(set(self.r))) == self.r, self

    @property
    def nowhere(self) -> bool:
        return not self.r and not self.zero

    def as_json(self) -> dict:
        return {"q": self.q, "r": list(self.r), "zero": self.zero}


Element = str | Classes
Alternative = tuple[Element, ...]


def classes(q: int, residues, zero: bool = False) -> Classes:
    """A Classes element in lowest terms: q is the lcm of the residues' reduced denominators."""
    residues = sorted({r % q for r in residues})
    lowest = math.lcm(1, *(q // math.gcd(r, q) for r in residues))
    return Classes(lowest, tuple(sorted({r * lowest // q for r in residues})), zero)


def _rationals(c: Classes, q: int) -> set[int]:
    """c's residues written over the denominator q (a multiple of c.q)."""
    return {r * (q // c.q) for r in c.r}


def contains(big: Element, small: Element) -> bool:
    """small is a subset of big."""
    if big == ANY:
        return True
    if big == NONZERO:
        return small == NONZERO or (isinstance(small, Classes) and not small.zero)
    if not isinstance(small, Classes):
        return False
    q = math.lcm(big.q, small.q)
    return _rationals(small, q) <= _rationals(big, q) and (big.zero or not small.zero)


def union(a: Element, b: Element) -> Element:
    if ANY in (a, b):
        return ANY
    if NONZERO in (a, b):
        other = b if a == NONZERO else a
        return ANY if isinstance(other, Classes) and other.zero else NONZERO
    q = math.lcm(a.q, b.q)
    return classes(q, _rationals(a, q) | _rationals(b, q), a.zero or b.zero)


def covers(big: Alternative, small: Alternative) -> bool:
    """Every point of the alternative ``small`` lies in ``big``."""
    return all(contains(b, s) for b, s in zip(big, small))


def within(inner, outer) -> bool:
    """Every alternative of the union ``inner`` lies in one alternative of ``outer``."""
    return all(any(covers(o, a) for o in outer) for a in inner)


def simplify(alternatives) -> tuple[Alternative, ...]:
    """A short union: empty alternatives dropped, subsumed ones removed, near-twins merged.

    Two alternatives that agree in every component but one are replaced by one with the
    union in that component; repeated until nothing changes.
    """
    alts = {a for a in alternatives if not any(isinstance(e, Classes) and e.nowhere for e in a)}
    changed = True
    while changed:
        changed = False
        for a, b in combinations(sorted(alts, key=_key), 2):
            differing = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
            if covers(a, b) or covers(b, a):
                alts.discard(b if covers(a, b) else a)
            elif len(differing) == 1:
                i = differing[0]
                alts -= {a, b}
                alts.add(a[:i] + (union(a[i], b[i]),) + a[i + 1:])
            else:
                continue
            changed = True
            break
    return tuple(sorted(alts, key=_key))


def _key(alternative: Alternative):
    return tuple((0, "") if e == ANY else (1, "") if e == NONZERO else (2, repr(e)) for e in alternative)


def everywhere(alternatives) -> bool:
    return any(all(e == ANY for e in a) for a in alternatives)


def as_json(alternatives) -> list:
    return [[e if isinstance(e, str) else e.as_json() for e in a] for a in alternatives]


def from_json(data) -> tuple[Alternative, ...]:
    def element(e):
        return e if isinstance(e, str) else Classes(int(e["q"]), tuple(int(r) for r in e["r"]), bool(e["zero"]))

    return tuple(tuple(element(e) for e in a) for a in data)


# --- words and LaTeX -------------------------------------------------------------


def _levels(c: Classes) -> dict[int, set[int]]:
    """The residues grouped by the reduced denominator d of r/q: {d: {numerators mod d}}."""
    levels: dict[int, set[int]] = {}
    for r in c.r:
        g = math.gcd(r, c.q)
        d = c.q // g
        levels.setdefault(d, set()).add(r // g)
    return levels


def _full(levels: dict[int, set[int]], d: int) -> bool:
    coprime = {a for a in range(d) if math.gcd(a, d) == 1} if d > 1 else {0}
    return levels.get(d, set()) == coprime


def _scaled(d: int, name: str) -> str:
    return name if d == 1 else f"{d} {name}"


def _class_words(c: Classes, name: str) -> str:
    if not c.r:
        return f"{name} = 0" if c.zero else "nowhere"
    levels = _levels(c)
    # The largest divisor D of q whose every level is full: "D omega an integer".
    whole = max((d for d in range(1, c.q + 1) if c.q % d == 0
                 and all(_full(levels, e) for e in range(1, d + 1) if d % e == 0)), default=None)
    parts = []
    if whole is not None:
        parts.append(f"{_scaled(whole, name)} {'an' if c.zero else 'a nonzero'} integer")
    for d in sorted(levels):
        if whole is not None and whole % d == 0:
            continue
        if _full(levels, d):
            kind = "an odd integer" if d in (2, 4, 8, 16) and d % 2 == 0 else f"an integer prime to {d}"
            parts.append(f"{_scaled(d, name)} {kind}")
        else:
            parts.append(f"{name} in {', '.join(f'{a}/{d}' for a in sorted(levels[d]))} + Z")
    if c.zero and whole is None:
        parts.append(f"{name} = 0")
    return " or ".join(parts)


def element_words(e: Element, name: str) -> str:
    if e == ANY:
        return f"{name} any real"
    if e == NONZERO:
        return f"{name} != 0"
    return _class_words(e, name)


def words(alternatives, names: tuple[str, ...]) -> str:
    """The set in words: "omega a nonzero integer or 4 omega an odd integer"."""
    if not alternatives:
        return "nowhere"
    if len(names) == 1:
        return " or ".join(element_words(a[0], names[0]) for a in alternatives)
    if everywhere(alternatives):
        return "every real " + ", ".join(names)
    phrases = []
    for a in alternatives:
        parts = [element_words(e, n) for e, n in zip(a, names)]
        phrases.append(", ".join(parts))
    return "; or ".join(phrases)


def _class_latex(c: Classes, name: str) -> str:
    pieces = []
    for r in c.r:
        if r == 0:
            pieces.append(r"\mathbb{Z}\setminus\{0\}" if not c.zero else r"\mathbb{Z}")
        else:
            g = math.gcd(r, c.q)
            pieces.append(rf"\tfrac{{{r // g}}}{{{c.q // g}}} + \mathbb{{Z}}")
    if c.zero and 0 not in c.r:
        pieces.append(r"\{0\}")
    return rf"{name} \in " + r" \cup ".join(rf"\left({p}\right)" if "+" in p or "setminus" in p else p
                                              for p in pieces)


def element_latex(e: Element, name: str) -> str:
    if e == ANY:
        return rf"{name} \in \mathbb{{R}}"
    if e == NONZERO:
        return rf"{name} \neq 0"
    if e.nowhere:
        return r"\emptyset"
    return _class_latex(e, name)


def _latex_name(name: str) -> str:
    return "\\" + name if name.startswith("omega") else name


def latex(alternatives, names: tuple[str, ...]) -> str:
    """The set as math: each alternative a conjunction, the union as 'or'."""
    names = tuple(_latex_name(n) for n in names)
    if not alternatives:
        return r"\emptyset"
    return r" \;\text{ or }\; ".join(
        r",\ ".join(element_latex(e, n) for e, n in zip(a, names)) for a in alternatives)


# --- membership ------------------------------------------------------------------


def element_contains(e: Element, value) -> bool:
    """Whether the real ``value`` (a Fraction or int for rationals, a float otherwise) lies in e."""
    if e == ANY:
        return True
    if value == 0:
        return e == ANY or (isinstance(e, Classes) and e.zero)
    if e == NONZERO:
        return True
    if not isinstance(value, (int, Fraction)):
        return False  # a residue class holds only rationals
    scaled = Fraction(value) * e.q
    return scaled.denominator == 1 and int(scaled) % e.q in e.r


def member(alternatives, point) -> bool:
    """Whether the point (one value per component) lies in the union."""
    return any(all(element_contains(e, v) for e, v in zip(a, point)) for a in alternatives)


# --- the set as one object -------------------------------------------------------


@dataclass(frozen=True)
class FrequencySet:
    """Where a statement holds exactly, as one object: the union ``alternatives`` over the components ``names``.

    Every set today holds for every N >= 1 (an identity in N); ``contains`` takes N so
    that a set which also says which N keeps the same call.

    Examples
    --------
    >>> s = FrequencySet((((classes(4, (0, 1, 3))),),), ("omega",))
    >>> s.words
    'omega a nonzero integer or 4 omega an odd integer'
    >>> s.contains(Fraction(3, 4), 64), s.contains(Fraction(1, 2), 64)
    (True, False)
    """

    alternatives: tuple[Alternative, ...]
    names: tuple[str, ...] = ("omega",)

    @property
    def words(self) -> str:
        return words(self.alternatives, self.names)

    @property
    def latex(self) -> str:
        return latex(self.alternatives, self.names)

    @property
    def json(self) -> list:
        """``holds_exactly_on``: a list of alternatives, each a list of per-component elements."""
        return as_json(self.alternatives)

    @property
    def everywhere(self) -> bool:
        return everywhere(self.alternatives)

    @property
    def nowhere(self) -> bool:
        return not self.alternatives

    def contains(self, omega, N: int = 1) -> bool:
        """Whether the point lies in the set: ``omega`` one value per component (a bare value for one).

        A value is an ``int``, a ``Fraction``, a float (taken at its exact binary value) or
        a SymPy number, whose rationality is decided exactly (``sqrt(2)`` lies in no
        residue class).  N must be an integer >= 1.
        """
        if isinstance(N, bool) or not isinstance(N, int) or not N >= 1:
            raise InvalidArgument(f"N={N!r} must be an integer >= 1")
        point = tuple(omega) if isinstance(omega, (tuple, list)) else (omega,)
        if len(point) != len(self.names):
            raise InvalidArgument(f"omega={omega!r} has {len(point)} components; this set has {len(self.names)} "
                             f"({', '.join(self.names)})")
        return member(self.alternatives, tuple(_exact_point(v) for v in point))

    def __str__(self) -> str:
        return self.words


def _exact_point(value):
    """A point's value as ``member`` takes it: a Fraction for a rational, the value itself otherwise."""
    if isinstance(value, bool):
        raise InvalidArgument(f"omega={value!r} is a bool, not a number")
    if isinstance(value, (int, Fraction)):
        return value
    if isinstance(value, float):
        if value != value or abs(value) == float("inf"):
            raise InvalidArgument(f"omega={value!r} must be a finite real number")
        return Fraction(value)
    rational = getattr(value, "is_rational", None)
    if rational:
        return Fraction(int(value.p), int(value.q))
    if rational is False and getattr(value, "is_extended_real", None):
        return value  # an exact irrational number: in no residue class, and not 0
    raise InvalidArgument(f"omega={value!r}: cannot decide whether it is a rational real number")
