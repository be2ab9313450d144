"""The difference as a polynomial over Q(i, its algebraic constants): the ring the procedure works in.

``zeros.z_form`` writes d = lhs - rhs as numerator / denominator in z = exp(i pi omega / Q),
omega, N, pi and the other symbols, with i and each algebraic constant (sqrt 2,
10^(3/10), ...) kept as generators.  Here i and those constants become what they are,
exact elements of the number field K = Q(i, constants), so that a zero needing
i^2 = -1 or sqrt(2)^2 = 2 is found, and polynomials are split by the generators
they hold: the coefficients of N and the other symbols (which must vanish one by one
for a statement to hold for every N), or of omega and pi (which must vanish one by
one on a class, where omega runs through infinitely many values and pi is
transcendental over Q-bar).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, reduce

import sympy as sp
from sympy.polys.rings import PolyRing

from whitenoise_verify.derivations import zeros


@dataclass(frozen=True)
class FieldForm:
    """numerator / prod(denominators) as polynomials over K in (z, omega, rest..., pi)."""

    ring: PolyRing
    numerator: object
    denominators: tuple  # ((polynomial, multiplicity), ...)
    Q: int  # z = exp(i pi omega / Q)
    z: sp.Symbol
    omega: sp.Symbol
    rest: tuple[sp.Symbol, ...]  # N (if present) and the other symbols, as generators
    pi: sp.Symbol

    @property
    def K(self):
        return self.ring.domain

    def index(self, symbol) -> int:
        return self.ring.symbols.index(symbol)


@cache
def _field(extra: tuple) -> tuple:
    """K and its generators i, extra... as elements of K.

    Q(i) is SymPy's Gaussian rationals (the fast case); otherwise Q(theta) for a primitive
    element theta, with i and each constant written in theta by ``primitive_element``
    (converting them with ``from_sympy`` would search for a field isomorphism each time).
    """
    if not extra:
        return sp.QQ_I, (sp.QQ_I.from_sympy(sp.I),)
    x = sp.Dummy("x")
    minimal, coeffs, reps = sp.primitive_element([sp.I, *extra], x, ex=True)
    theta = sp.Add(*(c * e for c, e in zip(coeffs, [sp.I, *extra])))
    K = sp.QQ.algebraic_field((sp.Poly(minimal, x), theta))
    return K, tuple(K.new([sp.QQ(int(sp.Rational(c).p), int(sp.Rational(c).q)) for c in rep]) for rep in reps)


def field_form(d: sp.Expr, omega: sp.Symbol, components: tuple = ()) -> FieldForm:
    """d over K; raises ``zeros.Unsupported`` outside exponential polynomials with rational rates.

    With several frequency ``components`` (the torus), the others' z and omega are generators
    of the rest, like N: the set found is then the one for every value of the other frequency.
    """
    components = tuple(components) or (omega,)
    form = zeros.z_form(d, components)
    symbols = form.ring.symbols
    at = components.index(omega)
    imag, z = symbols.index(zeros.IMAG), symbols.index(form.z[at])
    extra_at = [k for k, s in enumerate(symbols) if s in set(zeros.extra_constants(d))]
    pi_at = symbols.index(zeros.PI)
    rest_at = [k for k in range(len(symbols)) if k not in (0, imag, z, symbols.index(omega), pi_at, *extra_at)]
    extra = tuple(symbols[k] for k in extra_at)
    K, (imag_K, *extra_K) = _field(extra)
    ring = PolyRing([symbols[z], omega, *(symbols[k] for k in rest_at), zeros.PI], K, sp.polys.orderings.lex)
    keep = [z, symbols.index(omega), *rest_at, pi_at]
    unit = {}

    def convert(p):
        terms = {}
        for monom, coeff in p.terms():
            assert monom[0] == 0, "zeta appears only at classes"
            key = (monom[imag] % 4, tuple(monom[k] for k in extra_at))
            if key not in unit:
                value = imag_K ** key[0]
                for g, e in zip(extra_K, key[1]):
                    value = value * g**e
                unit[key] = value
            m = tuple(monom[k] for k in keep)
            terms[m] = terms.get(m, K.zero) + K.convert(coeff) * unit[key]
        return ring.from_dict({m: c for m, c in terms.items() if c})

    denominators = tuple((convert(f), m) for f, m in form.denominator)
    return FieldForm(ring, convert(form.numerator), denominators, form.periods[at], symbols[z], omega,
                     tuple(symbols[k] for k in rest_at), zeros.PI)


@cache
def _subring(ring: PolyRing, keep: tuple) -> PolyRing:
    return ring.clone(symbols=[ring.symbols[k] for k in keep])


def split(p, keep: tuple[int, ...]) -> list:
    """p as a polynomial in the generators not in ``keep``: its coefficients, polynomials in ``keep``."""
    ring = _subring(p.ring, keep)
    groups: dict = {}
    for monom, coeff in p.terms():
        key = tuple(e for k, e in enumerate(monom) if k not in keep)
        groups.setdefault(key, {})[tuple(monom[k] for k in keep)] = coeff
    return [ring.from_dict(g) for g in groups.values()]


def gcd_all(polys):
    """The gcd of a list of polynomials of one ring (0 for an empty list); stops at a constant."""
    polys = sorted((p for p in polys if p), key=lambda p: (len(p), p.degrees()))
    if not polys:
        return None
    g = polys[0]
    for p in polys[1:]:
        if g.is_ground:
            break
        g = g.gcd(p)
    return g.monic() if not g.is_ground else g.ring.one


def univariate(p, symbol) -> sp.Poly:
    """A polynomial of one generator as a sympy Poly over K."""
    ring = p.ring
    k = ring.symbols.index(symbol)
    return sp.Poly.from_dict({(m[k],): c for m, c in p.terms()}, symbol, domain=ring.domain)


def to_expr(p) -> sp.Expr:
    """A ring element as a SymPy expression (K's elements as their algebraic numbers)."""
    K = p.ring.domain
    return sp.Add(*(K.to_sympy(c) * sp.Mul(*(s**e for s, e in zip(p.ring.symbols, m))) for m, c in p.terms()))


def product(polys, one):
    return reduce(lambda a, b: a * b, polys, one)
