"""Isolated points told from families: a point listed by a finite stratum is isolated, a family member, or undecided.

The test is exact (groebner.isolated): a point is a member when it lies on the closure of a family stratum with
fewer zeros than its own, and isolated when its Jacobian is nonsingular or it is off every such closure.
"""

from __future__ import annotations

import random

import flint

from groebner.exact import ExactPoint
from groebner.isolated import closure, excluded, located
from groebner.strata import stratum_system
from groebner.system import Polynomial, System, restricted


def isolated_beside_families(
    system, strata, points, exact, where, orbit, simple, doubt
) -> tuple[list[int], list[str], bool]:
    """Which listed points are proven isolated when the solution set has families, and what the answer says.

    A point whose Jacobian is nonsingular is isolated. Otherwise it must be off its own stratum's family
    pieces (groebner.isolated.separate) and off the closure of every family stratum with fewer zeros than its
    own (only those closures reach its stratum): then it is isolated; on one of them it is a family member
    (a point of a positive-dimensional set), left out; the rest are left out as undecided, and named.
    """
    names = system.variables
    rng = random.Random(20261215)
    fam = [st for st in strata if st.dimension > 0]
    closures: dict[tuple[int, ...], tuple[Polynomial, ...]] = {}

    def closure_of(zero):
        if zero not in closures:
            closures[zero] = closure(system, zero)
        return closures[zero]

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
    for s, members in by_stratum.items():
        st = strata[s]
        below = [f for f in fam if frozenset(f.zero) < frozenset(st.zero)]
        if not below:
            for i in members:
                status[i] = "isolated"
            continue
        verdict = {i: "isolated" for i in members}
        for f in below:
            C = closure_of(f.zero)
            if st.dimension > 0:  # its points are not all known: only the balls decide
                for i in members:
                    if not excluded(exact[i].values, C) and verdict[i] == "isolated":
                        verdict[i] = "undecided"
                continue
            base, keep = stratum_system(system, st.zero), [j for j in range(system.nvars) if j not in st.zero]
            on = located(base, [_in_stratum(p, keep) for p in st.points], _restricted(C, st.zero, keep), rng)
            for i in members:
                v = on[where[i][1]]
                if v is True:
                    verdict[i] = "member"
                elif v is None and verdict[i] == "isolated":
                    verdict[i] = "undecided"
        status.update(verdict)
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
    if not left and not failed:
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
    return keep_ix, notes, not left and not failed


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
