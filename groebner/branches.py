"""A positive-dimensional ideal by the whole-ideal route: split by zero pattern (groebner.decompose), finite
branches solved (groebner.numeric), the others reported as components."""

from __future__ import annotations

import random
from collections.abc import Callable

from groebner.certify import CertifiedPoint
from groebner.decompose import describe, split
from groebner.evaluate import CompiledSystem
from groebner.invariants import check
from groebner.numeric import solve_finite
from groebner.solutions import Component, Solutions, ordered
from groebner.symmetry import SignGroup
from groebner.system import System


def solve_by_branches(
    system: System,
    compiled: CompiledSystem | None,
    rng: random.Random,
    progress: Callable[[float], None],
    budget: int,
    seconds: float,
) -> Solutions:
    """Split by zero pattern; solve the finite branches, report the others."""
    branches, finished = split(system, budget=budget, seconds=seconds)
    points: list[CertifiedPoint] = []
    components = []
    degree = 0
    proven = finished
    for k, br in enumerate(branches):
        if br.dimension == 0:
            pts, d, ok = solve_finite(
                br.basis, compiled, SignGroup(((1,) * system.nvars,)), rng, lambda f: None
            )
            points += pts
            degree += d
            proven = proven and ok
        else:
            components.append(
                Component(
                    br.dimension,
                    describe(system, br),
                    tuple(system.variables[i] for i in br.zero),
                )
            )
        progress(0.3 + 0.7 * (k + 1) / max(1, len(branches)))
    notes = [
        f"the solution set has positive-dimensional components ({len(components)} branches by zero pattern)"
    ]
    if not finished:
        notes.append("the split by zero pattern ran out of its budget: some branches are not explored")
    isolated_complete = None
    deficit = system.nvars - len(system.equations)
    if deficit > 0:
        # the affine dimension theorem: every component of V(f_1..f_k) in C^n has dimension >= n - k
        points, isolated_complete = [], True
        notes.append(
            f"{len(system.equations)} equations in {system.nvars} unknowns: every solution lies on a component "
            f"of dimension at least {deficit}, so there is no isolated solution (every isolated one is listed: none)"
        )
    elif components:
        notes.append(
            "isolated solutions that share their zero pattern with a component are not separated from it"
        )
    result = Solutions(
        system.variables,
        tuple(ordered(points)),
        degree,
        False,
        components=tuple(components),
        notes=tuple(notes),
        isolated_complete=isolated_complete,
    )
    check(result, None, tight=False)
    return result
