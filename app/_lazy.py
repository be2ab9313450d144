"""Package faces that import a name's module on first use.

The faces re-export the public names of their rooms; importing them eagerly would
load NumPy, finufft and the whole derivation before ``whitenoise-verify check`` can
even say that a statement does not parse.  Python's module ``__getattr__`` (PEP 562)
defers each import to the first access, and ``__dir__`` keeps ``dir()`` and tab
completion whole.
"""

from __future__ import annotations

import importlib
import sys


def face(package: str, names: dict[str, str]):
    """``(__getattr__, __dir__)`` for ``package``, where ``names`` maps each public name to its module."""

    def __getattr__(name: str):
        try:
            module = names[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)  # the next access is an ordinary attribute
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(names))

    return __getattr__, __dir__
