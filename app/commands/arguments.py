"""Command-line argument types shared by every command: the text converted, then the project's own check.

A value that does not convert is reported as "name='text' is not <kind>"; one that
converts but is not allowed, with the message of the check's ``InvalidArgument``.
"""

from __future__ import annotations

import argparse
import math
import re
from fractions import Fraction

from whitenoise_verify.derivations.errors import InvalidArgument


MAX_TEXT = 40  # characters of a bad value shown in a message (a 5000-digit number is not echoed whole)


def shown(text: str) -> str:
    return repr(text if len(text) <= MAX_TEXT else text[: MAX_TEXT - 3] + "...")


def typed(name: str, convert, kind: str, check=None):
    """An argparse type: convert the text, then apply ``check`` (its InvalidArgument becomes the message)."""

    def parse(text: str):
        try:
            if len(text) > 4 * MAX_TEXT:  # no count or size needs more; int() of 5000 digits raises anyway
                raise ValueError(text)
            value = convert(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"{name}={shown(text)} is not {kind}") from None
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


def shown_integer(value: int) -> str:
    """An integer for a message: whole up to 30 digits, else its head and its length."""
    text = str(value) if abs(value) < 10**30 else None
    return text or f"{str(value)[:12]}... ({len(str(abs(value)))} digits)"


def at_least(name: str, low: int, high: int | None = None, why: str = ""):
    """A check: an integer from ``low`` (to ``high``, when given; ``why`` says why the bound is there)."""

    def check(value: int) -> int:
        if not value >= low or (high is not None and not value <= high):
            raise InvalidArgument(f"{name}={shown_integer(value)} must be an integer >= {low}"
                                  + (f" and <= {high}" if high else "")
                                  + (f" ({why})" if why and high is not None and value > high else ""))
        return value

    return check


def count(name: str, low: int, high: int, why: str = ""):
    """An argparse type for a count: a whole number ('20000', '1e5') from ``low`` to ``high``, the bound said."""
    return typed(name, whole_number, "an integer", at_least(name, low, high, why))


def at_least_one(name: str):
    return at_least(name, 1)


# The bounds of every count and size argument, in one place (docs/limits.md lists them with their reasons).
MAX_POINTS_PER_SET = 10**7  # --N of generated sets: 1e7 points is 160-240 MiB as an array
MAX_SETS = 10**4  # --K of generated sets: one file each
MAX_RINGS = 10**6  # --rings, and rings x --ring-width (the grid's 1 GiB check refuses beyond |k| of about 2300)
MAX_MODES = 1000  # surface-rings --modes: 200 modes of a 20000-vertex mesh take 8-25 s here
MAX_ENVELOPE = 10**5  # surface-rings --envelope replicas (and at most 2e8 points in all)
MAX_CHECK_RUNS = 2 * 10**6  # surface-rings --check runs: 80000 take 6 s here, 2e6 about 2.5 minutes
MAX_BAND_WIDTH = 1e9
MIN_BAND_WIDTH = 1e-9  # and at most 1e6 bands over the modes' range, checked after the eigen-solve

_DECIMAL = re.compile(r"[0-9]{1,12}(?:\.[0-9]{0,12})?|\.[0-9]{1,12}")


def ratio(text: str) -> Fraction:
    """'2', '2.5' or '3/2': a ring width read exactly, ASCII digits only (no '1e309', no '²')."""
    top, slash, bottom = text.partition("/")
    if not _DECIMAL.fullmatch(top) or (slash and not re.fullmatch(r"[0-9]{1,12}", bottom)) or bottom == "0" * len(
            bottom) and slash:
        raise ValueError(text)
    value = Fraction(top) / (Fraction(bottom) if slash else 1)
    return value


def bounded_number(name: str, low: float, high: float):
    """An argparse type: a finite number from ``low`` to ``high`` (NaN, inf and 1e309 refused, with the bound)."""

    def check(value: float) -> float:
        if not (low <= value <= high):
            raise InvalidArgument(f"{name}={value:g} must be a number from {low:g} to {high:g}")
        return value

    return typed(name, float, "a number", check)
