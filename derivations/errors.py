"""The one error type for a caller's mistake, and the checks that raise it.

Messages name the argument, its value and what is allowed, in the manner of
Hypothesis' ``internal/validation.py``.
"""

from __future__ import annotations

BASES = ("complex", "real")
MOMENTS = ("R", "S")


class InvalidArgument(ValueError):
    """A caller passed a value outside what the function accepts."""


def check_basis(basis: object) -> str:
    if basis not in BASES:
        raise InvalidArgument(
            f"basis={basis!r} is not a known basis; allowed: {', '.join(map(repr, BASES))}"
        )
    return basis  # type: ignore[return-value]


def check_moment(moment: object) -> str:
    if moment not in MOMENTS:
        raise InvalidArgument(
            f"moment={moment!r} is not a known moment; allowed: {', '.join(map(repr, MOMENTS))}"
        )
    return moment  # type: ignore[return-value]
