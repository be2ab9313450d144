"""Command-line argument types shared by every command: the text converted, then the project's own check.

A value that does not convert is reported as "name='text' is not <kind>"; one that
converts but is not allowed, with the message of the check's ``InvalidArgument``.
"""

from __future__ import annotations

import argparse
import math

from whitenoise_verify.derivations.errors import InvalidArgument


def typed(name: str, convert, kind: str, check=None):
    """An argparse type: convert the text, then apply ``check`` (its InvalidArgument becomes the message)."""

    def parse(text: str):
        try:
            value = convert(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"{name}={text!r} is not {kind}") from None
        try:
            return check(value) if check else value
        except InvalidArgument as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    return parse


def whole_number(text: str) -> int:
    """'20000' or '1e9': a whole number, written either way."""
    try:
        return int(text)
    except ValueError:
        value = float(text)
        if not (math.isfinite(value) and value == int(value)):
            raise ValueError(text) from None
        return int(value)


def at_least(name: str, low: int, high: int | None = None):
    """A check: an integer from ``low`` (to ``high``, when given)."""

    def check(value: int) -> int:
        if not value >= low or (high is not None and not value <= high):
            raise InvalidArgument(f"{name}={value} must be an integer >= {low}" + (f" and <= {high}" if high else ""))
        return value

    return check


def at_least_one(name: str):
    return at_least(name, 1)
