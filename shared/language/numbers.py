"""Canonical W2W numbers: plain decimals, no exponent, no trailing zeros, no '+'."""

from __future__ import annotations

import math
from decimal import Decimal

from .errors import NumberFormatError

# Converted values (ft -> m, kn -> m/s) keep six decimals: enough for the spec's
# "at least 4 significant digits" at every magnitude a mission uses, and it absorbs
# binary noise such as 500 * 0.3048 = 152.39999999999998.
CONVERSION_DECIMALS = 6


def format_number(value: float) -> str:
    """Shortest decimal that reads back as ``value``, written without exponent."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise NumberFormatError(f"not a number: {value!r}")
    if not math.isfinite(value):
        raise NumberFormatError(f"not a finite number: {value!r}")
    if value == 0:
        return "0"  # also folds -0.0
    text = format(Decimal(repr(float(value))), "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text


def round_converted(value: float) -> float:
    """Round a unit-converted value to the precision the language keeps."""
    return round(value, CONVERSION_DECIMALS)
