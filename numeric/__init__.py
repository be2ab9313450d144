"""Numeric half of whitenoise-verify: the closed forms at high precision.

``derivations`` supplies the exact expressions; this package evaluates them.
"""

from .exact import exact_value

__all__ = ["exact_value"]
