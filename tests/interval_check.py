"""Independent check of a certified answer: the equations evaluated on each box in ball arithmetic contain 0."""

from __future__ import annotations

import flint

from groebner import System


def residual_contains_zero(system: System, values, radius) -> bool:
    """True when every equation's range over the box [v - r, v + r] contains 0 (necessary for a true solution)."""
    box = [flint.arb(float(v), float(r)) for v, r in zip(values, radius)]
    for f in system.equations:
        total = flint.arb(0)
        for m, c in f.terms:
            t = flint.arb(flint.fmpq(c.numerator, c.denominator))
            for x, e in zip(box, m):
                for _ in range(e):
                    t = t * x
            total += t
        if not total.contains(0):
            return False
    return True
