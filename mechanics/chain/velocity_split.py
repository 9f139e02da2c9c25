"""The critical points of V(e) split body by body at the orbital velocity (for mechanics.chain.directions).

SPEC.md's V sees the orbit normal Y and the radial Z, never the velocity X: in the axes' directions e_i the X row of
grad_i V = 2 nu_i e_i reads -2 nu_i e_iX = 0. At every critical point each body has its axis across the velocity
(e_iX = 0) or its multiplier nu_i = 0. For a subset S of the bodies, the square system with that row replaced by
e_iX (i in S) or by nu_i (i not in S) is a branch: its solutions are critical points (each replacement divides
-2 nu_i e_iX), and the 2^n branches hold them all. Each branch is solved by the whole ideal (groebner.solve) and its
solutions are certified on its own square system. A point lies on two branches only where e_iX = nu_i = 0 for some
i in S: it is listed on the branch without i (nu_i = 0 there by its equation), and where a ball does not decide
whether nu_i is 0 the listing is not claimed complete.

Three bodies in general position: branches of degree 8 to 64, 216 points in all, 0.3-0.5 s, where the whole ideal
in 12 unknowns ran FLINT's Buchberger out of 2 GiB at every random design tried (session 25).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction
from itertools import product

from groebner import Component, System
from groebner.certify import CertifiedPoint
from groebner.invariants import check
from groebner.orbits import orbits
from groebner.solutions import Solutions, ordered
from groebner.solver import solve
from groebner.symmetry import SignGroup
from groebner.system import Polynomial
from mechanics.chain.symmetry import sign_symmetries

Branch = tuple[bool, ...]
"""Per body: True when its axis is across the velocity (e_iX = 0), False when its multiplier nu_i is 0."""


def _x(i: int) -> int:
    """The index of e_iX among direction_names' unknowns (e1X, e1Y, e1Z, e2X, ..., nu1, ...)."""
    return 3 * i


def _nu(i: int, n: int) -> int:
    return 3 * n + i


def _monomial(k: int, *indices: int) -> tuple[int, ...]:
    return tuple(sum(1 for j in indices if j == v) for v in range(k))


def velocity_rows(system: System, n: int) -> bool:
    """True when each body's X row of direction_system (its equation 4i) is exactly -2 nu_i e_iX."""
    k = system.nvars
    return len(system.equations) == 4 * n and all(
        system.equations[4 * i] == Polynomial.from_terms({_monomial(k, _x(i), _nu(i, n)): Fraction(-2)})
        for i in range(n)
    )


def branch_system(system: System, n: int, across: Branch) -> System:
    """The branch `across` (module docstring): body i's X row replaced by e_iX or by nu_i."""
    k = system.nvars
    equations = list(system.equations)
    for i, a in enumerate(across):
        equations[4 * i] = Polynomial.from_terms({_monomial(k, _x(i) if a else _nu(i, n)): Fraction(1)})
    return System(system.variables, tuple(equations))


def _zero(p: CertifiedPoint, j: int) -> bool | None:
    """Whether coordinate j of the point is 0: proven so, proven not, or None (its box meets 0 undecided)."""
    if j in p.zeros or (p.midpoint[j] == 0 and p.radius[j] == 0):
        return True
    return None if abs(p.midpoint[j]) <= p.radius[j] else False


def _with_zeros(p: CertifiedPoint, forced: list[int]) -> CertifiedPoint:
    """The point with the coordinates its branch's equations make 0 exactly 0 (midpoint and radius): the box still
    holds the solution, and the sign symmetries that negate them fix it (its stabilizer, groebner.invariants)."""
    mid, rad = list(p.midpoint), list(p.radius)
    for j in forced:
        mid[j], rad[j] = 0j, 0.0
    return replace(p, midpoint=tuple(mid), radius=tuple(rad), zeros=tuple(sorted(set(p.zeros) | set(forced))))


def solve_by_velocity(system: System, n: int, progress: Callable[[float], None] | None = None) -> Solutions:
    """Every critical point of direction_system by its 2^n branches (module docstring), as one Solutions checked
    against its invariants (groebner.invariants): without families, its orbits under the whole system's sign group."""
    progress = progress or (lambda f: None)
    points: list[CertifiedPoint] = []
    components: list[Component] = []
    degree: int | None = 0
    complete, listed, doubt = True, True, 0
    branches = list(product((False, True), repeat=n))
    for b, across in enumerate(branches):
        part = branch_system(system, n, across)
        r = solve(part, symmetries=list(sign_symmetries(part).generators))
        for p in r.points:
            on_smaller = [_zero(p, _nu(i, n)) for i in range(n) if across[i]]
            if any(z is True for z in on_smaller):
                degree = None  # on a branch with fewer bodies across: listed there
                continue
            doubt += any(z is None for z in on_smaller)
            points.append(_with_zeros(p, [_x(i) if a else _nu(i, n) for i, a in enumerate(across)]))
        components += r.components
        complete = complete and r.complete
        listed = listed and r.every_isolated_listed
        degree = None if degree is None or r.degree is None else degree + r.degree
        progress((b + 1) / len(branches))
    notes = [
        f"the critical points by the axes across the orbital velocity: {len(branches)} branches (each body's axis "
        "across it, or its multiplier 0), each solved by the whole ideal"
    ]
    if doubt:
        notes.append(
            f"{doubt} points may lie on two branches (a multiplier's box meets 0): the listing is not claimed complete"
        )
    # beside families the points are not whole orbits (groebner.branches), so their orbits are not checked then
    group = None
    if not components:
        group = SignGroup.generated_by(system, list(sign_symmetries(system).generators))
        points = [replace(p, orbit=k) for p, k in zip(points, orbits(points, group) if points else [])]
    result = Solutions(
        system.variables,
        tuple(ordered(points)),
        degree if complete and not doubt else None,
        complete and not doubt,
        components=tuple(components),
        notes=tuple(notes),
        isolated_complete=listed and not doubt,
    )
    check(result, group, tight=False)
    return result
