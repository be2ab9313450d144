"""The rebuilt statements as people write them: the document's terms, then the exact residual.

SymPy hands an exact form back expanded (the real basis' Var P is 18 terms).  A person
writes the terms the document has (those free of sinc, which survive as omega -> oo)
and then the residual collected by powers of N, each coefficient as short as it goes.
``written`` builds that form:

* the residual is collected by powers of N, with the common factor of its coefficients
  or its factor in N alone taken out first where that is shorter (``form_size``: terms
  as printed, inner sums included);
* each coefficient is the shortest of a few equivalent normal forms: expanded,
  factored, and reduced modulo the polynomial relations between the
  s_k = sinc(k pi omega) of one frequency under several monomial orders;
* those relations are derived, not typed in (``relations``): the multiple-angle
  formulas (``sympy.expand_trig``) give sin(k a) in sin and cos of a base angle, and a
  Groebner basis eliminates the angle, its sine and cosine; each relation is then
  proved an identity by ``identities.vanishes_off_zero``;
* the printed form is a small tree (``Terms``, ``Scaled``, ``Ratio``, ...) that keeps
  the order and the brackets through printing; ``value`` is its SymPy value, and
  ``proved_equal`` proves it equal to the expanded form with the same decision procedure.

>>> from whitenoise_verify.derivations import N, power_variance
>>> form = written(power_variance("real"))
>>> len(form_terms(form)), len(top_terms(sp.expand(power_variance("real"))))
(5, 18)
>>> proved_equal(form, power_variance("real"))
True
"""

from __future__ import annotations

import math
from functools import cache

import sympy as sp

from whitenoise_verify.derivations import identities
from whitenoise_verify.derivations.model import N, omega


# --- counting ----------------------------------------------------------------------


def top_terms(expr: sp.Expr) -> tuple[sp.Expr, ...]:
    """The terms at the top level of a sum (one term for anything else)."""
    return sp.Add.make_args(expr)


def expanded_terms(expr: sp.Expr) -> int:
    """How many terms SymPy's expansion of expr has (unevaluated sums inside it flattened first)."""
    flat = sp.Add(*(sp.expand(t) for t in top_terms(sp.sympify(expr))))
    return len(top_terms(sp.expand(flat)))


def size(expr: sp.Expr) -> int:
    """Terms as printed, inner sums included: a(b + c) + d counts 3, its expansion ab + ac + d too."""
    if expr.is_Add:
        return sum(size(a) for a in expr.args)
    inner = [size(a) for a in expr.args if a.has(sp.Add)] if expr.args else []
    return max(1, sum(inner))


def _cost(expr: sp.Expr) -> tuple[int, int, int]:
    return size(expr), len(top_terms(expr)), sp.count_ops(expr)


# --- the s_k and their relations ---------------------------------------------------------


def rate(atom: sp.Expr, component: sp.Symbol) -> sp.Rational | None:
    """r with atom = sinc(r pi component), r > 0 rational; None for any other sinc."""
    ratio = sp.cancel(atom.args[0] / (sp.pi * component))
    return ratio if ratio.is_Rational and ratio > 0 else None


def sinc_atoms(expr: sp.Expr, components=(omega,)) -> dict[sp.Symbol, tuple[sp.Expr, ...]]:
    """For each frequency component, the sinc(r pi component) in expr, by increasing rate r."""
    found = {}
    for c in components:
        atoms = [a for a in sp.sympify(expr).atoms(sp.sinc) if rate(a, c) is not None]
        if atoms:
            found[c] = tuple(sorted(atoms, key=lambda a: rate(a, c)))
    return found


def _base(rates) -> sp.Rational:
    """The largest rational b with every rate an integer multiple of b."""
    top = math.gcd(*(int(r.p) for r in rates))
    bottom = math.lcm(*(int(r.q) for r in rates))
    return sp.Rational(top, bottom)


@cache
def _relations(rates: tuple[sp.Rational, ...]) -> tuple[tuple[sp.Symbol, ...], tuple[sp.Expr, ...]]:
    """(s_1..s_k, the relations between them) for s_i = sinc(rate_i a), a = pi omega != 0.

    r a s = sin(r a) = sin(m theta) with theta = b a; ``expand_trig`` writes sin(m theta)
    as a polynomial in T = sin(theta), C = cos(theta); with T^2 + C^2 = 1 and U a = 1
    (a != 0, which is where s = sin(r a)/(r a)), a lex Groebner basis of these
    polynomials, restricted to the ones free of U, a, T and C, generates every polynomial
    relation between the s_i (elimination theory).
    """
    s = tuple(sp.Dummy(f"s{i}") for i in range(len(rates)))
    a, t, c, u, theta = sp.Dummy("a"), sp.Dummy("T"), sp.Dummy("C"), sp.Dummy("U"), sp.Dummy("theta")
    b = _base(rates)
    system = [t**2 + c**2 - 1, u * a - 1]
    for r, si in zip(rates, s):
        multiple = sp.expand_trig(sp.sin(int(r / b) * theta)).subs({sp.sin(theta): t, sp.cos(theta): c})
        system.append(r * a * si - sp.expand(multiple))
    basis = sp.groebner(system, u, a, t, c, *s, order="lex")
    eliminated = tuple(g for g in basis.exprs if not g.has(u, a, t, c))
    return s, eliminated


_MULTIPLE_MAX = 4  # relations are derived among rates at most 4 times a common base (see ``relations``)


def _subfamilies(rates: tuple[sp.Rational, ...]) -> list[tuple[sp.Rational, ...]]:
    """For each rate b: the rates that are b, 2b, 3b or 4b, where there are at least two of them.

    Elimination with sin(m theta) of high degree m is slow (minutes at m = 8 with four
    rates); the double-angle relations people use, s_2 s_6 = (4 s_4^2 - s_2^2)/3 and the
    like, live among small multiples of one base.  A normal form needs some relations,
    not all of them, so the restriction costs at most a shorter form missed.
    """
    out = []
    for b in rates:
        members = tuple(r for r in rates if (r / b).is_Integer and r / b <= _MULTIPLE_MAX)
        if len(members) >= 2 and members not in out:
            out.append(members)
    return out


def relations(atoms: tuple[sp.Expr, ...], component: sp.Symbol = omega) -> tuple[sp.Expr, ...]:
    """Polynomial relations between these sinc(r pi component), as expressions equal to 0.

    Every relation between rates at most 4 times a common base (``_subfamilies``), derived
    by elimination (``_relations``).

    >>> s2, s4, s6 = (sp.sinc(k * sp.pi * omega) for k in (2, 4, 6))
    >>> relations((s2, s4, s6))
    (sinc(2*pi*omega)**2 + 3*sinc(2*pi*omega)*sinc(6*pi*omega) - 4*sinc(4*pi*omega)**2,)
    """
    by_rate = {rate(a, component): a for a in atoms}
    found = []
    for members in _subfamilies(tuple(sorted(by_rate))):
        symbols, eliminated = _relations(members)
        back = {s: by_rate[r] for s, r in zip(symbols, members)}
        found += [sp.expand(g.xreplace(back)) for g in eliminated]
    return tuple(dict.fromkeys(found))


def relation_proved(relation: sp.Expr, component: sp.Symbol = omega) -> bool:
    """The relation is 0 for every real value of the component (0 included), by ``identities``."""
    at_omega = relation.xreplace({component: omega}) if component != omega else relation
    return identities.vanishes_off_zero(at_omega) and sp.simplify(at_omega.subs(omega, 0)) == 0


# --- one coefficient ----------------------------------------------------------------


@cache
def _basis_for(relations_: tuple[sp.Expr, ...], gens: tuple[sp.Expr, ...], order: str):
    return sp.groebner(relations_, *gens, order=order)


def _orders(gens: tuple[sp.Expr, ...]):
    """Each s_k in turn as the largest variable (the one a reduction removes first), in two monomial orders."""
    rotations = [gens[i:] + gens[:i] for i in range(len(gens))]
    return [(tuple(reversed(r)), o) for r in rotations for o in ("grevlex", "lex")]


_FACTORED = 3  # how many of the shortest expanded forms are also tried factored (factor is the slow step)


def _normal_forms(expr: sp.Expr, families: dict) -> list[sp.Expr]:
    """expr expanded and factored, and reduced modulo each family's relations under several orders."""
    expanded = sp.expand(expr)
    reduced_forms = [expanded]
    for component, atoms in families.items():
        found = relations(atoms, component)
        if not found:
            continue
        for gens, order in _orders(atoms):
            try:
                basis = _basis_for(found, gens, order)
                _, remainder = sp.reduced(expanded, list(basis.exprs), *gens, order=order)
            except sp.PolynomialError:
                break  # not a polynomial in these s_k: no reduction
            reduced_forms.append(sp.expand(remainder))
    unique = sorted(dict.fromkeys(reduced_forms), key=_cost)
    return [*unique, sp.factor(expr), *(sp.factor(f) for f in unique[:_FACTORED])]


def shortest(expr: sp.Expr, components=(omega,)) -> sp.Expr:
    """The coefficient in the fewest terms among its normal forms (ties: fewer operations)."""
    return min(_normal_forms(expr, sinc_atoms(expr, components)), key=_cost)


# --- the printed form: a small tree, so that the order and the grouping survive printing ---------------


class Terms(tuple):
    """A sum printed in this order; an item is a SymPy expression or another node."""

    @property
    def value(self) -> sp.Expr:
        return sp.Add(*(value(t) for t in self))


class Scaled(tuple):
    """factor * (inner): (factor, inner), inner a node."""

    @property
    def value(self) -> sp.Expr:
        return self[0] * value(self[1])


class Product(tuple):
    """A product printed in this order; an item is a SymPy expression or another node."""

    @property
    def value(self) -> sp.Expr:
        return sp.Mul(*(value(t) for t in self))


class Ratio(tuple):
    """numerator / denominator, each a SymPy expression or a node."""

    @property
    def value(self) -> sp.Expr:
        return value(self[0]) / value(self[1])


class Power(tuple):
    """base ** exponent, base a node."""

    @property
    def value(self) -> sp.Expr:
        return value(self[0]) ** self[1]


NODES = (Terms, Scaled, Product, Ratio, Power)


def value(item) -> sp.Expr:
    """The SymPy value of a printed form (an expression is its own value)."""
    return item.value if isinstance(item, NODES) else item


def form_size(item) -> int:
    """``size`` of a printed form: its terms as printed, inner sums included."""
    if isinstance(item, (Terms, Product)):
        return sum(form_size(t) for t in item)
    if isinstance(item, Scaled):
        return (size(item[0]) if item[0].has(sp.Add) else 0) + form_size(item[1])
    if isinstance(item, Ratio):
        return form_size(item[0]) + (form_size(item[1]) if not _monomial(item[1]) else 0)
    if isinstance(item, Power):
        return form_size(item[0])
    return size(item)


def form_terms(item) -> tuple:
    """The top-level terms of a printed form."""
    if isinstance(item, Terms):
        return tuple(item)
    return (item,) if isinstance(item, NODES[1:]) else top_terms(item)


def _monomial(item) -> bool:
    return not isinstance(item, NODES) and not item.has(sp.Add)


def _form_cost(item) -> tuple[int, int, int]:
    return form_size(item), len(form_terms(item)), sp.count_ops(value(item))


def _sum(items: list):
    return Terms(items) if len(items) > 1 else items[0]


# --- the residual ---------------------------------------------------------------------


def _by_power_of_N(expr: sp.Expr) -> dict[int, sp.Expr] | None:
    """expr as sum_k N^k c_k with c_k free of N; None if it is not a Laurent polynomial in N."""
    out: dict[int, sp.Expr] = {}
    for term in top_terms(sp.expand(expr)):
        coefficient, power = term.as_independent(N, as_Add=False)
        if power == 1:
            k = 0
        elif power == N:
            k = 1
        elif power.is_Pow and power.base == N and power.exp.is_Integer:
            k = int(power.exp)
        else:
            return None
        out[k] = out.get(k, sp.Integer(0)) + coefficient
    return {k: c for k, c in out.items() if c != 0}


def _power_term(k: int, coefficient: sp.Expr) -> sp.Expr:
    """N^k c, without letting SymPy multiply a number into a sum (2 (a + b) stays so)."""
    return coefficient if k == 0 else sp.Mul(N**k, coefficient)


def _grouped(expr: sp.Expr, components):
    """sum_k N^k c_k, highest power first, each c_k at its shortest."""
    powers = _by_power_of_N(expr)
    if not powers:
        return None
    return _sum([_power_term(k, shortest(c, components)) for k, c in sorted(powers.items(), reverse=True)])


def _content(expr: sp.Expr, components):
    """g (sum_k N^k c_k / g), g the common factor of the coefficients c_k."""
    powers = _by_power_of_N(expr)
    if not powers or len(powers) < 2:
        return None
    g = sp.factor(sp.gcd_list([sp.expand(c) for c in powers.values()]))
    if g.is_Number:
        return None
    inner = _grouped(sp.expand(sp.cancel(expr / g)), components)
    return None if inner is None else Scaled((g, inner))


def _N_factor(expr: sp.Expr, components):
    """p(N) (the rest, grouped) when the residual has a factor p(N) in N alone."""
    in_N, rest = sp.Integer(1), sp.Integer(1)
    for f in sp.Mul.make_args(sp.factor(expr)):
        if f.free_symbols == {N}:
            in_N *= f
        else:
            rest *= f
    if not sp.fraction(in_N)[0].has(N):
        return None  # only 1/N^k: that is what grouping by N shows already
    inner = _grouped(sp.expand(rest), components)
    return None if inner is None else Scaled((in_N, inner))


def _by_monomial(expr: sp.Expr, components):
    """sum over the sinc monomials m of m times its coefficient, factored in N."""
    atoms = [a for family in sinc_atoms(expr, components).values() for a in family]
    try:
        poly = sp.Poly(sp.expand(expr), *atoms)
    except sp.PolynomialError:
        return None
    return _sum([sp.factor(c) * sp.Mul(*(a**e for a, e in zip(atoms, exps))) for exps, c in poly.terms()])


def written_residual(expr: sp.Expr, components=(omega,)):
    """The residual grouped by powers of N, with its common factor or its factor in N out where that is shorter.

    (Not a Laurent polynomial in N: the shorter of factored and collected by sinc monomials.)
    """
    grouped = _grouped(expr, components)
    if grouped is None:
        candidates = [sp.factor(expr), _by_monomial(expr, components)]
    else:
        candidates = [grouped, _content(expr, components), _N_factor(expr, components)]
    return min((c for c in candidates if c is not None), key=_form_cost)


# --- the whole statement -----------------------------------------------------------------


def _sinc_free(term: sp.Expr, components) -> bool:
    return not sinc_atoms(term, components)


def _plain(term: sp.Expr) -> bool:
    """A number, a power of N, or a sum of them: what merges into the document's 2 - 3/(2N)."""
    return not term.atoms(sp.Function, sp.Sum, sp.Integral) and term.free_symbols <= {N}


def _head_key(term: sp.Expr):
    """The document's terms: placeholders first, then by falling power of N."""
    if not _plain(term):
        return (0, 1 if term.could_extract_minus_sign() else 0)
    numerator, denominator = sp.fraction(sp.together(term))
    return (1, -(sp.degree(numerator, N) - sp.degree(denominator, N)))


def _head(terms: list[sp.Expr]) -> list[sp.Expr]:
    """The sinc-free terms, plain numbers and powers of N merged, in the document's order."""
    plain = sp.expand(sp.Add(*[t for t in terms if _plain(t)]))
    others = [t for t in terms if not _plain(t)]
    return sorted([*others, *(t for t in top_terms(plain) if t != 0)], key=_head_key)


def _fractions(expr: sp.Expr, components) -> tuple[sp.Expr, dict[sp.Expr, sp.Expr]]:
    """expr as a polynomial part plus numerator / denominator for each sinc-holding denominator."""
    polynomial, fractions = sp.Integer(0), {}
    for term in top_terms(expr):
        numerator, denominator = sp.fraction(sp.together(term))
        if _sinc_free(denominator, components):
            polynomial += term
        else:
            key = sp.factor(denominator)
            fractions[key] = fractions.get(key, sp.Integer(0)) + numerator
    return polynomial, fractions


def _denominator(expr: sp.Expr, components):
    """A factored denominator: its number and powers of N, then each sinc-holding factor written."""
    plain, written_factors = [], []
    for f in sp.Mul.make_args(expr):
        base, power = f.as_base_exp()
        if _sinc_free(base, components):
            plain.append(f)
        else:
            written_factors.append(Power((written(base, components), power)) if power != 1
                                   else written(base, components))
    if not written_factors:
        return expr
    inner = written_factors[0] if len(written_factors) == 1 else Product(written_factors)
    return Scaled((sp.Mul(*plain), inner))


def written(expr: sp.Expr, components=(omega,)):
    """expr as people write it: the document's terms, then the residual grouped by powers of N.

    A printed form (``Terms`` and the other nodes, or a SymPy expression); ``value`` gives
    its SymPy value, which is expr's: ``proved_equal`` proves it.
    """
    expr = sp.sympify(expr)
    if not sinc_atoms(expr, components):
        if _plain(expr) and expr.has(N):
            return _sum(_head(list(top_terms(sp.expand(expr)))))
        return expr
    polynomial, fractions = _fractions(expr, components)
    parts: list = []
    if polynomial != 0:
        expanded = top_terms(sp.expand(polynomial))
        parts += _head([t for t in expanded if _sinc_free(t, components)])
        residual = sp.Add(*[t for t in expanded if not _sinc_free(t, components)])
        if residual != 0:
            parts += list(form_terms(written_residual(residual, components)))
    for denominator, numerator in fractions.items():
        parts.append(Ratio((written(sp.expand(numerator), components), _denominator(denominator, components))))
    return _sum(parts)


def proved_equal(form, expr: sp.Expr, components=(omega,)) -> bool:
    """The printed form equals expr for every real frequency (0 included) and every N, by ``identities``.

    With two frequency components the difference is split by the monomials in the second
    one's sinc atoms, and every coefficient, then a function of the first alone, is
    decided; all of them 0 is sufficient, which is all a proof needs.
    """
    d = sp.expand(sp.expand(value(form)) - sp.expand(expr))
    if d == 0:
        return True
    d = sp.cancel(sp.together(d)) if d.has(sp.sinc) else d
    numerator = sp.fraction(sp.together(d))[0]
    pieces = [sp.expand(numerator)]
    if len(components) > 1:
        second = [a for family in sinc_atoms(numerator, components[1:]).values() for a in family]
        if second:
            pieces = [c for _, c in sp.Poly(sp.expand(numerator), *second).terms()]
    first = components[0]
    for piece in pieces:
        at = piece.xreplace({first: omega}) if first != omega else piece
        if at.free_symbols & set(components[1:]):
            return False  # a coefficient still holds the second component: not decided here
        if not (identities.vanishes_off_zero(at) and sp.simplify(at.subs(omega, 0)) == 0):
            return False
    return True
