"""Certified enclosures (python-flint's arb and acb balls) of the procedure's exact numbers.

An element of the number field K = Q(theta) is enclosed by enclosing theta: a root of
its minimal polynomial, isolated by ``acb_poly.roots`` (certified disjoint balls) and
picked as the one holding SymPy's numerical value of theta.  Every value computed from
balls is a ball that holds the true value; "nonzero" is decided only when 0 is outside.
"""

from __future__ import annotations

from functools import cache

import flint
import sympy as sp


def with_precision(bits: int):
    """A context in which arb and acb compute with ``bits`` bits (``flint.ctx`` restored after)."""
    return flint.ctx.workprec(bits)


@cache
def _theta(K, bits: int) -> flint.acb:
    if K.is_QQ or K == sp.QQ_I:
        return flint.acb(0, 1)
    minpoly = [flint.fmpq(int(c.p), int(c.q)) for c in (sp.Rational(k) for k in reversed(K.mod.to_list()))]
    approximation = complex(sp.N(K.ext.as_expr(), 30))
    with with_precision(bits + 20):
        polynomial = flint.acb_poly([flint.acb(c) for c in minpoly])
        roots = polynomial.roots(tol=flint.arb(2) ** -(bits + 10), maxprec=4 * bits + 200)
    best = min(roots, key=lambda r: abs(complex(r) - approximation))
    assert all(r is best or abs(complex(r) - approximation) > 1e-9 for r in roots), K
    return best


def element(K, c, bits: int) -> flint.acb:
    """A ball holding the element c of K (Q, Q(i) as QQ_I, or an algebraic field)."""
    if K.is_QQ:
        return flint.acb(_rational(c))
    if K == sp.QQ_I:
        return flint.acb(_rational(c.x), _rational(c.y))
    theta = _theta(K, bits)
    total = flint.acb(0)
    for q in c.to_list():  # highest power first
        total = total * theta + _rational(q)
    return total


def _rational(q) -> flint.arb:
    if not isinstance(q, flint.fmpq):
        q = sp.Rational(int(q.numerator), int(q.denominator)) if hasattr(q, "numerator") else sp.Rational(q)
        q = flint.fmpq(int(q.p), int(q.q))
    return flint.arb(q)


def pi() -> flint.arb:
    return flint.arb.pi()


def evaluate(p, values: dict, bits: int) -> flint.acb:
    """The ring element p at balls for its generators ({index: acb})."""
    K = p.ring.domain
    powers: dict = {}
    total = flint.acb(0)
    for monom, coeff in p.terms():
        term = element(K, coeff, bits)
        for k, e in enumerate(monom):
            if e:
                key = (k, e)
                if key not in powers:
                    powers[key] = values[k] ** e
                term = term * powers[key]
        total += term
    return total


def excludes_zero(value) -> bool:
    """The ball certainly does not hold 0."""
    if isinstance(value, flint.acb):
        return not value.contains(0)
    return not value.contains(0)
