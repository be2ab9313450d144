"""The lowest eigenpairs of S f = lambda M f, none missed: deflated Lanczos checked by Sylvester's inertia.

Single-vector Lanczos (``scipy.sparse.linalg.eigsh``) sees each eigenspace only through
its start vector's component there: in exact arithmetic it finds one vector per distinct
eigenvalue, and the further copies of a multiple eigenvalue (an icosphere's
eigenspaces have multiplicity up to 5) only through rounding, which depends on the BLAS.
Asking again for more with the same start vector does not cure that (it missed a copy at
k = 21 and again at k = 30 on icosphere(2) on one machine, and not on another).

So each round here runs eigsh on the M-orthogonal complement of every pair found so far
(the shift-invert operator between two projectors).  There the lowest eigenvalue not
yet found is the dominant one, and a start vector with a component in its eigenspace
finds at least one new copy of it: every round makes progress, whatever the rounding.
The rounds stop when the inertia count of S - tau M, just below the largest eigenvalue
found, equals the number found below tau and at least k are found below it.
"""

from __future__ import annotations

import numpy as np

DEGENERATE_GAP = 1e-6  # eigenvalues closer than this (relative) form one eigenspace, e.g. by symmetry
MAX_ROUNDS = 24  # each round finds a new copy of every lowest missing eigenvalue: multiplicity bounds the rounds


def one_blas_thread():
    """BLAS on one thread: ARPACK's level-2 calls gain little from threads, and on a shared
    2-core machine two spinning OpenBLAS threads made the 200-mode solve 3-4 times slower
    (96 s against 27 s at load 8, measured here)."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def eigenvalues_below(stiffness, mass, tau: float) -> int:
    """How many eigenvalues of S f = lambda M f lie below tau: Sylvester's inertia of S - tau M.

    SuperLU with a symmetric ordering and no pivoting factors the symmetric S - tau M as
    L D L^T (U = D L^T); the negative entries of D count the eigenvalues below tau.
    """
    import scipy.sparse.linalg as sla

    factor = sla.splu((stiffness - tau * mass).tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                      options=dict(SymmetricMode=True))
    if not (factor.perm_r == factor.perm_c).all():
        raise RuntimeError("SuperLU pivoted off the diagonal: the inertia count does not apply")
    return int((factor.U.diagonal() < 0).sum())


def _complement_solve(solve, mass, found: np.ndarray):
    """y -> Q solve(Q^T y), Q = I - V V^T M: shift-invert on the M-orthogonal complement of V.

    Q^T on the way in and Q on the way out keep the operator M-self-adjoint even where V
    holds eigenvectors only to rounding; the found pairs become eigenvalue 0 of it, which
    eigsh's largest-magnitude selection never takes.
    """
    if found.shape[1] == 0:
        return solve
    mass_found = mass @ found

    def deflated(y):
        y = np.asarray(y, dtype=np.float64)
        x = solve(y - mass_found @ (found.T @ y))
        return x - found @ (mass_found.T @ x)

    return deflated


def _deflated_round(stiffness, mass, sigma: float, solve, found: np.ndarray, asked: int, start: np.ndarray):
    """One eigsh run on the complement of ``found``: new (eigenvalues, vectors), M-orthogonal to ``found``."""
    import scipy.sparse.linalg as sla

    inverse = sla.LinearOperator(stiffness.shape, matvec=_complement_solve(solve, mass, found), dtype=np.float64)
    v0 = start - found @ ((mass @ found).T @ start)
    with one_blas_thread():
        values, vectors = sla.eigsh(stiffness, k=asked, M=mass, sigma=sigma, which="LM", OPinv=inverse, v0=v0)
    return values, vectors


def _margin(k: int) -> int:
    """Pairs asked beyond those needed, so that the cluster at the k-th is usually found whole in one round."""
    return 4 + k // 8


def lowest_pairs(stiffness, mass, k: int, sigma: float, solve, start: np.ndarray):
    """The k lowest eigenpairs (ascending), every copy of every multiple eigenvalue among them.

    ``solve(y)`` applies (S - sigma M)^-1; ``start`` is the seeded start vector.  Where the
    complement left is too small for eigsh (it needs k < n - 1), the rest is solved densely.
    """
    from scipy.linalg import eigh

    n = stiffness.shape[0]
    values, vectors = np.empty(0), np.empty((n, 0))
    asked = k + _margin(k)
    for _ in range(MAX_ROUNDS):
        if asked >= n - vectors.shape[1] - 1:  # a complement this small: all of it, densely
            return eigh(stiffness.toarray(), mass.toarray(), subset_by_index=[0, k - 1])
        new_values, new_vectors = _deflated_round(stiffness, mass, sigma, solve, vectors, asked, start)
        values = np.concatenate([values, new_values])
        vectors = np.concatenate([vectors, new_vectors], axis=1)
        order = np.argsort(values)
        values, vectors = values[order], vectors[:, order]
        tau = values[-1] - DEGENERATE_GAP * abs(values[-1])  # just below the largest found: its copies may be cut
        have = int((values < tau).sum())
        below = eigenvalues_below(stiffness, mass, tau)
        if below == have and have >= k:
            return values[:k], vectors[:, :k]
        asked = max(below - have, k - have, 1) + _margin(k)
    raise RuntimeError(f"eigsh found {have} of the {below} eigenvalues below {tau:.6g} after {MAX_ROUNDS} rounds")
