"""The claims' derived forms on disk, so that a cold run need not derive them again.

What is cached is exactly what the derivation computes for each claim: both exact
sides, the rebuilt statement and the residual threshold (``forms-*.json``), and what
checking the claims gave, each row of ``report.rows`` but its recorded expectation
(``verdicts-*.json``).  The file's name carries a hash of every source file of
``derivations`` and of the SymPy, mpmath, python-flint, lark and Python versions, so
any change to the derivation (or to what it computes with) makes a new file, rebuilt
from the derivation itself on the next run; nothing in it is ever written by hand.  The tests
check a loaded cache against a fresh derivation.  ``WHITENOISE_VERIFY_NO_CACHE=1``
turns it off; ``WHITENOISE_VERIFY_CACHE`` names its directory.

A cache is untrusted input (CI systems restore caches from other branches and forks),
so it holds data, never code:

- the forms are JSON of SymPy trees (``treejson``), read back through a whitelist of
  node classes: nothing is evaluated, imported or unpickled;
- the file carries an HMAC-SHA256 of its content under a per-user key kept outside
  the cache (``$XDG_CONFIG_HOME/whitenoise-verify/forms-cache.key``, mode 0600,
  created on first use), so a file written anywhere else, edited or forged, does not
  verify and is ignored; a restored cache is used only where its key is restored too;
- a cache file (or key) that is not a regular file owned by this user, or that group
  or others may write, is ignored with a one-line note on stderr;
- a file that is unreadable, truncated, too large, not JSON, of another format or
  whose trees are not what ``treejson`` writes is ignored, and rebuilt: never a
  traceback.
"""

from __future__ import annotations

import errno
import hashlib
import hmac
import json
import os
import stat
import sys
import tempfile
from importlib import metadata
from pathlib import Path

import sympy as sp

from whitenoise_verify.derivations import treejson

_ROOT = Path(__file__).resolve().parent
FORMAT = "whitenoise-verify forms cache, version 3"
MAX_BYTES = 64 << 20  # the derivation's forms take about 1 MiB
_KEY_BYTES = 32
_COMPUTES_WITH = ("mpmath", "python-flint", "lark")


def source_key() -> str:
    digest = hashlib.sha256()
    for path in sorted(_ROOT.rglob("*.py")):
        digest.update(str(path.relative_to(_ROOT)).encode())
        digest.update(path.read_bytes())
    digest.update(f"sympy {sp.__version__} python {sys.version}".encode())
    for package in _COMPUTES_WITH:  # the verdicts' sets are computed with these too
        try:
            digest.update(f" {package} {metadata.version(package)}".encode())
        except metadata.PackageNotFoundError:
            digest.update(f" {package} absent".encode())
    return digest.hexdigest()[:20]


def enabled() -> bool:
    return os.environ.get("WHITENOISE_VERIFY_NO_CACHE", "") not in ("1", "true", "yes")


def directory() -> Path:
    chosen = os.environ.get("WHITENOISE_VERIFY_CACHE")
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "whitenoise-verify"


def key_path() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return Path(base) / "whitenoise-verify" / "forms-cache.key"


def path(kind: str = "forms") -> Path:
    """The cache file of one kind of derived form (``forms``: the claims' sides; ``written``: their printed forms)."""
    return directory() / f"{kind}-{source_key()}.json"


def _note(message: str) -> None:
    try:
        print(f"whitenoise-verify: note: {message}", file=sys.stderr, flush=True)
    except (OSError, ValueError):  # stderr is gone: the note is not essential
        pass


class _Refused(Exception):
    """A file we must not trust (its owner or its mode); said in a note, then ignored."""


def _read_trusted(file: Path, limit: int) -> bytes:
    """The bytes of a regular file owned by this user and writable by nobody else; OSError if absent."""
    descriptor = os.open(file, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
    try:
        info = os.fstat(descriptor)  # of what was opened, so a swap after a check cannot fool it
        if not stat.S_ISREG(info.st_mode):
            raise _Refused(f"{file} is not a regular file")
        if hasattr(os, "getuid") and info.st_uid != os.getuid():
            raise _Refused(f"{file} belongs to another user (uid {info.st_uid})")
        if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
            raise _Refused(f"{file} may be written by group or others (mode {stat.S_IMODE(info.st_mode):o})")
        if info.st_size > limit:
            raise _Refused(f"{file} holds {info.st_size} bytes, more than a forms cache ({limit})")
        with os.fdopen(descriptor, "rb", closefd=False) as handle:
            return handle.read(limit + 1)
    finally:
        os.close(descriptor)


def _key(create: bool) -> bytes | None:
    """This user's cache key, created when asked and absent; None when it cannot be had or trusted."""
    where = key_path()
    try:
        key = _read_trusted(where, _KEY_BYTES)
        return key if len(key) == _KEY_BYTES else None
    except _Refused as refused:
        _note(f"the forms cache is not used: its key {refused}")
        return None
    except FileNotFoundError:
        if not create:
            return None
    except OSError:  # a symlink (O_NOFOLLOW), no permission: no key, no cache
        return None
    try:
        where.parent.mkdir(parents=True, exist_ok=True, mode=0o700)
        descriptor = os.open(where, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        key = os.urandom(_KEY_BYTES)
        with os.fdopen(descriptor, "wb") as handle:
            handle.write(key)
        return key
    except OSError:
        return None


def _signature(key: bytes, body: bytes) -> str:
    return hmac.new(key, body, hashlib.sha256).hexdigest()


def _strict_constant(name: str):
    raise ValueError(f"{name} is not JSON")


def load(kind: str = "forms") -> dict | None:
    """The cached forms for this very derivation, or None (absent, disabled, untrusted or unreadable)."""
    if not enabled():
        return None
    target = path(kind)
    try:
        raw = _read_trusted(target, MAX_BYTES)
    except _Refused as refused:
        _note(f"ignoring the forms cache: {refused}; the forms are derived instead")
        return None
    except OSError as error:
        if error.errno == errno.ELOOP:
            _note(f"ignoring the forms cache: {target} is a symbolic link; the forms are derived instead")
        return None
    key = _key(create=False)
    if key is None:
        return None
    try:
        header, _, body = raw.partition(b"\n")
        envelope = json.loads(header, parse_constant=_strict_constant)
        if not (isinstance(envelope, dict) and envelope.get("format") == FORMAT
                and envelope.get("source") == source_key() and isinstance(envelope.get("hmac"), str)):
            return None
        if not hmac.compare_digest(envelope["hmac"], _signature(key, body)):
            return None  # written elsewhere, edited or forged: derive instead
        forms = treejson.load(json.loads(body, parse_constant=_strict_constant))
    except (ValueError, RecursionError, UnicodeDecodeError):  # json's and treejson's refusals
        return None
    return forms if isinstance(forms, dict) else None


def store(forms: dict, kind: str = "forms") -> None:
    """Write the forms atomically (mode 0600); a cache that cannot be written is simply not kept."""
    if not enabled():
        return
    key = _key(create=True)
    if key is None:
        return
    target = path(kind)
    try:
        body = json.dumps(treejson.dump(forms), separators=(",", ":"), allow_nan=False).encode()
    except treejson.Unreadable:  # a form of a kind the whitelist lacks: not cached (the tests say which)
        return
    header = json.dumps({"format": FORMAT, "source": source_key(), "hmac": _signature(key, body)}).encode()
    try:
        target.parent.mkdir(parents=True, exist_ok=True, mode=0o700)
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{kind}-", suffix=".part")  # mode 0600
        try:
            with os.fdopen(handle, "wb") as out:
                out.write(header + b"\n" + body)
            os.replace(temporary, target)
        finally:
            Path(temporary).unlink(missing_ok=True)
    except OSError:
        return
