"""Package faces of ``derivations`` that import a name's module on first use (PEP 562).

Reading a statement (``derivations.statements.grammar``) or raising ``InvalidArgument``
must not load SymPy and build every claim first, so the faces defer each import.
(The application has its own ``whitenoise_verify._lazy``; ``derivations`` imports
nothing outside itself.)
"""

from __future__ import annotations

import importlib
import sys


def face(package: str, names: dict[str, str | None]):
    """``(__getattr__, __dir__)`` for ``package``: ``names`` maps a name to its module (None: a sub-module)."""

    def __getattr__(name: str):
        try:
            module = names[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        if module is None:
            return importlib.import_module(f"{package}.{name}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        setattr(sys.modules[package], name, value)  # the next access is an ordinary attribute
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(names))

    return __getattr__, __dir__
