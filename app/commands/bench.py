"""Benchmarks for the speed goals (kept out of the tests, which must not time anything)."""

from __future__ import annotations

import subprocess
import sys
import time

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


def _cpu_timed(fn, *args):
    start = time.process_time()
    value = fn(*args)
    return value, time.process_time() - start


def variance_reduction_ladder(claim: str, n_samples: int = 1024, measured_runs: int = 3000) -> list[str]:
    """Runs and CPU-seconds that rejecting ``claim`` (a pooled Var P statement) at N would take, rung by rung.

    Each rung adds one variance reduction: the campaign's pooled estimator (both bases from one transform,
    delta method), one basis per transform, the known mean, the control variates P, P^3, P^4 (fitted on a
    pilot), then more frequencies per run.  Per-run SDs and CPU per run are measured here (``measured_runs``
    runs, serially); the runs are SAFETY ((z + margin) SD / gap)^2 at the targeted family's critical z.
    """
    import math

    from whitenoise_verify.numeric.montecarlo import campaign
    from whitenoise_verify.numeric.montecarlo import control_variates as cv
    from whitenoise_verify.numeric.montecarlo import targets
    from whitenoise_verify.numeric.montecarlo.pooled import simulate_pooled

    target = targets.parse_target(claim, n_samples)
    plan = targets.plan([target], seed=0)
    exact, tested = targets._values(target, targets.Place(True))
    gap, z = abs(exact - tested), plan.z_crit

    def runs_for(sd: float) -> float:
        return campaign.SAFETY * ((z + campaign.POWER_MARGIN) * sd / gap) ** 2

    rows = []
    pooled, cpu = _cpu_timed(simulate_pooled, n_samples, measured_runs, 7)
    sd = pooled[target.basis].variance_se * math.sqrt(measured_runs)
    campaign_k = 1024 if target.basis == "complex" else 2048  # the campaign pools 1..1024 and 1/2..1024
    rows.append(("campaign's pooled check (both bases per transform, delta method)", campaign_k, sd,
                 cpu / measured_runs))
    means = cv.power_means(target.basis, n_samples)
    for k in (campaign_k, cv.values_per_run(n_samples), 4 * cv.values_per_run(n_samples)):
        pilot = cv.simulate_powers(target.basis, n_samples, 1000, 7, k, role=cv.PILOT)
        main, cpu = _cpu_timed(cv.simulate_powers, target.basis, n_samples, measured_runs, 8, k)
        ladder = cv.LADDER if k == campaign_k else (cv.DEFAULT,)
        for e in ladder:
            rows.append((("one basis per transform, " if k == campaign_k else "more frequencies per run, ") + e.label,
                         k, cv.per_run_sd(main, e, means, cv.fit_coefficients(pilot, e)), cpu / main.count))
    base = runs_for(rows[0][2]) * rows[0][3]
    lines = [f"variance reduction, {claim} at N = {n_samples} (gap {gap:.3g}, family critical z {z:.2f} + margin "
             f"{campaign.POWER_MARGIN:g}): runs and CPU-seconds to reject it, per rung (measured per-run SD and "
             f"CPU, {measured_runs} runs each):",
             f"  {'rung':<70} {'k':>6} {'SD/run':>9} {'runs':>9} {'ms/run':>7} {'CPU-s':>8} {'gain':>6}"]
    for label, k, sd, per_run in rows:
        runs = runs_for(sd)
        lines.append(f"  {label:<70} {k:>6} {sd:9.3g} {runs:9.3g} {1e3 * per_run:7.3f} {runs * per_run:8.3g} "
                     f"{base / (runs * per_run):6.0f}")
    (sim,) = plan.simulations
    lines.append(f"  the targeted run plans {sim.runs} runs (at least {targets.MIN_RUNS}) at k = {sim.k}: "
                 f"about {sim.runs * sim.cpu_per_run:.3g} CPU-s after a {sim.pilot_runs}-run pilot")
    return lines


def pooling_scan(n_values=(8, 64, 1024), k_values=(256, 1024, 4096, 16384), runs: int = 1000) -> list[str]:
    """k x Var(one run's estimate) of the default pooled estimator against k: constant while the k values of a
    run add information as independent values would; a floor from their correlation would make it grow.
    Beside it the CPU per value, which stops falling once the transform's modes, not the points, dominate."""
    from whitenoise_verify.numeric.montecarlo import control_variates as cv

    lines = [f"pooling more frequencies per run: k x Var(run) of Var P's estimate ({cv.DEFAULT.label}; "
             f"{runs} runs x 4096 / k, at least {runs}: the per-run values are heavy-tailed at small k) "
             f"and ns of CPU per value:"]
    for basis in ("complex", "real"):
        for n in n_values:
            means, cells = cv.power_means(basis, n), []
            for k in k_values:
                many = runs * max(1, 4096 // k)
                pilot = cv.simulate_powers(basis, n, many, 11, k, role=cv.PILOT)
                main, cpu = _cpu_timed(cv.simulate_powers, basis, n, many, 12, k)
                sd = cv.per_run_sd(main, cv.DEFAULT, means, cv.fit_coefficients(pilot, cv.DEFAULT))
                cells.append(f"k={k}: {k * sd * sd:.3g} ({1e9 * cpu / many / k:.0f} ns)")
            lines.append(f"  {basis:<7} N = {n:<5} " + ", ".join(cells))
    return lines


def _load() -> str:
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def targeted_runs(claims=("eq12", "eq19"), n_samples: int = 1024, seeds=(0, 1, 2), workers: int = 2) -> list[str]:
    """The whole command 'montecarlo --target CLAIM --N 1024', fresh processes: wall, CPU-seconds, load, outcome."""
    import json
    import resource

    lines = [f"'montecarlo --target CLAIM --N {n_samples} --workers {workers}', a fresh process each (start-up "
             f"included; CPU-s of the process and its workers; idle wall on {workers} cores is about CPU-s / "
             f"{workers} for the parallel part, CPU-s at most):"]
    for claim in claims:
        for seed in seeds:
            load = _load()
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "whitenoise_verify", "montecarlo", "--target", claim,
                                   "--N", str(n_samples), "--seed", str(seed), "--workers", str(workers), "--json"],
                                  capture_output=True, text=True, check=False)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            try:
                report = json.loads(done.stdout)
                what = report["targets"][0]["outcome"]
                z = next(c["z"] for c in report["checks"] if c["group"] == "document")
                runs = report["plan"][0]["runs"]
            except (ValueError, KeyError, IndexError, StopIteration):
                what, z, runs = f"FAILED (exit {done.returncode})", float("nan"), 0
            lines.append(f"  {claim} seed {seed}: {what}, z = {z:+.1f}, {runs} runs; {wall:.1f} s wall, "
                         f"{cpu:.1f} CPU-s (idle estimate {cpu / workers:.1f}-{cpu:.1f} s), load average {load}")
    return lines


def target_figures() -> list[str]:
    """Issue 22's goals: eq12 and eq19 rejected at N = 1024 within 2 minutes, and what each reduction gained."""
    return [*variance_reduction_ladder("eq12"), *variance_reduction_ladder("eq19"), *pooling_scan(),
            *targeted_runs()]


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
