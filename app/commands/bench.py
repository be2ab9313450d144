"""Benchmarks for the speed goals (kept out of the tests, which must not time anything)."""

from __future__ import annotations

import subprocess
import sys
import time
from functools import cache

from whitenoise_verify.commands.surface import bench_lines as surface_bench  # noqa: F401 (issue 12: the surface eigen-solve goal)


def symbolic_cold_run(repeat: int, cached: bool = True) -> list[float]:
    """Wall-clock seconds of a fresh interpreter running the symbolic check, ``repeat`` times.

    ``cached``: with the derived-forms cache of this derivation present (one untimed run
    first makes sure it is); else with it turned off, so everything is derived again.
    """
    import os

    env = dict(os.environ)
    if not cached:
        env["WHITENOISE_VERIFY_NO_CACHE"] = "1"
    command = [sys.executable, "-m", "whitenoise_verify", "symbolic"]
    if cached:
        subprocess.run(command, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(command, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        times.append(time.perf_counter() - start)
    return times


def symbolic_figures(repeat: int) -> list[str]:
    lines = []
    for cached, label in ((True, "forms cache present"), (False, "no cache: every form derived")):
        times = symbolic_cold_run(repeat, cached)
        best, median = min(times), sorted(times)[len(times) // 2]
        lines.append(f"cold run of 'whitenoise-verify symbolic', {label}: best {best:.2f} s, "
                     f"median {median:.2f} s over {repeat} runs (goal: <= 5 s with the cache)")
    return lines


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
    """Sample x frequency evaluations per second: the naive sum, the direct twin, the public periodogram."""
    import numpy as np

    from whitenoise_verify.numeric.spectra.direct import direct_periodogram, naive_periodogram
    from whitenoise_verify.numeric.spectra.grid import grid_periodogram
    from whitenoise_verify.numeric.spectra.periodogram import periodogram

    rng = np.random.default_rng(0)
    samples = rng.random((runs, n_samples))
    grids = {
        "integers 0..999": np.arange(n_frequencies, dtype=np.float64),
        "progression 3 + 0.37 k": 3 + 0.37 * np.arange(n_frequencies),
        "arbitrary reals in [0, 1000)": rng.random(n_frequencies) * 1000,
        "arbitrary reals near 1e12": 1e12 + rng.random(n_frequencies) * 1000,
    }
    evaluations = runs * n_samples * n_frequencies
    naive = _rate(lambda: naive_periodogram("complex", samples, grids["integers 0..999"]), evaluations)
    rates = {"naive numpy sum of exponentials (no phase care)": naive,
             "direct exact-phase sum (the slow twin)": _rate(
                 lambda: direct_periodogram("complex", samples, grids["arbitrary reals in [0, 1000)"]), evaluations)}
    for name, omegas in grids.items():
        rates[f"periodogram, {name}"] = _rate(lambda: periodogram("complex", samples, omegas), evaluations)
    rates["grid_periodogram (finufft, k = 0..999)"] = _rate(
        lambda: grid_periodogram("complex", samples, n_frequencies - 1), evaluations)
    lines = [f"kernel throughput at N = {n_samples} samples, {n_frequencies} frequencies, {runs} runs, complex basis:"]
    lines += [f"  {name:<50} {rate:10.3g} evaluations/s  ({rate / naive:6.1f} x naive)" for name, rate in rates.items()]
    return lines


def campaign_figures(workers: int = 2) -> list[str]:
    """Wall time of the default campaign with ``workers`` and what it resolves."""
    from whitenoise_verify.numeric.montecarlo.campaign import run_campaign

    from whitenoise_verify.commands.montecarlo import DEFAULT_RUNS
    from whitenoise_verify.commands.montecarlo_report import runs_to_reject, variance_resolution

    start = time.perf_counter()
    result = run_campaign(seed=0, base_runs=DEFAULT_RUNS, workers=workers)
    wall = time.perf_counter() - start
    resolution = variance_resolution(result)
    return [f"default montecarlo campaign (--runs {DEFAULT_RUNS}, {workers} workers, seed 0): {wall:.1f} s wall, "
            f"{'all as expected' if result.ok else 'NOT as expected'}",
            "  Var P at N = 64 (pooled) resolved to " + ", ".join(
                f"{100 * v:.2f} % ({b})" for b, v in sorted(resolution.items())),
            f"  Eq. 12 at N = 1024 would need about {runs_to_reject(result, 'eq12', 1024):.3g} pooled runs"]


def huge_run_memory(seconds: float = 20.0, workers: int = 2) -> list[str]:
    """Peak RSS (main process and workers) of 'montecarlo --runs 1e9' over its first seconds, then SIGINT."""
    import os
    import signal

    process = subprocess.Popen([sys.executable, "-m", "whitenoise_verify", "montecarlo", "--runs", "1e9",
                                "--workers", str(workers)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               preexec_fn=_default_sigint)
    peak, start = 0, time.perf_counter()
    try:
        while time.perf_counter() - start < seconds and process.poll() is None:
            time.sleep(0.5)
            peak = max(peak, _tree_rss_kib(process.pid))
        stop = time.perf_counter()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)
        ended = time.perf_counter() - stop
    finally:
        if process.poll() is None:
            os.kill(process.pid, signal.SIGKILL)
    return [f"'montecarlo --runs 1e9 --workers {workers}': peak RSS {peak / 1024:.0f} MiB (all processes) over its "
            f"first {seconds:g} s; SIGINT ended it in {ended:.2f} s"]


def _default_sigint() -> None:
    """A shell's background job inherits SIGINT ignored, and Python then keeps it ignored: undo that."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _tree_rss_kib(pid: int) -> int:
    total = 0
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            pids = [pid, *map(int, f.read().split())]
    except OSError:
        pids = [pid]
    for p in pids:
        try:
            with open(f"/proc/{p}/status") as status:
                total += next(int(line.split()[1]) for line in status if line.startswith("VmRSS:"))
        except (OSError, StopIteration):
            pass
    return total
