"""Chains in general position by certified homotopy continuation (issue 27): hinge points anywhere, full tensors.

Planar chains: the 2N quadrics in (s_i, c_i) by a total-degree homotopy; Bezout's bound 4^N is reached in general
position, so 4^N certified distinct solutions are a proof of completeness (homotopy.solve_total_degree).
Spatial chains: a coefficient-parameter homotopy (Sommese-Wampler 2005, ch. 7) from the kept generic member of
mechanics.chain.family (mechanics.chain.starts) to the chain's own parameters, tracked in projective space, every
end certified by Krawczyk's test on the chain's exact system. The generic count N is evidence (a total-degree run and
monodromy loops at a random complex member), so a spatial answer is never `complete`: it says how many of N are
certified, and what would prove N.
Both use the turns by pi about the orbital axes (sign vectors under which every member of the family is equivariant):
one path per orbit is tracked, its certified end's images are the others.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from groebner.certify import Completeness
from groebner.solutions import Solutions
from groebner.system import System
from homotopy.homotopies import Chart
from homotopy.solve import Found, answer, solve_total_degree, track_and_certify
from mechanics.chain.family import parameters_of, random_between, segment
from mechanics.chain.model import ChainEquilibria, ChainModel, answer_of, chain_system
from mechanics.chain.starts import start_of
from mechanics.chain.symmetry import orbital_rotations, sign_symmetries

Progress = Callable[[float], None] | None

SEED = 20261223
RETRIES = 4
"""Tries of the paths that gave nothing, after the first: on a new chart, then by detours."""

WHAT_PROVES = (
    "what would prove it: the generic root count N of the family proven (an exact degree over Q of the generic "
    "member, or a root bound of a formulation that reaches N), or the exact degree of this chain's own ideal"
)


def solve_spatial(model: ChainModel, system: System, progress: Progress = None) -> Solutions:
    """Every isolated equilibrium of the chain's system the parameter homotopy from the generic start reaches,
    certified."""
    start = start_of(model.n)
    rng = np.random.default_rng(SEED)
    p1 = parameters_of(model)
    symmetries = orbital_rotations(system.variables)
    chart = Chart.random(system.nvars, rng)
    found, again = track_and_certify(
        system,
        segment(model.n, start.p0, p1),
        start.x0,
        Found(),
        progress=progress,
        chart=chart,
        symmetries=symmetries,
    )
    tries = [len(start.x0) // 4]
    for attempt in range(RETRIES + 1):
        if not len(again):
            break
        # the paths that gave nothing again: on another chart, then by detours through random complex members of
        # the family (other paths to the same ends; shorter steps do not help where they fail: measured)
        tries.append(len(again))
        chart = Chart.random(system.nvars, rng)
        starts, p_from = start.x0[again], start.p0
        if attempt > 0:
            p_from = random_between(start.p0, p1, rng)
            starts = track_and_certify_to(model, start.p0, p_from, starts, chart)
        found, again = track_and_certify(
            system, segment(model.n, p_from, p1), starts, found, chart=chart, symmetries=symmetries
        )
    N = len(start.x0)
    count = len(found.points)
    evidence = (
        f"{count} certified distinct solutions (Krawczyk boxes in acb, pairwise disjoint) of the generic count; "
        f"{start.evidence}; paths tracked: {' + '.join(map(str, tries))} (one per orbit of the turns by pi about "
        "the orbital axes)"
    )
    notes = [
        f"completeness is evidence, not a proof: {count} of the family's N = {N} solutions are certified (by "
        "Morgan-Sommese's theorem no chain has more than N isolated ones, so if N is right the list is complete "
        f"when all {N} are certified); {WHAT_PROVES}"
    ]
    if count < N:
        notes.append(
            f"{N - count} paths did not end at a certified solution: at this chain some solutions may be singular "
            "or at infinity, or a path was lost"
        )
    return answer(system, found, Completeness("generic-count", N, count, False, evidence), notes, symmetries)


def track_and_certify_to(
    model: ChainModel, p0: np.ndarray, p1: np.ndarray, x0: np.ndarray, chart: Chart
) -> np.ndarray:
    """The ends at the complex member p1 of the paths from x0 at p0 (uncertified: only starts for the next leg)."""
    from homotopy.homotopies import projective
    from homotopy.solve import refine
    from homotopy.tracker import DONE, track
    from mechanics.chain.family import Layout, system_at

    ends = track(projective(segment(model.n, p0, p1), chart), chart.lift(x0))
    x = Chart.drop(ends.x[ends.status == DONE])
    return refine(system_at(model.n, Layout(model.n).q(p1)), x)


def solve_general(model: ChainModel, progress: Progress = None) -> ChainEquilibria:
    """The chain's equilibria by the homotopy engine, in the chain's answer."""
    system = chain_system(model)
    sym = sign_symmetries(system)
    if model.planar:
        result = solve_total_degree(system, progress=progress, symmetries=orbital_rotations(system.variables))
    else:
        result = solve_spatial(model, system, progress)
    return answer_of(model, system, sym, result)
