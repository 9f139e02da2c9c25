"""Exact numbers at the edge: JSON numbers and strings such as "3/10" or "0.3"."""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Annotated, Any

from pydantic import BeforeValidator, PlainSerializer, WithJsonSchema

MAX_DIGITS = 60
"""Largest number of digits accepted in a numerator or denominator."""

ASCII_RATIONAL = re.compile(r"[0-9+\-./eE \t\r\n]*")
"""The characters a rational's text may hold: ASCII digits, sign, point, exponent, slash and ASCII blanks. Python
would also read other scripts' digits ("١٧/١٠", full-width "１７/１０") and underscores ("1_7/10") as 17/10."""


RATIONAL_PATTERN = r"^[ \t\r\n]*[-+]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][-+]?[0-9]+)?(/[0-9]+)?[ \t\r\n]*$"
"""The JSON Schema of a rational's text (ASCII only: no `\\d` or `\\s`, which match other scripts' digits and
blanks)."""


def ascii_only(text: str) -> str:
    """`text` when it holds only the characters of `ASCII_RATIONAL`; otherwise a ValueError saying which one does not."""
    if ASCII_RATIONAL.fullmatch(text):
        return text
    odd = next(c for c in text if not ASCII_RATIONAL.fullmatch(c))
    raise ValueError(
        f"a rational is written in ASCII digits 0-9 with an optional sign, '.', exponent and '/': "
        f"{odd!r} (U+{ord(odd):04X}) is not allowed"
    )


def parse_exact(value: Any) -> Fraction:
    """Read an exact rational from a JSON number or a string; a float is read at its decimal text."""
    if isinstance(value, Fraction):
        result = value
    elif isinstance(value, bool):
        raise ValueError("a boolean is not a number")
    elif isinstance(value, int):
        result = Fraction(value)
    elif isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError("number must be finite")
        result = Fraction(repr(value))
    elif isinstance(value, str):
        text = value.strip(" \t\r\n")
        if not text:
            raise ValueError("expected a rational such as '3/10' or a decimal such as '0.3'")
        if len(text) > 2 * MAX_DIGITS + 8:
            raise ValueError(
                f"too long ({len(text)} characters): a rational has at most {MAX_DIGITS} digits in numerator and "
                "denominator"
            )
        ascii_only(text)
        exponent = re.search(r"[eE]\s*([-+]?[0-9]+)", text)
        if exponent and abs(int(exponent.group(1))) > MAX_DIGITS:
            raise ValueError(f"exponent too large: at most {MAX_DIGITS}")
        try:
            result = Fraction(text)
        except (ValueError, ZeroDivisionError) as exc:
            raise ValueError("expected a rational such as '3/10' or a decimal such as '0.3'") from exc
    else:
        raise ValueError("expected a number or a string holding an exact rational")
    if max(len(str(abs(result.numerator))), len(str(result.denominator))) > MAX_DIGITS:
        raise ValueError(f"rational too large: at most {MAX_DIGITS} digits in numerator and denominator")
    return result


def format_exact(value: Fraction) -> str:
    """The canonical text of an exact rational: '3/10', '-2', '0'."""
    return str(value)


Exact = Annotated[
    Fraction,
    BeforeValidator(parse_exact),
    PlainSerializer(format_exact, return_type=str),
    WithJsonSchema(
        {
            "anyOf": [
                {"type": "number"},
                {"type": "string", "pattern": RATIONAL_PATTERN},
            ],
            "description": "An exact rational: a JSON number (taken at its decimal value) or a string such as '3/10' or '0.3'.",
            "examples": ["3/10", 0.3],
        }
    ),
]
"""An exact rational parameter."""
