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
