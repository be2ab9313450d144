"""--runs from timed pilots: how large a campaign fits into a budget of seconds (``montecarlo --budget``)."""

from __future__ import annotations

import time
from functools import cache


def _timed(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def _scalable_parts(base_runs: int) -> None:
    """The parts of the campaign whose work grows with --runs, serially."""
    import numpy as np

    from whitenoise_verify import derivations
    from whitenoise_verify.numeric.montecarlo import campaign
    from whitenoise_verify.numeric.montecarlo.pooled import simulate_pooled
    from whitenoise_verify.numeric.pointsets.sphere import simulate_modes
    from whitenoise_verify.numeric.montecarlo.torus_vectors import BASES, simulate_vectors

    for n in campaign.CAMPAIGN_N:
        campaign.simulate(derivations.BASES, n, np.array(campaign.OMEGAS), campaign.default_runs(n, base_runs), 0)
    for n in campaign.POOLED_N:
        simulate_pooled(n, campaign.pooled_runs(base_runs), 0)
    for basis in BASES:
        for n in campaign.TORUS_VECTOR_N:
            simulate_vectors(basis, n, campaign.torus_vector_runs(base_runs), 0)
    for n in campaign.SPHERE_N:
        simulate_modes(campaign.SPHERE_MODES, n, 4 * base_runs, 0)


@cache
def _cost_model() -> dict[str, float]:
    """Seconds of the campaign's parts, from timed pilots (cached: one model per process)."""
    from whitenoise_verify.numeric.montecarlo import campaign

    small = dict(band=25, torus=50)
    pilot = _timed(lambda: campaign.run_campaign(0, 64, band_repetitions=small["band"], workers=1,
                                                 torus_repetitions=small["torus"]))
    low, high = _timed(_scalable_parts, 64), _timed(_scalable_parts, 320)
    torus = _timed(campaign._torus_checks, 0, small["torus"]) * campaign.TORUS["repetitions"] / small["torus"]
    band = _timed(campaign._band_checks, 0, small["band"]) * 1000 / small["band"]
    return dict(per_run=max(high - low, 1e-9) / (320 - 64), torus=torus, band=band,
                setup=max(pilot - low - torus * small["torus"] / campaign.TORUS["repetitions"], 0.0) * 0.5)


def plan_runs(budget: float, workers: int, max_runs: int = 10**9) -> tuple[int, str]:
    """--runs that fits the whole campaign into ``budget`` seconds, and a line saying what was planned.

    Timed pilots (``_cost_model``): the campaign at a small size (which also warms every cache
    the real run uses; half its set-up is counted again), the parts that grow with --runs at
    two sizes (their slope), and the fixed-size torus rings and band at a fraction of their
    size.  Never below ``minimum_runs()``, and it says so.
    """
    from whitenoise_verify.numeric.montecarlo import campaign

    start = time.perf_counter()
    minimum = campaign.minimum_runs()
    cost = _cost_model()
    spent = time.perf_counter() - start
    usable = max(1, workers) * 0.75  # 0.75: workers do not scale perfectly on a shared machine (measured)
    fixed = cost["torus"] + cost["band"]

    def predicted(r: int) -> float:
        return spent + cost["setup"] + max(cost["torus"], (fixed + cost["per_run"] * r) / usable)

    runs = int(((budget - spent - cost["setup"]) * usable - fixed) / cost["per_run"])
    if runs < minimum:
        return minimum, (f"budget {budget:g} s is below the shortest campaign that rejects every control: "
                         f"planning the minimum --runs {minimum} (about {predicted(minimum):.0f} s)")
    runs = min(runs, max_runs)
    return runs, f"budget {budget:g} s: --runs {runs} (about {predicted(runs):.0f} s, planning included)"
