"""A band's anisotropy that does not depend on the basis chosen inside a degenerate eigenspace.

On a symmetric surface (a sphere's 2l + 1 harmonics of degree l, a symmetric mesh) an
eigenspace of dimension d > 1 has no preferred orthonormal basis: the solver returns some
rotation Q of it, and the periodogram values P_i = (1/K) sum_s b_si^2, b_s = Q a_s, of its
modes depend on Q (their sum does not).  The band's ring variance is therefore replaced by
its expectation over a Haar-random (uniform) orthonormal basis of every eigenspace:

* a row q of a Haar-random Q is uniform on the unit sphere of R^d, and
  E q_i q_j q_k q_l = c (delta_ij delta_kl + delta_ik delta_jl + delta_il delta_jk) with
  c = 1 / (d (d + 2)), derived below from the contraction E |q|^4 = 1 and, as a second
  route, from Gaussian moments (q = g / |g|);
* so E (q . a)^2 (q . b)^2 = c (|a|^2 |b|^2 + 2 (a . b)^2), in particular E b_i^4 = 3 |a|^4 / (d (d + 2));
* and E_Q sum_{i in E} P_i^2 = ((tr G)^2 + 2 tr G^2) / (d + 2) with G = (1/K) sum_s a_s a_s^T,
  a function of G's invariants: the same for every basis of the eigenspace.

For white noise the band's terms need only E P_i P_j of one set (the general theorem's
covariances) and E a_i a_j = delta_ij: ``white_trace_moments``.
"""

from __future__ import annotations

from functools import cache
from itertools import combinations

import sympy as sp

from whitenoise_verify.derivations.induction import moments_of_sum
from whitenoise_verify.derivations.model import K, N, n

d = sp.Symbol("d", integer=True, positive=True)
"""The dimension of an eigenspace."""
c = sp.Symbol("c", positive=True)
T1 = sp.Symbol("T1", nonnegative=True)
"""(tr G)^2 of an eigenspace's K-averaged coefficient matrix G = (1/K) sum_s a_s a_s^T."""
T2 = sp.Symbol("T2", nonnegative=True)
"""tr G^2."""
S = sp.Symbol("S", positive=True)
"""sum over i, j in the eigenspace of E[P_i P_j] for one set (K = 1)."""
_i, _j = sp.symbols("i j", integer=True, positive=True)


@cache
def isotropic_coefficient() -> sp.Expr:
    """c in E q_i q_j q_k q_l = c (d_ij d_kl + d_ik d_jl + d_il d_jk), q uniform on the unit sphere of R^d.

    Contract i = j and k = l: sum_ij E q_i^2 q_j^2 = E |q|^4 = 1, and the three pairings
    give sum_ij 1 = d^2 (d_ii d_jj), and d each for d_ij d_ij and d_ij d_ji (the delta
    collapses the j sum to one term per i).
    """
    pairings = sp.summation(sp.summation(1, (_i, 1, d)), (_j, 1, d)) + 2 * sp.summation(1, (_i, 1, d))
    return sp.solve(sp.Eq(c * pairings, 1), c)[0]


@cache
def isotropic_coefficient_gaussian() -> sp.Expr:
    """The second route: q = g / |g| with g standard normal in R^d, |g| independent of q.

    E g_1^4 = E |g|^4 E q_1^4, E g_1^4 = 3 and E |g|^4 = E (chi^2_d)^2; and E q_1^4 = 3 c.
    """
    from sympy.stats import ChiSquared, E, Normal

    fourth = E(Normal("g", 0, 1) ** 4)
    norm_fourth = sp.simplify(E(ChiSquared("chi2", d) ** 2))
    return sp.simplify(fourth / norm_fourth / 3)


@cache
def projection_fourth_moment() -> tuple[sp.Expr, tuple[sp.Symbol, sp.Symbol, sp.Symbol]]:
    """E (q . a)^2 (q . b)^2 in (|a|^2, |b|^2, a . b): the isotropic tensor contracted with a a b b.

    Each of the three pairings of the four slots (a, a, b, b) contributes the product of the
    dot products of the vectors it pairs.
    """
    aa, bb, ab = sp.symbols("aa bb ab", nonnegative=True)
    dot = {("a", "a"): aa, ("b", "b"): bb, ("a", "b"): ab, ("b", "a"): ab}
    slots = ("a", "a", "b", "b")
    total = sp.Integer(0)
    for first in combinations(range(4), 2):
        if 0 not in first:
            continue  # each pairing once: the pair holding slot 0, and the other two
        rest = tuple(k for k in range(4) if k not in first)
        total += dot[slots[first[0]], slots[first[1]]] * dot[slots[rest[0]], slots[rest[1]]]
    return sp.expand(isotropic_coefficient() * total), (aa, bb, ab)


@cache
def haar_square_sum() -> sp.Expr:
    """E_Q sum_{i in E} P_i^2 for a Haar-random basis Q of a d-dimensional eigenspace, in T1 = (tr G)^2, T2 = tr G^2.

    Each of the d rows of Q is uniform on the sphere, so the sum is d E_q (sum_s (q . a_s)^2 / K)^2
    = (d / K^2) sum_st E (q . a_s)^2 (q . a_t)^2; with the projection moment, sum_st |a_s|^2 |a_t|^2
    = K^2 T1 and sum_st (a_s . a_t)^2 = K^2 T2.
    """
    moment, (aa, bb, ab) = projection_fourth_moment()
    # the moment is linear in |a|^2 |b|^2 and in (a . b)^2: read off their coefficients
    per_norms = moment.coeff(aa).coeff(bb)
    per_dots = moment.coeff(ab, 2)
    return sp.simplify(d * (per_norms * T1 + per_dots * T2))


@cache
def coefficient_second_moment() -> sp.Expr:
    """E a_i a_j = rho_ij (E f_i f_j) for a_i = F_i / sqrt N, by the engine on the pair (f_i, f_j); 0 and 1 here."""
    rho = sp.Symbol("rho", real=True)
    table = {(0, 0): 1, (1, 0): 0, (0, 1): 0, (1, 1): rho}
    joint = moments_of_sum((1, 1), lambda idx: sp.sympify(table[idx]))[(1, 1)].subs(n, N) / N
    return sp.simplify(joint), rho


@cache
def white_trace_moments() -> tuple[sp.Expr, sp.Expr]:
    """(E (tr G)^2, E tr G^2) for white noise: K independent sets, S = sum_{ij in E} E[P_i P_j] of one set.

    tr G = (1/K) sum_s |a_s|^2 and tr G^2 = (1/K^2) sum_st (a_s . a_t)^2.  The K terms s = t give
    E |a|^4 = S each; the K (K - 1) terms s != t factor over the two sets: (sum_i E a_i^2)^2 = d^2
    and sum_ij (E a_i a_j)^2 = d, with E a_i a_j = delta_ij (``coefficient_second_moment``).
    """
    second, rho = coefficient_second_moment()
    assert sp.simplify(second - rho) == 0  # E a_i a_j = E f_i f_j: 1 on the diagonal, 0 off it
    same_set = S
    other_norms = (d * second.subs(rho, 1)) ** 2  # (sum_i E a_i^2)^2
    other_dots = d * second.subs(rho, 1) ** 2  # sum_ij (E a_i a_j)^2: only i = j survive
    first = (K * same_set + K * (K - 1) * other_norms) / K**2
    squared = (K * same_set + K * (K - 1) * other_dots) / K**2
    return sp.simplify(first), sp.simplify(squared)
