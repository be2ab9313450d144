"""The complete procedure: where a difference d(omega, N) vanishes, as an ``ExactSet``.

d = P / D with P, D polynomials over K = Q(i, constants) in z = exp(i pi omega / Q),
omega, N, pi and the other symbols (``algebra``).  The statement holds at (omega, N)
exactly where P vanishes for every value of the other symbols and D does not, so:

- for every N at once: every coefficient f_j(z, omega, pi) of P in N and the others
  vanishes.  On a class (rational: z a root of unity; irrational: z algebraic on the
  circle) omega runs through infinitely many values and pi is transcendental over the
  algebraic numbers, so each coefficient of omega^a pi^b must vanish: z is a root of
  their gcd H(z), whose circle roots ``cyclotomic`` finds exactly (no bound on q).
  Off the classes, omega is a root of the gcd's other factor G(z, omega, pi)
  (``roots``, certified, with a decay bound); the coprime rest of the f_j has at most
  finitely many common zeros, and when one f_j is a constant multiple of G there are
  none at all;
- for some N only: a factor h(N) of every coefficient in z, omega, pi and the others
  makes the statement hold at h's positive integer roots, for every omega (``nsets``);
  what is left either cannot vanish (a coefficient is a constant multiple of h G),
  vanishes only at the N where a coefficient in N alone does (each such N then solved
  on its own), or ties omega to N: a ``Relation``, reported as not solved;
- omega = 0 is its own seam: d is evaluated there as printed (a printed 0/0 is undefined).
"""

from __future__ import annotations

import math
from fractions import Fraction

import sympy as sp

from whitenoise_verify.derivations import zeros
from whitenoise_verify.derivations.sets import algebra, cyclotomic, nsets, roots
from whitenoise_verify.derivations.sets.elements import ANY, NONZERO, ZERO, Relation, Roots, classes
from whitenoise_verify.derivations.sets.exact_set import EVERY_N, Alternative, ExactSet, NSet, only

_SAMPLE = (sp.Rational(3, 7), sp.Rational(355, 113))  # omega, pi where gcd degrees are bounded


def _seam(d: sp.Expr, omega: sp.Symbol, n_symbol, components=()) -> NSet | None:
    """The N at which d vanishes at omega = 0 as printed (None: at none, or undefined there)."""
    d0 = sp.sympify(d).subs(omega, 0).doit()
    if d0.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        return None
    form = algebra.field_form(d0, omega, components)
    if not form.numerator:
        return EVERY_N
    return _n_content(form, n_symbol)


def _n_content(form: algebra.FieldForm, n_symbol) -> NSet | None:
    if n_symbol not in form.ring.symbols:
        return None
    h = algebra.gcd_all(algebra.split(form.numerator, (form.index(n_symbol),)))
    if h.is_ground:
        return None
    found = nsets.positive_integer_roots(algebra.univariate(h, n_symbol))
    return only(*found) if found else None


def _class_alternatives(H, form: algebra.FieldForm, undefined: set, zero: bool) -> list:
    circle = cyclotomic.circle_roots(algebra.univariate(H, form.z))
    period = 2 * form.Q
    out = []
    residues = [Fraction(2 * form.Q * k, M) for k, M in circle.unity if (k, M) not in undefined]
    if residues:
        q = math.lcm(*(r.denominator for r in residues))
        out.append(classes(int(q), [int(r * q) for r in residues], zero, period))
    for w, points in circle.others:
        intervals = sorted(cyclotomic.angle_interval(p, form.Q) for p in points)
        p = _irrational_period(w, form.Q, len(points))
        intervals = tuple(iv for iv in intervals if iv[0] < p)
        out.append(Roots(_equation(cyclotomic.trig_form(w, form.omega, form.Q)), intervals, p))
    return out


def _irrational_period(w: sp.Poly, Q: int, kept: int) -> int:
    """The period of w's circle roots: 2Q / m for the largest m with w(z) a polynomial in z^m times z^j."""
    exponents = [k for (k,), _ in w.terms()]
    m = 2 * Q
    while m > 1:
        if (2 * Q) % m == 0 and len({e % m for e in exponents}) == 1 and kept % m == 0:
            return 2 * Q // m
        m -= 1
    return 2 * Q


def _equation(expr: sp.Expr) -> str:
    """'cos(2*pi*omega) = 1/3' for a cos(...) + b, else 'expr = 0'."""
    expr = sp.expand(expr)
    trig = [t for t in sp.Add.make_args(expr) if t.has(sp.cos, sp.sin, sp.sinc)]
    if len(trig) == 1:
        coeff, head = trig[0].as_coeff_Mul()
        rest = sp.expand(expr - trig[0])
        if not rest.has(sp.cos, sp.sin, sp.sinc):
            return f"{sp.sstr(head)} = {sp.sstr(-rest / coeff)}"
    return f"{sp.sstr(expr)} = 0"


def _undefined_classes(form: algebra.FieldForm) -> set:
    """(k, M) of the roots of unity where a denominator factor vanishes identically (d undefined there)."""
    out = set()
    for f, _ in form.denominators:
        h = algebra.gcd_all(algebra.split(f, (0,)))
        if h is not None and not h.is_ground:
            out |= set(cyclotomic.circle_roots(algebra.univariate(h, form.z)).unity)
    return out


def _without_monomial(polys: list) -> list:
    """The polynomials divided by the largest monomial dividing all of them."""
    low = None
    for p in polys:
        for monom in p.monoms():
            low = monom if low is None else tuple(min(a, b) for a, b in zip(low, monom))
    if low is None or not any(low):
        return polys
    ring = polys[0].ring
    return [ring.from_dict({tuple(a - b for a, b in zip(m, low)): c for m, c in p.terms()}) for p in polys]


def _extra_factor(Fall, H, form: algebra.FieldForm):
    """G / H, G the gcd of Fall in K[z, omega, pi]; computed exactly only when a specialization says it is not 1.

    For any values omega0, pi0 keeping f_1's degree in z, G(z, omega0, pi0) divides
    gcd_j f_j(z, omega0, pi0), so a gcd of H's degree there proves G / H free of z.
    """
    ring = Fall[0].ring
    gens = ring.gens
    Fall = _without_monomial(Fall)  # z^a omega^b pi^c: no root off omega = 0 (the seam's)
    H = _without_monomial([H])[0]
    f1 = Fall[0]
    special = [f.subs(gens[1], _SAMPLE[0]).subs(gens[2], _SAMPLE[1]) for f in Fall]
    bound = None
    if special[0].degree(0) == f1.degree(0):
        g = algebra.gcd_all(special)
        bound = g.degree(0) if g is not None else 0
    h_degree = H.degree(0)
    if bound == h_degree:
        if all(f.degree(1) <= 0 for f in Fall):
            return None
        atz = [f.subs(gens[0], sp.Rational(2, 3)).subs(gens[2], _SAMPLE[1]) for f in Fall]
        if atz[0].degree(1) == f1.degree(1):
            g = algebra.gcd_all(atz)
            if g is None or g.degree(1) <= 0:
                return None
    G = algebra.gcd_all(Fall)
    Hs = ring.from_dict({(m[0], 0, 0): c for m, c in H.terms()})
    rest = _without_monomial([G.quo(Hs)])[0]
    return None if rest.degree(0) <= 0 and rest.degree(1) <= 0 else rest


def _root_alternative(g, form: algebra.FieldForm, leaves_out: list, text: str | None = None):
    found = roots.real_roots(g, 0, 1, 2, form.Q)
    text = text or _equation(_real_form(g, form))
    if not found.real:
        leaves_out.append(f"the real roots of {text}, a complex equation (not searched)")
        return []
    if found.undecided:
        leaves_out.append(f"{len(found.undecided)} interval(s) near a root of {text} not decided")
    found_roots = tuple(_exact_if_rational(g, iv, form.Q) for iv in found.roots)
    found = roots.RootSearch(found_roots, found.undecided, found.bound, found.period, found.real)
    if found.period is not None:
        return [Roots(text, found.roots, found.period)] if found.roots else []
    if found.bound is None:
        pattern = (f"roots listed for |omega| <= {roots.WINDOW}; more may lie beyond, where the leading "
                   "coefficient in omega vanishes on the unit circle")
        return [Roots(text, found.roots, None, False, pattern, Fraction(roots.WINDOW))]
    if not found.roots:
        return []
    return [Roots(text, found.roots, None, not found.undecided, "" if not found.undecided else "undecided intervals",
                  found.bound)]


def _simplest_between(lo: Fraction, hi: Fraction) -> Fraction:
    """The rational of smallest denominator in [lo, hi] (Stern-Brocot)."""
    floor = math.floor(lo)
    if floor + 1 <= hi or floor == lo:
        return Fraction(floor if floor == lo else floor + 1)
    inverse = _simplest_between(1 / (hi - floor), 1 / (lo - floor))
    return floor + 1 / inverse


def _exact_if_rational(g, interval, Q: int):
    """(r, r) when the certified interval's root is a rational r (decided exactly), else the interval.

    At omega = r, z = exp(i pi r / Q) is a root of unity: g vanishes there exactly when every
    coefficient of pi in g(z, r, pi) vanishes at it (pi is transcendental), decided by ``cyclotomic``.
    """
    lo, hi = interval
    if lo == hi:
        return interval
    r = _simplest_between(lo, hi)
    if r.denominator > 10**4:
        return interval
    at = g.subs(g.ring.gens[1], sp.Rational(r.numerator, r.denominator))
    h = algebra.gcd_all(algebra.split(at, (0,)))
    if h is None:
        return (r, r)
    if h.is_ground:
        return interval
    turn = (r / (2 * Q)) % 1
    if (turn.numerator, turn.denominator) in set(cyclotomic.circle_roots(algebra.univariate(h, g.ring.symbols[0])).unity):
        return (r, r)
    return interval


def _as_printed(d: sp.Expr, form: algebra.FieldForm, n_symbol, H) -> str | None:
    """The roots' equation in the statement's own terms (sinc(pi omega)^2 = 1/2), when d is c h(N) g(omega).

    Only when H is trivial and d, divided by its factor in N alone, is free of N and of the
    other symbols (then its zeros off omega = 0 are exactly the roots' factor's); else None.
    """
    if not H.is_ground or len(form.ring.symbols) > 3 + (n_symbol in form.ring.symbols) or sp.count_ops(d) > 200:
        return None
    rest = sp.factor_terms(sp.factor(d))
    _, factors = rest.as_coeff_mul()
    kept = [f for f in factors if not (f.free_symbols <= {n_symbol})]
    if len(kept) != 1 or kept[0].has(n_symbol) or kept[0].is_Pow and kept[0].base.free_symbols <= {form.omega}:
        return None
    return _equation(kept[0] if not kept[0].is_Pow else kept[0].base)


def _real_form(g, form: algebra.FieldForm) -> sp.Expr:
    """g(z, omega, pi) z^(-n/2) sqrt(lambda) as a real expression in omega (for the equation's text)."""
    z, omega = form.z, form.omega
    ratio = roots.conjugate_ratio(g, 0)
    expr = algebra.to_expr(g).subs(zeros.PI, sp.pi)
    n = g.degree(0)
    unit = sp.sqrt(g.ring.domain.to_sympy(ratio)) if ratio is not None else 1
    expr = sp.expand(expr.subs(z, sp.exp(sp.I * sp.pi * omega / form.Q)) * sp.exp(-sp.I * sp.pi * omega * n / (2 * form.Q))
                     * unit)
    expr = sp.expand(sp.expand_complex(expr.rewrite(sp.cos)))
    return sp.re(expr) if expr.has(sp.I) else expr


def _remainder(form: algebra.FieldForm, n_symbol, h, G_degrees, d, omega, names, components=()) -> list:
    """What P / (h G) adds: nothing, the sets at special N, or a relation between omega and N.

    Each coefficient c of P in the other symbols is h G u.  When some u is a constant
    (c has G's degrees in z and omega and h's in N), P / (h G) never vanishes; when some u
    is free of z and omega, it vanishes only at the N where u does, each solved on its own.
    """
    P, ring = form.numerator, form.ring
    keep = tuple(k for k, s in enumerate(ring.symbols) if s in (form.z, omega, n_symbol, form.pi))
    parts = algebra.split(P, keep)
    n_at = keep.index(form.index(n_symbol)) if n_symbol in ring.symbols else None
    h_degree = h.degree(0) if h is not None else 0
    shaped = [c for c in parts if c.degree(0) == G_degrees[0] and c.degree(1) == G_degrees[1]]
    if any(n_at is None or c.degree(n_at) == h_degree for c in shaped):
        return []
    if shaped:
        c = min(shaped, key=lambda c: c.degree(n_at))
        u = algebra.gcd_all(algebra.split(c, (n_at,)))
        special = set(nsets.positive_integer_roots(algebra.univariate(u, n_symbol)))
        if h is not None:
            special -= set(nsets.positive_integer_roots(algebra.univariate(h, n_symbol)))
        out = []
        for n0 in sorted(special):
            at = exact_set(d.subs(n_symbol, n0), omega, n_symbol, names, components)
            out += [Alternative(a.elements, only(n0)) for a in at.alternatives if a.n.kind == "all"]
        return out
    return [Alternative((Relation(f"{sp.sstr(d)} = 0"),))]


def exact_set(d: sp.Expr, omega: sp.Symbol, n_symbol: sp.Symbol, names=("omega",), components=()) -> ExactSet:
    """Where d vanishes, over omega real and N >= 1, every other symbol free (see the module doc).

    ``components``: every frequency of d (the torus); the others are then free like the other symbols.
    """
    d = sp.sympify(d)
    form = algebra.field_form(d, omega, components)
    seam = _seam(d, omega, n_symbol, components)
    alternatives, leaves_out = [], []
    if not form.numerator:
        element = ANY if seam == EVERY_N else NONZERO
        alternatives.append(Alternative((element,)))
        if seam is not None and seam != EVERY_N:
            alternatives.append(Alternative((ZERO,), seam))
        return ExactSet.of(alternatives, names)
    ring = form.ring
    pi_at = form.index(form.pi)
    Fall = algebra.split(form.numerator, (0, 1, pi_at))
    H = algebra.gcd_all(algebra.split(form.numerator, (0,)))
    zero = seam == EVERY_N
    alternatives += [Alternative((e,)) for e in _class_alternatives(H, form, _undefined_classes(form), zero)]
    extra = _extra_factor(Fall, H, form) if len(ring.symbols) >= 3 else None
    G_degrees = (H.degree(0), 0)
    if extra is not None:
        text = _as_printed(d, form, n_symbol, H)
        alternatives += [Alternative((e,)) for e in _root_alternative(extra, form, leaves_out, text)]
        G_degrees = (H.degree(0) + extra.degree(0), extra.degree(1))
    if seam is not None:
        alternatives.append(Alternative((ZERO,), seam))
    h = None
    if n_symbol in ring.symbols:
        n_at = form.index(n_symbol)
        h = algebra.gcd_all(algebra.split(form.numerator, (n_at,)))
        if h.is_ground:
            h = None
        else:
            found = nsets.positive_integer_roots(algebra.univariate(h, n_symbol))
            if found:
                at_zero = seam is not None and all(seam.holds(n) for n in found)
                alternatives.append(Alternative((ANY if at_zero else NONZERO,), only(*found)))
    alternatives += _remainder(form, n_symbol, h, G_degrees, d, omega, names, components)
    if zeros.E in ring.symbols:
        leaves_out.append("points where a relation between e and pi would be needed (e is taken as algebraically "
                          "independent of pi, which is Schanuel's conjecture, unproved)")
    return ExactSet.of(alternatives, names, leaves_out)
