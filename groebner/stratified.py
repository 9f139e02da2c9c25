"""The exact route: strata solved exactly (groebner.strata), balls tightened until the Jacobian decides, then the
families (groebner.families) and the multiplicities (groebner.multiplicities) settled.

A point is proven simple in I when the Jacobian's determinant excludes 0 in ball arithmetic; then its
multiplicity is 1. The union of the strata lists every solution, so the answer is complete by construction once
every orbit's multiplicity is known: deg I is their sum.
"""

from __future__ import annotations

import math

import flint

from groebner.certify import CertifiedPoint, from_ball, refuse_if_too_close
from groebner.decompose import Branch, describe
from groebner.evaluate import CompiledSystem
from groebner.exact import precision
from groebner.families import Closures, isolated_beside_families, proven_members
from groebner.invariants import check
from groebner.multiplicities import basis_multiplicities, local_multiplicities
from groebner.orbits import orbits
from groebner.quotient import sign_symmetries
from groebner.solutions import Component, Solutions, ordered
from groebner.strata import Stratum, renamed, renamed_pattern, solve_by_strata, solve_stratum

TARGET = 1e-30
"""Relative radius of the exact solutions' balls on the first pass."""
TIGHTER = 3
"""Passes that square the target (1e-60, 1e-120, 1e-240) for strata whose simple points the Jacobian left undecided."""


def solve_exactly(
    system, compiled, group, pairs, rng, progress, empty=frozenset(), permutations=()
) -> Solutions:
    """The exact stratified method; strata that are not finite are families, described by their equations.
    `permutations` (verified permutation symmetries) spare the strata and closures they map onto others."""
    strata = solve_by_strata(
        system,
        pairs=pairs,
        rng=rng,
        progress=lambda f: progress(0.9 * f),
        proven_empty=empty,
        permutations=permutations,
    )
    families = _families(system, strata)
    points, exact, doubt, where = _collected(strata)
    orbit = orbits(points, group) if points else []
    simple = _simple_orbits(compiled, exact, orbit, TARGET)
    target = TARGET
    sign_group = None
    members: frozenset[int] | None = None  # finite strata proven all family members: never tightened
    closures: Closures = {}
    for _ in range(TIGHTER):  # simple in its stratum, yet the Jacobian undecided: the balls are too wide
        doubtful = {
            where[i][0] for i in range(len(points)) if not simple[orbit[i]] and exact[i].multiplicity == 1
        }
        doubtful = {s for s in doubtful if strata[s].dimension == 0}
        if families and doubtful and members is None:
            sign_group = sign_group or sign_symmetries(system, pairs)
            members = proven_members(
                system,
                strata,
                _none_simple(doubtful, where, orbit, simple),
                pairs,
                sign_group,
                permutations,
                closures,
            )
        doubtful -= members or frozenset()
        if not doubtful:
            break
        target = target * target
        if sign_group is None:
            sign_group = sign_symmetries(system, pairs)
        tightened: list[int] = []
        for s in sorted(doubtful):
            strata[s] = _renamed_from(strata, s, tightened, permutations) or solve_stratum(
                system, strata[s].zero, rng, pairs, sign_group, target=target
            )
            tightened.append(s)
        points, exact, doubt, where = _collected(strata)
        orbit = orbits(points, group)
        simple = _simple_orbits(compiled, exact, orbit, target)
    refuse_if_too_close(points, [e.values for e in exact])
    notes: list[str] = [
        f"exact: {len(strata)} strata by zero pattern, each solved by a rational univariate representation"
    ]
    if empty:
        notes.append(
            f"{len(empty)} strata proven empty by eliminants of the parametric family, not solved (groebner.parametric)"
        )
    isolated_complete = None
    if families:
        if sign_group is None:
            sign_group = sign_symmetries(system, pairs)
        keep, more, isolated_complete = isolated_beside_families(
            system,
            strata,
            points,
            exact,
            where,
            orbit,
            simple,
            doubt,
            pairs,
            sign_group,
            permutations,
            members or frozenset(),
            closures,
        )
        points, orbit = [points[i] for i in keep], [orbit[i] for i in keep]
        notes += more
    unresolved = sorted({o for o in orbit if not simple[o]})
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, orbit[i], 1 if simple[orbit[i]] else None)
        for i, p in enumerate(points)
    ]
    degree: int | None = len(points)
    complete = True
    if families:
        degree, complete = None, False
    elif unresolved:
        in_stratum = {orbit[i]: e.multiplicity for i, e in enumerate(exact)}
        local = local_multiplicities(compiled, points, exact, unresolved)
        points, degree, complete, more = local or basis_multiplicities(system, points, unresolved, in_stratum)
        notes += more
    progress(1.0)
    result = Solutions(
        system.variables,
        tuple(ordered(points)),
        degree,
        complete,
        tuple(families),
        tuple(notes),
        method="strata",
        isolated_complete=isolated_complete,
    )
    check(result, group)
    return result


def _none_simple(strata: set[int], where, orbit, simple) -> set[int]:
    """The given strata none of whose points is proven simple (only those can be all family members)."""
    out = set(strata)
    for i, (s, _) in enumerate(where):
        if simple[orbit[i]]:
            out.discard(s)
    return out


def _renamed_from(strata, s, sources, permutations) -> Stratum | None:
    """Stratum s as one of `sources` renamed by a permutation symmetry mapping it onto s, if one does."""
    for t in sources:
        for perm in permutations:
            if renamed_pattern(strata[t].zero, perm) == strata[s].zero:
                return renamed(strata[t], perm)
    return None


def _families(system, strata) -> list[Component]:
    """The strata that are not finite, each a component described by its equations."""
    families = []
    for st in strata:
        if st.dimension > 0:
            nonzero = tuple(i for i in range(system.nvars) if i not in st.zero)
            families.append(
                Component(
                    st.dimension,
                    describe(system, Branch(st.zero, nonzero, None)),  # type: ignore[arg-type]
                    tuple(system.variables[i] for i in st.zero),
                )
            )
    return families


def _collected(strata):
    """The strata's points as certified boxes, their exact balls, whether undecided beside a family, and where."""
    points: list[CertifiedPoint] = []
    exact = []
    doubt: list[bool] = []
    where: list[tuple[int, int]] = []
    for s, st in enumerate(strata):
        for k, p in enumerate(st.points):
            points.append(st.boxes[k] if st.boxes else from_ball(p.values, st.zero, p.real, p.multiplicity))
            exact.append(p)
            doubt.append(bool(st.undecided and st.undecided[k]))
            where.append((s, k))
    return points, exact, doubt, where


def _simple_orbits(compiled, exact, orbit, target: float) -> dict[int, bool]:
    """Per orbit: simple in its stratum and det J excludes 0 on the balls (at a precision that keeps them)."""
    bits = max(256, int(-2 * math.log2(target)) + 64)
    simple: dict[int, bool] = {}
    for i in range(len(exact)):
        if orbit[i] not in simple:
            simple[orbit[i]] = exact[i].multiplicity == 1 and _jacobian_simple(
                compiled, exact[i].values, bits
            )
    return simple


def _jacobian_simple(compiled: CompiledSystem, values, bits: int = 256) -> bool:
    """True when det J excludes 0 at the ball: the solution is simple (multiplicity 1) in I."""
    with precision(bits):
        J = compiled.jacobian_ball(list(values), flint.acb(0))
        det = flint.acb_mat(J).det()
    return not det.contains(0)
