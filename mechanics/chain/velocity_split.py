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
in 12 unknowns ran FLINT's Buchberger out of 2 GiB at every random design tried (session 25). Four: 6^4 = 1 296
points, 3.4-4.1 s; the branch with every axis across the velocity, out of the bases' reach, is 2n quadrics in the
axes' Y and Z components once nu is eliminated (`across_quadrics`), solved by a total-degree homotopy (4^n paths:
Bezout's count, so 4^n certified points are all of them) and lifted back (`solve_across`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction
from itertools import product

import numpy as np

from groebner import Component, System
from groebner.certify import CertifiedPoint, krawczyk
from groebner.evaluate import CompiledSystem, newton
from groebner.invariants import check
from groebner.numeric import stabilizer_zeros
from groebner.orbits import orbits
from groebner.solutions import Solutions, ordered
from groebner.solver import solve
from groebner.symmetry import SignGroup
from groebner.system import Polynomial
from homotopy.certification import tightened
from homotopy.solve import solve_total_degree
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


HOMOTOPY_FROM = 4
"""From this many bodies the branch with every axis across the velocity is solved as `across_quadrics` by a
total-degree homotopy: for four, its whole ideal did not finish in 10 minutes (nor with nu eliminated), its 256 paths
take 0.5 s; for three the exact branch (64 points, 0.1-0.3 s) stays."""
KRAWCZYK_RADII = (1e-12, 1e-10, 1e-8)
"""The radii tried, times 1 + |x|, to certify a lifted point of `across_quadrics` on its branch's square system."""

Terms = dict[tuple[int, ...], Fraction]


def _shifted(f: Terms, j: int) -> Terms:
    """x_j f."""
    return {tuple(e + (v == j) for v, e in enumerate(m)): c for m, c in f.items()}


def _minus(f: Terms, g: Terms) -> Terms:
    out = dict(f)
    for m, c in g.items():
        out[m] = out.get(m, Fraction(0)) - c
    return {m: c for m, c in out.items() if c}


def across_quadrics(system: System, n: int) -> tuple[System, list[Terms], list[Fraction]]:
    """The branch with every axis across the velocity in y_i = e_iY and z_i = e_iZ alone: y_i G_iZ - z_i G_iY = 0
    and y_i^2 + z_i^2 = c_i, G_i = grad_i V (direction_system's Y and Z rows without their -2 nu_i terms: V sees no X
    and no nu). 2n quadrics, so at most 4^n solutions (Bezout), one to one with the branch's: e_iX = 0 and
    nu_i = (y_i G_iY + z_i G_iZ) / (2 c_i) solve its rows. Also the G's (in all the unknowns) and the c's, for the lift."""
    k = system.nvars
    grads: list[Terms] = []
    radii, equations = [], []
    keep = [j for i in range(n) for j in (_x(i) + 1, _x(i) + 2)]
    for i in range(n):
        gy, gz = ({m: c for m, c in system.equations[4 * i + r].terms if not m[_nu(i, n)]} for r in (1, 2))
        sphere = {
            m: c for m, c in system.equations[4 * i + 3].terms if not m[_x(i)]
        }  # e_iX = 0 on the branch
        grads += [gy, gz]
        radii.append(-sphere.get((0,) * k, Fraction(0)))
        for f in (_minus(_shifted(gz, _x(i) + 1), _shifted(gy, _x(i) + 2)), sphere):
            if any(e and v not in keep for m in f for v, e in enumerate(m)):
                raise ArithmeticError("a gradient of V with an X or nu term: not SPEC.md's V")
            equations.append(Polynomial.from_terms({tuple(m[v] for v in keep): c for m, c in f.items()}))
    names = tuple(system.variables[j] for j in keep)
    return System(names, tuple(equations)), grads, radii


def _value(f: Terms, x: np.ndarray) -> complex:
    return complex(sum(float(c) * np.prod([x[v] ** e for v, e in enumerate(m) if e]) for m, c in f.items()))


def _lifted(p: CertifiedPoint, n: int, grads: list[Terms], radii: list[Fraction], k: int) -> np.ndarray:
    """A solution of `across_quadrics` in the branch's unknowns: e_iX = 0, nu_i = (y_i G_iY + z_i G_iZ) / (2 c_i)."""
    x = np.zeros(k, dtype=complex)
    for i in range(n):
        x[_x(i) + 1], x[_x(i) + 2] = p.midpoint[2 * i], p.midpoint[2 * i + 1]
    for i in range(n):
        y, z = x[_x(i) + 1], x[_x(i) + 2]
        x[_nu(i, n)] = (y * _value(grads[2 * i], x) + z * _value(grads[2 * i + 1], x)) / (2 * float(radii[i]))
    return x


def solve_across(system: System, n: int) -> Solutions:
    """The branch with every axis across the velocity by `across_quadrics` and homotopy.solve_total_degree (complete
    when all 4^n are certified), each solution lifted to the branch's unknowns, refined there by Newton's method and
    certified by Krawczyk, with the coordinates a sign symmetry nearly fixes at 0 (groebner.numeric.stabilizer_zeros)."""
    part = branch_system(system, n, (True,) * n)
    reduced, grads, radii = across_quadrics(system, n)
    r = solve_total_degree(reduced)
    compiled = CompiledSystem.of(part)
    group = SignGroup.generated_by(part, list(sign_symmetries(part).generators))
    points: list[CertifiedPoint] = []
    for p in r.points:
        x = newton(compiled, _lifted(p, n, grads, radii, system.nvars))
        scale = 1 + float(np.max(np.abs(x)))
        zeros = stabilizer_zeros(x, group)  # at 0 the box is that symmetry's own: proven 0
        x[list(zeros)] = 0
        start = x.real if p.real else x
        cert = next(
            (c for rad in KRAWCZYK_RADII if (c := krawczyk(compiled, start, rad * scale)) is not None), None
        )
        if cert is not None:
            points.append(replace(cert, zeros=zeros))
    complete = r.complete and len(points) == len(r.points)
    notes = (
        f"every axis across the velocity: {len(points)} of Bezout's {4**n} solutions of {2 * n} quadrics in the axes' "
        "Y and Z components certified, then certified again on the branch's own system",
    )
    return Solutions(part.variables, tuple(points), 4**n if complete else None, complete, notes=notes)


def _zero(p: CertifiedPoint, j: int) -> bool | None:
    """Whether coordinate j of the point is 0: proven so, proven not, or None (its box meets 0 undecided)."""
    if j in p.zeros or (p.midpoint[j] == 0 and p.radius[j] == 0):
        return True
    return None if abs(p.midpoint[j]) <= p.radius[j] else False


def _meet(p: CertifiedPoint, q: CertifiedPoint) -> bool:
    """Whether two certified boxes meet (each coordinate's real and imaginary intervals overlap)."""
    return all(
        abs(a.real - b.real) <= r + s and abs(a.imag - b.imag) <= r + s
        for a, b, r, s in zip(p.midpoint, q.midpoint, p.radius, q.radius)
    )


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
    said: tuple[str, ...] = ()  # the homotopy branch's account of its count, and why a branch is not complete
    branches = list(product((False, True), repeat=n))
    for b, across in enumerate(branches):
        part = branch_system(system, n, across)
        if n >= HOMOTOPY_FROM and all(across):
            r = solve_across(system, n)
            said += r.notes
        else:
            r = solve(part, symmetries=list(sign_symmetries(part).generators))
        if (
            r.every_isolated_listed
        ):  # boxes doubles certified only wide (ill-conditioned points: their members'
            # verdicts stayed undetermined) shrunk at 128 bits on the branch's own system
            r = replace(r, points=tuple(tightened(part, r.points)))
        earlier = len(points)  # the branches with fewer bodies across come first (False < True)
        for p in r.points:
            on_smaller = [_zero(p, _nu(i, n)) for i in range(n) if across[i]]
            if any(z is True for z in on_smaller):
                degree = None  # on a branch with fewer bodies across: listed there
                continue
            q = _with_zeros(p, [_x(i) if a else _nu(i, n) for i, a in enumerate(across)])
            if any(z is None for z in on_smaller):
                # maybe on a branch with fewer bodies across: if so, in a box listed there (those branches hold all
                # their solutions when complete), so a box that meets none is a point of this branch only
                if any(_meet(q, o) for o in points[:earlier]):
                    degree, doubt = None, doubt + 1  # listed once, from there; not proven the same point
                    continue
                doubt += not complete  # an earlier branch incomplete: not excluded
            points.append(q)
        components += r.components
        if not r.every_isolated_listed:
            across_bodies = ", ".join(str(i + 1) for i, a in enumerate(across) if a) or "none"
            said += (
                f"the branch with bodies {across_bodies} across the velocity is not complete: {'; '.join(r.notes)}",
            )
        complete = complete and r.complete
        listed = listed and r.every_isolated_listed
        degree = None if degree is None or r.degree is None else degree + r.degree
        progress((b + 1) / len(branches))
    notes = [
        f"the critical points by the axes across the orbital velocity: {len(branches)} branches (each body's axis "
        "across it, or its multiplier 0), each solved by the whole ideal"
        + (" but the one with every axis across it (below)" if n >= HOMOTOPY_FROM else ""),
        *said,
    ]
    if doubt:
        notes.append(
            f"{doubt} points may lie on two branches (a multiplier's box meets 0 and the point's box one listed on "
            "the other): each listed once, and the listing is not claimed complete"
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
