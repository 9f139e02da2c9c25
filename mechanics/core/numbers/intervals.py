"""Numbers of the verdicts: exact rationals, arb balls, and certified float intervals (outward rounded)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from flint import arb, fmpq


@dataclass(frozen=True)
class Interval:
    """A closed real interval [lo, hi] (outward-rounded floats) certified to contain a value."""

    lo: float
    hi: float

    def contains_zero(self) -> bool:
        """True when 0 lies in [lo, hi]."""
        return self.lo <= 0.0 <= self.hi

    def to_list(self) -> list[float]:
        """[lo, hi] for JSON."""
        return [self.lo, self.hi]


def outward(x: arb) -> Interval:
    """The float interval just containing the ball x."""
    lo, hi = float(x.lower()), float(x.upper())
    return Interval(math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf))


def exact_interval(x: Fraction) -> Interval:
    """The float interval just containing the rational x."""
    f = float(x)
    return (
        Interval(f, f)
        if Fraction(f) == x
        else Interval(math.nextafter(f, -math.inf), math.nextafter(f, math.inf))
    )


def is_exact(x: Any) -> bool:
    """An int or a Fraction (never a bool, a float or a ball)."""
    return isinstance(x, (int, Fraction)) and not isinstance(x, bool)


def fraction_of_arb(x: arb) -> Fraction:
    """The midpoint of a ball as an exact rational (a dyadic number)."""
    man, exp = x.mid().man_exp()
    m, e = int(man), int(exp)
    return Fraction(m * 2**e) if e >= 0 else Fraction(m, 2 ** (-e))


def to_arb(x: Any) -> arb:
    """An exact ball for ints, Fractions and floats (a float is its exact binary value); balls unchanged."""
    if isinstance(x, arb):
        return x
    if isinstance(x, Fraction):
        return arb(fmpq(x.numerator, x.denominator))
    if isinstance(x, int):
        return arb(x)
    return arb(float(x))


def to_fmpq(x: Any) -> fmpq:
    """An exact rational (int or Fraction) as fmpq."""
    q = Fraction(x)
    return fmpq(q.numerator, q.denominator)


def mid(x: Any) -> float:
    """A float near x (the midpoint of a ball)."""
    return float(x.mid()) if isinstance(x, arb) else float(x)
