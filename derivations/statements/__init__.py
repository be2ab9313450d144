"""Users' own statements about the suite's quantities, read by a grammar (never evaluated), as claims.

``user_claim("Var[P] = 1 - 1/N", basis="complex")`` is a ``derivations.verdicts.Claim``
like the document's, for ``derivations.verdicts.check``.  Needs ``lark``.  Names are
imported on first use: ``statements.grammar`` alone reads a statement without SymPy.
"""

import importlib

_NAMES = {"as_text": "claim", "user_claim": "claim", "MAX_DEPTH": "grammar", "MAX_LENGTH": "grammar",
          "VOCABULARY": "vocabulary", "Context": "vocabulary", "statement_of": "vocabulary"}


def __getattr__(name: str):
    try:
        module = _NAMES[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_NAMES))


__all__ = ["MAX_DEPTH", "MAX_LENGTH", "VOCABULARY", "Context", "as_text", "statement_of", "user_claim"]
