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


Permutation = tuple[int, ...]
"""x -> y with y[perm[j]] = x[j]: coordinate j of a solution becomes coordinate perm[j] of another."""


def permuted(f: Polynomial, perm: Permutation) -> Polynomial:
    """f with x_j renamed x_perm[j]: f(x) = permuted(f)(y) for y[perm[j]] = x[j]."""
    out = {}
    for m, c in f.terms:
        image = [0] * len(m)
        for j, e in enumerate(m):
            image[perm[j]] = e
        out[tuple(image)] = c
    return Polynomial.from_terms(out)


def _normalised(f: Polynomial) -> Polynomial:
    """f divided by the coefficient of its first term: equal for equations that are multiples of one another."""
    f = Polynomial.from_terms(dict(f.terms))  # its terms in their sorted order
    lead = f.terms[0][1]
    return Polynomial(tuple((m, c / lead) for m, c in f.terms))


def is_permutation_symmetry(system: System, perm: Permutation) -> bool:
    """Exact check that the renaming maps every equation to a nonzero multiple of an equation: the ideal onto
    itself, hence solutions to solutions (with their multiplicities)."""
    n = system.nvars
    if sorted(perm) != list(range(n)):
        return False
    equations = {_normalised(f) for f in system.equations if f.terms}
    return all(_normalised(permuted(f, perm)) in equations for f in system.equations if f.terms)
