"""Where a difference d vanishes identically (in N and every other symbol): computed from d.

Each frequency component is tried in a few states: left free (any real but 0),
omega = 0 on its own, and every rational residue class omega = j + r/q (j an integer
symbol, q up to a bound derived from d).  A state combination is screened first by
evaluating d in floating point at a few points (most fail at once), and a survivor is
then proved symbolically:

- with sinc(a) = sin(a)/a and the exponential rewrite, d becomes a rational function of
  z = exp(i pi omega / Q), omega, N, pi and the other symbols (``ZForm``); z and omega
  are algebraically independent, and pi is transcendental, so d vanishes for every real
  omega exactly when that rational function is 0;
- at omega = 2 Q i + e + r/q (i an integer symbol, e = 0 .. 2Q - 1) z is the root of
  unity zeta^(e q + r), zeta = exp(i pi / (q Q)); the numerator vanishes for every
  integer i and N exactly when it is 0 modulo the cyclotomic polynomial of zeta.

The same substitution decides the limit N -> oo at each state (by degrees in N once the
coefficients are reduced), which gives the set where a statement holds as N -> oo.
"""

from __future__ import annotations

import cmath
import itertools
import math
from dataclasses import dataclass
from functools import cache

import sympy as sp

from whitenoise_verify.derivations import sets
from whitenoise_verify.derivations.sets import NONZERO, Classes

_NUMERIC_TOLERANCE = 1e-9


@dataclass(frozen=True)
class State:
    """One component's state: 'free' (any real but 0), 'zero', or the class r/q + Z."""

    kind: str
    q: int = 1
    r: int = 0

    def element(self) -> sets.Element:
        if self.kind == "free":
            return NONZERO
        if self.kind == "zero":
            return Classes(1, (), True)
        return sets.classes(self.q, (self.r,))  # r = 0: the nonzero integers

    def label(self, name: str) -> str:
        if self.kind == "free":
            return f"{name} free"
        if self.kind == "zero":
            return f"{name} = 0"
        return f"{name} in {self.r}/{self.q} + Z" if self.r else f"{name} a nonzero integer"


# --- numeric screening -------------------------------------------------------------


def _sinc(a):
    return cmath.sin(a) / a if a != 0 else 1.0


_MODULES = [{"sinc": _sinc, "Abs": abs, "re": lambda a: complex(a).real, "im": lambda a: complex(a).imag,
             "conjugate": lambda a: complex(a).conjugate(), "KroneckerDelta": lambda a, b: 1.0 if a == b else 0.0,
             "log": cmath.log}, "cmath"]
_FREE_VALUES = (0.41421356237309515, 1.7182818284590453, -0.5772156649015329, 2.6457513110645907)
_INTEGERS = (1, -2, 3, 5)
_N_VALUES = (2, 5, 3)
_OTHER_VALUES = (0.3137, 1.7213, 0.0571, 2.2)


def _opaque(expr: sp.Expr) -> sp.Expr:
    """Sums over unspecified samples become opaque real symbols (one per distinct sum)."""
    sums = {s: sp.Dummy("sum", real=True) for s in expr.atoms(sp.Sum)}
    return expr.xreplace(sums)


@dataclass(frozen=True)
class Numeric:
    """d as a fast floating-point function of the components, N and the rest, term by term."""

    components: tuple[sp.Symbol, ...]
    others: tuple[sp.Symbol, ...]
    terms: object

    def value(self, point: tuple, n: float, trial: int) -> tuple[complex, float]:
        """d at the point, and the sum of its terms' sizes (the scale its smallness is judged by)."""
        rest = [_other_value(s, trial, k) for k, s in enumerate(self.others)]
        try:
            terms = [complex(t) for t in self.terms(*point, n, *rest)]
        except (ZeroDivisionError, OverflowError, ValueError, TypeError):
            return complex("nan"), 1.0
        return sum(terms), sum(abs(t) for t in terms)


def numeric(d: sp.Expr, components: tuple[sp.Symbol, ...], n_symbol: sp.Symbol) -> Numeric:
    """d compiled once as the list of its terms: their sum is d, the sum of their sizes its scale."""
    d = _opaque(d)
    others = tuple(sorted(d.free_symbols - set(components) - {n_symbol}, key=sp.default_sort_key))
    args = (*components, n_symbol, *others)
    terms = sp.lambdify(args, list(sp.Add.make_args(d)), modules=_MODULES)
    return Numeric(components, others, terms)


def _other_value(symbol: sp.Symbol, trial: int, k: int) -> float:
    """The value a symbol other than the components and N takes at a trial point."""
    return 2 + (trial + k) % 3 if symbol.is_integer else _OTHER_VALUES[(trial + k) % len(_OTHER_VALUES)]


def _point(states: tuple[State, ...], trial: int) -> tuple[float, ...]:
    values = []
    for k, s in enumerate(states):
        if s.kind == "free":
            values.append(_FREE_VALUES[(trial + k) % len(_FREE_VALUES)])
        elif s.kind == "zero":
            values.append(0.0)
        else:
            values.append(_INTEGERS[(trial + 2 * k) % len(_INTEGERS)] + s.r / s.q)
    return tuple(values)


def screen(f: Numeric, states: tuple[State, ...], trials: int = 3) -> tuple | None:
    """None when d looks 0 at every trial point of the states, else the first point where it is not."""
    for trial in range(trials):
        point = _point(states, trial)
        n = _N_VALUES[trial % len(_N_VALUES)]
        value, scale = f.value(point, n, trial)
        if not abs(value) <= _NUMERIC_TOLERANCE * (1.0 + scale):
            return point, n
    return None


# --- symbolic proof ----------------------------------------------------------------


_PI = sp.Dummy("pi")  # pi is transcendental: as an independent symbol it decides nothing wrongly
_IMAG = sp.Dummy("imag")  # i, with i^2 = -1 imposed by reduction (and i = zeta^(M/4) at classes)
_ZETA = sp.Dummy("zeta")


@dataclass(frozen=True)
class ZForm:
    """d as numerator / denominator polynomials in z_c = exp(i pi omega_c / Q_c), omega_c and the rest.

    Both are elements of one polynomial ring over the rationals with generators zeta, i,
    z_c, omega_c, the remaining symbols, pi and any other algebraic number (kept as a
    generator of its own, so a zero that needs its relation is left unproved), zeta
    first so that division by a polynomial in zeta reduces in zeta.
    """

    components: tuple[sp.Symbol, ...]
    z: tuple[sp.Symbol, ...]
    periods: tuple[int, ...]  # Q_c
    ring: object
    numerator: object
    denominator: tuple  # ((factor, multiplicity), ...): the product is the denominator

    def gen(self, symbol: sp.Symbol):
        return self.ring.gens[self.ring.symbols.index(symbol)]


def _rate(f: sp.Expr, component: sp.Symbol) -> sp.Rational | None:
    """a in sinc, sin or cos(a pi omega_c + ...) or exp(i a pi omega_c + ...), when rational and nonzero."""
    unit = sp.I * sp.pi if isinstance(f, sp.exp) else sp.pi
    a = sp.expand(f.args[0]).coeff(component) / unit
    return sp.Rational(a) if a.is_Rational and a != 0 else None


_PHASES = (sp.sinc, sp.sin, sp.cos, sp.exp)


def _phase_periods(expr: sp.Expr, components) -> tuple[int, ...]:
    """Q_c: the lcm of the denominators of every rate, so that each phase is an integer power of z_c."""
    periods = [1] * len(components)
    for f in expr.atoms(*_PHASES):
        for k, c in enumerate(components):
            a = _rate(f, c)
            if a is not None:
                periods[k] = math.lcm(periods[k], int(a.q))
    return tuple(periods)


class _Unsupported(Exception):
    """An expression the ring conversion does not cover (it is then left unproved)."""


_E = sp.Dummy("e")  # Euler's e: a generator of its own, as if independent of pi (Schanuel's conjecture)
Unsupported, IMAG, PI, E = _Unsupported, _IMAG, _PI, _E  # for the complete procedure (``sets.algebra``)


def extra_constants(d: sp.Expr) -> list:
    """The algebraic constants of d (rational powers of rationals: sqrt 2, 10^(3/10)), each a generator."""
    return sorted({a for a in d.atoms(sp.Pow) if a.base.is_Rational and a.exp.is_Rational and not a.exp.is_Integer},
                  key=sp.default_sort_key)


def _has_e(d: sp.Expr) -> bool:
    """Whether d holds Euler's e: as E itself or as e^k, which SymPy keeps as exp(k) (exp(710))."""
    return d.has(sp.E) or any(f.args[0].is_Integer for f in d.atoms(sp.exp))


def z_form(d: sp.Expr, components: tuple[sp.Symbol, ...]) -> ZForm:
    """d as numerator / (product of denominator factors), built by ring arithmetic, no expansion."""
    d = _opaque(sp.sympify(d))
    periods = _phase_periods(d, components)
    z = tuple(sp.Dummy(f"z{k}") for k in range(len(components)))
    fixed = [_ZETA, _IMAG, *z, *components]
    others = sorted(d.free_symbols - set(fixed), key=sp.default_sort_key) + ([_E] if _has_e(d) else [])
    extra = extra_constants(d)
    ring = sp.polys.rings.PolyRing([*fixed, *others, _PI, *extra], sp.QQ, sp.polys.orderings.lex)
    top, factors = _Converter(ring, components, z, periods, extra).fraction(d)
    return ZForm(components, z, periods, ring, top, tuple(factors.values()))


def _key(p) -> tuple:
    return tuple(sorted(p.items()))


def _as_factors(p) -> tuple[object, dict]:
    """A polynomial as (constant, {key: (factor, 1)}): a monomial split into its generators."""
    if len(p) == 1:
        ((monom, coeff),) = p.items()
        ring = p.ring
        factors = {}
        for g, e in zip(ring.gens, monom):
            if e:
                factors[_key(g)] = (g, e)
        return coeff, factors
    return p.ring.domain.one, {_key(p): (p, 1)}


class _Converter:
    """Expression -> (numerator, denominator factors) by ring arithmetic.

    A denominator is kept as a product of the factors the expression itself divides by
    (generators, and polynomials such as E[P]^2), so a sum over a common denominator
    needs no polynomial gcd: the lcm takes each factor's largest power.  sinc(a pi omega)
    = (z^(2aQ) - 1) / (2 i a pi omega z^(aQ)), 1/i = -i, and likewise sin, cos, exp.
    """

    def __init__(self, ring, components, z, periods, extra):
        self.ring, self.components, self.periods = ring, components, periods
        self.gen = {sym: g for sym, g in zip(ring.symbols, ring.gens)}
        self.z = {c: self.gen[zc] for c, zc in zip(components, z)}
        self.extra = set(extra)

    def fraction(self, e: sp.Expr):
        one = self.ring.one
        if e.is_Rational:
            return self.ring(sp.Rational(e)), {}
        if e in self.gen or e in self.extra:
            return self.gen[e], {}
        if e == sp.pi:
            return self.gen[_PI], {}
        if e == sp.E:
            return self.gen[_E], {}
        if isinstance(e, sp.exp) and e.args[0].is_Integer:  # e^k
            return self.fraction(sp.Pow(sp.E, e.args[0], evaluate=False))
        if e == sp.I:
            return self.gen[_IMAG], {}
        if e.is_Add:
            parts = [self.fraction(a) for a in e.args]
            return _sum(parts, one)
        if e.is_Mul:
            num, den = one, {}
            for a in e.args:
                n, d = self.fraction(a)
                num = num * n
                den = _times(den, d)
            return num, den
        if e.is_Pow and e.exp.is_Integer:
            n, d = self.fraction(e.base)
            k = int(e.exp)
            if k >= 0:
                return n**k, {key: (f, m * k) for key, (f, m) in d.items()}
            return self._inverse(n, d, -k)
        if isinstance(e, (sp.sinc, sp.sin, sp.cos, sp.exp)):
            return self._trig(e)
        raise _Unsupported(type(e).__name__)

    def _inverse(self, n, d, k: int):
        if not n:
            raise _Unsupported("division by zero")
        constant, factors = _as_factors(n)
        imag = factors.pop(_key(self.gen[_IMAG]), None)
        num = self.ring.one
        for f, m in d.values():
            num = num * f ** (m * k)
        num = num * self.ring(self.ring.domain.quo(self.ring.domain.one, constant ** k))
        if imag is not None:  # 1/i = -i
            num = num * (-self.gen[_IMAG]) ** (imag[1] * k)
        return num, {key: (f, m * k) for key, (f, m) in factors.items()}

    def _rate(self, f: sp.Expr):
        """(component, a, exponent of z) when f's argument is exactly a pi omega_c (i a pi omega_c for exp)."""
        unit = sp.I * sp.pi if isinstance(f, sp.exp) else sp.pi
        for c in self.components:
            a = _rate(f, c)
            if a is not None and sp.expand(f.args[0] - a * unit * c) == 0:
                return c, a, int(a * self.periods[self.components.index(c)])
        return None

    def _trig(self, e: sp.Expr):
        one = self.ring.one
        if isinstance(e, sp.exp):
            found = self._rate(e)
            if found is None:
                raise _Unsupported("exp")
            c, _, k = found
            zc = self.z[c]
            return (zc**k, {}) if k >= 0 else (one, _as_factors(zc ** -k)[1])
        found = self._rate(e)
        if found is None:
            raise _Unsupported(type(e).__name__)
        c, a, k = found
        sign, k = (1 if k > 0 else -1), abs(k)
        zc, imag, half = self.z[c], self.gen[_IMAG], self.ring(sp.Rational(1, 2))
        power = _as_factors(zc**k)[1]
        if isinstance(e, sp.cos):
            return (zc ** (2 * k) + 1) * half, power
        odd = (zc ** (2 * k) - 1) * half * (-imag)  # (z^2k - 1) / (2 i)
        if isinstance(e, sp.sin):
            return odd * sign, power
        scale = self.ring(1 / abs(a))
        return odd * scale, _times(power, {_key(self.gen[_PI]): (self.gen[_PI], 1), _key(self.gen[c]): (self.gen[c], 1)})


def _times(a: dict, b: dict) -> dict:
    out = dict(a)
    for key, (f, m) in b.items():
        out[key] = (f, out[key][1] + m) if key in out else (f, m)
    return out


def _sum(parts, one):
    """Sum of fractions over the lcm of their factored denominators."""
    lcm: dict = {}
    for _, den in parts:
        for key, (f, m) in den.items():
            if key not in lcm or lcm[key][1] < m:
                lcm[key] = (f, m)
    total = None
    for num, den in parts:
        scale = one
        for key, (f, m) in lcm.items():
            missing = m - (den[key][1] if key in den else 0)
            if missing:
                scale = scale * f**missing
        term = num * scale
        total = term if total is None else total + term
    return total, lcm


@cache
def _reduced_ring(ring, dropped: tuple):
    """The ring without the z_c and i generators: zeta, omega_c, N, pi and the rest."""
    return ring.clone(symbols=[sym for sym in ring.symbols if sym not in dropped])


@cache
def _cyclotomic(ring, order: int):
    return ring(sp.cyclotomic_poly(order, _ZETA))


def _substituted(form: ZForm, states: tuple[State, ...], parity: tuple[int, ...], part) -> dict:
    """A ring element at the states, reduced: i^2 = -1 and, at classes, z_c and i powers of zeta.

    omega_c itself stays a generator: omega = 2 Q i_c + e + r/q is an affine image of the
    integer i_c, and a rational function of omega vanishes at infinitely many such omega
    exactly when it is 0.  At omega = 2 Q i_c + e + r/q, z_c = exp(i pi (e + r/q) / Q) is
    zeta^k with zeta = exp(2 pi i / M); exponents of zeta are reduced mod M and the
    result modulo the M-th cyclotomic polynomial, which is irreducible over Q.  Without
    classes, i is reduced by i^2 = -1 and kept as a flag.  Returns {monomial: coefficient}
    over ``_target_symbols``; empty means 0.
    """
    symbols = form.ring.symbols
    class_at = {symbols.index(zc): k for k, zc in enumerate(form.z) if states[k].kind == "class"}
    imag_at, zeta_at = symbols.index(_IMAG), symbols.index(_ZETA)
    keep = [k for k in range(len(symbols)) if k != imag_at and k not in class_at]
    if not class_at:
        terms: dict = {}
        for monom, coeff in part.terms():
            key = (*(monom[k] for k in keep), monom[imag_at] % 2)
            terms[key] = terms.get(key, 0) + (-coeff if monom[imag_at] % 4 >= 2 else coeff)
        return {k: c for k, c in terms.items() if c}
    order = math.lcm(4, *(2 * s.q * p for s, p in zip(states, form.periods) if s.kind == "class"))
    step = {position: (parity[k] * states[k].q + states[k].r) * order // (2 * states[k].q * form.periods[k])
            for position, k in class_at.items()}
    zeta_slot = keep.index(zeta_at)
    terms = {}
    for monom, coeff in part.terms():
        exponent = monom[zeta_at] + monom[imag_at] * (order // 4) + sum(monom[p] * a for p, a in step.items())
        key = [monom[k] for k in keep]
        key[zeta_slot] = exponent % order
        key = tuple(key)
        terms[key] = terms.get(key, 0) + coeff
    target = _reduced_ring(form.ring, tuple(symbols[k] for k in range(len(symbols)) if k not in keep))
    value = target.from_dict({k: c for k, c in terms.items() if c})
    reduced = value.rem([_cyclotomic(target, order)])
    return {(*monom, 0): coeff for monom, coeff in reduced.terms() if coeff}


def _target_symbols(form: ZForm, states: tuple[State, ...]) -> list:
    classes = {zc for zc, s in zip(form.z, states) if s.kind == "class"}
    return [sym for sym in form.ring.symbols if sym != _IMAG and sym not in classes]


def _parities(states: tuple[State, ...], form: ZForm):
    ranges = [range(2 * p) if s.kind == "class" else (0,) for s, p in zip(states, form.periods)]
    return itertools.product(*ranges)


def proved_zero(form: ZForm, states: tuple[State, ...]) -> bool:
    """d is 0 identically at these states (free components free, classes for every j)."""
    return all(not _substituted(form, states, parity, form.numerator)
               and all(_substituted(form, states, parity, f) for f, _ in form.denominator)
               for parity in _parities(states, form))


def large_N_degrees(form: ZForm, states: tuple[State, ...], n_symbol: sp.Symbol):
    """Per parity, the degrees in N of the reduced numerator and denominator (-1 for 0)."""
    position = _target_symbols(form, states).index(n_symbol)
    for parity in _parities(states, form):
        top = _substituted(form, states, parity, form.numerator)
        bottom = 0
        for factor, multiplicity in form.denominator:
            reduced = _substituted(form, states, parity, factor)
            if not reduced:
                bottom = None  # the expression is undefined at these states
                break
            bottom += multiplicity * max(k[position] for k in reduced)
        if bottom is None:
            yield 0, -1
            continue
        yield max((k[position] for k in top), default=-1), bottom


# --- the set ---------------------------------------------------------------------


@dataclass(frozen=True)
class ZeroSet:
    """Where d vanishes identically (or tends to 0), with how it was found."""

    alternatives: tuple[sets.Alternative, ...]
    max_q: int  # every class r/q + Z with q <= max_q was tried (and the rates' own denominators)
    failures: tuple[tuple[tuple[float, ...], int], ...]  # (component values, N) where d != 0, one per failing state
    unproved: tuple[str, ...]  # states that looked 0 numerically but could not be proved (never counted as holding)
    exceptions: tuple[sets.Alternative, ...] = ()  # classes inside an alternative where it fails (limits only)


def _rates(d: sp.Expr, components: tuple[sp.Symbol, ...]) -> list[int]:
    """The numerators of the rates a of every sinc(a pi omega), sin, cos and exp(i a pi omega) in d."""
    return [1] + [abs(int(a.p)) for f in d.atoms(*_PHASES) for c in components if (a := _rate(f, c)) is not None]


def denominators(d: sp.Expr, components: tuple[sp.Symbol, ...]) -> tuple[int, ...]:
    """The classes' denominators q worth trying: the divisors of each rate, and every q <= 8.

    sinc(a pi omega) vanishes exactly on Z/a minus 0, and the special values of sin and
    cos at which terms cancel lie on the same lattices; q <= 8 adds classes that serve
    as witnesses of failure.
    """
    wanted = set(range(1, 9))
    for a in _rates(d, components):
        wanted |= {q for q in range(1, a + 1) if a % q == 0}
    return tuple(sorted(wanted))


def _states(qs: tuple[int, ...]) -> list[State]:
    out = [State("free"), State("class", 1, 0)]
    for q in qs:
        if q > 1:
            out += [State("class", q, r) for r in range(1, q) if math.gcd(r, q) == 1]
    return out


class _Pattern:
    """d with some components set to 0 (a zero pattern), lazily compiled and rewritten."""

    def __init__(self, d: sp.Expr, components, zeros: tuple[bool, ...], n_symbol):
        point = {c: 0 for c, z in zip(components, zeros) if z}
        self.free = tuple(c for c, z in zip(components, zeros) if not z)
        self.d = sp.sympify(d).subs(point).doit() if point else sp.sympify(d)
        self.undefined = self.d.has(sp.nan, sp.zoo, sp.oo, -sp.oo)
        self.n_symbol = n_symbol
        self._numeric = self._form = self._leading = None

    def numeric(self) -> Numeric:
        if self._numeric is None:
            self._numeric = numeric(self.d, self.free, self.n_symbol)
        return self._numeric

    def form(self) -> ZForm:
        if self._form is None:
            self._form = z_form(self.d, self.free)
        return self._form

    def leading(self) -> "_LeadingScreen":
        if self._leading is None:
            self._leading = _LeadingScreen(self.form(), self.n_symbol)
        return self._leading


def _combined(zeros, states) -> tuple[State, ...]:
    it = iter(states)
    return tuple(State("zero") if z else next(it) for z in zeros)


def zero_set(d: sp.Expr, components: tuple[sp.Symbol, ...], n_symbol: sp.Symbol, decide=None) -> ZeroSet:
    """The union of state combinations at which d is identically 0.

    ``decide(pattern, states)`` replaces the exact-zero test (e.g. by the large-N test);
    then every class is tested on its own, since a limit that holds for free omega can
    fail at a class, and such classes are returned as exceptions.
    """
    qs = denominators(d, components)
    states = _states(qs)
    holding, failing, failures, unproved = [], [], [], []
    for zeros in itertools.product((False, True), repeat=len(components)):
        pattern = _Pattern(d, components, zeros, n_symbol)
        if pattern.undefined:
            failures.append((tuple(0.0 if z else math.nan for z in zeros), 0))
            continue
        for combo in itertools.product(states, repeat=len(pattern.free)):
            full = _combined(zeros, combo)
            alternative = tuple(s.element() for s in full)
            if decide is None and any(sets.covers(h, alternative) for h in holding):
                continue
            if decide is not None:
                (holding if decide(pattern, combo) else failing).append(alternative)
                continue
            miss = screen(pattern.numeric(), combo) if pattern.free else (
                None if _constant_zero(pattern.d) else ((), 0))
            if miss is not None:
                failures.append((_combined_point(zeros, miss[0]), miss[1]))
            elif not pattern.free or _proved(pattern, combo):
                holding.append(alternative)
            else:
                unproved.append(", ".join(s.label(str(c)) for s, c in zip(full, components)))
    simplified = sets.simplify(holding)
    exceptions = sets.simplify(f for f in failing if any(sets.covers(h, f) for h in simplified))
    return ZeroSet(simplified, max(qs), tuple(failures), tuple(unproved), exceptions)


def _proved(pattern, combo) -> bool:
    try:
        return proved_zero(pattern.form(), combo)
    except _Unsupported:
        # Phases not of the form exp(i a pi omega) with a rational (e.g. exp(2 pi i omega x)):
        # with every component free, cancelling after the exponential rewrite still decides zero.
        if all(s.kind == "free" for s in combo):
            from whitenoise_verify.derivations.identities import vanishes_off_zero  # noqa: PLC0415

            return vanishes_off_zero(_opaque(pattern.d))
        return False


def _combined_point(zeros, values) -> tuple[float, ...]:
    it = iter(values)
    return tuple(0.0 if z else next(it) for z in zeros)


def _constant_zero(expr: sp.Expr) -> bool:
    expr = _opaque(expr)
    if expr.has(sp.sin, sp.cos, sp.exp, sp.sinc, sp.log):
        expr = sp.simplify(expr)
    return sp.cancel(sp.together(expr)) == 0


# --- the limit N -> oo -------------------------------------------------------------


class _LeadingScreen:
    """The numerator's coefficients of N^k for k at least the denominator's degree, for a numeric look.

    If one of them is clearly nonzero at a point of a state, d cannot tend to 0 there
    (the denominator's degree at a state is at most its generic one), so only states that
    pass this screen are decided exactly.  The coefficients are evaluated straight from
    the ring's terms (float coefficients, cached powers of each generator's value).
    """

    def __init__(self, form: ZForm, n_symbol: sp.Symbol):
        symbols = form.ring.symbols
        position = symbols.index(n_symbol)
        degree = sum(m * max((monom[position] for monom in f.monoms()), default=0) for f, m in form.denominator)
        self.top: dict[int, list] = {}
        for monom, coeff in form.numerator.terms():
            if monom[position] >= degree:
                used = tuple((k, e) for k, e in enumerate(monom) if e and k != position)
                self.top.setdefault(monom[position], []).append((used, float(coeff)))
        self.symbols, self.form = symbols, form

    def _values(self, states: tuple[State, ...], trial: int) -> list[complex]:
        point = dict(zip(self.form.components, _point(states, trial)))
        values = []
        for k, sym in enumerate(self.symbols):
            if sym in point:
                values.append(point[sym])
            elif sym in self.form.z:
                index = self.form.z.index(sym)
                values.append(cmath.exp(1j * math.pi * point[self.form.components[index]] / self.form.periods[index]))
            elif sym == _IMAG:
                values.append(1j)
            elif sym == _PI:
                values.append(math.pi)
            elif sym == _ZETA:
                values.append(1.0)
            else:
                values.append(_other_value(sym, trial, k))
        return values

    def may_vanish(self, states: tuple[State, ...]) -> bool:
        for trial in range(2):
            values = self._values(states, trial)
            for terms in self.top.values():
                total, scale = 0j, 0.0
                for used, coeff in terms:
                    term = coeff
                    for k, e in used:
                        term *= values[k] ** e
                    total += term
                    scale += abs(term)
                if not abs(total) <= _NUMERIC_TOLERANCE * (1.0 + scale):
                    return False
        return True


def large_N_zero_at(pattern, states: tuple[State, ...], n_symbol: sp.Symbol) -> bool:
    """lim_{N -> oo} d = 0 identically at the states: the reduced numerator has the lower degree in N."""
    if not pattern.free:
        from whitenoise_verify.derivations.identities import large_N_value  # noqa: PLC0415  (constants only: the plain limit)

        value = large_N_value(_opaque(pattern.d))
        return value is not None and sp.simplify(value) == 0
    try:
        form = pattern.form()
    except _Unsupported:
        return False
    if n_symbol not in form.ring.symbols:
        return proved_zero(form, states)
    if not pattern.leading().may_vanish(states):
        return False
    return all(top < bottom for top, bottom in large_N_degrees(form, states, n_symbol))


def large_N_set(d: sp.Expr, components: tuple[sp.Symbol, ...], n_symbol: sp.Symbol) -> ZeroSet:
    """Where lim_{N -> oo} d = 0, over the same states as ``zero_set`` (every class tested on its own)."""
    return zero_set(d, components, n_symbol, decide=lambda pattern, states: large_N_zero_at(pattern, states, n_symbol))
