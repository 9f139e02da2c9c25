"""Exact numbers at the edge: JSON numbers and strings such as "3/10" or "0.3"."""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Annotated, Any

from pydantic import BeforeValidator, PlainSerializer, WithJsonSchema

MAX_DIGITS = 60
"""Largest number of digits accepted in a numerator or denominator."""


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
        text = value.strip()
        if not text:
            raise ValueError("expected a rational such as '3/10' or a decimal such as '0.3'")
        if len(text) > 2 * MAX_DIGITS + 8:
            raise ValueError(
                f"too long ({len(text)} characters): a rational has at most {MAX_DIGITS} digits in numerator and "
                "denominator"
            )
        exponent = re.search(r"[eE]\s*([-+]?\d+)", text)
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
                {"type": "string", "pattern": r"^\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?(/\d+)?\s*$"},
            ],
            "description": "An exact rational: a JSON number (taken at its decimal value) or a string such as '3/10' or '0.3'.",
            "examples": ["3/10", 0.3],
        }
    ),
]
"""An exact rational parameter."""
