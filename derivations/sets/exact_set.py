"""The set where a statement holds: a union of alternatives, each frequencies x N.

An alternative has one element per frequency component (``elements``) and an N-set
(``NSet``: every N >= 1, only some N, N >= n0, or every N but some).  ``ExactSet`` is
the object users get: ``.words``, ``.latex``, ``.json``, ``.contains(omega, N)``,
built back from its JSON by ``ExactSet.from_json`` and compared by meaning with
``same_set`` (or ``==``): the same union whatever the order or spelling.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from itertools import combinations

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.sets import words as _words
from whitenoise_verify.derivations.sets.elements import (ANY, NONZERO, Classes, Element, Relation, Roots, contains,
    element_contains, element_from_json, sort_key, union)

N_KINDS = ("all", "only", "min", "except")


@dataclass(frozen=True, order=True)
class NSet:
    """The N >= 1 of an alternative: 'all', 'only' (values), 'min' (N >= values[0]) or 'except' (values)."""

    kind: str = "all"
    values: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        assert self.kind in N_KINDS and all(v >= 1 for v in self.values), self

    def holds(self, n: int) -> bool:
        if self.kind == "all":
            return True
        if self.kind == "only":
            return n in self.values
        if self.kind == "min":
            return n >= self.values[0]
        return n not in self.values

    def covers(self, other: "NSet") -> bool:
        """Every N of ``other`` is one of ours."""
        if self.kind == "all" or self == other:
            return True
        if other.kind == "only":
            return all(self.holds(n) for n in other.values)
        if other.kind == "min":
            return (self.kind == "min" and self.values[0] <= other.values[0]) or (
                self.kind == "except" and all(n < other.values[0] for n in self.values))
        if other.kind == "except" and self.kind == "except":
            return set(self.values) <= set(other.values)
        return other.kind != "all" and self.kind == "except" and other.kind == "min"

    def as_json(self) -> dict | None:
        if self.kind == "all":
            return None
        return {self.kind: self.values[0]} if self.kind == "min" else {self.kind: list(self.values)}

    @staticmethod
    def from_json(data) -> "NSet":
        if data is None:
            return EVERY_N
        ((kind, value),) = data.items()
        values = (int(value),) if kind == "min" else tuple(sorted({int(v) for v in value}))
        return NSet(kind, values) if not (kind == "min" and values[0] <= 1) else EVERY_N


EVERY_N = NSet()


def only(*values: int) -> NSet:
    return NSet("only", tuple(sorted(set(values))))


@dataclass(frozen=True)
class Alternative:
    """One piece of the union: omega_c in elements[c] for each component, and N in ``n``."""

    elements: tuple[Element, ...]
    n: NSet = EVERY_N

    def as_json(self):
        elements = [e if isinstance(e, str) else e.as_json() for e in self.elements]
        n = self.n.as_json()
        return elements if n is None else {"omega": elements, "N": n}

    @property
    def complete(self) -> bool:
        return not any(isinstance(e, Relation) or (isinstance(e, Roots) and not e.complete) for e in self.elements)


def alternative(a) -> Alternative:
    """An Alternative from itself or from a plain tuple of elements (every N)."""
    return a if isinstance(a, Alternative) else Alternative(tuple(a))


def covers(big, small) -> bool:
    """Every point of the alternative ``small`` lies in ``big``."""
    big, small = alternative(big), alternative(small)
    return big.n.covers(small.n) and all(contains(b, s) for b, s in zip(big.elements, small.elements))


def within(inner, outer) -> bool:
    """Every alternative of the union ``inner`` lies in one alternative of ``outer``."""
    return all(any(covers(o, a) for o in outer) for a in inner)


def _empty(a: Alternative) -> bool:
    return any(isinstance(e, Classes) and e.nowhere for e in a.elements) or (a.n.kind == "only" and not a.n.values)


def simplify(alternatives) -> tuple[Alternative, ...]:
    """A short union: empty alternatives dropped, subsumed ones removed, near-twins merged.

    Two alternatives with the same N-set that agree in every component but one are
    replaced by one with the union in that component (when one element says it);
    repeated until nothing changes.
    """
    alts = {alternative(a) for a in alternatives}
    alts = {a for a in alts if not _empty(a)}
    changed = True
    while changed:
        changed = False
        for a, b in combinations(sorted(alts, key=_key), 2):
            if covers(a, b) or covers(b, a):
                alts.discard(b if covers(a, b) else a)
                changed = True
                break
            differing = [i for i, (x, y) in enumerate(zip(a.elements, b.elements)) if x != y]
            if a.n == b.n and len(differing) == 1:
                i = differing[0]
                merged = union(a.elements[i], b.elements[i])
                if merged is not None:
                    alts -= {a, b}
                    alts.add(Alternative(a.elements[:i] + (merged,) + a.elements[i + 1:], a.n))
                    changed = True
                    break
            elif a.elements == b.elements and {a.n.kind, b.n.kind} == {"only"}:
                alts -= {a, b}
                alts.add(Alternative(a.elements, NSet("only", tuple(sorted(set(a.n.values) | set(b.n.values))))))
                changed = True
                break
    return tuple(sorted(alts, key=_key))


def _key(a: Alternative):
    return (tuple(sort_key(e) for e in a.elements), a.n)


def everywhere(alternatives) -> bool:
    return any(all(e == ANY for e in alternative(a).elements) and alternative(a).n.kind == "all"
               for a in alternatives)


NOTHING_FOUND = "no point found"  # the words of an empty set that is not complete (never "nowhere")


@dataclass(frozen=True, eq=False)
class ExactSet:
    """Where a statement holds, as a union of ``Alternative``; ``names`` name the components."""

    alternatives: tuple[Alternative, ...]
    names: tuple[str, ...] = ("omega",)
    leaves_out: tuple[str, ...] = field(default=())  # what the set does not decide, in words

    @staticmethod
    def of(alternatives, names=("omega",), leaves_out=()) -> "ExactSet":
        return ExactSet(simplify(alternatives), tuple(names), tuple(leaves_out))

    @property
    def complete(self) -> bool:
        return not self.leaves_out and all(a.complete for a in self.alternatives)

    @property
    def json(self) -> list:
        """The set as JSON: a list of alternatives (the ``holds_exactly_on`` of a verdict)."""
        return [a.as_json() for a in self.alternatives]

    @staticmethod
    def from_json(data, names: tuple[str, ...] | None = None) -> "ExactSet":
        """The set a ``json`` value describes (names default to omega, or omega_1, omega_2)."""
        alternatives = []
        for entry in data:
            if isinstance(entry, dict):
                alternatives.append(Alternative(tuple(element_from_json(e) for e in entry["omega"]),
                                                NSet.from_json(entry.get("N"))))
            else:
                alternatives.append(Alternative(tuple(element_from_json(e) for e in entry)))
        if names is None:
            width = len(alternatives[0].elements) if alternatives else 1
            names = ("omega",) if width == 1 else tuple(f"omega_{k + 1}" for k in range(width))
        return ExactSet.of(alternatives, names)

    @property
    def words(self) -> str:
        """The set in words: "omega a nonzero integer or 4 omega an odd integer".

        An empty set is "nowhere" only where it is complete (a theorem); an empty set that
        leaves points undecided is "no point found".
        """
        if not self.alternatives and self.leaves_out:
            return NOTHING_FOUND
        return words(self.alternatives, self.names)

    @property
    def latex(self) -> str:
        """The set as math: each alternative a conjunction, the union as 'or'."""
        return latex(self.alternatives, self.names)

    def contains(self, omega, N: int | None = None) -> bool | None:
        """Whether the statement holds at omega (a number, or a tuple on the torus) and N.

        Rationals as ``int`` or ``fractions.Fraction`` are decided exactly; a float is
        taken as a real number near it (inside a certified root interval counts).
        N=None asks whether it holds there for every N >= 1.  None: the set does not
        decide (a relation between omega and N, or roots it does not list).
        """
        if N is not None and (isinstance(N, bool) or not isinstance(N, int) or not N >= 1):
            raise InvalidArgument(f"N={N!r} must be an integer >= 1")
        point = tuple(omega) if isinstance(omega, (tuple, list)) else (omega,)
        if len(point) != len(self.names):
            raise InvalidArgument(f"omega={omega!r} has {len(point)} components; this set has {len(self.names)} "
                                  f"({', '.join(self.names)})")
        point = tuple(_point_value(v) for v in point)
        unknown = False
        for a in self.alternatives:
            if N is None and a.n.kind != "all":
                continue
            if N is not None and not a.n.holds(N):
                continue
            answers = [_relation_at(e, point, N) if isinstance(e, Relation) else element_contains(e, v)
                       for e, v in zip(a.elements, point)]
            if all(x is True for x in answers):
                return True
            unknown |= any(x is None for x in answers) and not any(x is False for x in answers)
        # outside every alternative: a theorem only where the set leaves nothing out, else undecided
        return None if unknown or self.leaves_out else False

    @property
    def everywhere(self) -> bool:
        return everywhere(self.alternatives)

    @property
    def nowhere(self) -> bool:
        return not self.alternatives

    def __str__(self) -> str:
        return self.words

    def __eq__(self, other) -> bool:
        return isinstance(other, ExactSet) and same_set(self, other)

    def __hash__(self) -> int:
        return hash(len(self.alternatives))


def FrequencySet(alternatives, names: tuple[str, ...] = ("omega",)) -> ExactSet:
    """The set of the given alternatives (tuples of elements, or ``Alternative``), as an ``ExactSet``."""
    return ExactSet.of(alternatives, names)


def _point_value(value):
    """A point's value as the elements take it: int, Fraction, float, or an exact SymPy irrational."""
    if isinstance(value, bool):
        raise InvalidArgument(f"omega={value!r} is a bool, not a number")
    if isinstance(value, (int, Fraction)):
        return value
    if isinstance(value, float):
        if value != value or abs(value) == float("inf"):
            raise InvalidArgument(f"omega={value!r} must be a finite real number")
        return value
    rational = getattr(value, "is_rational", None)
    if rational:
        return Fraction(int(value.p), int(value.q))
    if rational is False and getattr(value, "is_extended_real", None):
        return value  # an exact irrational: in no residue class, and not 0
    raise InvalidArgument(f"omega={value!r}: cannot decide whether it is a rational real number")


def _relation_at(e: Relation, point, n) -> bool | None:
    """False where the relation's left side is clearly nonzero at (omega, N) (30 digits), else None."""
    if n is None or not all(isinstance(v, (int, Fraction)) for v in point) or len(point) != 1 or not e.equation:
        return None  # (a relation read back from words has no equation)
    import sympy as sp  # noqa: PLC0415  (the relation is SymPy text)

    lhs = sp.sympify(e.equation.partition("=")[0], locals={"N": sp.Symbol("N"), "omega": sp.Symbol("omega")})
    w = point[0]
    value = lhs.subs({sp.Symbol("omega"): sp.Rational(w.numerator, w.denominator) if isinstance(w, Fraction)
                      else sp.Integer(w), sp.Symbol("N"): n}).evalf(30)
    if value.has(sp.nan, sp.zoo) or not value.is_number:
        return None
    return False if abs(complex(value)) > 1e-20 else None


def _same_element(a: Element, b: Element) -> bool:
    if isinstance(a, Roots) and isinstance(b, Roots):
        return (a.period == b.period and a.complete == b.complete and len(a.roots) == len(b.roots)
                and all(lo1 <= hi2 and lo2 <= hi1 for (lo1, hi1), (lo2, hi2) in zip(sorted(a.roots), sorted(b.roots))))
    if isinstance(a, Relation) and isinstance(b, Relation):
        return True
    return a == b


def same_set(a: ExactSet, b: ExactSet) -> bool:
    """The same union of classes, roots and N-sets, whatever the order or spelling of either.

    Both are brought to canonical form (``simplify``); classes compare exactly, certified
    root intervals by overlap, relations by being there.
    """
    left, right = simplify(a.alternatives), simplify(b.alternatives)
    if len(left) != len(right):
        return False
    unmatched = list(right)
    for x in left:
        match = next((y for y in unmatched if x.n == y.n and len(x.elements) == len(y.elements)
                      and all(_same_element(e, f) for e, f in zip(x.elements, y.elements))), None)
        if match is None:
            return False
        unmatched.remove(match)
    return True


# --- words and LaTeX of a union --------------------------------------------------------


def _alternative_words(a: Alternative, names) -> str:
    parts = [_words.element_words(e, n) for e, n in zip(a.elements, names)]
    if len(names) > 1 and all(e == ANY for e in a.elements):
        parts = ["every real " + ", ".join(names)]
    n = _words.n_words(a.n.kind, a.n.values)
    if n and all(e == ANY for e in a.elements) and len(names) == 1:
        return f"{n} ({parts[0]})"
    return ", ".join(parts + ([n] if n else []))


def words(alternatives, names: tuple[str, ...]) -> str:
    alternatives = [alternative(a) for a in alternatives]
    if not alternatives:
        return "nowhere"
    if everywhere(alternatives):
        return f"{names[0]} any real" if len(names) == 1 else "every real " + ", ".join(names)
    texts = [_alternative_words(a, names) for a in alternatives]
    # "omega in 0, 1/3 + 2Z, omega != 0" restricts its own alternative: after it a bare "or" would read as
    # part of the restriction (``reader``: "or" binds tighter than ","), so such a union takes "; or".
    plain = len(names) == 1 and all(a.n.kind == "all" for a in alternatives) and not any(
        f", {names[0]} " in t for t in texts)
    return (" or " if plain else "; or ").join(texts)


def latex(alternatives, names: tuple[str, ...]) -> str:
    alternatives = [alternative(a) for a in alternatives]
    if not alternatives:
        return r"\emptyset"

    def one(a: Alternative) -> str:
        parts = [_words.element_latex(e, n) for e, n in zip(a.elements, names)]
        n = _words.n_latex(a.n.kind, a.n.values)
        return r",\ ".join(parts + ([n] if n else []))

    return r" \;\text{ or }\; ".join(one(a) for a in alternatives)


def member(alternatives, point, n: int | None = None) -> bool:
    """Whether the point (one value per component) lies in the union (for every N when n is None)."""
    return ExactSet(tuple(alternative(a) for a in alternatives), tuple("omega" for _ in point)).contains(
        tuple(point), n) is True


def as_json(alternatives) -> list:
    return [alternative(a).as_json() for a in alternatives]


def from_json(data) -> tuple[Alternative, ...]:
    return ExactSet.from_json(data).alternatives


__all__ = ["ANY", "EVERY_N", "NONZERO", "Alternative", "ExactSet", "FrequencySet", "NSet", "alternative", "as_json", "covers",
           "everywhere", "from_json", "latex", "member", "only", "same_set", "simplify", "within", "words"]
