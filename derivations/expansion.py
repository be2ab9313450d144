"""Route 2: the same moments without the induction.

(a) Index patterns.  E[F^a conj(F)^b] = sum over the ways the a + b sample indices
    coincide: a set partition pi of the positions, N (N-1) ... (N - |pi| + 1) index
    choices for it, and for each block the one-sample moment of the positions it
    holds.  The one-sample moments come from SymPy's ``integrate`` on the basis
    function itself (not from the characteristic function of route 1), with omega
    declared nonzero, so these forms hold for omega != 0.
(b) Brute force.  For N <= 3, integrate P and P^2 over x_1, ..., x_N directly.

Both give expressions in ``omega_nonzero``; ``omega = 0`` is the constant function,
checked on its own (``at_zero``).
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy.utilities.iterables import multiset_partitions

from whitenoise_verify.derivations.errors import check_basis, check_moment
from whitenoise_verify.derivations.model import N, x

omega_nonzero = sp.Symbol("omega", real=True, nonzero=True)
"""The frequency of route 2: its forms divide by omega."""

_ORDERS = {"R": 1, "S": 2}


def _basis(basis: str, frequency: sp.Expr) -> sp.Expr:
    if check_basis(basis) == "complex":
        return sp.exp(-2 * sp.pi * sp.I * frequency * x)
    return sp.sqrt(2) * sp.cos(2 * sp.pi * frequency * x)


@cache
def direct_moment(basis: str, p: int, q: int) -> sp.Expr:
    """E[f^p conj(f)^q] for omega != 0, by SymPy integrating the basis function itself."""
    f = _basis(basis, omega_nonzero)
    integrand = sp.expand(f**p * sp.conjugate(f) ** q)
    return sp.expand(sp.integrate(integrand, (x, 0, 1)))


def pattern_moment(basis: str, a: int, b: int) -> sp.Expr:
    """E[F^a conj(F)^b] for N samples, summed over index coincidence patterns."""
    positions = [("f", i) for i in range(a)] + [("g", i) for i in range(b)]
    total = sp.Integer(0)
    for partition in multiset_partitions(list(range(len(positions)))):
        weight = sp.ff(N, len(partition))
        for block in partition:
            p = sum(1 for i in block if positions[i][0] == "f")
            weight *= direct_moment(basis, p, len(block) - p)
        total += weight
    return sp.expand(total)


def pattern_partial(basis: str, moment: str) -> sp.Expr:
    """E[P] (moment 'R') or E[P^2] (moment 'S') by index patterns, for omega != 0."""
    order = _ORDERS[check_moment(moment)]
    return sp.expand(pattern_moment(basis, order, order) / N**order)


def brute_force(basis: str, moment: str, samples: int, frequency: sp.Expr = omega_nonzero) -> sp.Expr:
    """E[P] or E[P^2] for ``samples`` (<= 3) samples by SymPy's N-fold ``integrate``."""
    if not 1 <= samples <= 3:
        raise ValueError(f"samples={samples} must be 1, 2 or 3 for brute-force integration")
    xs = sp.symbols(f"x1:{samples + 1}", real=True)
    f = _basis(basis, frequency)
    F = sum(f.subs(x, xi) for xi in xs)
    power = sp.expand(F * sp.conjugate(F)) / samples
    integrand = sp.expand(power ** _ORDERS[check_moment(moment)])
    for xi in xs:
        integrand = sp.integrate(integrand, (xi, 0, 1))
    return sp.expand(integrand)
