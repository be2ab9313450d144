"""The claims' derived forms on disk, so that a cold run need not derive them again.

What is cached is exactly what the derivation computes for each claim: both exact
sides, the rebuilt statement and the residual threshold.  The file's name carries a
hash of every source file of ``derivations`` and of the SymPy and Python versions, so
any change to the derivation (or to SymPy) makes a new file, rebuilt from the
derivation itself on the next run; nothing in it is ever written by hand.  The tests
check a loaded cache against a fresh derivation.  ``WHITENOISE_VERIFY_NO_CACHE=1``
turns it off; ``WHITENOISE_VERIFY_CACHE`` names its directory.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from pathlib import Path

import sympy as sp

_ROOT = Path(__file__).resolve().parent


def source_key() -> str:
    digest = hashlib.sha256()
    for path in sorted(_ROOT.rglob("*.py")):
        digest.update(str(path.relative_to(_ROOT)).encode())
        digest.update(path.read_bytes())
    digest.update(f"sympy {sp.__version__} python {sys.version}".encode())
    return digest.hexdigest()[:20]


def enabled() -> bool:
    return os.environ.get("WHITENOISE_VERIFY_NO_CACHE", "") not in ("1", "true", "yes")


def directory() -> Path:
    chosen = os.environ.get("WHITENOISE_VERIFY_CACHE")
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "whitenoise-verify"


def path(kind: str = "forms") -> Path:
    """The cache file of one kind of derived form (``forms``: the claims' sides; ``written``: their printed forms)."""
    return directory() / f"{kind}-{source_key()}.pickle"


def load(kind: str = "forms") -> dict | None:
    """The cached forms for this very derivation, or None (absent, disabled or unreadable)."""
    if not enabled():
        return None
    try:
        with open(path(kind), "rb") as handle:
            return pickle.load(handle)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ValueError):
        return None


def store(forms: dict, kind: str = "forms") -> None:
    """Write the forms atomically; a cache that cannot be written is simply not kept."""
    if not enabled():
        return
    target = path(kind)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{kind}-", suffix=".part")
        try:
            with os.fdopen(handle, "wb") as out:
                pickle.dump(forms, out, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(temporary, target)
        finally:
            Path(temporary).unlink(missing_ok=True)
    except OSError:
        return
