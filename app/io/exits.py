"""The exit codes a CI job can rely on, and the one place that turns how a command ended into one.

=====  ==========================================================================
 code  meaning
=====  ==========================================================================
   0   every verdict and every Monte Carlo check as recorded
   1   a verdict or a Monte Carlo outcome differs (and only that)
   2   a usage error: a bad argument, an unreadable input, an unwritable ``-o``
   3   the environment failed: disk full, out of memory, a tool (pdflatex) or an
       optional Python package missing
   4   an internal error (a bug): the only case that prints a traceback
 130   interrupted (SIGINT, Ctrl-C)
 141   the reader of standard output went away (``| head``): ends quietly
 143   terminated (SIGTERM)
=====  ==========================================================================

Every ending but 0, 1 and 141 prints one line on stderr (4 prints the traceback too).  SIGTERM is turned
into an exception (``Terminated``, a ``KeyboardInterrupt``) so that ``finally``
blocks and context managers run: temporary files and scratch directories are
removed exactly as on Ctrl-C.
"""

from __future__ import annotations

import errno
import os
import signal
import sys
import threading
import traceback
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager

EXIT_OK = 0
EXIT_DIFFERS = 1
EXIT_USAGE = 2
EXIT_ENVIRONMENT = 3
EXIT_INTERNAL = 4
EXIT_INTERRUPTED = 130  # 128 + SIGINT, what a shell reports for Ctrl-C
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what `yes | head` reports for yes
EXIT_TERMINATED = 143  # 128 + SIGTERM

ENVIRONMENT_ERRNOS = frozenset(
    code for code in (errno.ENOSPC, getattr(errno, "EDQUOT", None), errno.EIO, errno.ENOMEM, errno.EMFILE,
                      errno.ENFILE, errno.EFBIG) if code is not None)
"""OS errors that are the machine's fault, not the path's: exit 3 rather than 2."""


class EnvironmentFailure(Exception):
    """The machine, not the user, failed (a tool is missing, it failed): reported as one line, exit 3."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that cleanup runs; exit 143."""


def is_environment_error(error: OSError) -> bool:
    return error.errno in ENVIRONMENT_ERRNOS


def _raise_terminated(signum, frame) -> None:
    raise Terminated


@contextmanager
def sigterm_raises() -> Iterator[None]:
    """Within the block SIGTERM raises ``Terminated``; the previous handler is restored after."""
    if threading.current_thread() is not threading.main_thread():  # signal.signal works in the main thread only
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _say(prog: str, message: str) -> None:
    try:
        print(f"{prog}: {message}", file=sys.stderr, flush=True)
    except OSError:  # stderr itself is gone: nothing left to tell
        pass


def _silence_stdout() -> None:
    """After a broken pipe, point stdout at /dev/null so the interpreter's final flush cannot fail again.

    The recipe of the Python documentation (signal module, "Note on SIGPIPE").
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # stdout is not a real file (a test's capture)
        pass


def _os_error_text(error: OSError) -> str:
    where = f"{error.filename}: " if error.filename else ""
    what = error.strerror or str(error)
    if error.errno in (errno.ENOSPC, getattr(errno, "EDQUOT", None)):
        what += " (the disk is full; no partial file was left)"
    return where + what


def _missing_module(error: ModuleNotFoundError, own_packages: tuple[str, ...]) -> bool:
    """A third-party package that is not installed (an environment failure), not one of ours (a bug)."""
    top = (error.name or "").split(".")[0]
    return bool(top) and top not in own_packages


def _stdout_closed() -> bool:
    """Started with stdout closed (``>&-``): Python then sets sys.stdout to None."""
    if sys.stdout is None:
        return True
    try:
        descriptor = sys.stdout.fileno()
    except (OSError, ValueError, AttributeError):  # a test's capture, a StringIO: no file number, not closed
        return False
    try:
        os.fstat(descriptor)
    except OSError as error:
        return error.errno == errno.EBADF
    return False


def _ended(body: Callable[[], int]) -> int:
    """``body``'s code; argparse's --help and --version end with SystemExit, raised on once what they
    printed has reached stdout (a closed pipe there is a BrokenPipeError, hence 141, not exit 0)."""
    try:
        return body()
    except SystemExit:
        sys.stdout.flush()
        raise


def run_command(body: Callable[[], int], prog: str, usage_errors: tuple[type[BaseException], ...],
                own_packages: tuple[str, ...] = ()) -> int:
    """Run ``body`` and return its exit code, turning every way it can end into one of the codes above."""
    if _stdout_closed():
        _say(prog, "error: standard output is closed (>&-): nothing can be printed; redirect it, "
                   "e.g. >/dev/null, to discard it")
        return EXIT_ENVIRONMENT
    with sigterm_raises(), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")  # each distinct warning once
        code = _run(body, prog, usage_errors, own_packages)
    if caught and code in (EXIT_OK, EXIT_DIFFERS):  # after an error, the error alone is the story
        first = caught[0]
        more = f" ({len(caught)} warnings in all)" if len(caught) > 1 else ""
        _say(prog, f"warning: {str(first.message).splitlines()[0]} ({first.category.__name__}){more}")
    return code


def _run(body: Callable[[], int], prog: str, usage_errors: tuple[type[BaseException], ...],
         own_packages: tuple[str, ...]) -> int:
    try:
        code = _ended(body)
        sys.stdout.flush()  # a closed pipe shows up here, not in the interpreter's exit
        return code
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    except usage_errors as error:
        _say(prog, f"error: {error}")
        return EXIT_USAGE
    except EnvironmentFailure as error:
        _say(prog, f"error: {error}")
        return EXIT_ENVIRONMENT
    except MemoryError as error:
        _say(prog, f"error: out of memory{f' ({error})' if str(error) else ''}; ask for less work")
        return EXIT_ENVIRONMENT
    except ModuleNotFoundError as error:
        if not _missing_module(error, own_packages):
            return _internal(prog)
        _say(prog, f"error: the Python package {error.name!r} is not installed (pip install {error.name})")
        return EXIT_ENVIRONMENT
    except OSError as error:
        _say(prog, f"error: {_os_error_text(error)}")
        # A path the user named that cannot be used is a usage error; the rest is the machine's.
        usage = error.filename is not None and not is_environment_error(error)
        return EXIT_USAGE if usage else EXIT_ENVIRONMENT
    except Terminated:
        _say(prog, "terminated (SIGTERM); temporary files removed")
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        _say(prog, "interrupted (SIGINT); temporary files removed")
        return EXIT_INTERRUPTED
    except Exception:
        return _internal(prog)


def _internal(prog: str) -> int:
    traceback.print_exc()
    _say(prog, "internal error (a bug, exit 4): please report the traceback above")
    return EXIT_INTERNAL
