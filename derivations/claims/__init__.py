"""The document's statements as data, one module per section, in one registry."""

from __future__ import annotations

import sys
import types
from functools import cache

from whitenoise_verify.derivations.verdicts import Claim
from whitenoise_verify.derivations.claims import beyond, complex_basis, definitions, real_basis, runs, torus


class DuplicateClaim(ValueError):
    pass


def _registry(*groups: tuple[Claim, ...]) -> tuple[Claim, ...]:
    seen: set[str] = set()
    for claim in (c for group in groups for c in group):
        if claim.id in seen:
            raise DuplicateClaim(f"claim id {claim.id!r} is declared twice")
        seen.add(claim.id)
    return tuple(c for group in groups for c in group)


@cache
def claims() -> tuple[Claim, ...]:
    """Every claim, in the document's order."""
    return _in_document_order(_registry(complex_basis.CLAIMS, real_basis.CLAIMS, runs.CLAIMS, definitions.CLAIMS,
                                        beyond.CLAIMS, torus.CLAIMS))


def _equation_key(claim: Claim) -> tuple:
    digits = "".join(ch for ch in claim.equation if ch.isdigit() or ch == ".")
    sections = {"1": 0, "2": 1, "2.1": 2, "abstract": 3, "beyond": 4}
    number = float(digits) if digits and claim.section in ("1", "2") else 99.0
    return (sections[claim.section], number)


def _in_document_order(registered: tuple[Claim, ...]) -> tuple[Claim, ...]:
    """Sorted by section, then equation number; the declaration order breaks ties."""
    return tuple(sorted(registered, key=_equation_key))


class _CallablePackage(types.ModuleType):
    """``derivations.claims`` names both this package and the function ``claims()``.

    The package face imports its names on first use; once this sub-package is imported,
    Python binds the name to the package, so the package is made callable as the function.
    """

    def __call__(self) -> tuple[Claim, ...]:
        return claims()


sys.modules[__name__].__class__ = _CallablePackage
