"""Sign symmetries: diagonal maps x_i -> s_i x_i that send every equation to plus or minus itself."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from groebner.system import Polynomial, System

Signs = tuple[int, ...]


def _image(f: Polynomial, s: Signs) -> Polynomial:
    out = {}
    for m, c in f.terms:
        sign = 1
        for si, e in zip(s, m):
            if si < 0 and e % 2:
                sign = -sign
        out[m] = c * sign
    return Polynomial.from_terms(out)


def is_symmetry(system: System, s: Signs) -> bool:
    """Exact check that x -> s x maps each equation to +f or -f, hence solutions to solutions."""
    for f in system.equations:
        g = _image(f, s)
        neg = Polynomial.from_terms({m: -c for m, c in f.terms})
        if g != f and g != neg:
            return False
    return True


@dataclass(frozen=True)
class SignGroup:
    """A finite group of verified sign symmetries of a system."""

    elements: tuple[Signs, ...]

    @staticmethod
    def generated_by(system: System, generators: list[Signs]) -> SignGroup:
        n = system.nvars
        for g in generators:
            if len(g) != n or any(v not in (1, -1) for v in g):
                raise ValueError("a sign symmetry is a vector of +1/-1, one per variable")
            if not is_symmetry(system, g):
                raise ValueError(f"{g} is not a symmetry of the system")
        group = {(1,) * n}
        frontier = list(group)
        while frontier:
            nxt = []
            for h in frontier:
                for g in generators:
                    k = tuple(a * b for a, b in zip(h, g))
                    if k not in group:
                        group.add(k)
                        nxt.append(k)
            frontier = nxt
        return SignGroup(tuple(sorted(group, reverse=True)))

    @property
    def order(self) -> int:
        return len(self.elements)

    def orbit(self, x: np.ndarray) -> list[np.ndarray]:
        """The images of x under the group (with repetitions when x has zero coordinates)."""
        return [np.asarray(s) * x for s in self.elements]
