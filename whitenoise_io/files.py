"""Writing results: every file atomically (a temporary file beside it, then a rename)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


class OutputError(Exception):
    """An output directory or file that cannot be written; reported as one line, exit 2."""


def output_directory(path: str) -> Path:
    """The directory, created if needed, checked writable before any work is done."""
    directory = Path(path)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        probe = tempfile.NamedTemporaryFile(dir=directory, prefix=".write-test-", delete=True)
        probe.close()
    except OSError as error:
        raise OutputError(f"-o {path!r} is not a writable directory ({error.strerror or error})") from None
    return directory


def _publish(temporary: str, path: Path) -> None:
    """Give the finished temporary file ordinary permissions and rename it into place."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temporary, 0o666 & ~umask)
    os.replace(temporary, path)


def _atomic(path: Path, write, suffix: str) -> Path:
    """Let ``write`` fill a temporary file beside ``path``, then rename it in: never half a file."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(handle)
    try:
        write(temporary)
        _publish(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically."""
    payload = data.encode() if isinstance(data, str) else data
    return _atomic(path, lambda temporary: Path(temporary).write_bytes(payload), ".part")


def save_figure_atomic(figure, path: Path) -> Path:
    """matplotlib's savefig, atomically (the temporary keeps the suffix savefig reads the format from)."""
    return _atomic(path, lambda temporary: figure.savefig(temporary, dpi=150, bbox_inches="tight"), path.suffix)
