"""A computation run with a wall-clock and a memory limit: an overrun is one line and exit 3, never a hang.

``call_bounded(fn, seconds, memory_bytes, what)`` forks a child that sets its address-space
limit (``RLIMIT_AS``), calls ``fn`` and sends its result back over a pipe; the parent
waits at most ``seconds``.  Past the time the child is killed and ``EnvironmentFailure``
(exit 3) says which limit was hit; a ``MemoryError`` in the child comes back as a
``MemoryError`` (exit 3, "out of memory"); any other exception of the child is raised
again in the parent, with the child's traceback as a note.  Ctrl-C and SIGTERM reach the
parent (the child ignores SIGINT and dies with its parent), which kills the child before
it ends.  Where ``fork`` is missing (not POSIX) ``fn`` simply runs here, unbounded.

The result crosses the pipe pickled: it is this process's own child talking to it, not a
file or any outside input.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import time
import traceback

from whitenoise_verify.io.exits import EnvironmentFailure

_HEADER = 8  # bytes of the length prefix


def _child(fn, memory_bytes: int, write_fd: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    except (ImportError, ValueError, OSError):  # no such limit here: the wall clock still holds
        pass
    try:
        outcome = ("ok", fn())
    except MemoryError:
        outcome = ("memory", None)
    except BaseException as error:  # handed to the parent, which raises it
        outcome = ("error", (error, traceback.format_exc()))
    try:
        data = pickle.dumps(outcome)
    except Exception:  # an exception that does not pickle: its text will do
        error = outcome[1][0] if outcome[0] == "error" else outcome[1]
        data = pickle.dumps(("error", (RuntimeError(repr(error)), "")))
    payload = len(data).to_bytes(_HEADER, "big") + data
    view = memoryview(payload)
    while view:
        view = view[os.write(write_fd, view):]


def _read(read_fd: int, deadline: float) -> bytes | None:
    """Everything the child writes, or None when the deadline passes first."""
    chunks = []
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return None
        ready, _, _ = select.select([read_fd], [], [], remaining)
        if not ready:
            return None
        chunk = os.read(read_fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def _describe(status: int) -> str:
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        name = signal.Signals(number).name if number in signal.Signals._value2member_map_ else str(number)
        return f"was killed by {name}"
    return f"exited with status {os.WEXITSTATUS(status)}"


def call_bounded(fn, seconds: float, memory_bytes: int, what: str):
    """``fn()`` in a child process limited to ``seconds`` of wall clock and ``memory_bytes`` of address space."""
    if not hasattr(os, "fork"):
        return fn()
    read_fd, write_fd = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns into the caller's code
        code = 0
        try:
            os.close(read_fd)
            _child(fn, memory_bytes, write_fd)
        except BaseException:
            code = 70
        finally:
            os._exit(code)
    os.close(write_fd)
    finished = False
    try:
        data = _read(read_fd, time.monotonic() + seconds)
        if data is None:
            raise EnvironmentFailure(f"{what} ran past the time limit of {seconds:g} s and was stopped "
                                     f"(--time-limit raises it)")
        _, status = os.waitpid(pid, 0)
        finished = True
        if len(data) < _HEADER or len(data) != _HEADER + int.from_bytes(data[:_HEADER], "big"):
            raise EnvironmentFailure(f"{what} {_describe(status)} before it finished (out of memory within "
                                     f"the {memory_bytes / 2**30:g} GiB limit?)")
        kind, value = pickle.loads(data[_HEADER:])
    finally:
        os.close(read_fd)
        if not finished:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            os.waitpid(pid, 0)
    if kind == "memory":
        raise MemoryError(f"{what} needed more than the {memory_bytes / 2**30:g} GiB memory limit")
    if kind == "error":
        error, text = value
        if text and hasattr(error, "add_note"):
            error.add_note(f"in the checking process:\n{text}")
        raise error
    return value


__all__ = ["call_bounded"]
