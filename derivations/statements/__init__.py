"""Users' own statements about the suite's quantities, read by a grammar (never evaluated), as claims.

``user_claim("Var[P] = 1 - 1/N", basis="complex")`` is a ``derivations.verdicts.Claim``
like the document's, for ``derivations.verdicts.check``.  Needs ``lark``.  Names are
imported on first use: ``statements.grammar`` alone reads a statement without SymPy.
"""

from whitenoise_verify.derivations._lazy import face

_NAMES = {"as_text": "claim", "user_claim": "claim", "MAX_DEPTH": "grammar", "MAX_LENGTH": "grammar",
          "VOCABULARY": "vocabulary", "Context": "vocabulary", "statement_of": "vocabulary"}


__getattr__, __dir__ = face(__name__, _NAMES)


__all__ = ["MAX_DEPTH", "MAX_LENGTH", "VOCABULARY", "Context", "as_text", "statement_of", "user_claim"]
