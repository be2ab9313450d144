"""Pooled estimators (calibrated over seeds), executors (bitwise the same everywhere), interrupts and memory."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from limits import Deadline, run, wait

from whitenoise_verify.numeric.montecarlo import cluster
from whitenoise_verify.numeric.montecarlo.campaign import run_campaign
from whitenoise_verify.numeric.exact import exact_value
from whitenoise_verify.numeric.montecarlo.simulation import simulate
from whitenoise_verify.numeric.montecarlo.pooled import frequencies, simulate_pooled
from whitenoise_verify.commands.montecarlo_report import as_json

QUANTITIES = (("mean", "mean_se"), ("second_moment", "second_moment_se"), ("variance", "variance_se"))


def test_pooled_values_are_one_value_at_every_pooled_frequency():
    """What makes pooling legitimate: the exact E[P], E[P^2], Var P agree at every pooled frequency."""
    for basis in ("complex", "real"):
        omegas = frequencies(basis, 8)
        for quantity, _ in QUANTITIES:
            values = {float(exact_value(quantity, basis, 5, w, digits=30)) for w in omegas}
            assert max(values) - min(values) < 1e-20, (basis, quantity, values)
    # and not at the complex basis' half-integers (why the complex basis pools integers only)
    assert abs(float(exact_value("mean", "complex", 5, 0.5)) - float(exact_value("mean", "complex", 5, 1.0))) > 1


@pytest.mark.parametrize("n_samples", [16, 64])
def test_pooled_z_is_standard_normal_over_seeds(n_samples):
    """Batch-means SEs are honest: z = (estimate - exact) / SE has mean 0 and spread 1 over 40 seeds.

    40 seeds know the mean of z to +-0.16 and its spread to about +-12 %, so a bias of half an SE,
    or SEs off by a third either way, fail it.  (At these N the values at different integers are
    nearly uncorrelated, so the batch-means SE is close to the naive one; below N = 8 it is not,
    and a run's values hinge on a few sample gaps: the campaign does not pool there.)
    """
    exact = {b: {q: float(exact_value(q, b, n_samples, 1.0)) for q, _ in QUANTITIES} for b in ("complex", "real")}
    z = {}
    for seed in range(40):
        for basis, r in simulate_pooled(n_samples, 200, seed, k_max=64).items():
            for q, se in QUANTITIES:
                z.setdefault((basis, q), []).append((getattr(r, q) - exact[basis][q]) / getattr(r, se))
    for key, values in z.items():
        values = np.array(values)
        assert abs(values.mean()) < 0.5 and 0.7 < values.std(ddof=1) < 1.35, (key, values.mean(), values.std())


def test_pooled_estimates_reject_a_wrong_variance():
    """The pooled check can fail: Var = 1 at N = 16 (truth 15/16) is many SEs away at 400 runs."""
    r = simulate_pooled(16, 400, 3, k_max=256)["complex"]
    assert abs(r.variance - 1.0) / r.variance_se > 8
    assert abs(r.variance - (1 - 1 / 16)) / r.variance_se < 5


def test_ordered_results_keep_a_bounded_window_and_the_order():
    submitted = []

    class Recorder(cluster.SerialExecutor):
        def submit(self, fn, *args):
            submitted.append(args[0])
            return super().submit(fn, *args)

    calls = ((lambda i: i * i, (i,)) for i in range(100))
    seen = []
    for value in cluster.ordered_results(Recorder(), calls, window=3):
        seen.append(value)
        assert len(submitted) - len(seen) <= 3  # never more than the window ahead
    assert seen == [i * i for i in range(100)]


def test_workers_above_the_cpu_count_are_capped_with_a_warning():
    with pytest.warns(UserWarning, match="more than the"):
        assert cluster.cap_workers(cluster.cpu_count() + 5) == cluster.cpu_count()


def _tiny_campaign(**where):
    return json.dumps(as_json(run_campaign(seed=5, base_runs=40, band_repetitions=8, torus_repetitions=8, **where)))


def test_campaign_json_is_bitwise_the_same_on_one_process_and_two():
    assert _tiny_campaign(workers=2) == _tiny_campaign(workers=1)


def test_campaign_json_is_bitwise_the_same_on_a_dask_cluster():
    """A LocalCluster of 2 worker processes; the band, sphere and torus groups left out to keep it quick
    (fresh workers would derive the torus forms again), the blocks and their merge order all in."""
    distributed = pytest.importorskip("dask.distributed", reason="the [dask] extra is not installed")
    one = _tiny_campaign(workers=1, beyond=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        assert _tiny_campaign(scheduler=c.scheduler_address, beyond=False) == one
        # and a bare simulate through the same cluster
        omegas = np.array([0.3, 7.0])
        local = simulate(("real",), 3, omegas, 5000, seed=9, chunk_blocks=2)["real"]
        remote = simulate(("real",), 3, omegas, 5000, seed=9, scheduler=c.scheduler_address)["real"]
        assert all(np.array_equal(getattr(local, f), getattr(remote, f)) for f in ("mean", "m2", "m3", "m4"))


def test_unreachable_scheduler_is_one_line_exit_2():
    deadline = Deadline(30)  # 3 s of connection timeout plus start-up
    done = run([sys.executable, "-m", "whitenoise_verify", "montecarlo", "--scheduler", "tcp://127.0.0.1:9"], 60,
               capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot be reached" in lines[0], done.stderr
    deadline.check("montecarlo --scheduler tcp://127.0.0.1:9")


def _tree_rss_kib(pid: int) -> int:
    """Resident memory of a process and its children, from /proc."""
    total = 0
    for p in [pid, *_children(pid)]:
        try:
            with open(f"/proc/{p}/status") as status:
                total += next(int(line.split()[1]) for line in status if line.startswith("VmRSS:"))
        except (FileNotFoundError, StopIteration, ProcessLookupError):
            pass
    return total


def _children(pid: int) -> list[int]:
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(c) for c in f.read().split()]
    except FileNotFoundError:
        return []


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:
        return f.read().split()[2] != "Z"


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_huge_run_stays_bounded_and_a_signal_ends_it_and_its_workers(signum):
    """--runs 1e9 on 2 workers: memory stays flat below 1 GiB; a signal ends everything within 2 s."""
    # SIGINT back to default in the child: a background job (CI under nohup, say) inherits it ignored
    process = subprocess.Popen([sys.executable, "-m", "whitenoise_verify", "montecarlo", "--runs", "1e9",
                                "--workers", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline, workers, peak = Deadline(60), [], 0
        while deadline.elapsed() < deadline.bound and len(workers) < 2:
            time.sleep(0.25)
            workers = _children(process.pid)
        assert len(workers) >= 2, "the worker processes never started"
        for _ in range(12):  # 3 s of blocks in flight
            time.sleep(0.25)
            peak = max(peak, _tree_rss_kib(process.pid))
        assert peak < 1 << 20, f"{peak / 2**10:.0f} MiB"
        ending = Deadline(2.0 + 1.0)  # 2 s, and the polling's own second
        process.send_signal(signum)
        wait(process, 10, f"montecarlo after {signal.Signals(signum).name}")
        ending.check(f"montecarlo's ending after {signal.Signals(signum).name}")
        time.sleep(0.2)
        assert not any(_alive(w) for w in workers)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()


def test_scheduler_without_the_dask_extra_names_the_extra_and_exits_3(monkeypatch, capsys):
    import builtins

    from whitenoise_verify.commands.cli import main

    real_import = builtins.__import__

    def no_dask(name, *args, **kwargs):
        if name.startswith(("dask", "distributed")):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_dask)
    assert main(["montecarlo", "--scheduler", "tcp://127.0.0.1:8786", "--runs", "2000"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["whitenoise-verify: error: montecarlo --scheduler needs the optional extra: "
                   "from a clone, pip install -c constraints.txt '.[dask]' (module 'distributed' is missing)"]
