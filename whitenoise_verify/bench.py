"""Benchmarks for the speed goals (kept out of the tests, which must not time anything)."""

from __future__ import annotations

import subprocess
import sys
import time


def symbolic_cold_run(repeat: int) -> list[float]:
    """Wall-clock seconds of a fresh interpreter running the symbolic check, ``repeat`` times."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "whitenoise_verify", "symbolic"],
            check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        times.append(time.perf_counter() - start)
    return times


def _rate(fn, evaluations: int, min_seconds: float = 0.5) -> float:
    """Evaluations per second of fn, repeated until min_seconds have passed."""
    fn()  # warm up (plans, caches)
    count, start = 0, time.perf_counter()
    while True:
        fn()
        count += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return count * evaluations / elapsed


def kernel_throughput(n_samples: int = 1000, n_frequencies: int = 1000, runs: int = 4) -> list[str]:
    """Sample x frequency evaluations per second of the naive sum and of each kernel, one run."""
    import numpy as np

    from numeric.kernels import grid_periodogram, naive_periodogram, periodogram

    rng = np.random.default_rng(0)
    samples = rng.random((runs, n_samples))
    grid = np.arange(n_frequencies, dtype=np.float64)
    evaluations = runs * n_samples * n_frequencies
    rates = {
        "naive numpy sum of exponentials": _rate(lambda: naive_periodogram("complex", samples, grid), evaluations),
        "direct kernel, exact phase (any real omega)": _rate(lambda: periodogram("complex", samples, grid), evaluations),
        "grid kernel, finufft (integer omega)": _rate(
            lambda: grid_periodogram("complex", samples, n_frequencies - 1), evaluations),
    }
    naive = rates["naive numpy sum of exponentials"]
    lines = [f"kernel throughput at N = {n_samples} samples, {n_frequencies} frequencies, complex basis:"]
    lines += [f"  {name:<46} {rate:10.3g} evaluations/s  ({rate / naive:6.1f} x naive)" for name, rate in rates.items()]
    return lines


def _timed(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def _scalable_parts(base_runs: int) -> None:
    """The parts of the campaign whose work grows with --runs, serially."""
    import numpy as np

    import derivations
    from numeric import campaign
    from numeric.pooled import simulate_pooled
    from numeric.sphere import simulate_modes
    from numeric.torus_vectors import BASES, simulate_vectors

    for n in campaign.CAMPAIGN_N:
        campaign.simulate(derivations.BASES, n, np.array(campaign.OMEGAS), campaign.default_runs(n, base_runs), 0)
    for n in campaign.POOLED_N:
        simulate_pooled(n, campaign.pooled_runs(base_runs), 0)
    for basis in BASES:
        for n in campaign.TORUS_VECTOR_N:
            simulate_vectors(basis, n, campaign.torus_vector_runs(base_runs), 0)
    for n in campaign.SPHERE_N:
        simulate_modes(campaign.SPHERE_MODES, n, 4 * base_runs, 0)


def plan_runs(budget: float, workers: int, max_runs: int = 10**9) -> tuple[int, str]:
    """--runs that fits the whole campaign into ``budget`` seconds, and a line saying what was planned.

    Timed pilots: the campaign at a small size (which also warms every cache the real run
    uses), the parts that grow with --runs at two sizes (their slope), and the fixed-size
    torus rings and band at a fraction of their size.  Never below ``minimum_runs()``.
    """
    from numeric import campaign

    start = time.perf_counter()
    minimum = campaign.minimum_runs()
    small = dict(band=25, torus=50)
    pilot = _timed(lambda: campaign.run_campaign(0, 64, band_repetitions=small["band"], workers=1,
                                                 torus_repetitions=small["torus"]))
    low, high = _timed(_scalable_parts, 64), _timed(_scalable_parts, 320)
    per_run = max(high - low, 1e-9) / (320 - 64)
    torus = _timed(campaign._torus_checks, 0, small["torus"]) * campaign.TORUS["repetitions"] / small["torus"]
    band = _timed(campaign._band_checks, 0, small["band"]) * 1000 / small["band"]
    setup = max(pilot - low - (torus * small["torus"] / campaign.TORUS["repetitions"]), 0.0) * 0.5  # caches warm now
    spent = time.perf_counter() - start
    usable = max(1, workers) * 0.9  # 0.9: workers do not scale perfectly
    runs = int(((budget - spent - setup) * usable - torus - band) / per_run)

    def predicted(r: int) -> float:
        return spent + setup + max(torus, (torus + band + per_run * r) / usable)

    if runs < minimum:
        return minimum, (f"budget {budget:g} s is below the shortest campaign that rejects every control: "
                         f"planning the minimum --runs {minimum} (about {predicted(minimum):.0f} s)")
    runs = min(runs, max_runs)
    return runs, f"budget {budget:g} s: --runs {runs} (about {predicted(runs):.0f} s, planning included)"


_RSS_PROBE = """
import resource, numpy as np
from numeric.campaign import OMEGAS
from numeric.montecarlo import simulate
simulate(("complex", "real"), {n}, np.array(OMEGAS), {runs}, seed=0, workers={workers})
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak_memory(n_samples: int = 1024, run_counts: tuple[int, ...] = (2000, 8000)) -> list[str]:
    """Peak RSS of a fresh process simulating the campaign's frequencies, for growing run counts."""
    lines = [f"peak memory of the Monte Carlo at N = {n_samples}, 9 frequencies, both bases:"]
    for runs in run_counts:
        out = subprocess.run([sys.executable, "-c", _RSS_PROBE.format(n=n_samples, runs=runs)],
                             capture_output=True, text=True, check=True).stdout
        lines.append(f"  {runs:>7} runs: {int(out.split()[-1]) / 1024:6.0f} MiB peak RSS")
    return lines
