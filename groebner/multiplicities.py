"""Multiplicities of the orbits the Jacobian does not prove simple, and with them deg I.

Three independent proofs, tried in this order by the exact route (groebner.stratified):
1. local: each orbit's local ring at one of its points, exactly in the point's number field (groebner.multiplicity);
2. from the whole ideal's basis: deg I shared among the orbits, with lower bounds from partial ideals
   I + (x_T) (their local rings are quotients of I's);
3. by traces of multiplication matrices (groebner.traces, Stickelberger), when the bounds do not settle it.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations

from groebner.basis import QuotientTooLarge, groebner_basis
from groebner.certify import CertifiedPoint
from groebner.exact import NotZeroDimensional
from groebner.multiplicity import multiplicity
from groebner.numeric import MAX_DENSE_DEGREE
from groebner.strata import stratum_system
from groebner.system import Polynomial, System, restricted
from groebner.traces import trace_multiplicities

SERIES_ORDER = 16
"""Highest multiplicity that local_multiplicities proves (the order of its power series; corank 2 met 9)."""


def local_multiplicities(
    compiled, points, exact, unresolved
) -> tuple[list[CertifiedPoint], int, bool, list[str]] | None:
    """Every orbit's multiplicity exactly at one of its points (groebner.multiplicity: the implicit function theorem
    in the point's number field), without the whole ideal's basis; None when one is not found.

    The strata list every solution, so deg I = dim Q[x]/I is the sum of the multiplicities over them.
    """
    system = compiled.system
    members = {o: sum(1 for p in points if p.orbit == o) for o in unresolved}
    mu: dict[int, int] = {}
    for o in unresolved:
        k = next(i for i, p in enumerate(points) if p.orbit == o)
        zero = tuple(sorted(points[k].zeros))
        keep = [c for c in range(system.nvars) if c not in zero]
        try:
            found = multiplicity(stratum_system(system, zero), keep, compiled, exact[k].values, SERIES_ORDER)
        except (NotZeroDimensional, ArithmeticError):
            return None
        if found is None:
            return None
        mu[o] = found
    n_simple = sum(1 for p in points if p.multiplicity == 1)
    degree = n_simple + sum(members[o] * mu[o] for o in unresolved)
    notes = [
        _not_simple(members),
        f"deg I = {degree}: multiplicities "
        + ", ".join(f"{mu[o]} (orbit of {members[o]})" for o in unresolved)
        + ", each exact at a point of its orbit (implicit function theorem in the point's number field)",
    ]
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, p.orbit, mu.get(p.orbit, p.multiplicity))
        for p in points
    ]
    return points, degree, True, notes


def _not_simple(members: dict[int, int]) -> str:
    """The note on the orbits (orbit -> number of points) that the Jacobian does not prove simple."""
    return (
        f"{sum(members.values())} solutions in {len(members)} orbit(s) are not proven simple by the Jacobian"
    )


def basis_multiplicities(
    system, points, unresolved, in_stratum
) -> tuple[list[CertifiedPoint], int | None, bool, list[str]]:
    """deg I from the whole ideal's basis; the orbits not proven simple share what the simple ones leave.

    An orbit's points have one multiplicity (the symmetries are automorphisms); it is at least 2 when
    the Jacobian is singular, and at least the multiplicity in the stratum's ideal (a quotient of the
    local ring of I). One such orbit takes all that is left; several are determined when their lower
    bounds already add up to deg I, or else by traces (groebner.traces).
    """
    gb = groebner_basis(system)
    try:
        std = gb.standard_monomials(limit=MAX_DENSE_DEGREE)
        degree: int | None = len(std)
    except QuotientTooLarge:
        std, degree = [], None
    n_simple = sum(1 for p in points if p.multiplicity == 1)
    members = {o: sum(1 for p in points if p.orbit == o) for o in unresolved}
    notes = [_not_simple(members)]
    lower = {o: max(2, in_stratum[o]) for o in unresolved}
    if degree is not None:
        extra = degree - n_simple
        if sum(members[o] * lower[o] for o in unresolved) < extra:
            lower = _partial_lower_bounds(system, points, unresolved, members, lower, extra)
        share = None
        if degree == len(points):
            share = {o: 1 for o in unresolved}  # as many distinct solutions as deg I: every one is simple
        elif len(unresolved) == 1:
            ((o, size),) = members.items()
            share = {o: extra // size} if extra % size == 0 and extra // size >= 2 else None
        elif sum(members[o] * lower[o] for o in unresolved) == extra:
            share = dict(lower)  # each at least its lower bound, and the bounds already add up to deg I
        else:
            share = trace_multiplicities(gb, std, points, unresolved, members)
        if share is not None:
            notes.append(
                f"deg I = {degree}: multiplicities "
                + ", ".join(f"{share[o]} (orbit of {members[o]})" for o in unresolved)
            )
            points = [
                CertifiedPoint(
                    p.midpoint, p.radius, p.real, p.zeros, p.orbit, share.get(p.orbit, p.multiplicity)
                )
                for p in points
            ]
            return points, degree, True, notes
    names = system.variables
    patterns = sorted({tuple(names[i] for i in p.zeros) for p in points if p.orbit in members})
    notes.append(
        "every distinct solution is listed (exact), but the multiplicities of these orbits are not determined"
        + (f" (deg I = {degree}, {n_simple} simple)" if degree is not None else "")
        + "; their zero patterns: "
        + "; ".join(", ".join(z) + " = 0" if z else "none zero" for z in patterns)
    )
    return points, degree, False, notes


PARTIAL_FREED = 2
"""Coordinates of a zero pattern freed at most in _partial_lower_bounds (each freed one makes its basis larger)."""
PARTIAL_BASES = 128
"""And at most this many of its (small) bases per answer."""


def _partial_lower_bounds(system, points, unresolved, members, lower, extra: int) -> dict[int, int]:
    """Lower bounds mu_I(O) >= mu_{I_T}(O) from the ideals I_T = I + (x_j : j in T), T inside O's zero pattern S.

    I_T contains I, so its local ring at a point of O is a quotient of that of I: mu_{I_T} <= mu_I. Localized where
    the coordinates off S are nonzero (t prod x_N = 1), I_T's solutions are the points of the strata between T and S
    (T <= S' <= S): all of them known here. When the others are simple (mu_I = 1, so mu_{I_T} = 1) and O is the only
    orbit left, dim Q[x, t]/(I_T, t prod x_N - 1) = #others + |O| mu_{I_T}(O) gives mu_{I_T}(O) exactly.
    """
    out = dict(lower)
    tried = 0
    n = system.nvars
    patterns = {o: tuple(sorted(next(p for p in points if p.orbit == o).zeros)) for o in unresolved}
    for k in range(1, PARTIAL_FREED + 1):  # one freed coordinate for every orbit first, then two
        for o, S in patterns.items():
            N = tuple(j for j in range(n) if j not in S)
            for freed in combinations(S, k) if k <= len(S) else ():
                T = frozenset(S) - frozenset(freed)
                between = [p for p in points if T <= frozenset(p.zeros) <= frozenset(S)]
                if any(p.orbit != o and p.multiplicity != 1 for p in between):
                    continue
                if tried >= PARTIAL_BASES:
                    return out
                tried += 1
                deg = _localized_degree(system, tuple(sorted(T)), N)
                others = sum(1 for p in between if p.orbit != o)
                if deg is not None and (deg - others) % members[o] == 0:
                    out[o] = max(out[o], (deg - others) // members[o])
        if sum(members[o] * out[o] for o in unresolved) >= extra:
            break
    return out


def _localized_degree(system: System, T: tuple[int, ...], N: tuple[int, ...]) -> int | None:
    """dim Q[x, t]/(I + (x_T), t prod x_N - 1), None when not finite."""
    keep = [j for j in range(system.nvars) if j not in T]
    eqs = [g for g in (restricted(f, T, keep) for f in system.equations) if not g.is_zero]
    sat = tuple(int(j in N) for j in keep) + (1,)
    local = System(tuple(system.variables[j] for j in keep), tuple(eqs)).with_variable("_t")
    local = local.add(Polynomial.from_terms({sat: Fraction(1), (0,) * len(sat): Fraction(-1)}))
    gb = groebner_basis(local)
    if gb.is_unit:
        return 0
    if gb.dimension() != 0:
        return None
    try:
        return len(gb.standard_monomials(limit=MAX_DENSE_DEGREE))
    except QuotientTooLarge:
        return None
