"""The document's statements as data, one module per section, in one registry."""

from __future__ import annotations

from functools import cache

from ..verdicts import Claim
from . import complex_basis, real_basis, runs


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
    return _registry(complex_basis.CLAIMS, real_basis.CLAIMS, runs.CLAIMS)
