"""Time limits in the tests: bounds that stop a hung case, never speed goals (those are in `bench`).

A wall-clock bound stretches with the machine's load (the tests ran at load 20-30 on a 2-core
machine and their fixed bounds ran out), and a bound that runs out says which bound, how long,
and the load, so that a reader can tell a slow machine from a hang.  Where a case's work must be
bounded, bound its CPU time instead (``RLIMIT_CPU``): that does not move with the load.
"""

from __future__ import annotations

import os
import subprocess
import time

CORES = os.cpu_count() or 1


def load() -> float:
    """The one-minute load average."""
    return os.getloadavg()[0]


def stretched(seconds: float) -> float:
    """A wall bound of ``seconds`` on an idle machine, times the load per core above 1."""
    return seconds * max(1.0, load() / CORES)


def ran_past(what: str, seconds: float) -> str:
    return f"{what} ran past {seconds:.0f} s (load {load():.1f} on {CORES} cores)"


def run(argv, seconds: float, **kwargs) -> subprocess.CompletedProcess:
    """``subprocess.run`` under a stretched wall bound whose expiry names the command, the bound and the load."""
    bound = stretched(seconds)
    try:
        return subprocess.run(argv, timeout=bound, **kwargs)
    except subprocess.TimeoutExpired:
        shown = argv if isinstance(argv, str) else " ".join(map(str, argv))
        raise AssertionError(ran_past(repr(shown[:160]), bound)) from None


def communicate(process: subprocess.Popen, seconds: float, what: str):
    """``process.communicate`` under a stretched bound; on expiry the process is killed and the bound named."""
    bound = stretched(seconds)
    try:
        return process.communicate(timeout=bound)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate()
        raise AssertionError(ran_past(what, bound)) from None


def wait(process: subprocess.Popen, seconds: float, what: str) -> int:
    bound = stretched(seconds)
    try:
        return process.wait(timeout=bound)
    except subprocess.TimeoutExpired:
        process.kill()
        raise AssertionError(ran_past(what, bound)) from None


class Deadline:
    """A stretched wall bound for a polling loop: ``deadline.check(what)`` fails naming it and the load."""

    def __init__(self, seconds: float):
        self.bound = stretched(seconds)
        self.start = time.monotonic()

    def elapsed(self) -> float:
        return time.monotonic() - self.start

    def check(self, what: str) -> None:
        assert self.elapsed() < self.bound, ran_past(what, self.bound)
