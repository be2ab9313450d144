"""Opening an input file: a regular file of a sane size, checked before anything is read.

A FIFO would block the read forever, ``/dev/zero`` would fill the memory, a directory
would fail with an unhelpful message: ``open_regular`` stats the path first (following
symlinks), refuses anything but a regular file, opens it without blocking (a path
swapped for a FIFO between the check and the open cannot hang it), checks the opened
file again, and refuses a file larger than the format's cap before reading a byte.
Errors are raised as the caller's error type (``InvalidArgument`` for the readers), one
line naming the file and what is allowed.
"""

from __future__ import annotations

import os
import stat

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"))


def _size(n: int) -> str:
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n} bytes"


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def open_regular(path, what: str, limit: int, error=ValueError):
    """A binary file object of the regular file ``path``, at most ``limit`` bytes; ``error`` otherwise.

    ``what`` names the input in messages ("point file", "mesh", "claims file").
    """
    name = os.fspath(path)
    if not name:
        raise error(f"the {what} path '' is empty: give a file name")
    try:
        info = os.stat(name)
    except FileNotFoundError:
        raise error(f"{name}: cannot be read (no such file)") from None
    except OSError as failure:
        raise error(f"{name}: cannot be read ({failure.strerror or failure})") from None
    if not stat.S_ISREG(info.st_mode):
        raise error(f"{name}: {_kind(info.st_mode)}, not a {what}: only regular files are read")
    if info.st_size > limit:
        raise error(f"{name}: {_size(info.st_size)}, more than a {what} may hold ({_size(limit)})")
    try:
        descriptor = os.open(name, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as failure:
        raise error(f"{name}: cannot be read ({failure.strerror or failure})") from None
    opened = os.fstat(descriptor)
    if not stat.S_ISREG(opened.st_mode) or opened.st_size > limit:  # swapped after the check above
        os.close(descriptor)
        raise error(f"{name}: {_kind(opened.st_mode) if not stat.S_ISREG(opened.st_mode) else _size(opened.st_size)}"
                    f" when opened, not a {what} of at most {_size(limit)}")
    return os.fdopen(descriptor, "rb")


def read_regular(path, what: str, limit: int, error=ValueError) -> bytes:
    """All bytes of the regular file ``path`` (at most ``limit``; a file that grows past it is refused)."""
    with open_regular(path, what, limit, error) as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise error(f"{os.fspath(path)}: grew past the {_size(limit)} a {what} may hold while it was read")
    return data


__all__ = ["open_regular", "read_regular"]
