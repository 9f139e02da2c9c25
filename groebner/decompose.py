"""Splitting a positive-dimensional solution set by which coordinates vanish.

Every solution has exactly one zero set S. The branch of S is
V(I + <x_i : i in S>) minus {prod_{j not in S} x_j = 0}, the zero set of
J_S = I + <x_S> + <1 - t prod x_N> (Rabinowitsch's trick, CLO 4.4). The branches
partition V(I); each is split further only while it is positive-dimensional, so a
branch that is empty or finite is settled with one Groebner basis.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from groebner.basis import GroebnerBasis, groebner_basis
from groebner.system import Polynomial, System, format_polynomial


@dataclass(frozen=True)
class Branch:
    """A set of coordinates forced to zero, a set forced nonzero, and the basis of that branch's ideal."""

    zero: tuple[int, ...]
    nonzero: tuple[int, ...]
    basis: GroebnerBasis

    @property
    def dimension(self) -> int:
        return self.basis.dimension()


def branch_system(system: System, zero: tuple[int, ...], nonzero: tuple[int, ...]) -> System:
    """J_S in the variables x and one more, t: x_S = 0 and t * prod x_N = 1."""
    base = system.substitute_zero(zero).with_variable("_t")
    n = base.nvars
    if not nonzero:
        return base
    mono = tuple(1 if (i in nonzero or i == n - 1) else 0 for i in range(n))
    saturation = Polynomial.from_terms({mono: Fraction(1), (0,) * n: Fraction(-1)})
    return base.add(saturation)


def split(
    system: System, order: tuple[int, ...] | None = None, budget: int = 4096, seconds: float = 60.0
) -> tuple[list[Branch], bool]:
    """The nonempty branches that are finite, or positive-dimensional with every coordinate decided.

    Returns the branches and whether the split finished within `budget` Groebner bases and `seconds`.
    """
    import time

    deadline = time.monotonic() + seconds
    order = tuple(range(system.nvars)) if order is None else order
    out: list[Branch] = []
    stack: list[tuple[tuple[int, ...], tuple[int, ...]]] = [((), ())]
    spent = 0
    while stack:
        zero, nonzero = stack.pop()
        spent += 1
        if spent > budget or time.monotonic() > deadline:
            return out, False
        gb = groebner_basis(branch_system(system, zero, nonzero))
        if gb.is_unit:
            continue
        branch = Branch(zero, nonzero, gb)
        undecided = [i for i in order if i not in zero and i not in nonzero]
        if branch.dimension == 0 or not undecided:
            out.append(branch)
            continue
        v = undecided[0]
        stack.append((zero, tuple(sorted(nonzero + (v,)))))
        stack.append((tuple(sorted(zero + (v,))), nonzero))
    return out, True


def describe(system: System, branch: Branch) -> tuple[str, ...]:
    """Equations of a branch as text: the system with its zeros substituted, and the coordinates that vanish."""
    reduced = system.substitute_zero(branch.zero)
    names = system.variables
    eqs = [
        format_polynomial(f, names)
        for f in reduced.equations
        if sum(1 for m, _ in f.terms) > 1 or f.degree() > 1
    ]
    eqs += [f"{names[i]} = 0" for i in branch.zero]
    eqs += [f"{names[i]} != 0" for i in branch.nonzero]
    return tuple(dict.fromkeys(eqs))
