"""How long a chain solve takes, told from the engine its structure calls for (mechanics.chain.engines).

Measured on the 2-core build machine under other work (load average 2-3), warm process, solve and verdicts:

| structure | engine | unknowns | solutions | measured |
|---|---|---|---|---|
| one body | whole ideal | 6 | 24 | 0.05 s |
| planar, N = 2 / 3 / 4, seed 000 geometry | whole ideal | 4 / 6 / 8 | 16 / 64 / 256 | 0.1 / 0.3-0.5 / 1-5 s |
| planar, N = 4 / 5 / 6, general position | total degree | 8 / 10 / 12 | 4^N, proven | 0.8-0.9 / 1.7-1.9 / 7.5-9.4 s |
| the same, data even in y, judged in space | total degree | 8 / 10 / 12 | 4^N, proven | 1.0-1.1 / 2.8-3.8 / 11-15 s |
| two bodies, seed 001 geometry (axes relabelled or not) | two-body strata | 12 | 960 | 0.1-1 s |
| a body hinged at its centre of mass, spatial | the body alone and the chain without it, paired | 6 + the rest's | 24 x the rest's | the two costs added: 0.1 s on a bus; 9 s over HTTP between two general bodies |
| two bodies, general position | parameter homotopy | 12 | 960 of N = 960 | 1-2.5 s |
| two bodies, general position but one symmetric body hinged on its axis | parameter homotopy, gauge slice | 11 | 352 of N = 352 | 1.3 s |
| three spatial bodies, general position | parameter homotopy | 18 | 38 912 of N = 38 912 | 145-210 s + verdicts: a job |
| three spatial bodies, the first or last symmetric about an axis (a frame axis or a tilted one) and hinged on it | parameter homotopy, gauge slice | 17 | 13 568 of N = 13 568 | 31-38 s + verdicts: a job |
"""

from __future__ import annotations

from dataclasses import dataclass

from mechanics.chain.model import ChainModel, free_axes, tilted_axes, turns_freely, turns_off_its_axes

PLANAR_AXES_SECONDS = {1: 0.1, 2: 0.5, 3: 1.5, 4: 5.0}
"""The whole-ideal route on seed 000's geometry (hinges on the x axes, principal axes), and the verdicts in space;
the whole answer over HTTP as below: N = 3, 0.30-0.50 s (4 random designs, 32-64 real); N = 4, 1.0-2.3 s (4 designs,
100-164 real); near-axisymmetric booms (A = 1/1000, C = B + 1/1000): N = 3, 0.45-0.49 s, N = 4, 2.8-4.9 s (176-256
real). Until session 17: 3 and 12 s, so a planar chain of 4 in seed 000's geometry was refused (413)."""
HOMOTOPY_PLANAR_IN_SPACE_SECONDS = {1: 0.1, 2: 0.5, 3: 1.0, 4: 2.0, 5: 5.0, 6: 20.0}
"""Planar chains in general position whose data are even in y: the solve, then every real equilibrium judged in
space (a 3N x 3N certified pencil spectrum per orbit) and in the plane, the whole answer over HTTP (TestClient, one
child per request, warm server, idle 2-core machine, bench/load.py's chain_request(N, planar=True, seed)): N = 2,
0.44-0.50 s (seeds 1-6); N = 3, 0.52-0.63 s (seeds 1-6, 24-40 real); N = 4, 1.0-1.1 s (seeds 1-3, 84-100 real);
N = 5, 2.8-3.8 s (seeds 1-3, 176-240 real); N = 6, 11.3-15.4 s (seeds 1-3, 660-760 real), since the total-degree
runs' strict corrector (session 18: no path-jumped ends for the loops to recover; before, N = 4 0.95-3.0 s, N = 5
3.3-7.0 s, N = 6 12.6-25 s). The real count is not known before the solve; the figure is for the many, and a
request that runs past the budget goes on as a job (the hand-off)."""
HOMOTOPY_PLANAR_SECONDS = {1: 0.1, 2: 0.2, 3: 0.3, 4: 1.0, 5: 2.5, 6: 12.0}
"""The homotopy engine, planar chains in general position judged in the plane (data not even in y): 4^N paths,
tracked and certified, and the verdicts; the whole answer over HTTP as below, bench/load.py's designs with a J_xy of
1/3 in body 1: N = 4, 0.81-0.91 s; N = 5, 1.7-1.9 s; N = 6, 7.5-9.4 s (seeds 1-3, 84-760 real; session 17, before
the strict corrector: 0.77-1.1, 2.0-4.9 and 8.5-19 s)."""
HOMOTOPY_SPATIAL_SECONDS = {2: 5.0, 3: 1500.0}
"""The homotopy engine from the kept generic start, with the verdicts: two bodies 960 solutions (240 paths), about 1
s, and 3-5 s where monodromy loops at the target fill up lost paths (one or two loops); three bodies 38 912 (9 728
paths), about 60 s of first pass, up to four loops of about 45 s each at the target (bench/chain.py seed 1: three
loops, all 38 912 certified, 2 072 real, 192 s; a bus with two appendages two loops, 145-210 s) and the verdicts of
some 500-2 400 orbits: a job. 1500 s leaves room for a loaded machine (at load 6-9 one loop took 979 s)."""
HOMOTOPY_FREE_SECONDS = {2: 3.0, 3: 300.0}
"""Two bodies in general position but for one, symmetric about a frame axis with its hinge points on it: 352
solutions of the gauge slice (88 paths), 0.12-0.3 s (bench/chain.py --case spatial-free, seeds 1-30), and the
verdicts of the families' members: the whole answer over HTTP 1.3 s for a boom on a bus (288 families). Three
bodies, the first or last free about an axis (a frame axis or a tilted one): 13 568 solutions of the slice
(3 392 paths, then monodromy loops of 5-8 s at the target), 12-135 s for the solve (bench/chain.py --case
spatial-free --bodies 3, seeds 1-4: 17, 12, 135 and 60 s, the third with 14 loops; --case spatial-tilted seeds 1-2:
20 and 17 s; a bus with a panel and a boom, first or last, or a sphere hinged off its axes: 31-38 s), and the verdicts of its 2 880-4 656 members: the whole job
48-56 s on an idle machine, 108 s loaded (31 MB of JSON; the same 32 stable and 4 624 unstable families from either
end). 300 s leaves room for a loaded machine: a job."""
DIRECTIONS_SECONDS = {1: 0.1, 2: 1.0, 3: 4.0, 4: 40.0}
"""Every body turning freely about its own axis (mechanics.chain.directions): two bodies 0.1-0.3 s for the solve and
the families' verdicts (a cube bus with a boom, two cubes hinged at an edge or at their faces' centres); three
0.3-1.1 s for the solve and 0.4-0.7 s for the verdicts of 52-120 families (random cubes and symmetric bodies on
tilted axes); four 3.4-4.1 s for the solve and 3.7-11.3 s for the verdicts of 216-296 families: a job."""
SPLIT_SCALE = 1.6
"""A chain split at a body hinged at its centre of mass (mechanics.chain.centred): the shorter chain's cost times
this, plus the body's own. The pairs are 24 times the shorter chain's equilibria, judged once per orbit of a larger
group: on a bus, 0.2 s for the whole answer against 0.1 + 0.1 s; between two bodies in general position (the
shorter chain's estimate 5 s, its solve 1-2 s), solve 2.0-2.2 s, verdicts 3.4-4.4 s (13 824 real, 864 orbits), the
whole answer over HTTP 9 s (a request past the budget goes on as a job: the hand-off)."""
HOMOTOPY_FREE_PAIR_SECONDS = {3: 30.0}
"""Three bodies, two of them symmetric about an axis (a frame axis or a tilted one) and hinged on it (a bus between
two booms, or a boom and its tip mass): 4 736 solutions of the slice (x, x; 1 184 paths), the solve 2.0-5.1 s (the
booms in turned frames the longer; 12.6 s at a design whose paths needed loops, bench/chain.py --case
spatial-two-free seed 3), the verdicts of its 3 040 members about 1 s since they are judged once per orbit of 16
(mechanics.chain.slice_orbits; 7-18 s before); the whole job over HTTP 5.7-10.1 s, idle. 30 s leaves room for a
loaded machine and for the loops: a job."""
STRATA_TWO_SECONDS = 2.0
"""A two-body chain in seed 001's geometry with its axes relabelled (the two-body engine's cost otherwise)."""
OUT_OF_REACH_SECONDS = float("inf")


@dataclass(frozen=True)
class ChainCost:
    """Expected seconds of one solve, and what decided it."""

    seconds: float
    case: str


def chain_cost(model: ChainModel) -> ChainCost:
    """The estimate the synchronous budget (413 rule) is checked against, by the engine the chain is routed to
    (mechanics.chain.engines); inf where no engine answers in reach."""
    from mechanics.chain.centred import without_body
    from mechanics.chain.engines import engine_for, on_x_axes

    n = model.n
    engine = engine_for(model)
    if engine == "strata":
        return _strata_cost(model)
    if engine == "sphere":
        from mechanics.chain.sphere import centre_sphere

        j = centre_sphere(model)
        assert j is not None
        rest = chain_cost(without_body(model, j))
        return ChainCost(
            rest.seconds,
            f"a chain of {n} bodies in space with body {j + 1} a sphere hinged at its centre, solved as {rest.case} "
            "(the sphere's mass a point at its hinge)",
        )
    if engine == "split":
        from mechanics.chain.centred import alone, centred_body

        j = centred_body(model)
        assert j is not None
        rest, own = chain_cost(without_body(model, j)), chain_cost(alone(model.bodies[j]))
        return ChainCost(
            SPLIT_SCALE * rest.seconds + own.seconds,
            f"a chain of {n} bodies in space with body {j + 1} hinged at its centre of mass, solved as body {j + 1} "
            f"alone ({own.case}) and, without it, {rest.case}",
        )
    if engine == "directions":
        return ChainCost(
            DIRECTIONS_SECONDS.get(n, OUT_OF_REACH_SECONDS),
            f"a chain of {n} bodies in space, each turning freely about its own axis ({4 * n} unknowns: the axes' "
            "directions and their multipliers, by the whole ideal over Q, branch by branch at the orbital velocity)",
        )
    if engine == "homotopy" and model.planar:
        from mechanics.chain.stability import judged_in_space

        table = HOMOTOPY_PLANAR_IN_SPACE_SECONDS if judged_in_space(model) else HOMOTOPY_PLANAR_SECONDS
        return ChainCost(
            table.get(n, OUT_OF_REACH_SECONDS),
            f"a planar chain of {n} bodies in general position ({2 * n} unknowns, {4**n} paths)"
            + (", judged in space" if judged_in_space(model) else ""),
        )
    turning = sum(k is not None or u is not None for k, u in zip(free_axes(model), tilted_axes(model)))
    if engine == "homotopy" and turning > 1:
        return ChainCost(
            HOMOTOPY_FREE_PAIR_SECONDS.get(n, OUT_OF_REACH_SECONDS),
            f"a chain of {n} bodies in space with two bodies that turn freely about their axes ({6 * n - 2} unknowns "
            "on the gauge slice, by continuation from its family's generic member)",
        )
    if engine == "homotopy" and turns_freely(model):
        return ChainCost(
            HOMOTOPY_FREE_SECONDS.get(n, OUT_OF_REACH_SECONDS),
            f"a chain of {n} bodies in space with a body that turns freely about an axis ({6 * n - 1} unknowns on "
            "the gauge slice, by continuation from its family's generic member)",
        )
    if engine == "homotopy":
        return ChainCost(
            HOMOTOPY_SPATIAL_SECONDS.get(n, OUT_OF_REACH_SECONDS),
            f"a chain of {n} bodies in space ({6 * n} unknowns, by continuation from the family's generic member)",
        )
    if n == 1:
        return ChainCost(0.1, "one rigid body (6 unknowns)")
    if model.planar and on_x_axes(model):
        return ChainCost(
            PLANAR_AXES_SECONDS.get(n, OUT_OF_REACH_SECONDS),
            f"a planar chain of {n} bodies with seed 000's geometry ({2 * n} unknowns)",
        )
    if engine == "none" and (free := turns_off_its_axes(model)):
        which = ", ".join(f"body {i + 1}" for i in free)
        return ChainCost(
            OUT_OF_REACH_SECONDS,
            f"a chain of {n} bodies in space where {which} turns freely about several axes (other than a sphere "
            "hinged at its centre), or about a line that is no axis of symmetry of its own (the chain's moments making "
            "a torque vanish): its families of equilibria are not described",
        )
    if engine == "none":
        return ChainCost(OUT_OF_REACH_SECONDS, f"a chain of {n} bodies in space ({6 * n} unknowns)")
    unknowns = 2 * n if model.planar else 6 * n
    return ChainCost(
        OUT_OF_REACH_SECONDS,
        f"a chain of {n} bodies with a body that turns freely ({unknowns} unknowns): its equilibria are families, "
        "solved on a gauge slice; the whole ideal over Q is out of reach here, and continuation keeps the slice's "
        "generic start only for two spatial bodies of which one turns freely, and for three of which one or two "
        "turn freely",
    )


def _strata_cost(model: ChainModel) -> ChainCost:
    """The two-body engine's own estimate where the chain is seed 001's geometry as it stands."""
    from mechanics.chain.seed import seed_two_body
    from mechanics.core.geometry.parameters import two_body_coefficients
    from mechanics.two_body.cost import solve_cost

    bodies = seed_two_body(model)
    if bodies is None:
        return ChainCost(
            STRATA_TWO_SECONDS, "two bodies with hinges on principal axes, axes relabelled (12 unknowns)"
        )
    cost = solve_cost(two_body_coefficients(*bodies))
    return ChainCost(cost.seconds, f"two bodies with hinges on their principal x axes: {cost.case}")
