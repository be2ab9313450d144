"""Writing results: every file atomically (a temporary file beside it, then a rename).

An interrupted or failing write (Ctrl-C, SIGTERM through ``exits.sigterm_raises``,
a full disk) removes its temporary file, and an error names the file that was
asked for, never the hidden temporary.

What is replaced is respected (``check_target``):

- a symbolic link is followed: its target is written, atomically, by a temporary file
  beside the *target*, and the link stays a link (a chain of links, or a dangling
  link, is followed to the file it names);
- an existing file keeps its permission bits (a 0600 file stays 0600); a new file gets
  0666 minus the umask;
- ``/dev/stdout``, ``/dev/stderr`` and ``/dev/null`` are written in place (naming them
  means the stream), not atomically;
- every other device node, FIFO, socket or directory is refused (``OutputError``, exit
  2) before anything is written: renaming a file over it would replace the node.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from pathlib import Path

from whitenoise_verify.io.exits import is_environment_error


class OutputError(Exception):
    """An output directory or file that cannot be written; reported as one line, exit 2."""


def output_directory(path: str, option: str = "-o") -> Path:
    """The directory, created if needed, checked writable before any work is done.

    ``option`` is how the command line names the directory in a message (``-o``, ``--generate``).
    A full disk is re-raised as the OSError it is (the environment's failure, exit 3), not an OutputError.
    """
    if not str(path):
        raise OutputError(f"{option} '' is empty: give a directory, e.g. {option} out")
    directory = Path(path)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=directory, prefix=".write-test-", delete=True):
            pass
    except OSError as error:
        if is_environment_error(error):
            raise OSError(error.errno, error.strerror, str(directory)) from None
        raise OutputError(f"{option} {str(path)!r} is not a writable directory ({error.strerror or error})") from None
    return directory


FIGURE_SUFFIXES = (".png", ".pdf", ".svg")


def output_file(path: str, option: str, drop_suffixes: tuple[str, ...] = ()) -> Path:
    """A file to write (or, for figures, the stem of several): its directory created and checked writable.

    Every command's file option (``--plot``, ``--junit-xml``) goes through here, as every
    directory option goes through ``output_directory``, so ``--plot out/x`` makes ``out/``
    just as ``latex -o out`` does.  A suffix in ``drop_suffixes`` is dropped: ``--plot
    bands.png`` means the stem ``bands`` (both ``bands.png`` and ``bands.pdf`` are written).
    """
    if not str(path):
        raise OutputError(f"{option} '' is empty: give a file name, e.g. {option} out/result")
    target = Path(path)
    if target.suffix.lower() in drop_suffixes:
        target = target.with_suffix("")
    if target.is_dir():
        raise OutputError(f"{option} {str(path)!r} is a directory: give a file name in it, e.g. "
                          f"{option} {str(target / 'result')!r}")
    parent = str(target.parent) or "."
    try:
        output_directory(parent, option)
    except OutputError as error:
        reason = str(error).split(" is not a writable directory ", 1)[-1]
        raise OutputError(f"{option} {str(path)!r}: its directory {parent!r} cannot be created or written "
                          f"{reason}") from None
    return target


IN_PLACE = ("/dev/stdout", "/dev/stderr", "/dev/null")
"""Paths written in place rather than replaced: naming them means the stream."""

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"))


def check_target(path: Path | str) -> tuple[Path, int | None]:
    """Where a write to ``path`` lands (a symlink's target) and the mode it keeps (None: a new file).

    Raises OutputError for an empty path and for anything but a regular file or a new name:
    a directory, a device node, a FIFO or a socket (``IN_PLACE`` paths are not checked here).
    """
    if not str(path):
        raise OutputError("the output path '' is empty: give a file name")
    real = Path(os.path.realpath(path))
    try:
        info = os.stat(real)
    except FileNotFoundError:
        return real, None
    except OSError as error:
        raise OSError(error.errno, error.strerror, str(path)) from None
    if stat.S_ISREG(info.st_mode):
        return real, stat.S_IMODE(info.st_mode)
    kind = next((name for test, name in _KINDS if test(info.st_mode)), "not a regular file")
    raise OutputError(f"{str(path)!r} is {kind}: only regular files are written (atomically), and "
                      f"/dev/stdout, /dev/stderr, /dev/null in place")


def _publish(temporary: str, path: Path, mode: int | None = None) -> None:
    """Give the finished temporary file its permissions (the replaced file's, else ordinary ones), rename it in."""
    if mode is None:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    os.chmod(temporary, mode)
    os.replace(temporary, path)


def _discard(temporary: str | None) -> None:
    if temporary is not None:
        Path(temporary).unlink(missing_ok=True)


def _atomic(path: Path, write, suffix: str) -> Path:
    """Let ``write`` fill a temporary file beside ``path`` (its target), then rename it in: never half a file."""
    target, mode = check_target(path)
    temporary = None
    try:
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=suffix)
        os.close(handle)
        write(temporary)
        _publish(temporary, target, mode)
    except OSError as error:
        _discard(temporary)
        # Name the file asked for: the hidden temporary is gone and means nothing to the user.
        raise OSError(error.errno, error.strerror or str(error), str(path)) from error
    except BaseException:
        _discard(temporary)
        raise
    return path


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically (``IN_PLACE`` streams directly); returns ``path``."""
    payload = data.encode() if isinstance(data, str) else data
    if str(path) in IN_PLACE:
        # The process's own streams, not a new open of the name: reopening /dev/stdout when it is a
        # redirected file would truncate it and write over what was printed before.
        stream = {"/dev/stdout": sys.stdout, "/dev/stderr": sys.stderr}.get(str(path))
        if stream is None:
            Path(path).write_bytes(payload)
        else:
            stream.flush()
            stream.buffer.write(payload)
            stream.buffer.flush()
        return Path(path)
    return _atomic(Path(path), lambda temporary: Path(temporary).write_bytes(payload), ".part")


def save_figure_atomic(figure, path: Path, dpi: int = 150) -> Path:
    """matplotlib's savefig, atomically (the temporary keeps the suffix savefig reads the format from)."""
    return _atomic(path, lambda temporary: figure.savefig(temporary, dpi=dpi, bbox_inches="tight"), path.suffix)
