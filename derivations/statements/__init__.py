"""Users' own statements about the suite's quantities, read by a grammar (never evaluated), as claims.

``user_claim("Var[P] = 1 - 1/N", basis="complex")`` is a ``derivations.verdicts.Claim``
like the document's, for ``derivations.verdicts.check``.  Needs ``lark``.
"""

from .claim import as_text, user_claim
from .grammar import MAX_DEPTH, MAX_LENGTH
from .vocabulary import VOCABULARY, Context, statement_of

__all__ = ["MAX_DEPTH", "MAX_LENGTH", "VOCABULARY", "Context", "as_text", "statement_of", "user_claim"]
