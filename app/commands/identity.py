"""What produced a result: this package's version and those of the libraries the verdicts depend on.

Every ``--json`` output carries them (``versions``), and so does derivation.tex, so
that a recorded result can be traced to the code and libraries that made it.
"""

from __future__ import annotations

import json
import platform
from importlib import metadata

LIBRARIES = ("sympy", "mpmath", "numpy", "finufft", "lark")


def version() -> str:
    try:
        return metadata.version("whitenoise-verify")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def versions() -> dict[str, str]:
    found = {"whitenoise-verify": version(), "python": platform.python_version()}
    for name in LIBRARIES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


def stamped(payload, key: str = "claims") -> dict:
    """The payload with ``versions`` added: a dict gains the key, a list is put under ``key``."""
    if isinstance(payload, dict):
        return {**payload, "versions": versions()}
    return {"versions": versions(), key: payload}


def dumps(payload, key: str = "claims", **options) -> str:
    """Strict JSON: a NaN or an infinity is a bug (``ValueError``, exit 4), never printed as ``NaN``.

    Undefined values are ``null`` where they are made, with a reason beside them.
    """
    return json.dumps(stamped(payload, key), allow_nan=False, **options)
