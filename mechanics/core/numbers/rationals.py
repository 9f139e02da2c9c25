"""Exact rationals across libraries: Fraction <-> sympy.Rational (and FLINT's fmpq), and exact division.

The one place where an exact number changes library; every model's system is built from Fractions and sympy
Rationals, and FLINT returns fmpq.

>>> to_sympy(Fraction(-3, 4))
-3/4
>>> to_fraction(to_sympy(Fraction(5, 7)))
Fraction(5, 7)
>>> quotient(3, 6), quotient(1.5, 3)
(Fraction(1, 2), 0.5)
"""

from __future__ import annotations

from fractions import Fraction
from numbers import Rational
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import sympy


def to_sympy(q: Rational | int) -> sympy.Rational:
    """The sympy Rational of an exact rational (Fraction or int); sympy is imported only when a model needs it."""
    import sympy

    return sympy.Rational(int(q.numerator), int(q.denominator))


def to_fraction(x: Any) -> Fraction:
    """The Fraction of an exact rational from sympy or FLINT (attributes p, q) or Python (numerator, denominator)."""
    if hasattr(x, "p") and hasattr(x, "q"):
        return Fraction(int(x.p), int(x.q))
    return Fraction(int(x.numerator), int(x.denominator))


def quotient(x: Any, y: Any) -> Any:
    """x / y, exact (a Fraction) when both are ints or Fractions; in the inputs' number type otherwise."""
    if isinstance(x, (int, Fraction)) and isinstance(y, (int, Fraction)):
        return Fraction(x) / Fraction(y)
    return x / y
