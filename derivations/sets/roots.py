"""Isolated real roots of g(exp(i pi omega / Q), omega, pi) = 0, each certified by interval arithmetic.

Where omega appears outside z (sinc(pi omega) = sin(pi omega) / (pi omega)), a factor g
of the difference's numerator vanishes at isolated real omega.  The procedure, all in
arb balls (python-flint), so every "no root here" and "exactly one root here" is proved:

1. a real function with the same zeros: on |z| = 1, conj(g) = z^(-n) g* (g* the
   conjugate-reciprocal of g); when g* = lambda g, F = sqrt(lambda) z^(-n/2) g is real;
2. a decay bound: g = sum_j omega^j b_j(z); if |b_m| >= beta > 0 on the unit circle
   (checked on arcs covering it) and |b_j| <= B_j there, no root has |omega| > W =
   max(1, sum_j B_j / beta);
3. inside [-W, W], bisection: an interval where F's ball excludes 0 holds no root; one
   where F' excludes 0 holds one root exactly when F changes sign between its ends.
   Intervals still undecided at width 2^-40 are reported, never dropped.

Without a decay bound (b_m vanishes somewhere on the circle: roots may go on forever)
the roots in a window are listed and the set says it is not complete.  With no omega
in g at all, F has period 2Q and its roots in one period are listed (a periodic set).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import sympy as sp

from whitenoise_verify.derivations.sets import balls

BITS = 128
MIN_WIDTH = Fraction(1, 2**40)
WINDOW = 10  # |omega| <= WINDOW listed when there is no decay bound
MAX_STEPS = 20000


@dataclass(frozen=True)
class RootSearch:
    roots: tuple[tuple[Fraction, Fraction], ...]  # each holds exactly one root (lo == hi: the exact root)
    undecided: tuple[tuple[Fraction, Fraction], ...]
    bound: Fraction | None  # every root has |omega| <= bound (None: no decay bound)
    period: int | None = None
    real: bool = True  # False: g is not real up to a unit on the real line (only its common roots with g*)


class _Real:
    """F(omega) = Re(mu z^(-n/2) g(z, omega, pi)) and its derivatives as ball functions of a real ball omega.

    d/domega of u g(z, omega) with u = z^(-n/2) is u D(g), D(g) = (i pi / Q) (z g_z - n g / 2) + g_omega,
    again a polynomial, so every derivative is evaluated from the ring, with no series.
    """

    def __init__(self, g, z_at: int, omega_at: int, pi_at: int, Q: int, mu):
        self.g, self.z_at, self.omega_at, self.pi_at, self.Q, self.mu = g, z_at, omega_at, pi_at, Q, mu
        self.n = g.degree(z_at)
        K, gens = g.ring.domain, g.ring.gens
        self._i_pi_q = gens[pi_at] * K.quo(K.from_sympy(sp.I), K.convert(Q))
        self.dg = self.D(g)

    def D(self, p):
        gens = self.g.ring.gens
        z = gens[self.z_at]
        half = self.g.ring.domain.quo(self.g.ring.domain.convert(self.n), self.g.ring.domain.convert(2))
        return self._i_pi_q * (z * p.diff(z) - p * half) + p.diff(gens[self.omega_at])

    def at(self, p, w: flint.arb) -> flint.arb:
        z = flint.acb(w * Fraction_to_arb(Fraction(1, self.Q))).exp_pi_i()
        values = {self.z_at: z, self.omega_at: flint.acb(w), self.pi_at: flint.acb(flint.arb.pi())}
        unit = self.mu * flint.acb(-w * Fraction_to_arb(Fraction(self.n, 2 * self.Q))).exp_pi_i()
        return (unit * balls.evaluate(p, values, BITS)).real

    def value(self, w: flint.arb) -> flint.arb:
        return self.at(self.g, w)

    def derivative(self, w: flint.arb) -> flint.arb:
        return self.at(self.dg, w)


def Fraction_to_arb(x: Fraction) -> flint.arb:
    return flint.arb(flint.fmpq(x.numerator, x.denominator))


def _ball(a: Fraction, b: Fraction) -> flint.arb:
    return Fraction_to_arb(a).union(Fraction_to_arb(b))


def conjugate_ratio(g, z_at: int):
    """lambda with g* = lambda g over Q(i) (g* the conjugate-reciprocal in z), or None."""
    ring, n = g.ring, g.degree(z_at)
    K = ring.domain
    star = {}
    for monom, c in g.terms():
        m = list(monom)
        m[z_at] = n - m[z_at]
        star[tuple(m)] = K(c.x, -c.y) if hasattr(c, "y") else c
    star = ring.from_dict(star)
    monom, c = next(iter(g.terms()))
    ratio = K.quo(star.get(monom, K.zero), c)
    if not ratio or star - g * ratio:
        return None
    return ratio


def _sign(F: _Real, x: Fraction) -> int:
    """The certified sign of F at x (0: undecided at this precision)."""
    v = F.value(Fraction_to_arb(x))
    return 1 if v > 0 else -1 if v < 0 else 0


def _isolate(F: _Real, lo: Fraction, hi: Fraction):
    roots, undecided, stack, steps = [], [], [(lo, hi)], 0
    while stack:
        a, b = stack.pop()
        steps += 1
        if steps > MAX_STEPS:
            undecided.append((a, b))
            continue
        ball = _ball(a, b)
        if not F.value(ball).contains(0):
            continue
        if not F.derivative(ball).contains(0):
            sa, sb = _sign(F, a), _sign(F, b)
            if sa and sb:
                if sa != sb:
                    roots.append(_refine(F, a, b, sa))
                continue
        if b - a < MIN_WIDTH:
            undecided.append((a, b))
            continue
        mid = _split(a, b)
        stack += [(mid, b), (a, mid)]
    return roots, undecided


def _split(a: Fraction, b: Fraction) -> Fraction:
    """A point between a and b with a short binary expansion, off the middle (so not a likely exact root)."""
    target = a + (b - a) * Fraction(33, 64)
    scale = 2 ** max(0, math.ceil(-math.log2(float(b - a))) + 8)
    return Fraction(round(target * scale), scale)


def _refine(F: _Real, a: Fraction, b: Fraction, sign_a: int, width: Fraction = Fraction(1, 2**52)):
    """Bisection on the sign; a point where the sign is undecided (an exact root, often) is stepped off."""
    while b - a > width:
        for share in (Fraction(1, 2), Fraction(33, 64), Fraction(29, 64)):
            mid = a + (b - a) * share
            s = _sign(F, mid)
            if s:
                break
        else:
            break
        a, b = (mid, b) if s == sign_a else (a, mid)
    return a, b


def _circle_lower_bound(b, z_at: int, pi_at: int, arcs: int = 256) -> float:
    """A certified lower bound of |b(z, pi)| on |z| = 1 (0 when none is found)."""
    others = [k for k in range(b.ring.ngens) if k not in (z_at, pi_at)]
    assert all(b.degree(k) <= 0 for k in others), "b_m depends only on z and pi"
    while arcs <= 4096:
        low = math.inf
        for k in range(arcs):
            phi = _ball(Fraction(2 * k, arcs), Fraction(2 * (k + 1), arcs))
            z = flint.acb(phi).exp_pi_i()
            value = balls.evaluate(b, {z_at: z, pi_at: flint.acb(flint.arb.pi())}, BITS)
            low = min(low, float(abs(value).lower()))
            if low <= 0:
                break
        if low > 0:
            return low
        arcs *= 4
    return 0.0


def _upper(b, pi_at: int) -> float:
    total = flint.arb(0)
    for monom, c in b.terms():
        total += abs(balls.element(b.ring.domain, c, BITS)) * flint.arb.pi() ** monom[pi_at]
    return float(total.upper()) * (1 + 1e-12)


def decay_bound(g, z_at: int, omega_at: int, pi_at: int) -> Fraction | None:
    """W with no root beyond |omega| > W, or None (the top coefficient in omega vanishes on the circle)."""
    m = g.degree(omega_at)
    by_power: dict[int, dict] = {}
    for monom, c in g.terms():
        mm = list(monom)
        j, mm[omega_at] = mm[omega_at], 0
        by_power.setdefault(j, {})[tuple(mm)] = c
    parts = {j: g.ring.from_dict(t) for j, t in by_power.items()}
    beta = _circle_lower_bound(parts[m], z_at, pi_at)
    if beta <= 0:
        return None
    total = sum(_upper(parts[j], pi_at) for j in parts if j < m)
    return Fraction(max(1.0, total / beta)).limit_denominator(1) + 1


def real_roots(g, z_at: int, omega_at: int, pi_at: int, Q: int) -> RootSearch:
    """Every real root of g(exp(i pi omega / Q), omega, pi) (or those in a window, said so), certified."""
    ratio = conjugate_ratio(g, z_at)
    if ratio is None:
        return RootSearch((), (), None, real=False)
    with balls.with_precision(BITS):
        mu = balls.element(g.ring.domain, ratio, BITS).sqrt()
        F = _Real(g, z_at, omega_at, pi_at, Q, mu)
        if g.degree(omega_at) <= 0:
            roots, undecided = _isolate(F, Fraction(0), Fraction(2 * Q))
            roots = [r for r in roots if r[0] < 2 * Q]
            return RootSearch(tuple(sorted(roots)), tuple(undecided), None, period=2 * Q)
        bound = decay_bound(g, z_at, omega_at, pi_at)
        W = bound if bound is not None else Fraction(WINDOW)
        delta = _clear_of_zero(F)
        if delta is None:
            roots, undecided = _isolate(F, -W, W)
        else:  # omega = 0 is a root of F of known order with no other root within delta (the seam decides 0)
            left, right = _isolate(F, -W, -delta), _isolate(F, delta, W)
            roots, undecided = left[0] + right[0], left[1] + right[1]
        return RootSearch(tuple(sorted(roots)), tuple(sorted(undecided)), bound)


def _clear_of_zero(F: _Real) -> Fraction | None:
    """When F(0) = 0: a delta such that 0 is F's only root in [-delta, delta], else None (F(0) != 0).

    k is the order of the root (the first derivative nonzero at 0, decided exactly: at z = 1,
    omega = 0 it is a polynomial in pi); where F^(k) keeps its sign on [-delta, delta], F has
    no other root there (Rolle).
    """
    p, gens = F.g, F.g.ring.gens
    for _ in range(8):
        at_zero = p.subs(gens[F.z_at], 1).subs(gens[F.omega_at], 0) if p else p
        if at_zero:
            break
        p = F.D(p)
    else:
        raise AssertionError("a root of order 8 at omega = 0")
    if p is F.g:
        return None
    delta = Fraction(1, 16)
    while delta > MIN_WIDTH:
        if not F.at(p, _ball(-delta, delta)).contains(0):
            return delta
        delta /= 4
    raise AssertionError("no neighbourhood of omega = 0 clear of roots")
