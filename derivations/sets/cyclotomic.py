"""Every root of a polynomial H(z) over K = Q(i, constants) on the unit circle: the classes.

z = exp(i pi omega / Q) is a root of unity exactly when omega is rational, so the
rational classes where H(z) = 0 are its roots of unity, and the irrational classes its
other roots on the unit circle.  Both are found exactly:

1. the norm of H (``Poly.lift``: the product of its conjugates over K) is a polynomial
   over Q holding every root of H; FLINT factors it over Z;
2. a factor w is cyclotomic (``fmpz_poly.is_cyclotomic``: Phi_M, and phi(M) <= deg H
   [K:Q] bounds M, so no order is missed), or has roots on the unit circle, counted
   exactly: w(z) at z = (1 + i t) / (1 - i t) is real on the real t-line up to a
   constant, and its real roots are isolated over Q (``Poly.intervals``);
3. which roots of w are roots of H: g = gcd_K(H, w) and w / g share no root, so at
   each root of w exactly one of them vanishes; balls of rising precision decide which.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import flint
import sympy as sp

from whitenoise_verify.derivations.sets import balls

_t = sp.Dummy("t")


@dataclass(frozen=True)
class CircleRoots:
    """H's roots on the unit circle: roots of unity exp(2 pi i k / M), and other angles (balls, in [0, 2 pi))."""

    unity: tuple[tuple[int, int], ...]  # (k, M), gcd(k, M) = 1
    others: tuple[tuple[sp.Poly, tuple], ...]  # (the Q-irreducible factor w, angles of H's roots on it)


def _integer_poly(p: sp.Poly) -> flint.fmpz_poly:
    p = p.clear_denoms()[1]
    return flint.fmpz_poly([int(c) for c in reversed(p.all_coeffs())])


def _sympy_poly(w: flint.fmpz_poly, z) -> sp.Poly:
    return sp.Poly([int(c) for c in reversed(w.coeffs())], z, domain=sp.QQ)


def norm(H: sp.Poly) -> sp.Poly:
    """A polynomial over Q whose roots include every root of H."""
    K = H.get_domain()
    if K.is_QQ:
        return H
    if K == sp.QQ_I:
        conj = sp.Poly.from_list([K(c.x, -c.y) for c in H.rep.to_list()], H.gen, domain=K)
        return sp.Poly((H * conj).as_expr(), H.gen, domain=sp.QQ)
    return H.lift()


def _belongs(H: sp.Poly, w: sp.Poly, points) -> list[bool]:
    """For each point (a function bits -> acb ball) that is a root of w: is it a root of H?"""
    K = H.get_domain()
    wK = sp.Poly(w.as_expr(), H.gen, domain=K)
    g = H.gcd(wK)
    if g.degree() == w.degree():
        return [True] * len(points)
    if g.degree() == 0:
        return [False] * len(points)
    rest = wK.quo(g)
    out = []
    for point in points:
        bits = 64
        while True:
            with balls.with_precision(bits):
                z = point(bits)
                in_g, in_rest = _value(g, z, bits), _value(rest, z, bits)
            if balls.excludes_zero(in_g) or balls.excludes_zero(in_rest):
                out.append(not balls.excludes_zero(in_g))
                break
            bits *= 2
            assert bits < 1 << 16, "a root of w in neither factor"
    return out


def _value(p: sp.Poly, z: flint.acb, bits: int) -> flint.acb:
    K = p.get_domain()
    total = flint.acb(0)
    for c in p.rep.to_list():
        total = total * z + balls.element(K, c, bits)
    return total


def _root_of_unity(k: int, M: int):
    return lambda bits: flint.acb(flint.arb(flint.fmpq(2 * k, M))).exp_pi_i()


def _circle_points(w: sp.Poly) -> list:
    """w's roots on the unit circle, as functions bits -> ball of the root, via z = (1 + i t) / (1 - i t)."""
    n, z = w.degree(), w.gen
    v = sp.Poly(sp.cancel(sp.expand((1 - sp.I * _t) ** n * w.as_expr().subs(z, (1 + sp.I * _t) / (1 - sp.I * _t)))),
                _t, domain=sp.QQ_I)
    coeffs = v.all_coeffs()
    real = sp.Poly([sp.re(c) for c in coeffs], _t, domain=sp.QQ)
    imag = sp.Poly([sp.im(c) for c in coeffs], _t, domain=sp.QQ)
    common = real.gcd(imag) if not imag.is_zero else real
    if common.is_zero or common.degree() <= 0:
        return []
    return [_refined_point(common, lo, hi) for (lo, hi), _ in common.intervals()]


def _exact(x: flint.arb) -> Fraction:
    m, e = (int(v) for v in x.mid().man_exp())
    return Fraction(m * 2**e) if e >= 0 else Fraction(m, 2 ** (-e))


def _ball(a, b) -> flint.arb:
    a, b = sp.Rational(a), sp.Rational(b)
    return flint.arb(flint.fmpq(int(a.p), int(a.q))).union(flint.arb(flint.fmpq(int(b.p), int(b.q))))


def _refined_point(p: sp.Poly, lo, hi):
    """The root t of p in [lo, hi] as z = (1 + i t) / (1 - i t), refined to the precision asked."""
    def point(bits: int) -> flint.acb:
        a, b = (lo, hi) if lo == hi else p.refine_root(lo, hi, eps=sp.Rational(1, 2 ** (bits + 8)))
        it = flint.acb(0, _ball(a, b))
        return (1 + it) / (1 - it)

    return point


def circle_roots(H: sp.Poly) -> CircleRoots:
    """Every root of H on the unit circle, exactly classified (roots of unity by order, others by factor)."""
    if H.degree() <= 0:
        return CircleRoots((), ())
    unity, others = [], []
    factors = _integer_poly(norm(H)).factor()[1]
    for w, _ in factors:
        if w.degree() < 1:
            continue
        order = w.is_cyclotomic()
        wp = _sympy_poly(w, H.gen)
        if order:
            ks = [k for k in range(order) if sp.igcd(k, order) == 1]
            inside = _belongs(H, wp, [_root_of_unity(k, order) for k in ks])
            unity += [(k, order) for k, keep in zip(ks, inside) if keep]
            continue
        points = _circle_points(wp)
        if not points:
            continue
        inside = _belongs(H, wp, points)
        kept = tuple(p for p, keep in zip(points, inside) if keep)
        if kept:
            others.append((wp, kept))
    return CircleRoots(tuple(sorted(unity)), tuple(others))


def angle_interval(point, Q: int, bits: int = 128) -> tuple[Fraction, Fraction]:
    """omega = Q phi / pi in [0, 2Q) for a root exp(i phi) (a ball function), as a certified interval."""
    with balls.with_precision(bits):
        omega = point(bits).arg() * Q / flint.arb.pi()  # arg in (-pi, pi]
        lo, hi = _exact(omega.lower()), _exact(omega.upper())
    if hi <= 0:
        lo, hi = lo + 2 * Q, hi + 2 * Q
    return lo, hi


def trig_form(w: sp.Poly, omega: sp.Symbol, Q: int) -> sp.Expr:
    """A self-reciprocal w(z) with z = exp(i pi omega / Q), times z^(-deg/2), as a real sum of cosines."""
    n = w.degree()
    coeffs = w.all_coeffs()[::-1]  # coeffs[k] of z^k
    expr = sp.Integer(0)
    for k, c in enumerate(coeffs):
        j = k - sp.Rational(n, 2)
        if j > 0:
            expr += 2 * c * sp.cos(j * sp.pi * omega / Q)
        elif j == 0:
            expr += c
    return expr
