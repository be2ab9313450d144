"""Where the blocks of a campaign run: this process, local worker processes, or a Dask cluster.

Every executor has ``submit(fn, *args) -> future`` (``future.result()``); the caller
streams its blocks through ``ordered_results``, which keeps at most ``window`` of them
in flight and hands results back in submission order.  Blocks carry their own seeds
and are merged in that order, so a result is bitwise the same on one process, W
processes or a cluster, and memory does not grow with the number of blocks.

Interrupts: worker processes ignore SIGINT (a Ctrl-C reaches the whole process
group; only the main process should act on it), and while a local pool is open a
SIGTERM to the main process raises ``KeyboardInterrupt`` there too; either way the
pool's processes are terminated, not waited for, so the command ends within a
second or two.
"""

from __future__ import annotations

import os
import re
import signal
import threading
import warnings
from collections import deque
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager

from derivations.errors import InvalidArgument

DASK_TIMEOUT_S = 3.0
_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9a-fA-F:]+\]|[^\s:/\[\]]+):\d{1,5}$")


def cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def cap_workers(workers: int) -> int:
    """Local workers above the CPU count only compete for the same cores: cap them, with a warning."""
    cpus = cpu_count()
    if workers > cpus:
        warnings.warn(f"workers={workers} is more than the {cpus} CPUs here; using {cpus}", stacklevel=2)
        return cpus
    return workers


class _Deferred:
    """A future of the serial executor: computed when asked for, so nothing runs ahead."""

    def __init__(self, fn, args):
        self._call = (fn, args)

    def result(self):
        fn, args = self._call
        return fn(*args)


class SerialExecutor:
    def submit(self, fn, *args):
        return _Deferred(fn, args)


def _worker_start() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _terminate(pool: ProcessPoolExecutor) -> None:
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=1.0)
        if process.is_alive():
            process.kill()


@contextmanager
def local_pool(workers: int):
    """A process pool that is terminated, not drained, when anything (an interrupt included) goes wrong."""
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_start)
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _raise_interrupt) if in_main else None
    try:
        yield pool
    except BaseException:
        _terminate(pool)
        raise
    else:
        pool.shutdown(wait=True)
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)


class _DaskExecutor:
    def __init__(self, client):
        self.client = client

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)


@contextmanager
def dask_cluster(address: str, timeout: float = DASK_TIMEOUT_S):
    """A client of the Dask scheduler at ``address``; one-line InvalidArgument if it cannot be reached."""
    if not isinstance(address, str) or not _ADDRESS.match(address):
        raise InvalidArgument(f"scheduler={address!r} must be a Dask scheduler address such as tcp://host:8786")
    try:
        from dask.distributed import Client
    except ImportError:
        raise InvalidArgument(f"scheduler={address!r} needs dask.distributed: "
                              "pip install 'whitenoise-verify[dask]'") from None
    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as error:
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InvalidArgument(f"scheduler={address!r} cannot be reached within {timeout:g} s: {message}") from None
    try:
        yield _DaskExecutor(client)
    finally:
        client.close()


@contextmanager
def executor(workers: int = 1, scheduler: str | None = None):
    """The executor for ``workers`` local processes (1: this process) or the Dask ``scheduler``."""
    if scheduler is not None:
        with dask_cluster(scheduler) as dask:
            yield dask
    elif workers > 1:
        with local_pool(workers) as pool:
            yield pool
    else:
        yield SerialExecutor()


def ordered_results(pool, calls, window: int):
    """Results of ``pool.submit(fn, *args)`` for each (fn, args) of ``calls``, in order, at most ``window`` in flight."""
    pending = deque()
    for fn, args in calls:
        pending.append(pool.submit(fn, *args))
        if len(pending) >= window:
            yield pending.popleft().result()
    while pending:
        yield pending.popleft().result()


def window_for(pool) -> int:
    """Blocks in flight: enough to keep every worker busy, few enough that memory stays flat."""
    if isinstance(pool, SerialExecutor):
        return 1
    if isinstance(pool, _DaskExecutor):
        workers = sum(w.get("nthreads", 1) for w in pool.client.scheduler_info().get("workers", {}).values())
        return max(4, 3 * workers)
    return max(4, 3 * pool._max_workers)
