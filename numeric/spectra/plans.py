"""finufft's type-1 plans at a tolerance that every finufft ``pyproject.toml`` allows accepts.

A type-1 transform's round-off grows with the number of modes along its longest
dimension (finufft's SISC paper, section 4.2: about eps_mach times the fine grid's
length), so no requested tolerance below that floor is delivered.  finufft up to 2.5
quietly delivers the floor; 2.6 refuses such a plan (error 26, "eps tolerance too small
to achieve", at 0.35 eps_mach x modes, measured: 7.8e-14 at 1001 modes, 7.8e-12 at
100001).  Every plan here asks for the larger of the tolerance wanted and
ROUNDING_FLOOR x eps_mach x modes, and the callers' error bounds use what was asked
(``achievable_eps``), so the bound stated is the one delivered, under every version.
"""

from __future__ import annotations

import numpy as np

ROUNDING_FLOOR = 2.0
"""A factor over finufft 2.6's refusal limit of 0.35 eps_mach x modes (about 6): within its
"achievable" range, with room for a version that counts the upsampled grid's length instead."""


def achievable_eps(eps: float, modes: tuple[int, ...]) -> float:
    """The tolerance a plan of these mode counts asks for: ``eps``, or the rounding floor where that is larger."""
    return max(float(eps), ROUNDING_FLOOR * float(np.finfo(np.float64).eps) * max(modes))


def type1_plan(modes: tuple[int, ...], eps: float, n_trans: int = 1):
    """finufft's type-1 plan, modes centred (-m..m), exp(-i k x), one thread, at ``achievable_eps``."""
    import finufft

    return finufft.Plan(1, tuple(modes), n_trans=n_trans, eps=achievable_eps(eps, modes), isign=-1, nthreads=1,
                        modeord=0)
