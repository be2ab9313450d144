"""Users' own statements about the suite's quantities, read by a grammar (never evaluated), as claims.

``user_claim("Var[P] = 1 - 1/N", basis="complex")`` is a ``derivations.verdicts.Claim``
like the document's, for ``derivations.verdicts.check``.  Needs ``lark``.
"""

from whitenoise_verify.derivations.statements.claim import as_text, user_claim
from whitenoise_verify.derivations.statements.grammar import MAX_DEPTH, MAX_LENGTH
from whitenoise_verify.derivations.statements.vocabulary import VOCABULARY, Context, statement_of

__all__ = ["MAX_DEPTH", "MAX_LENGTH", "VOCABULARY", "Context", "as_text", "statement_of", "user_claim"]
