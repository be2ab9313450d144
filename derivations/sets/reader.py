"""A set written in words, read back into the set: "omega is a nonzero integer" -> ``ExactSet``.

What the suite prints for a set (``ExactSet.words``) reads back to that set, and so do
the spellings a person types for it ("omega an integer other than 0", "omega in Z \\ {0}",
"2*omega a nonzero integer", "every real omega"), so that an ``expected_condition`` is
compared with the computed set by meaning (``same_set``), not as text.  The spellings are
listed in ``docs/ci.md``.

Nothing is evaluated.  The text is bounded, cut into tokens of a whitelist (numbers; the
names omega, omega_1, omega_2, m, n and N; a fixed vocabulary), and read by recursive
descent into a small tree; the equations inside a roots note are kept as text.  Then
the tree becomes the set: a part is one alternative (a condition on one component or on
N, the rest free), ``or`` a union, ``,`` an intersection.  From loosest to tightest:
``;`` (or ``; or``) between alternatives, ``,`` (or ``and``) between the conditions of
one alternative, ``or`` between parts of one condition -- as the suite prints
"omega an odd integer or omega = 0, omega >= 0".

A number in a list of roots or points stands for what it was printed from: a fraction
p/q is exact, a decimal every real within half a unit of its last digit, an integer
every real within half a unit of its sixth significant digit (the suite prints roots to
six).  Certified roots then compare by overlap, as ``same_set`` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from whitenoise_verify.derivations.errors import InvalidArgument
from whitenoise_verify.derivations.sets.elements import ANY, NONNEGATIVE, NONZERO, ZERO, Element, Relation, Roots
from whitenoise_verify.derivations.sets.exact_set import EVERY_N, Alternative, ExactSet, NSet, simplify
from whitenoise_verify.derivations.sets.meet import meet_alternatives, nonnegative
from whitenoise_verify.derivations.sets.spelling import (ADJECTIVES, MAX_MODULUS, Token, Unreadable, exact, interval,
    lattice, note, tokens, whole)

MAX_LENGTH = 4000  # characters: the suite's longest condition (a roots note with its equation) is under 1000
MAX_DEPTH = 4  # parentheses read as conditions, nested ("N = 1 (omega any real)" is one)
MAX_N = 10**9
MAX_ALTERNATIVES = 256
EXAMPLE = ("write the set as 'holds on' prints it, e.g. 'omega a nonzero integer' or "
           "'N = 1 (omega any real); or 2 omega a nonzero integer' (docs/ci.md lists the spellings)")

_FAMILIES = {"omega": ("omega",), "omega_1": ("omega_1", "omega_2"), "omega_2": ("omega_1", "omega_2"),
             "m": ("m", "n"), "n": ("m", "n")}


# --- the tree: what the text says, before the names give it a width --------------------------


@dataclass(frozen=True)
class _Part:
    """One condition: component ``name`` (None: none) in ``element``, and N in ``n``."""

    name: str | None
    element: Element
    n: NSet
    at: int


@dataclass(frozen=True)
class _Sign:
    """'name >= 0' (or '> 0'): keeps only the nonnegative points of the classes it is joined to."""

    name: str
    positive: bool
    at: int


@dataclass(frozen=True)
class _AnyOf:
    parts: tuple
    at: int


@dataclass(frozen=True)
class _AllOf:
    parts: tuple
    at: int


_EVERYTHING = _Part(None, ANY, EVERY_N, 0)
_SOLE = "the component"  # the name of a condition that names none ("a nonzero integer")


# --- the reader ------------------------------------------------------------------------------------


class _Reader:
    def __init__(self, text: str, offset: int = 0, depth: int = 0) -> None:
        self.tokens, self.k, self.depth = tokens(text, offset), 0, depth

    # tokens
    def peek(self, ahead: int = 0) -> Token:
        return self.tokens[min(self.k + ahead, len(self.tokens) - 1)]

    def at(self, kind: str, value: str | None = None, ahead: int = 0) -> bool:
        t = self.peek(ahead)
        return t.kind == kind and (value is None or t.value == value)

    def take(self) -> Token:
        t = self.peek()
        self.k += 1
        return t

    def accept(self, kind: str, value: str | None = None) -> Token | None:
        return self.take() if self.at(kind, value) else None

    def expect(self, kind: str, value: str | None = None, what: str | None = None) -> Token:
        if not self.at(kind, value):
            self.fail(f"expected {what or repr(value)}")
        return self.take()

    def fail(self, problem: str, token: Token | None = None):
        if token is None:  # the problem is the token here: say what it is
            token = self.peek()
            problem += ", found " + ("the end" if token.kind == "end" else repr(
                "(" + token.value + ")" if token.kind == "paren" else token.value))
        raise Unreadable(problem, token.at)

    # the grammar
    def whole(self):
        tree = self.union()
        if not self.at("end"):
            self.fail("expected ';', ',' or 'or' between conditions")
        return tree

    def union(self):
        start, alternatives = self.peek().at, [self.conj()]
        while self.accept("sym", ";"):
            self.accept("word", "or")
            alternatives.append(self.conj())
        return alternatives[0] if len(alternatives) == 1 else _AnyOf(tuple(alternatives), start)

    def conj(self):
        start, items = self.peek().at, [self.group()]
        while self.accept("sym", ",") or self.accept("word", "and"):
            items.append(self.group())
        return items[0] if len(items) == 1 else _AllOf(tuple(items), start)

    def group(self):
        start, parts = self.peek().at, [self.part()]
        while self.accept("word", "or"):
            parts.append(self.part())
        if len(parts) > 1 and any(isinstance(p, _Sign) for p in parts):
            sign = next(p for p in parts if isinstance(p, _Sign))
            raise Unreadable(f"'{sign.name} >= 0' restricts what it is joined to with ',', not with 'or'", sign.at)
        return parts[0] if len(parts) == 1 else _AnyOf(tuple(parts), start)

    def part(self):
        t = self.peek()
        if t.kind == "paren":
            return self.inner(self.take())
        if t.kind == "N":
            return self.n_condition()
        if t.kind == "word" and t.value in ("nowhere", "everywhere", "every", "all", "at", "no"):
            return {"nowhere": self.nowhere, "everywhere": self.everywhere, "every": self.every, "all": self.every,
                    "at": self.relation, "no": self.no_roots}[t.value]()
        if t.kind == "word" and (t.value in ADJECTIVES or t.value in ("a", "an", "any", "integer", "real")):
            return self.predicate(Token("name", _SOLE, t.at), 1)  # "any real": the set's one component
        scale = 1
        if t.kind == "num":
            scale = whole(self.take(), 1, MAX_MODULUS, "the factor before a name")
            self.accept("sym", "*")
        name = self.expect("name", what="omega (or omega_1, omega_2, m, n) or N")
        return self.predicate(name, scale)

    def inner(self, paren: Token):
        if self.depth >= MAX_DEPTH:
            raise Unreadable(f"parentheses nested deeper than {MAX_DEPTH}", paren.at)
        return _Reader(paren.value, paren.at, self.depth + 1).whole()

    def nowhere(self):
        return _AnyOf((), self.take().at)

    def everywhere(self):
        self.take()
        return _EVERYTHING

    def every(self):
        """'every real omega_1, omega_2': each listed component any real (the others are free anyway)."""
        start = self.take()
        self.accept("word", "real")
        names = [self.expect("name", what="a name after 'every real'")]
        while (self.at("sym", ",") or self.at("word", "and")) and self.at("name", ahead=1) and (
                self.peek(2).kind in ("end", "paren") or self.peek(2).value in (",", ";", "or", "and")):
            self.take()
            names.append(self.take())
        return _AllOf(tuple(_Part(n.value, ANY, EVERY_N, n.at) for n in names), start.at)

    def predicate(self, name: Token, scale: int):
        if self.accept("word", "is") and self.at("num"):
            return self.points(name, scale)  # "omega is 0"
        t, at = self.peek(), name.at
        if t.kind == "sym" and t.value in ("!=", ">=", ">", "="):
            self.take()
            if t.value == "=":
                return self.points(name, scale)
            zero = self.expect("num", what="0")
            if Fraction(zero.value) != 0:
                self.fail(f"only '{name.value} {t.value} 0' is a condition here", zero)
            if t.value == "!=":
                return _Part(name.value, NONZERO, EVERY_N, at)
            return _Sign(name.value, t.value == ">", at)
        if self.accept("word", "in"):
            return self.member(name, scale)
        if t.kind == "word" and t.value == "any":
            self.take(), self.expect("word", "real"), self.accept("word", "number")
            return _Part(name.value, ANY, EVERY_N, at)
        if t.kind == "word" and t.value == "not":
            self.take()
            if Fraction(self.expect("num", what="0").value) != 0:
                self.fail(f"only '{name.value} is not 0' is a condition here", self.peek(-1))
            return _Part(name.value, NONZERO, EVERY_N, at)
        if t.kind == "word" and (t.value in ("a", "an", "integer", "multiple", "real") or t.value in ADJECTIVES):
            return _Part(name.value, self.kind(scale, at), EVERY_N, at)
        self.fail(f"expected what {name.value} is ('any real', 'a nonzero integer', '!= 0', '= 0', 'in 2Z', ...)")

    def kind(self, scale: int, at: int) -> Element:
        """'[a|an] [nonzero|positive|nonnegative] [even|odd] integer [prime to p] [other than 0]', 'multiple of p'."""
        self.accept("word", "a") or self.accept("word", "an")
        adjectives = []
        while self.peek().kind == "word" and self.peek().value in ADJECTIVES:
            adjectives.append(self.take().value)
        if self.accept("word", "real") or (adjectives == ["nonzero"] and not self.at("word", "integer")
                                           and not self.at("word", "multiple")):
            self.accept("word", "number")
            if set(adjectives) - {"nonzero"}:
                self.fail("a real number is only 'any real' or 'nonzero'")
            return NONZERO if adjectives else ANY
        parity = [a for a in adjectives if a in ("even", "odd")]
        if len(parity) > 1:
            self.fail("an integer is even or odd, not both")
        if self.accept("word", "multiple"):
            self.expect("word", "of")
            step = whole(self.expect("num", what="a whole number"), 1, MAX_MODULUS, "a multiple's factor")
            if parity:
                self.fail("write 'a multiple of p' without 'even' or 'odd'")
            offsets = [0]
        else:
            self.expect("word", "integer", "'integer' or 'multiple of p'")
            offsets, step = ([1], 2) if parity == ["odd"] else ([0], 2) if parity == ["even"] else ([0], 1)
            if self.accept("word", "prime"):
                self.expect("word", "to")
                p = whole(self.expect("num", what="a whole number"), 1, MAX_MODULUS, "'prime to p'")
                if parity:
                    self.fail("write 'an integer prime to p' without 'even' or 'odd'")
                offsets, step = [a for a in range(p) if math.gcd(a, p) == 1], p
        nonzero = bool({"nonzero", "positive"} & set(adjectives)) or self.other_than_zero()
        sign = NONNEGATIVE if {"positive", "nonnegative"} & set(adjectives) else None
        return lattice(offsets, Fraction(step), scale, at, False if nonzero else None, sign)

    def other_than_zero(self) -> bool:
        """'other than 0', 'different from 0', 'except 0', 'but not 0' after an integer."""
        start = self.k
        if self.accept("word", "other"):
            self.expect("word", "than")
        elif self.accept("word", "different"):
            self.expect("word", "from")
        elif self.accept("word", "but"):
            self.expect("word", "not")
        elif not self.accept("word", "except"):
            return False
        zero = self.expect("num", what="0")
        if exact(zero) != 0:
            self.k = start
            self.fail("only 0 can be left out of a class of integers")
        return True

    def numbers(self) -> tuple[bool, list[Token], bool]:
        """'a, b, c' with '...' before and/or after: (leading dots, numbers, trailing dots)."""
        lead = bool(self.accept("dots"))
        if lead:
            self.expect("sym", ",")
        values = [self.expect("num", what="a number")]
        while self.at("sym", ",") and (self.at("dots", ahead=1) or self.at("num", ahead=1) and not (
                self.at("name", ahead=2) or self.at("sym", "*", ahead=2))):  # ", 4 n an integer": a new condition
            self.take()
            if self.accept("dots"):
                return lead, values, True
            values.append(self.take())
        return lead, values, False

    def points(self, name: Token, scale: int):
        """'omega = 0', 'omega = 0, 1, 2, ...', 'omega = -0.44, 0.44 (every real root of EQ)', 'omega = 1/2'."""
        lead, values, tail = self.numbers()
        if self.at("paren"):
            if scale != 1 or lead or tail:
                self.fail("a roots note follows a plain list of roots")
            equation, complete, pattern, period = note(self.take())
            if period is not None:
                raise Unreadable("'the roots in [0, p)' belong to 'omega in theta + pZ for theta = ...'", name.at)
            roots = tuple(sorted(interval(v) for v in values))
            return _Part(name.value, Roots(equation, roots, None, complete, pattern), EVERY_N, name.at)
        return self.point_set(name, values, lead, tail, scale)

    def point_set(self, name: Token, values, lead: bool, tail: bool, scale: int):
        """Listed points: 0 is the class {0}, the others exact or printed roots; with '...' a progression."""
        if lead or tail:
            return _Part(name.value, self.progression(values, lead, tail, scale, name), EVERY_N, name.at)
        others = [v for v in values if Fraction(v.value) != 0]
        parts = [_Part(name.value, ZERO, EVERY_N, name.at)] if len(others) < len(values) else []
        if others:
            roots = sorted(tuple(x / scale for x in interval(v)) for v in others)
            subject = name.value if scale == 1 else f"{scale}*{name.value}"
            factors = [f"{subject} - {v.value}" for v in others]  # an equation these points solve, for its words
            equation = factors[0] if len(factors) == 1 else "*".join(f"({f})" for f in factors)
            parts.append(_Part(name.value, Roots(f"{equation} = 0", tuple(roots), None, True), EVERY_N, name.at))
        return parts[0] if len(parts) == 1 else _AnyOf(tuple(parts), name.at)

    def progression(self, values, lead: bool, tail: bool, scale: int, name: Token) -> Element:
        numbers = [exact(v) for v in values]
        steps = {b - a for a, b in zip(numbers, numbers[1:])}
        if len(numbers) < 2 or len(steps) != 1 or not steps.pop() > 0:
            raise Unreadable("a list with '...' needs two or more numbers rising by one step, as in "
                             "'0, 1, 2, ...'", values[0].at)
        step, first = numbers[1] - numbers[0], numbers[0]
        if lead and tail:
            return lattice([first], step, scale, name.at)
        if lead:
            raise Unreadable("'..., a, b' (every number below) is not a set of classes; "
                             "'..., a, b, ...' and 'a, b, ...' are", values[0].at)
        if not 0 <= first <= step:
            raise Unreadable(f"'{values[0].value}, ...' leaves out the nonnegative points below it: "
                             "start the list at 0 or at its step", values[0].at)
        return lattice([first % step], step, scale, name.at, first == 0, NONNEGATIVE)

    def member(self, name: Token, scale: int):
        """'omega in 2Z', 'in Z \\ {0}', 'in 1/8, 7/8 + Z', 'in {1/4, 3/4} + Z', 'in Z + 1/2', 'in R', 'in theta + Z ...'."""
        at = name.at
        if self.accept("sym", "R"):
            return _Part(name.value, NONZERO if self.without_zero() else ANY, EVERY_N, at)
        if self.accept("word", "theta"):
            return self.periodic_roots(name, scale)
        if (self.at("num") and self.at("sym", "Z", ahead=1)) or self.at("sym", "Z"):
            step = self.lattice_step()
            offsets = [exact(v) for v in self.numbers()[1]] if self.accept("sym", "+") else [Fraction(0)]
        else:
            braced = bool(self.accept("sym", "{"))
            lead, values, tail = self.numbers()
            if braced:
                self.expect("sym", "}")
            if braced and not self.at("sym", "+"):
                return self.point_set(name, values, lead, tail, scale)
            if lead or tail:
                self.fail("'...' lists points: write 'omega = 0, 1, 2, ...'")
            self.expect("sym", "+", "'+ Z' (or '+ pZ') after the numbers")
            step = self.lattice_step()
            offsets = [exact(v) for v in values]
        zero = False if self.without_zero() else None
        return _Part(name.value, lattice(offsets, step, scale, at, zero), EVERY_N, at)

    def lattice_step(self) -> Fraction:
        step = whole(self.take(), 1, MAX_MODULUS, "the period of 'pZ'") if self.at("num") else 1
        self.expect("sym", "Z", "'Z' or 'pZ'")
        return Fraction(step)

    def without_zero(self) -> bool:
        """'\\ {0}' after a set."""
        if not self.accept("sym", "\\"):
            return False
        self.expect("sym", "{")
        if exact(self.expect("num", what="0")) != 0:
            self.fail("only {0} can be taken out of a set here", self.peek(-1))
        self.expect("sym", "}")
        return True

    def periodic_roots(self, name: Token, scale: int):
        """'omega in theta + Z for theta = 0.195913, 0.804087 (the roots in [0, 1) of EQ)'."""
        self.expect("sym", "+")
        step = self.lattice_step()
        self.expect("word", "for"), self.expect("word", "theta"), self.expect("sym", "=")
        lead, values, tail = self.numbers()
        paren = self.expect("paren", what="'(the roots in [0, p) of EQUATION)'")
        equation, _, _, period = note(paren)
        if period is None or period != step or lead or tail or scale != 1:
            raise Unreadable(f"'theta + {step}Z' needs the note '(the roots in [0, {step}) of EQUATION)'", paren.at)
        roots = tuple(sorted(interval(v) for v in values))
        return _Part(name.value, Roots(equation, roots, int(period), True), EVERY_N, name.at)

    def relation(self):
        """'at each N possibly isolated omega where a relation between omega and N holds (not solved)'."""
        start = self.take()
        self.expect("word", "each"), self.expect("N", what="'N'")
        self.expect("word", "possibly"), self.expect("word", "isolated")
        name = self.expect("name", what="a name")
        for word in ("where", "a", "relation", "between"):
            self.expect("word", word)
        if self.expect("name", what=name.value).value != name.value:
            self.fail(f"the relation is between {name.value} and N", self.peek(-1))
        self.expect("word", "and"), self.expect("N", what="'N'"), self.expect("word", "holds")
        if self.at("paren"):
            remark = self.take()
            if " ".join(remark.value.split()).lower() != "not solved":
                raise Unreadable("a relation's note is '(not solved)'", remark.at)
        return _Part(name.value, Relation(""), EVERY_N, start.at)

    def no_roots(self):
        """'no omega (roots of EQ; what is left out)': a search that found no root; 'no point found': the
        empty set of a search that leaves points undecided (read as the empty set: completeness is not compared)."""
        start = self.take()
        if self.accept("word", "point"):
            self.expect("word", "found", what="'found' (no point found)")
            return _AnyOf((), start.at)
        name = self.expect("name", what="a name")
        equation, complete, pattern, period = note(self.expect("paren", what="'(roots of EQUATION; ...)'"))
        return _Part(name.value, Roots(equation, (), period, complete, pattern), EVERY_N, name.at)

    def n_condition(self):
        """'N = 1', 'N in {1, 2}', 'N >= 7', 'N > 6', 'N != 3', 'N not in {3, 5}', 'N <= 4', then '(omega ...)'."""
        start = self.take()
        said_is = self.accept("word", "is")
        t = Token("sym", "=", self.peek().at) if said_is and self.at("num") else self.take()  # "N is 1"
        if t.kind == "sym" and t.value in (">=", ">", "<=", "<"):
            bound = whole(self.expect("num", what="a whole number"), 0, MAX_N, "N's bound")
            bound += {">=": 0, ">": 1, "<=": 0, "<": -1}[t.value]
            if t.value in (">=", ">"):
                n = EVERY_N if bound <= 1 else NSet("min", (bound,))
            elif bound > 10**4:
                self.fail("'N <= b' takes b up to 10000", t)
            else:
                n = NSet("only", tuple(range(1, bound + 1)))
        elif t.kind == "sym" and t.value in ("=", "!="):
            values = self.whole_numbers()
            n = NSet("only" if t.value == "=" else "except", values)
        elif t.kind == "word" and t.value in ("in", "notin", "not"):
            if t.value == "not":
                self.expect("word", "in")
            self.expect("sym", "{")
            values = self.whole_numbers()
            self.expect("sym", "}")
            n = NSet("only" if t.value == "in" else "except", values)
        else:
            self.fail("expected 'N = 1', 'N >= 7', 'N != 3' or 'N in {1, 2}'", t)
        part = _Part(None, ANY, n, start.at)
        return _AllOf((part, self.inner(self.take())), start.at) if self.at("paren") else part

    def whole_numbers(self) -> tuple[int, ...]:
        lead, values, tail = self.numbers()
        if lead or tail:
            self.fail("N takes a finite list here: 'N >= 7' for every N from 7 on")
        return tuple(sorted({whole(v, 1, MAX_N, "N") for v in values}))


# --- the set the tree says ---------------------------------------------------------------------------


def _index(name: str, names: tuple[str, ...], at: int) -> int:
    if name == _SOLE and len(names) == 1:
        return 0
    if name == _SOLE:
        raise Unreadable(f"say which of {', '.join(names)} the condition is on", at)
    if name not in names:
        raise Unreadable(f"{name} is not a component of this set ({', '.join(names)})", at)
    return names.index(name)


def _evaluate(node, names: tuple[str, ...]) -> list[Alternative]:
    if isinstance(node, _Part):
        elements = [ANY] * len(names)
        if node.name is not None:
            elements[_index(node.name, names, node.at)] = node.element
        return [Alternative(tuple(elements), node.n)]
    if isinstance(node, _Sign):
        raise Unreadable(f"'{node.name} {'>' if node.positive else '>='} 0' alone is not a set the suite describes: "
                         "join it to a class with ',' ('omega an even integer, omega >= 0')", node.at)
    if isinstance(node, _AnyOf):
        return list(simplify([a for part in node.parts for a in _evaluate(part, names)]))
    unions = [_evaluate(p, names) for p in node.parts if not isinstance(p, _Sign)]
    if not unions:
        return _evaluate(node.parts[0], names)
    result = unions[0]
    for union in unions[1:]:
        result = [m for a in result for b in union if (m := meet_alternatives(a, b, node.at)) is not None]
        if len(result) > MAX_ALTERNATIVES:
            raise Unreadable(f"more than {MAX_ALTERNATIVES} alternatives", node.at)
        result = list(simplify(result))
    for sign in (p for p in node.parts if isinstance(p, _Sign)):
        index = _index(sign.name, names, sign.at)
        result = [s for a in result if (s := nonnegative(a, index, sign.positive, sign.name, sign.at)) is not None]
    return list(simplify(result))


def _names_in(node) -> set[str]:
    if isinstance(node, (_Part, _Sign)):
        return {node.name} - {None, _SOLE}
    return set().union(*(_names_in(p) for p in node.parts))


def _short(text: str, width: int = 80) -> str:
    return repr(text if len(text) <= width else text[: width - 3] + "...")


def _tree(text: object, name: str):
    if not isinstance(text, str):
        raise InvalidArgument(f"{name}={text!r} must be a string (the set in words, as 'holds on' prints it)")
    if len(text) > MAX_LENGTH:
        raise InvalidArgument(f"{name} of {len(text)} characters is too long; at most {MAX_LENGTH} are read")
    stripped = text.rstrip()
    if stripped.endswith(".") and not stripped.endswith("..."):
        stripped = stripped[:-1]  # a sentence's full stop
    try:
        return _Reader(stripped).whole()
    except Unreadable as error:
        raise InvalidArgument(f"{name}={_short(text)} cannot be read: {error.problem} (character {error.at + 1}); "
                              f"{EXAMPLE}") from None


def condition_names(text: str, name: str = "condition") -> tuple[str, ...] | None:
    """The components a set in words is over: ('omega',), ('omega_1', 'omega_2') or ('m', 'n'); None if it names none.

    >>> condition_names("omega_2 a nonzero integer"), condition_names("nowhere")
    (('omega_1', 'omega_2'), None)
    """
    found = _names_in(_tree(text, name))
    families = {_FAMILIES[n] for n in found}
    if len(families) > 1:
        raise InvalidArgument(f"{name}={_short(text)} names {', '.join(sorted(found))}: one set is over omega, "
                              "over omega_1 and omega_2, or over m and n")
    return families.pop() if families else None


def read_condition(text: str, name: str = "condition", names: tuple[str, ...] | None = None) -> ExactSet:
    """The set a condition in words says, over ``names`` (default: the names it uses, else omega).

    Parameters
    ----------
    text : str
        The set in words: what ``ExactSet.words`` prints, or a spelling of it (``docs/ci.md``).
    name : str
        What the text is, for the message of an ``InvalidArgument`` when it cannot be read.
    names : tuple of str, optional
        The components, when the caller knows them (a text naming no component, "nowhere",
        is then a set over them).

    Examples
    --------
    >>> from whitenoise_verify.derivations.sets import ExactSet
    >>> read_condition("omega is an integer other than 0").words
    'omega a nonzero integer'
    >>> read_condition("4*omega an odd integer") == ExactSet.from_json([[{"q": 4, "r": [1, 3], "zero": False}]])
    True
    """
    tree = _tree(text, name)
    names = tuple(names) if names is not None else condition_names(text, name) or ("omega",)
    try:
        return ExactSet.of(_evaluate(tree, names), names)
    except Unreadable as error:
        raise InvalidArgument(f"{name}={_short(text)} cannot be read: {error.problem} (character {error.at + 1}); "
                              f"{EXAMPLE}") from None


__all__ = ["EXAMPLE", "MAX_LENGTH", "condition_names", "read_condition"]
