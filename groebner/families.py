"""Isolated points told from families: a point listed by a finite stratum is isolated, a family member, or undecided.

The test is exact (groebner.isolated): a point is a member when it lies on the closure of a family stratum with
fewer zeros than its own, and isolated when its Jacobian is nonsingular or it is off every such closure.

A point p of the stratum Z is tested against the family stratum S (S inside Z) on V(I_S : x_v^oo) for one v in
Z - S, x_v(p) = 0 (groebner.isolated.closure with near = (v,)), not on the closure itself (I_S saturated by every
coordinate off S): that variety is the closure of V(I_S) minus V(x_v), which holds the closure of the stratum S.
On it, p is a limit of solutions with x_v != 0, other than p: not isolated, a member (CLO 4.4, Theorem 10). Off it,
p is off the closure of the stratum S. One saturation step instead of one per coordinate off S, and the step is
shared by every stratum Z with the same v: v is the one of Z - S that most strata could share.

When the closure's equations lie in the ideal of Z's quotient system (normal forms 0, CLO 2.6) every point of Z is
on it without counting V(J_Z + C); strata whose points are all members so are found before groebner.stratified
tightens balls (`proven_members`), since no tightening proves a member simple.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Iterable, Sequence

import flint

from groebner.basis import groebner_basis
from groebner.exact import ExactPoint
from groebner.isolated import closure, excluded, located
from groebner.quotient import F2Vector, Quotient, invariant_coordinates, quotient
from groebner.strata import Stratum, renamed_pattern, stratum_system
from groebner.symmetry import Permutation, permuted
from groebner.system import Polynomial, System, integer_primitive, restricted


def isolated_beside_families(
    system,
    strata,
    points,
    exact,
    where,
    orbit,
    simple,
    doubt,
    pairs=(),
    group: Sequence[F2Vector] = (),
    permutations: Sequence[Permutation] = (),
    members: frozenset[int] = frozenset(),
    closures: Closures | None = None,
) -> tuple[list[int], list[str], bool]:
    """Which listed points are proven isolated when the solution set has families, and what the answer says.

    A point whose Jacobian is nonsingular is isolated. Otherwise it must be off its own stratum's family
    pieces (groebner.isolated.separate) and off the closure of every family stratum with fewer zeros than its
    own (only those closures reach its stratum): then it is isolated; on one of them it is a family member
    (a point of a positive-dimensional set), left out; the rest are left out as undecided, and named.
    A finite stratum is tested on its orbits under the sign group `group` (respecting `pairs`), in its invariant
    coordinates (`on_closure`); the closures nearest it (most zeros, the cheapest) first, and none once every
    point of it is a member. A closure that a permutation symmetry maps one computed before onto is that one
    renamed. The strata in `members` were proven all members before (`proven_members`), and `closures` holds the
    closures computed then.
    """
    names = system.variables
    rng = random.Random(20261215)
    fam = [st for st in strata if st.dimension > 0]
    closures = {} if closures is None else closures

    def closure_of(zero, near):
        return _closure_of(system, zero, near, closures, permutations)

    status: dict[int, str] = {}  # index -> "isolated" | "member" | "undecided"
    for i in range(len(points)):
        if simple[orbit[i]]:
            status[i] = "isolated"
        elif doubt[i]:
            status[i] = "undecided"
    by_stratum: dict[int, list[int]] = {}
    for i in range(len(points)):
        if i not in status:
            by_stratum.setdefault(where[i][0], []).append(i)
    decided: dict[int, dict[int, str]] = {}  # stratum -> verdict per point index, the strata tested so far
    shared = _shared(strata, fam, by_stratum)
    for s, indices in by_stratum.items():
        st = strata[s]
        if s in members:
            decided[s] = {i: "member" for i in indices}
            status.update(decided[s])
            continue
        mirrored = _mirrored_verdict(s, indices, strata, decided, permutations, exact)
        if mirrored is not None:
            status.update(mirrored)
            decided[s] = mirrored
            continue
        below = [f for f in fam if frozenset(f.zero) < frozenset(st.zero)]
        if not below:
            for i in indices:
                status[i] = "isolated"
            continue
        verdict = {i: "isolated" for i in indices}
        for f in sorted(below, key=lambda f: -len(f.zero)):
            if all(v == "member" for v in verdict.values()):
                break
            C = closure_of(f.zero, (_near(st, f, shared),))
            if st.dimension > 0:  # its points are not all known: only the balls decide
                for i in indices:
                    if not excluded(exact[i].values, C) and verdict[i] == "isolated":
                        verdict[i] = "undecided"
                continue
            on = on_closure(system, st, C, pairs, group, rng)
            for i in indices:
                v = on[where[i][1]]
                if v is True:
                    verdict[i] = "member"
                elif v is None and verdict[i] == "isolated":
                    verdict[i] = "undecided"
        status.update(verdict)
        decided[s] = verdict
    keep_ix = [i for i in range(len(points)) if status[i] == "isolated"]
    left = [i for i in range(len(points)) if status[i] == "undecided"]
    n_members = sum(1 for v in status.values() if v == "member")
    notes = [
        f"the solution set has positive-dimensional components ({len(fam)} strata by zero pattern are families)"
    ]
    if n_members:
        notes.append(
            f"{n_members} solutions of finite strata lie on the closure of a family: members, not listed"
        )
    failed = [st for st in fam if not st.separated]
    hidden = [st for st in fam if st.separated and st.hidden]
    if not left and not failed and not hidden:
        notes.append(
            "every isolated solution is listed: family strata split by factoring and their finite pieces' points "
            "separated exactly from the family pieces; points with a singular Jacobian tested exactly against the "
            "closures of the families (groebner.isolated)"
        )
    if left:
        patterns = sorted({tuple(names[j] for j in points[i].zeros) for i in left})
        notes.append(
            f"{len(left)} solutions with a singular Jacobian are not listed: not decided whether they lie on a "
            "family; their zero patterns: "
            + "; ".join(", ".join(z) + " = 0" if z else "none zero" for z in patterns)
        )
    for st in failed:
        notes.append(
            "the family stratum " + ", ".join(names[j] for j in st.zero) + " = 0 could not be split: "
            "isolated solutions inside it are not separated from its family"
        )
    for st in hidden:
        notes.append(
            f"the family stratum {_pattern(names, st.zero)} has a family piece that was not "
            "split within its bounds (groebner.equidimensional): isolated solutions hidden inside that piece, if "
            "any, are not listed"
        )
    return keep_ix, notes, not left and not failed and not hidden


def _pattern(names: tuple[str, ...], zero: tuple[int, ...]) -> str:
    """A zero pattern as the notes write it: 'a22, a32 = 0', or 'with no coordinate 0'."""
    return ", ".join(names[j] for j in zero) + " = 0" if zero else "with no coordinate 0"


Closures = dict[tuple[tuple[int, ...], tuple[int, ...]], tuple[Polynomial, ...]]
"""Closures computed so far, by (family stratum, near): see `_closure_of`."""


def _closure_of(
    system: System,
    zero: tuple[int, ...],
    near: tuple[int, ...],
    closures: Closures,
    permutations: Sequence[Permutation],
) -> tuple[Polynomial, ...]:
    """V(I_S : x_near^oo) for the family stratum S = `zero` (isolated.closure), kept in `closures`; renamed when a
    permutation symmetry maps one computed before onto it."""
    if (zero, near) not in closures:
        for perm in permutations:
            inv = tuple(sorted(range(len(perm)), key=lambda j: perm[j]))
            source = (renamed_pattern(zero, inv), renamed_pattern(near, inv))
            if source in closures:
                closures[zero, near] = tuple(permuted(f, perm) for f in closures[source])
                break
        else:
            closures[zero, near] = closure(system, zero, near)
    return closures[zero, near]


def _shared(
    strata: Sequence[Stratum], fam: Sequence[Stratum], tested: Iterable[int]
) -> Counter[tuple[tuple[int, ...], int]]:
    """(family S, v): how many of the `tested` strata may test their points on V(I_S : x_v^oo)."""
    shared: Counter[tuple[tuple[int, ...], int]] = Counter()
    for s in tested:
        for f in fam:
            if frozenset(f.zero) < frozenset(strata[s].zero):
                shared.update((f.zero, v) for v in strata[s].zero if v not in f.zero)
    return shared


def _near(st: Stratum, f: Stratum, shared: Counter[tuple[tuple[int, ...], int]]) -> int:
    """The coordinate v of st - f whose closure V(I_f : x_v^oo) most strata could share (module docstring)."""
    return max(set(st.zero) - set(f.zero), key=lambda v: (shared[f.zero, v], -v))


def proven_members(
    system: System,
    strata: Sequence[Stratum],
    candidates: Iterable[int],
    pairs: Sequence[tuple[int, int]],
    group: Sequence[F2Vector],
    permutations: Sequence[Permutation],
    closures: Closures,
) -> frozenset[int]:
    """The finite strata among `candidates` whose every point is proven a family member: every point on the
    closure nearest the stratum (the first that isolated_beside_families tests) by ideal containment (`_all_on`),
    or the image under a permutation symmetry of such a stratum (it maps V(I) onto itself, families onto families).

    A member lies on a positive-dimensional set, so its Jacobian is singular: no tightening of its balls proves it
    simple (groebner.stratified asks this before tightening). Only proofs are used: a stratum not proven stays out.
    """
    fam = [st for st in strata if st.dimension > 0]
    tested = sorted(candidates)
    shared = _shared(strata, fam, tested)
    out: set[int] = set()
    for s in tested:
        st = strata[s]
        if st.dimension > 0 or not st.points:
            continue
        if any(renamed_pattern(strata[t].zero, perm) == st.zero for t in out for perm in permutations):
            out.add(s)
            continue
        below = sorted((f for f in fam if frozenset(f.zero) < frozenset(st.zero)), key=lambda f: -len(f.zero))
        if not below:
            continue
        C = _closure_of(system, below[0].zero, (_near(st, below[0], shared),), closures, permutations)
        if _all_on(system, st, C, pairs, group):
            out.add(s)
    return frozenset(out)


def _all_on(
    system: System,
    st: Stratum,
    C: Sequence[Polynomial],
    pairs: Sequence[tuple[int, int]],
    group: Sequence[F2Vector],
) -> bool:
    """True when every point of the finite stratum st is proven to lie on V(C): C in the stratum's invariant
    coordinates lies in the ideal of its saturated quotient system (`_contained`). False proves nothing."""
    try:
        Q = quotient(system, st.zero, pairs, group)
        QC = quotient(System(system.variables, tuple(C)), st.zero, pairs, group)
    except ValueError:  # an element of C not semi-invariant under the group
        return False
    return _contained(Q, QC)


def _contained(Q: Quotient, QC: Quotient) -> bool:
    """Every equation of QC (a closure in the stratum's invariant coordinates) lies in the ideal of Q.system: then it
    vanishes at every quotient point, so every orbit, hence every point of the stratum, lies on the closure (each
    element of the closure is its quotient equation times a monomial that is a unit on the stratum's torus)."""
    gb = groebner_basis(Q.system)
    return all(gb.contains({m + (0,): c for m, c in integer_primitive(f).items()}) for f in QC.base.equations)


def _mirrored_verdict(s, members, strata, decided, permutations, exact) -> dict[int, str] | None:
    """The verdicts of stratum s's points copied from a stratum tested before that a permutation symmetry maps onto
    it, point by point (member, isolated and undecided are properties of a point that a symmetry of the system
    keeps); None unless each point is matched: the renamed balls of exactly one tested point meet its own."""
    st = strata[s]
    for perm in permutations:
        inv = sorted(range(len(perm)), key=lambda k: perm[k])
        for t, verdict in decided.items():
            if strata[t].dimension != st.dimension or renamed_pattern(strata[t].zero, perm) != st.zero:
                continue
            images = {j: [exact[j].values[k] for k in inv] for j in verdict}
            copied = {}
            for i in members:
                hits = [
                    j for j, y in images.items() if all(a.overlaps(b) for a, b in zip(exact[i].values, y))
                ]
                if len(hits) != 1:
                    break
                copied[i] = verdict[hits[0]]
            else:
                return copied
    return None


def on_closure(
    system: System,
    st: Stratum,
    C: Sequence[Polynomial],
    pairs: Sequence[tuple[int, int]],
    group: Sequence[F2Vector],
    rng: random.Random,
) -> list[bool | None]:
    """Per point of the finite stratum st, whether it lies on V(C) (groebner.isolated.located), one test per orbit.

    C is the reduced basis of a closure, an ideal the sign group maps to itself, so each of its elements is
    semi-invariant (the ideal is graded by the group's characters, and a reduced basis of a graded ideal is
    graded), and V(C) is a union of orbits. In the stratum's invariant coordinates (groebner.quotient) each orbit
    is one point: the exact count of V(J_S + C) runs on a system |H| times smaller. Without a group, or when an
    element of C is not semi-invariant, the points are tested one by one in the stratum's own coordinates.
    """
    by_orbit = _on_closure_by_orbits(system, st, C, pairs, group, rng) if group else None
    if by_orbit is not None:
        return by_orbit
    keep = [j for j in range(system.nvars) if j not in st.zero]
    base = stratum_system(system, st.zero)
    return located(base, [_in_stratum(p, keep) for p in st.points], _restricted(C, st.zero, keep), rng)


def _on_closure_by_orbits(system, st, C, pairs, group, rng) -> list[bool | None] | None:
    """on_closure in the quotient; None when C does not fit it or the points' orbits are not told apart.

    Each point's invariant coordinates (a ball holding its quotient point) must meet exactly one representative's,
    the representatives pairwise apart and len(points) / |H| of them, the number of quotient points: then they are
    all the quotient points, and each point's orbit is the one it meets."""
    try:
        Q = quotient(system, st.zero, pairs, group)
        QC = quotient(System(system.variables, tuple(C)), st.zero, pairs, group)
    except ValueError:  # an element of C not semi-invariant under the group
        return None
    if _contained(Q, QC):  # every quotient point on V(QC): the count below would find them all
        return [True] * len(st.points)
    reps: list[tuple[flint.acb, ...]] = []
    orbit_of = []
    for p in st.points:
        y = invariant_coordinates(Q, p.values)
        meets = [k for k, r in enumerate(reps) if all(a.overlaps(b) for a, b in zip(y, r))]
        if len(meets) > 1:
            return None
        if not meets:
            meets = [len(reps)]
            reps.append(y)
        orbit_of.append(meets[0])
    if len(reps) * Q.order != len(st.points):
        return None
    points = []
    for k, r in enumerate(reps):
        first = st.points[orbit_of.index(k)]
        prod = flint.acb(1)
        for v in r:
            prod *= v
        points.append(ExactPoint(r + (1 / prod,), first.multiplicity, first.real))
    other = System(Q.base.variables, QC.base.equations).with_variable("_t")
    on = located(Q.system, points, other, rng)
    return [on[k] for k in orbit_of]


def _in_stratum(p, keep: list[int]):
    """A point of a stratum in stratum_system's coordinates: its nonzero coordinates and t = 1 / their product."""
    values = [p.values[j] for j in keep]
    prod = flint.acb(1)
    for v in values:
        prod *= v
    return ExactPoint(tuple(values) + (1 / prod,), p.multiplicity, p.real)


def _restricted(C, zero, keep: list[int]) -> System:
    """Equations in all variables restricted to a stratum (x_zero = 0), in stratum_system's variables (x_keep, t)."""
    out = tuple(g for g in (restricted(f, zero, keep) for f in C) if not g.is_zero)
    return System(tuple(f"x{j}" for j in keep), out).with_variable("_t")
