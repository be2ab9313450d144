"""Words and LaTeX for elements, N-sets and sets: "omega a nonzero integer or 4 omega an odd integer"."""

from __future__ import annotations

import math
from fractions import Fraction

from whitenoise_verify.derivations.sets.elements import ANY, NONNEGATIVE, NONZERO, Classes, Element, Relation, Roots


def _levels(c: Classes) -> dict[int, set[int]]:
    """The residues grouped by the reduced denominator d of r/q: {d: {numerators mod d}}."""
    levels: dict[int, set[int]] = {}
    for r in c.r:
        g = math.gcd(r, c.q)
        levels.setdefault(c.q // g, set()).add(r // g)
    return levels


def _full(levels: dict[int, set[int]], d: int) -> bool:
    coprime = {a for a in range(d) if math.gcd(a, d) == 1} if d > 1 else {0}
    return levels.get(d, set()) == coprime


def _scaled(d: int, name: str) -> str:
    return name if d == 1 else f"{d} {name}"


def _fraction_text(value: Fraction) -> str:
    return str(value.numerator) if value.denominator == 1 else f"{value.numerator}/{value.denominator}"


def _period_one_words(c: Classes, name: str) -> str:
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
            kind = "an odd integer" if d in (2, 4, 8, 16) else f"an integer prime to {d}"
            parts.append(f"{_scaled(d, name)} {kind}")
        else:
            parts.append(f"{name} in {', '.join(f'{a}/{d}' for a in sorted(levels[d]))} + Z")
    if c.zero and whole is None:
        parts.append(f"{name} = 0")
    return " or ".join(parts)


def _periodic_words(c: Classes, name: str) -> str:
    p = c.period
    if c.q == 1 and c.r == (0,):
        kind = "an even integer" if p == 2 else f"a multiple of {p}"
        return f"{name} {kind if c.zero else 'a nonzero ' + kind.split(' ', 1)[1]}"
    if c.q == 1 and p == 2 and c.r == (1,):
        return f"{name} an odd integer" + (f" or {name} = 0" if c.zero else "")
    shown = ", ".join(_fraction_text(Fraction(r, c.q)) for r in c.r)
    text = f"{name} in {shown} + {p}Z"
    if 0 in c.r and not c.zero:
        text += f", {name} != 0"
    elif c.zero and 0 not in c.r:
        text += f" or {name} = 0"
    return text


def _class_words(c: Classes, name: str) -> str:
    if not c.r:
        return f"{name} = 0" if c.zero else "nowhere"
    if c.sign == NONNEGATIVE:
        if c.q == 1 and c.r == (0,) and c.period == 1:
            return f"{name} = 0, 1, 2, ..." if c.zero else f"{name} a positive integer"
        plain = Classes(c.q, c.r, c.zero, c.period)
        return f"{_class_words(plain, name)}, {name} >= 0"
    return _period_one_words(c, name) if c.period == 1 else _periodic_words(c, name)


def _roots_text(roots, digits: int = 6) -> str:
    out = []
    for lo, hi in roots:
        if lo == hi:
            out.append(_fraction_text(lo))
        else:
            out.append(f"{float((lo + hi) / 2):.{digits}g}")
    return ", ".join(out)


def _roots_words(e: Roots, name: str) -> str:
    if e.period is not None:
        lattice = "Z" if e.period == 1 else f"{e.period}Z"
        return (f"{name} in theta + {lattice} for theta = {_roots_text(e.roots)} "
                f"(the roots in [0, {e.period}) of {e.equation})")
    listed = f"{name} = {_roots_text(e.roots)}" if e.roots else f"no {name}"
    if e.complete:
        return f"{listed} (every real root of {e.equation})"
    return f"{listed} (roots of {e.equation}; {e.pattern})"


def element_words(e: Element, name: str) -> str:
    if e == ANY:
        return f"{name} any real"
    if e == NONZERO:
        return f"{name} != 0"
    if isinstance(e, Classes):
        return _class_words(e, name)
    if isinstance(e, Roots):
        return _roots_words(e, name)
    if isinstance(e, Relation):
        return f"at each N possibly isolated {name} where a relation between {name} and N holds (not solved)"
    raise TypeError(e)


def n_words(kind: str, values: tuple[int, ...]) -> str:
    if kind == "all":
        return ""
    if kind == "min":
        return f"N >= {values[0]}"
    shown = ", ".join(map(str, values))
    if kind == "only":
        return f"N = {shown}" if len(values) == 1 else f"N in {{{shown}}}"
    return f"N != {shown}" if len(values) == 1 else f"N not in {{{shown}}}"


# --- LaTeX -----------------------------------------------------------------------


def _latex_name(name: str) -> str:
    head, _, index = name.partition("_")
    head = "\\" + head if head == "omega" else head
    return f"{head}_{{{index}}}" if index else head


def _fraction_latex(value: Fraction) -> str:
    if value.denominator == 1:
        return str(value.numerator)
    sign = "-" if value < 0 else ""
    return rf"{sign}\tfrac{{{abs(value.numerator)}}}{{{value.denominator}}}"


def _class_latex(c: Classes, name: str) -> str:
    lattice = r"\mathbb{Z}" if c.period == 1 else rf"{c.period}\mathbb{{Z}}"
    if c.sign == NONNEGATIVE:
        lattice = rf"({lattice} \cap [0, \infty))"
    pieces = []
    for r in c.r:
        if r == 0:
            pieces.append(rf"{lattice}\setminus\{{0\}}" if not c.zero else lattice)
        else:
            pieces.append(rf"{_fraction_latex(Fraction(r, c.q))} + {lattice}")
    if c.zero and 0 not in c.r:
        pieces.append(r"\{0\}")
    return rf"{name} \in " + r" \cup ".join(rf"\left({p}\right)" if "+" in p or "setminus" in p else p
                                              for p in pieces)


def _roots_latex(e: Roots, name: str) -> str:
    import sympy as sp  # noqa: PLC0415  (the equation is SymPy text: printed through sympy.latex)

    lhs, _, rhs = e.equation.partition("=")
    equation = f"{sp.latex(sp.sympify(lhs))} = {sp.latex(sp.sympify(rhs or '0'))}"
    if e.period is not None:
        lattice = r"\mathbb{Z}" if e.period == 1 else rf"{e.period}\mathbb{{Z}}"
        return rf"{name} \in \theta + {lattice},\ {equation}\ (\theta \approx {_roots_text(e.roots)})"
    where = rf"{name} \approx {_roots_text(e.roots)}" if e.roots else r"\emptyset"
    note = "" if e.complete else r"\ \text{(" + e.pattern + ")}"
    return rf"{where}\ \text{{ where }} {equation}{note}"


def element_latex(e: Element, name: str) -> str:
    name = _latex_name(name)
    if e == ANY:
        return rf"{name} \in \mathbb{{R}}"
    if e == NONZERO:
        return rf"{name} \neq 0"
    if isinstance(e, Classes):
        return r"\emptyset" if e.nowhere else _class_latex(e, name)
    if isinstance(e, Roots):
        return _roots_latex(e, name)
    return (r"\text{at each } N \text{ possibly isolated } " + name
            + r" \text{ where a relation between } " + name + r" \text{ and } N \text{ holds (not solved)}")


def n_latex(kind: str, values: tuple[int, ...]) -> str:
    if kind == "all":
        return ""
    if kind == "min":
        return rf"N \geq {values[0]}"
    shown = ", ".join(map(str, values))
    if kind == "only":
        return f"N = {shown}" if len(values) == 1 else rf"N \in \{{{shown}\}}"
    return rf"N \neq {shown}" if len(values) == 1 else rf"N \notin \{{{shown}\}}"
