"""Where the blocks of a campaign run: this process, local worker processes, or a Dask cluster.

Every executor has ``submit(fn, *args) -> future`` (``future.result()``); the caller
streams its blocks through ``ordered_results``, which keeps at most ``window`` of them
in flight and hands results back in submission order.  Blocks carry their own seeds
and are merged in that order, so a result is bitwise the same on one process, W
processes or a cluster, and memory does not grow with the number of blocks.

Interrupts: worker processes ignore SIGINT (a Ctrl-C reaches the whole process
group; only the main process should act on it) and die with the main process
(PR_SET_PDEATHSIG on Linux); while a local pool is open a SIGTERM to the main
process raises ``whitenoise_verify.io.exits.Terminated`` there (a KeyboardInterrupt, so
the same cleanup runs, reported as SIGTERM, exit 143); either way the workers are
terminated, not waited for, and no helper thread is left to join, so the command
ends within a second or two.
"""

from __future__ import annotations

import os
import re
import signal
import warnings
from collections import deque
from contextlib import contextmanager

from whitenoise_verify.derivations.errors import InvalidArgument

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


def _die_with_parent() -> None:
    """Linux: end this worker when the main process dies, even by SIGKILL (no orphans computing on)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the main process's terminate() still applies
        pass


def _worker_loop(conn) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a Ctrl-C is the main process's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent()
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return
        fn, args = task
        try:
            outcome = (True, fn(*args))
        except Exception as error:  # handed to the main process, which raises it
            outcome = (False, error)
        conn.send(outcome)


class _Future:
    def __init__(self, pool: "LocalPool", index: int):
        self._pool, self._index = pool, index

    def result(self):
        return self._pool.result_of(self._index)


class LocalPool:
    """Worker processes fed one task at a time over pipes, without helper threads.

    concurrent.futures' pool needs its manager and feeder threads joined at exit, and they
    can hang when workers are terminated mid-transfer; here nothing but the main thread
    waits, so terminating the workers always ends everything.
    """

    def __init__(self, workers: int):
        import multiprocessing

        context = multiprocessing.get_context("fork" if hasattr(os, "fork") else "spawn")
        self._workers = []
        for _ in range(workers):
            parent, child = context.Pipe()
            process = context.Process(target=_worker_loop, args=(child,), daemon=True)
            process.start()
            child.close()
            self._workers.append((process, parent))
        self.size = workers
        self._waiting: deque = deque()
        self._busy: dict = {}
        self._done: dict = {}
        self._next = 0

    def submit(self, fn, *args) -> _Future:
        index, self._next = self._next, self._next + 1
        self._waiting.append((index, fn, args))
        self._dispatch()
        return _Future(self, index)

    def _dispatch(self) -> None:
        for _, conn in self._workers:
            if conn not in self._busy and self._waiting:
                index, fn, args = self._waiting.popleft()
                conn.send((fn, args))
                self._busy[conn] = index

    def _death(self, conn):
        """The machine's failure, not ours (exit 3): a worker killed by a signal (the OOM killer, a CPU-time
        limit, a user's kill) or gone without an answer."""
        from whitenoise_verify.io.exits import EnvironmentFailure

        process = next(p for p, c in self._workers if c is conn)
        process.join(1.0)
        code = process.exitcode
        if code is not None and code < 0:
            import signal

            how = f"killed by {signal.Signals(-code).name}"
            why = {signal.SIGKILL: " (out of memory, or a kill)", signal.SIGXCPU: " (its CPU-time limit)"}
            how += why.get(-code, "")
        else:
            how = "ended without an answer" if code is None else f"ended with status {code}"
        return EnvironmentFailure(f"a Monte Carlo worker process {how}; the run was stopped")

    def result_of(self, index: int):
        from multiprocessing.connection import wait

        while index not in self._done:
            assert self._busy, "a result was asked for that was never submitted"
            for conn in wait(list(self._busy)):
                try:
                    outcome = conn.recv()
                except (EOFError, OSError):
                    raise self._death(conn) from None
                self._done[self._busy.pop(conn)] = outcome
            self._dispatch()
        ok, value = self._done.pop(index)
        if not ok:
            raise value
        return value

    def close(self) -> None:
        for process, conn in self._workers:
            try:
                conn.send(None)
            except OSError:
                pass
        for process, _ in self._workers:
            process.join(timeout=5)
        self.terminate()

    def terminate(self) -> None:
        for process, _ in self._workers:
            if process.is_alive():
                process.terminate()
        for process, conn in self._workers:
            process.join(timeout=1.0)
            if process.is_alive():
                process.kill()
                process.join()
            conn.close()


@contextmanager
def local_pool(workers: int):
    """Worker processes that are terminated, not drained, when anything (an interrupt included) goes wrong."""
    from whitenoise_verify.io.exits import sigterm_raises

    with sigterm_raises():  # SIGTERM stays SIGTERM (Terminated, exit 143), whoever called us
        pool = LocalPool(workers)
        try:
            yield pool
        except BaseException:
            pool.terminate()
            raise
        pool.close()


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
        # A missing optional package is the environment's failure (exit 3), as for the surfaces extra.
        from whitenoise_verify.io.exits import EnvironmentFailure

        raise EnvironmentFailure("montecarlo --scheduler needs the optional extra: "
                                 "from a clone, pip install -c constraints.txt '.[dask]' (module 'distributed' is missing)") from None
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
    return max(4, 3 * pool.size)
