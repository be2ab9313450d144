"""Exact sets where a statement holds, and the complete procedure that computes them.

The set object (``ExactSet``) has a small public face: ``.words``, ``.latex``,
``.json``, ``.contains(omega, N)``, ``ExactSet.from_json``, ``same_set`` and
``read_condition`` (a set in words read back: ``reader``).  Its
pieces: ``elements`` (classes r/q + pZ, irrational classes and isolated roots as
equations with certified roots, relations left unsolved), ``exact_set`` (alternatives
of elements x N-sets), ``words``.  The procedure: ``algebra`` (the difference as a
polynomial in z = exp(i pi omega / Q), omega, N, pi over Q(i, algebraic constants)),
``cyclotomic`` (every rational and irrational class, from a gcd), ``roots``
(isolated real roots by interval arithmetic, with a decay bound), ``nsets`` (the N
where a statement holds, and inequalities in N), ``procedure`` (all of it together).

>>> from whitenoise_verify.derivations.sets import ExactSet
>>> s = ExactSet.from_json([[{"q": 1, "r": [0], "zero": True, "period": 2}]])
>>> s.words, s.contains(4), s.contains(3)
('omega an even integer', True, False)
"""

from whitenoise_verify.derivations.sets.elements import (ANY, NONNEGATIVE, NONZERO, ZERO, Classes, Element, Relation,
    Roots, classes, contains, element_contains, integers, union)
from whitenoise_verify.derivations.sets.exact_set import (EVERY_N, Alternative, ExactSet, FrequencySet, NSet,
    alternative, as_json,
    covers, everywhere, from_json, latex, member, only, same_set, simplify, within, words)
from whitenoise_verify.derivations.sets.words import element_latex, element_words
from whitenoise_verify.derivations.sets.reader import condition_names, read_condition

__all__ = ["ANY", "EVERY_N", "NONNEGATIVE", "NONZERO", "ZERO", "Alternative", "Classes", "Element", "ExactSet",
           "FrequencySet", "NSet",
           "Relation", "Roots", "alternative", "as_json", "classes", "condition_names", "contains", "covers",
           "element_contains", "element_latex", "element_words", "everywhere", "from_json", "integers", "latex",
           "member", "only", "read_condition", "same_set", "simplify", "union", "within", "words"]
