"""Where two conditions of one alternative both hold: the intersection of elements, of N-sets, of alternatives.

What ``reader`` needs to read "omega in 0, 1/3 + 2Z, omega != 0" or "N = 1 (omega any real)":
an intersection computed exactly where an element says it (classes with classes, with
"!= 0" and ">= 0"; N-sets with N-sets), and an ``Unreadable`` naming both where none
does (classes and roots).  None means that no point is in both.
"""

from __future__ import annotations

import math

from whitenoise_verify.derivations.sets.elements import ANY, NONNEGATIVE, NONZERO, Classes, Element, Roots, classes
from whitenoise_verify.derivations.sets.exact_set import EVERY_N, Alternative, NSet
from whitenoise_verify.derivations.sets.spelling import MAX_MODULUS, Unreadable


def _refuse(x: Element, y: Element, at: int):
    from whitenoise_verify.derivations.sets.words import element_words  # noqa: PLC0415  (only for the message)

    raise Unreadable(f"'{element_words(x, 'omega')}' and '{element_words(y, 'omega')}' joined by ',' are not a "
                     "set the suite describes", at)


def meet(x: Element, y: Element, at: int) -> Element | None:
    """The points of both x and y (None: there are none); an ``Unreadable`` where no element says them."""
    if x == ANY or x == y:
        return y
    if y == ANY:
        return x
    if y == NONZERO:
        x, y = y, x
    if x == NONZERO:
        if isinstance(y, Classes):
            return Classes(y.q, y.r, False, y.period, y.sign) if y.r else None
        if isinstance(y, Roots) and (0, 0) not in y.roots:
            return y
        if isinstance(y, Roots) and y.period is None:
            kept = tuple(r for r in y.roots if r != (0, 0))
            return Roots(y.equation, kept, None, y.complete, y.pattern) if kept or not y.complete else None
        _refuse(x, y, at)
    if isinstance(x, Classes) and isinstance(y, Classes):
        q, period = math.lcm(x.q, y.q), math.lcm(x.period, y.period)
        if q * period > MAX_MODULUS:
            raise Unreadable(f"classes finer than q * period = {MAX_MODULUS}", at)
        residues = x.residues(q, period) & y.residues(q, period)
        zero = x.zero and y.zero
        if not residues and not zero:
            return None
        sign = NONNEGATIVE if NONNEGATIVE in (x.sign, y.sign) and residues else None
        return classes(q, residues, zero, period, sign)
    _refuse(x, y, at)


def _excluded(n: NSet, at: int) -> set[int]:
    """The N a cofinite N-set leaves out."""
    if n.kind == "min":
        if n.values[0] > 10**4:
            raise Unreadable("'N >= b' with b above 10000 joined to 'N != ...'", at)
        return set(range(1, n.values[0]))
    return set(n.values) if n.kind == "except" else set()


def meet_n(a: NSet, b: NSet, at: int) -> NSet | None:
    """The N of both (None: there are none): finite with anything is finite; cofinite ones leave out both lists."""
    if a == EVERY_N or a == b:
        return b
    if b == EVERY_N:
        return a
    if a.kind == "only" or b.kind == "only":
        finite, other = (a, b) if a.kind == "only" else (b, a)
        kept = tuple(v for v in finite.values if other.holds(v))
        return NSet("only", kept) if kept else None
    if a.kind == b.kind == "min":
        return NSet("min", (max(a.values[0], b.values[0]),))
    excluded = _excluded(a, at) | _excluded(b, at)
    top = max(excluded)
    return NSet("min", (top + 1,)) if excluded == set(range(1, top + 1)) else NSet("except", tuple(sorted(excluded)))


def meet_alternatives(a: Alternative, b: Alternative, at: int) -> Alternative | None:
    """Component by component and in N (None: the two share no point)."""
    n = meet_n(a.n, b.n, at)
    elements = []
    for x, y in zip(a.elements, b.elements):
        e = meet(x, y, at)
        if e is None or (isinstance(e, Classes) and e.nowhere):
            return None
        elements.append(e)
    return None if n is None else Alternative(tuple(elements), n)


def nonnegative(a: Alternative, index: int, positive: bool, name: str, at: int) -> Alternative | None:
    """The alternative with only the points omega >= 0 (> 0 if ``positive``) of its classes at ``index``."""
    e = a.elements[index]
    if not isinstance(e, Classes):
        raise Unreadable(f"'{name} >= 0' restricts a class of numbers, as in '{name} an even integer, "
                         f"{name} >= 0' or '{name} = 0, 1, 2, ...'", at)
    if not e.r:
        return None if positive else a
    restricted = classes(e.q, e.r, e.zero and not positive, e.period, NONNEGATIVE)
    return Alternative(a.elements[:index] + (restricted,) + a.elements[index + 1:], a.n)


__all__ = ["meet", "meet_alternatives", "meet_n", "nonnegative"]
