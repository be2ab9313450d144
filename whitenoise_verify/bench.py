"""Benchmarks for the speed goals (kept out of the tests, which must not time anything)."""

from __future__ import annotations

import subprocess
import sys
import time

from .surface_command import bench_lines as surface_bench  # noqa: F401 (issue 12: the surface eigen-solve goal)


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


def plan_runs(budget: float, workers: int) -> int:
    """--runs that fits the campaign into ``budget`` seconds, from a short timed pilot."""
    import numpy as np

    from numeric.campaign import OMEGAS, work_units
    from numeric.montecarlo import simulate

    pilot_runs, n_samples = 2048, 64
    simulate(("complex", "real"), n_samples, np.array(OMEGAS), 2, seed=0)  # derives the printed terms once
    start = time.perf_counter()
    simulate(("complex", "real"), n_samples, np.array(OMEGAS), pilot_runs, seed=0)
    per_draw = (time.perf_counter() - start) / (pilot_runs * n_samples)
    fixed = 6.0  # symbolic set-up, exact values and the band measurement, measured at about 5 s
    usable = max(budget - fixed, 0.0) * max(1, workers) * 0.9  # 0.9: workers do not scale perfectly
    runs = int(usable / (per_draw * work_units(1)))
    return max(100, min(runs, 10**9))


_RSS_PROBE = """
import resource, numpy as np
from numeric.campaign import OMEGAS
from numeric.montecarlo import simulate
simulate(("complex", "real"), {n}, np.array(OMEGAS), {runs}, seed=0)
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
