"""Writing results: every file atomically (a temporary file beside it, then a rename).

An interrupted or failing write (Ctrl-C, SIGTERM through ``exits.sigterm_raises``,
a full disk) removes its temporary file, and an error names the file that was
asked for, never the hidden temporary.
"""

from __future__ import annotations

import os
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


def _publish(temporary: str, path: Path) -> None:
    """Give the finished temporary file ordinary permissions and rename it into place."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temporary, 0o666 & ~umask)
    os.replace(temporary, path)


def _discard(temporary: str | None) -> None:
    if temporary is not None:
        Path(temporary).unlink(missing_ok=True)


def _atomic(path: Path, write, suffix: str) -> Path:
    """Let ``write`` fill a temporary file beside ``path``, then rename it in: never half a file."""
    temporary = None
    try:
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
        os.close(handle)
        write(temporary)
        _publish(temporary, path)
    except OSError as error:
        _discard(temporary)
        # Name the file asked for: the hidden temporary is gone and means nothing to the user.
        raise OSError(error.errno, error.strerror or str(error), str(path)) from error
    except BaseException:
        _discard(temporary)
        raise
    return path


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically."""
    payload = data.encode() if isinstance(data, str) else data
    return _atomic(path, lambda temporary: Path(temporary).write_bytes(payload), ".part")


def save_figure_atomic(figure, path: Path, dpi: int = 150) -> Path:
    """matplotlib's savefig, atomically (the temporary keeps the suffix savefig reads the format from)."""
    return _atomic(path, lambda temporary: figure.savefig(temporary, dpi=dpi, bbox_inches="tight"), path.suffix)
