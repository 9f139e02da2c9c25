"""Chains in general position by certified homotopy continuation (issue 27): hinge points anywhere, full tensors.

Planar chains: the 2N quadrics in (s_i, c_i) by a total-degree homotopy; Bezout's bound 4^N is reached in general
position, so 4^N certified distinct solutions are a proof of completeness (homotopy.solve_total_degree).
Spatial chains: a coefficient-parameter homotopy (Sommese-Wampler 2005, ch. 7) from the kept generic member of
mechanics.chain.family (mechanics.chain.starts) to the chain's own parameters, tracked in projective space, every
end certified by Krawczyk's test on the chain's exact system. The generic count N is evidence (a total-degree run and
monodromy loops at a random complex member), so a spatial answer is never `complete`: it says how many of N are
certified, and what would prove N.
What the paths miss is looked for by monodromy loops at the chain itself (homotopy.monodromy.fill_up: planar chains
through random members of the coefficient family, spatial ones through random complex members of the chain family),
every end certified on the exact system; the answer says how many loops ran and what they added.
Both use the turns by pi about the orbital axes (sign vectors under which every member of the family is equivariant):
one path per orbit is tracked, its certified end's images are the others.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from groebner.certify import Completeness
from groebner.solutions import Solutions
from groebner.system import System
from homotopy.homotopies import Chart, Homotopy
from homotopy.monodromy import Caps, FillUp, fill_up
from homotopy.paths import Found, stage, track_and_certify
from homotopy.solve import answer, checked, solve_total_degree
from homotopy.tracker import LOOSE, LOOSER, STRICT, Settings
from mechanics.chain.axial import axial_members, free_axis_of
from mechanics.chain.family import (
    Layout,
    Reversal,
    Slice,
    Turn,
    body_reversed,
    member_segment,
    parameters_of,
    random_between,
    reordered,
    reversed_chain,
)
from mechanics.chain.model import (
    ChainEquilibria,
    ChainModel,
    InSlice,
    answer_of,
    chain_system,
    free_answer,
    free_axes,
    tilted_axes,
)
from mechanics.chain.slice_orbits import slice_orbits
from mechanics.chain.starts import Start, has_start, kept_turn, start_of
from mechanics.chain.symmetry import orbital_rotations, sign_symmetries

Progress = Callable[[float], None] | None

SEED = 20261223

FILL_UP = {2: Caps(quiet_loops=2, loops=12, seconds=30.0), 3: Caps(quiet_loops=1, loops=4, seconds=600.0)}
"""The caps of the monodromy fill-up at the target (homotopy.monodromy.fill_up) by the number of bodies. Two
bodies: a loop is 720 paths, 2-3 s (ten designs: the one or two loops needed certified all that were missing).
Three: a loop is 29 184 paths, 45 s here (about three first passes); once the large ill-conditioned ends are
certified at higher precision (homotopy.certification.certified_precisely), a bus with two appendages misses 24-160
of 38 912 after the paths, and two loops certified all 38 912 (136 and 20 more), a third adds nothing: a loop that
adds nothing ends them."""


FILL_UP_FREE = {3: Caps(quiet_loops=3, loops=30, seconds=300.0)}
"""The same for a chain with a free body (its gauge slice), where they differ. Three bodies, one free at an end: a
loop is about 10 000 paths, 5-8 s here. After the paths 1 320 of 13 568 were missing at a bus with a panel and a boom
(five loops: 500, 584, 176, 56, 4). At a design with the first body free about x (its paths fail at any step size)
1 680 were missing, which fifteen loops found, irregularly (140, 100, 48, 96, 172, 140, 8, 304, 288, 176, 72, 80,
32, 20, 4; 118 s): twelve left 56 missing. bench/chain.py --case spatial-free --bodies 3 seeds 1-4: 0, 0, 14 and 6
loops, all 13 568. Three quiet loops, not one (session 23): once the second and third tries (RETRIES) leave only
a few orbits missing, a loop often adds none of them, and the next one does (a bus with a panel and a boom, two
designs: 4 and 12 missing after the tries, one quiet loop stopped there; three found them all, 33-34 s in all).
"""


RETRIES: tuple[Settings, ...] = (LOOSE, LOOSER)
"""The correctors of the second and third tries of the paths that gave nothing, each on a new chart
(homotopy.tracker): a light appendage on a heavy bus sends its paths through large ill-conditioned points where the
strict corrector's steps fall below their floor. Eight random designs with products of inertia and hinges off the
axes, mass ratios 3e-5 to 2e-4: with the strict corrector's second try six lost solutions (832-952 of 960); with
LOOSE only, 920-956; with both, seven certify all 960 and one 932. At 1e-5: 628 -> 648 and 832 -> 948 (large ends
that doubles do not certify)."""


WHAT_PROVES = (
    "what would prove it: the generic root count N of the family proven (an exact degree over Q of the generic "
    "member, or a root bound of a formulation that reaches N), or the exact degree of this chain's own ideal"
)


@dataclass(frozen=True)
class Reach:
    """How the paths reach a chain from its family's kept start: the start, the chain's point p1 of the family, the
    homotopy between two members in the unknowns of the system solved, and the start solutions in those unknowns."""

    start: Start
    p1: np.ndarray
    segment: Callable[[np.ndarray, np.ndarray], Homotopy]
    x0: np.ndarray
    reversed: bool = False
    """The start is the family's of the chain read from its other end (mechanics.chain.family.Reversal)."""

    @property
    def evidence(self) -> str:
        """The start's evidence of N, naming the end the chain was read from when it was reversed."""
        n = self.start.n
        read = (
            f" (this chain read from its other end: the start's body k is this chain's body {n + 1} - k)"
            if self.reversed
            else ""
        )
        return self.start.evidence + read


def reach_of(model: ChainModel, free: tuple[int | None, ...] = (), turn: Turn | None = None) -> Reach:
    """The chain in general position (free = ()), with a body free about a frame axis (`free`: the sliced unknowns
    of mechanics.chain.family.Slice), or with one free about its tilted axis (`turn`: the gauge system's unknowns,
    the family's through mechanics.chain.family.Turn)."""
    # a body kept free only at the other end (a tilted one, or one free about a frame axis): the chain read backwards
    if turn is not None and not has_start(model.n, turn.free):
        other, back = reversed_chain(model), body_reversed(model.n)
        far = turn.reversed()
        start = start_of(model.n, far.free)
        return Reach(
            start,
            far.parameters(other),
            lambda a, b: reordered(far.segment(a, b), back, back),
            far.starts(start.x0)[:, back],
            True,
        )
    if turn is not None:
        start = start_of(model.n, turn.free)
        return Reach(start, turn.parameters(model), turn.segment, turn.starts(start.x0))
    if free and not has_start(model.n, free):
        flip = Reversal(Layout(model.n, free))
        start = start_of(model.n, flip.other.free)
        p1 = parameters_of(reversed_chain(model), flip.other.free)
        return Reach(
            start,
            p1,
            lambda a, b: flip.homotopy(member_segment(flip.other, a, b)),
            flip.points(start.x0),
            True,
        )
    lay, start = Layout(model.n, free), start_of(model.n, free)
    return Reach(start, parameters_of(model, free), lambda a, b: member_segment(lay, a, b), start.x0)


def solve_spatial(
    model: ChainModel,
    system: System,
    progress: Progress = None,
    free: tuple[int | None, ...] = (),
    turn: Turn | None = None,
) -> Solutions:
    """Every isolated equilibrium of the chain's system the parameter homotopy from the generic start reaches,
    certified; the paths with the strict corrector (homotopy.tracker.STRICT). With `free` (a body symmetric about a
    frame axis, its hinge points on it), the family is mechanics.chain.family.Layout(n, free) and `system` the chain's
    on its gauge slice (mechanics.chain.family.Slice); with `turn`, a body symmetric about its tilted axis is turned
    onto a frame axis in the paths (mechanics.chain.family.Turn) and `system` is chain_system(model, gauge=True)."""
    reach = reach_of(model, free, turn)
    start, p1 = reach.start, reach.p1
    rng = np.random.default_rng(SEED)
    symmetries = orbital_rotations(system.variables)
    chart = Chart.random(system.nvars, rng)
    found, again = track_and_certify(
        system,
        reach.segment(start.p0, p1),
        reach.x0,
        Found(),
        STRICT,
        progress=stage(progress, 0.0, 0.8),
        chart=chart,
        symmetries=symmetries,
    )
    N = len(start.x0)
    tries = [N // 4]
    rows = again  # start rows whose paths gave nothing yet
    for settings in RETRIES:
        if not len(rows) or len(found.points) >= N:
            break
        # the paths that gave nothing (failed, diverged, or met another path's end: either may have jumped) again,
        # on another chart; what they still miss the loops at the target look for (homotopy.monodromy.fill_up)
        tries.append(len(rows))
        found, back = track_and_certify(
            system,
            reach.segment(start.p0, p1),
            reach.x0[rows],
            found,
            settings,
            chart=Chart.random(system.nvars, rng),
            symmetries=symmetries,
        )
        rows = rows[back]
    found, filled = fill_up_chain(model, system, found, stage(progress, 0.8, 1.0), free, turn)
    count = len(found.points)
    evidence = (
        f"{count} certified distinct solutions (Krawczyk boxes in acb, pairwise disjoint) of the generic count; "
        f"{reach.evidence}; paths tracked: {' + '.join(map(str, tries))} (one per orbit of the turns by pi about "
        f"the orbital axes); {filled.evidence}"
    )
    notes = [
        f"completeness is evidence, not a proof: {count} of the family's N = {N} solutions are certified (by "
        "Morgan-Sommese's theorem no chain has more than N isolated ones, so if N is right the list is complete "
        f"when all {N} are certified); {WHAT_PROVES}"
    ]
    if count < N:
        notes.append(
            f"{N - count} paths did not end at a certified solution, and {filled.summary}: at this chain some "
            "solutions may be singular (multiple), on a positive-dimensional family or at infinity, which neither "
            "the paths nor the loops certify, or a path was lost"
        )
    return answer(system, found, Completeness("generic-count", N, count, False, evidence), notes, symmetries)


def _caps(n: int, sliced: bool) -> Caps:
    """The fill-up's caps for n bodies, on a free body's gauge slice or not (FILL_UP_FREE, else FILL_UP)."""
    return (FILL_UP_FREE.get(n) if sliced else None) or FILL_UP.get(n, Caps())


def fill_up_chain(
    model: ChainModel,
    system: System,
    found: Found,
    progress: Progress = None,
    free: tuple[int | None, ...] = (),
    turn: Turn | None = None,
) -> tuple[Found, FillUp]:
    """The solutions the paths from the generic start missed, looked for by monodromy loops at the chain's own
    parameters through random complex members near the segment from the start (homotopy.monodromy.fill_up)."""
    reach = reach_of(model, free, turn)
    start, p1 = reach.start, reach.p1
    return fill_up(
        system,
        reach.segment,
        p1,
        lambda rng: random_between(start.p0, p1, rng),
        found,
        len(start.x0),
        orbital_rotations(system.variables),
        seed=SEED,
        caps=_caps(model.n, bool(free) or turn is not None),
        progress=progress,
    )


def solve_free(model: ChainModel, progress: Progress = None) -> ChainEquilibria:
    """A spatial chain with a body symmetric about a frame axis, its hinge points on it, otherwise in general
    position: every real solution of its gauge slice (mechanics.chain.family.Slice), each a member of a circle of
    equilibria, by the parameter homotopy from the kept generic member of that family; the slice's unknowns are
    eliminated for the paths and restored (exactly 0) in the answer (mechanics.chain.model.free_answer)."""
    free = free_axes(model)
    sliced = chain_system(model, gauge=True)
    cut = Slice(Layout(model.n, free))
    result = solve_spatial(model, cut.system(sliced), progress, free)
    symmetries = orbital_rotations(sliced.variables)
    lifted = checked(
        replace(result, variables=sliced.variables, points=tuple(cut.lift(p) for p in result.points)),
        sliced,
        symmetries,
    )
    return with_orbits(free_answer(model, sliced, sign_symmetries(sliced), lifted, in_slice(model)))


def with_orbits(answer: ChainEquilibria) -> ChainEquilibria:
    """The answer with its members' orbits under the turns by pi (mechanics.chain.slice_orbits), when every one of
    the family's N solutions of the slice is certified (the list of real ones is then complete as far as N is
    right, which the turns' joins need); the members of families lying in the slice stay in orbits of their own."""
    c = answer.completeness
    if c is None or c.certified != c.bound:
        return answer
    kept = len(answer.family_members) - answer.in_slice
    orbits = slice_orbits(answer.model, answer.family_members[:kept])
    return replace(answer, member_orbits=orbits + (-1,) * answer.in_slice)  # -1: judged alone


def solve_tilted(model: ChainModel, progress: Progress = None) -> ChainEquilibria:
    """A spatial chain with bodies symmetric about their tilted axes u, their hinge points on them (a sphere hinged
    off its axes, a boom with products of inertia hinged on its axis), and perhaps bodies free about frame axes: every
    real solution of its gauge slice (chain_system with gauge=True: y . w1 = 0 for each tilted body), each a member of
    a family of equilibria, by the parameter homotopy from the kept start of the family where each tilted body is
    free about a frame axis (mechanics.chain.starts.kept_turn), the bodies turned onto those axes in the paths (mechanics.chain.family.Turn)
    and every end certified on the chain's own gauge system over Q."""
    sliced = chain_system(model, gauge=True)
    turn = kept_turn(model)
    if turn is None:
        raise ValueError("no kept start serves this chain's pattern of free bodies (mechanics.chain.engines)")
    result = solve_spatial(model, sliced, progress, turn=turn)
    return with_orbits(free_answer(model, sliced, sign_symmetries(sliced), result, in_slice(model)))


AXIAL_BODIES = 2
"""The chains whose families in the slice are looked for exactly (mechanics.chain.axial): two bodies, 0.1-1 s. With
three, the axial system is 15 equations in 14 unknowns (the other bodies' rows, s and r; eight torques on their six
degrees of freedom, so in general position there is no such family), and its exact solve had not finished after
10 minutes: those families are not looked for, and the answer says so."""


def in_slice(model: ChainModel) -> InSlice:
    """The families that lie in the free body's gauge slice, found exactly (mechanics.chain.axial); for more than
    AXIAL_BODIES bodies none are looked for (InSlice not proven: the answer says some families may be missing)."""
    if model.n > AXIAL_BODIES:
        return InSlice((), False)
    axis = free_axis_of(model)
    assert axis is not None  # the routes of two bodies that call this have one free body
    found = axial_members(model, axis)
    return InSlice(found.members, found.proven)


def solve_general(model: ChainModel, progress: Progress = None) -> ChainEquilibria:
    """The chain's equilibria by the homotopy engine, in the chain's answer."""
    if any(u is not None for u in tilted_axes(model)):
        return solve_tilted(model, progress)
    if any(k is not None for k in free_axes(model)):
        return solve_free(model, progress)
    system = chain_system(model)
    sym = sign_symmetries(system)
    if model.planar:
        result = solve_total_degree(system, progress=progress, symmetries=orbital_rotations(system.variables))
    else:
        result = solve_spatial(model, system, progress)
    return answer_of(model, system, sym, result)
