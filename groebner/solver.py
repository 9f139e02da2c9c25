"""solve: a system in, every solution certified out.

Two independent methods, each step a module of its own:

1. the exact route (`pairs` given, the default of the models), groebner.stratified: the solutions split by
   zero pattern (groebner.strata), each stratum written in invariant coordinates of its sign group
   (groebner.quotient) and solved by a rational univariate representation (groebner.exact); every coordinate
   is a ball that provably holds it, complete by construction. Then the points beside families are told
   isolated or members (groebner.families), and the orbits the Jacobian does not prove simple get their
   multiplicities (groebner.multiplicities, groebner.traces);
2. the whole ideal's route (a cross-check, and for systems without pairs), on its reduced Groebner basis
   (Stetter; Cox, Little, O'Shea, Using Algebraic Geometry, ch. 2): finite ideals by eigenvectors, Newton and
   Krawczyk (groebner.numeric, its clashes resolved by groebner.clashes), exactly when that leaves clusters
   (groebner.whole); positive-dimensional ones split into branches by zero pattern (groebner.branches).

Both return Solutions (groebner.solutions), each answer checked against its own invariants
(groebner.invariants) before it is returned.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

from groebner.basis import groebner_basis
from groebner.branches import solve_by_branches
from groebner.evaluate import CompiledSystem
from groebner.parametric import ParameterPoint
from groebner.solutions import Component, Solutions
from groebner.stratified import solve_exactly
from groebner.symmetry import Permutation, SignGroup, Signs, is_permutation_symmetry
from groebner.system import System
from groebner.whole import solve_whole

__all__ = ["Component", "Solutions", "solve"]


def solve(
    system: System,
    symmetries: Sequence[Signs] = (),
    progress: Callable[[float], None] | None = None,
    seed: int = 20261213,
    split_budget: int = 2048,
    split_seconds: float = 60.0,
    pairs: Sequence[tuple[int, int]] | None = None,
    family: ParameterPoint | None = None,
    permutations: Sequence[Permutation] = (),
) -> Solutions:
    """All solutions of a polynomial system over Q, each certified, with a proof of completeness when it holds.

    With `pairs` (coordinates that the symmetries negate together, see groebner.quotient) the exact
    stratified method is used; where a stratum is not finite, or without pairs, the whole-ideal
    method. Positive-dimensional solution sets are split by zero pattern (groebner.decompose): the
    finite branches are solved and certified, the others are returned as components. With `family` (the
    system as a parametric family at a point, groebner.parametric) the strata its eliminants prove empty
    there are not solved. `permutations` are symmetries that rename the coordinates (groebner.symmetry.Permutation;
    each checked exactly, like the sign symmetries): on the exact route a stratum or closure one maps another onto
    is the other renamed, not computed again.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> r = solve(System.from_sympy([x**2 + y**2 - 1, x - y], [x, y]))
    >>> r.complete, r.degree, len(r.real)
    (True, 2, 2)
    >>> sorted(round(p.values[0], 6) for p in r.real)
    [-0.707107, 0.707107]
    """
    progress = progress or (lambda f: None)
    group = SignGroup.generated_by(system, list(symmetries))
    for perm in permutations:
        if not is_permutation_symmetry(system, tuple(perm)):
            raise ValueError(f"{tuple(perm)} is not a permutation symmetry of the system")
    square = len(system.equations) == system.nvars
    compiled = CompiledSystem.of(system) if square else None
    rng = random.Random(seed)
    if pairs is not None and compiled is not None:  # 1. exactly, stratum by stratum
        empty = family.empty_strata(system) if family is not None else frozenset()
        return solve_exactly(
            system, compiled, group, pairs, rng, progress, empty, tuple(map(tuple, permutations))
        )
    gb = groebner_basis(system)  # 2. by the whole ideal's basis
    progress(0.3)
    if gb.is_unit:
        return Solutions(
            system.variables, (), 0, True, notes=("the equations are inconsistent: no solution",)
        )
    if gb.dimension() == 0:
        return solve_whole(system, gb, compiled, group, rng, lambda f: progress(0.3 + 0.7 * f))
    return solve_by_branches(system, compiled, rng, progress, split_budget, split_seconds)
