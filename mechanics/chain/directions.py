"""A chain whose every body turns freely about its own axis: the chain is its axes' directions.

Let each body i of a spatial chain be symmetric about the line along u_i with its hinge points on it (a frame axis,
mechanics.chain.model.free_axes, or a tilted one, `tilted_axis`: a cube or a sphere hinged off its centre, a boom
hinged on its axis): J_i = mu_i I + (lambda_i - mu_i) u_i u_i^T / c_i with c_i = u_i . u_i, prev_i = beta_i u_i and
next_i = alpha_i u_i. With e_i = R_i u_i (the axis in orbital axes, |e_i|^2 = c_i), R_i J_i R_i^T = mu_i I +
(lambda_i - mu_i) e_i e_i^T / c_i and R_i next_i = alpha_i e_i, so SPEC.md's V is a quadratic polynomial in
e = (e_1, ..., e_n) with rational coefficients (`direction_potential`):

    V(e) = sum_i (lambda_i - mu_i) (3 e_iZ^2 - e_iY^2) / c_i + sum_i m_i (r_iY^2 - 3 r_iZ^2) + const,
    p_1 = 0,  p_(i+1) = p_i + alpha_i e_i - beta_(i+1) e_(i+1),  r_i = p_i - sum_k m_k p_k / sum_k m_k.

(R_1, ..., R_n) is an equilibrium iff e is a critical point of V on the product of the spheres |e_i|^2 = c_i: each
body's torque about u_i vanishes identically, its other two components are V's derivatives along its sphere. So
the equilibria are the critical points of V(e), grad_i V = 2 nu_i e_i, |e_i|^2 = c_i: 4n equations in e and the
multipliers nu (`direction_system`), solved branch by branch at the orbital velocity, each branch by the whole ideal
over Q (mechanics.chain.velocity_split: certified, complete by the degrees). Each real critical point is a family of dimension n, every body turning about its axis: listed by one
member, R_i = E_i U_i^T, U_i the frame (u_i, w1_i, w2_i) normalised (mechanics.chain.model.slice_normals) and E_i an
orthonormal frame whose first column is e_i / |e_i|, both in ball arithmetic; judged there with every turn
Routh-reduced (mechanics.chain.families). Every member is checked against the chain's own equations before the
answer leaves.

Before (session 24): two such bodies hinged off their frames' axes (two cubes hinged at an edge, a cube bus with a
boom on its axis) went to the whole ideal of the gauge slice, out of reach: 413.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np
from flint import arb, ctx

from groebner import CertifiedPoint, Component, System
from groebner.symmetry import is_symmetry
from mechanics.chain.model import (
    ChainEquilibria,
    ChainEquilibrium,
    ChainModel,
    Vector,
    axis_moments,
    chain_system,
    dot,
    equilibrium_of,
    free_axes,
    slice_normals,
    symmetry_axis,
    tilted_axes,
    vector_text,
    verify,
)
from mechanics.chain.symmetry import sign_symmetries
from mechanics.chain.velocity_split import solve_by_velocity, velocity_rows

if TYPE_CHECKING:  # sympy only where the exact system is derived: 0.2 s of a cold `orbeq call`
    import sympy as sp

AXIS = (
    (Fraction(1), Fraction(0), Fraction(0)),
    (Fraction(0), Fraction(1), Fraction(0)),
    (Fraction(0), Fraction(0), Fraction(1)),
)


def axes_of(model: ChainModel) -> list[Vector] | None:
    """Each body's axis u_i (a frame axis e_k, or its tilted axis), when every body of the spatial chain turns
    freely about one; else None."""
    if model.planar:
        return None
    frame, tilted = free_axes(model), tilted_axes(model)
    out: list[Vector] = []
    for body, k, u in zip(model.bodies, frame, tilted):
        if k is not None and symmetry_axis(body) == k:  # symmetric about e_k, its hinge points on it
            out.append(AXIS[k])
        elif k is None and u is not None:
            out.append(u)
        else:
            return None
    return out


def along(v: Vector | None, u: Vector) -> Fraction:
    """t with v = t u (a hinge point on the axis; 0 for none)."""
    return Fraction(0) if v is None else dot(v, u) / dot(u, u)


def direction_potential(model: ChainModel, axes: list[Vector], e: list[sp.Matrix]) -> sp.Expr:
    """V(e) of the module docstring, up to a constant (e_i: 3 x 1 in orbital X, Y, Z)."""
    import sympy as sp

    n = model.n
    p = [sp.zeros(3, 1)]
    for i in range(n - 1):
        a = along(model.bodies[i].next, axes[i])
        b = along(model.bodies[i + 1].prev, axes[i + 1])
        p.append(p[-1] + sp.Rational(a) * e[i] - sp.Rational(b) * e[i + 1])
    masses = [sp.Rational(b.mass) for b in model.bodies]
    mean = sum((m * q for m, q in zip(masses, p)), sp.zeros(3, 1)) / sum(masses)
    V = sp.Integer(0)
    for i, (body, u) in enumerate(zip(model.bodies, axes)):
        lam, mu = axis_moments(body.inertia, u)
        V += sp.Rational((lam - mu) / dot(u, u)) * (3 * e[i][2] ** 2 - e[i][1] ** 2)
        r = p[i] - mean
        V += masses[i] * (r[1] ** 2 - 3 * r[2] ** 2)
    return sp.expand(V)


def direction_names(n: int) -> list[str]:
    """e_i's components and the multipliers: e1X, e1Y, e1Z, ..., nu1, ..."""
    return [f"e{i + 1}{c}" for i in range(n) for c in "XYZ"] + [f"nu{i + 1}" for i in range(n)]


def direction_system(model: ChainModel, axes: list[Vector]) -> System:
    """grad_i V = 2 nu_i e_i and |e_i|^2 = c_i (module docstring): 4n equations in 4n unknowns over Q."""
    import sympy as sp

    n = model.n
    names = direction_names(n)
    syms = sp.symbols(names)
    e = [sp.Matrix(syms[3 * i : 3 * i + 3]) for i in range(n)]
    nu = syms[3 * n :]
    V = direction_potential(model, axes, e)
    eqs = []
    for i in range(n):
        eqs += [sp.diff(V, x) - 2 * nu[i] * x for x in e[i]]
        eqs.append((e[i].T * e[i])[0] - sp.Rational(dot(axes[i], axes[i])))
    return System.from_sympy(eqs, syms)


def critical_balls(p: CertifiedPoint) -> list[arb]:
    """The critical point's coordinates as balls: its certified box, exactly 0 where the point is proven to have a
    zero coordinate (a sign symmetry negating it maps the box, hence its one solution, to itself). Three free bodies:
    16 of 92 families undetermined, 20 from the boxes alone."""
    return [arb(0) if j in p.zeros else arb(z.real, r) for j, (z, r) in enumerate(zip(p.midpoint, p.radius))]


def _frame(u: Vector) -> list[list[arb]]:
    """(u, w1, w2) normalised, as columns (slice_normals: an orthogonal right-handed triple)."""
    cols = [u, *slice_normals(u)]
    out = []
    for v in cols:
        s = arb(dot(v, v).numerator) / arb(dot(v, v).denominator)
        out.append([arb(Fraction(c).numerator) / arb(Fraction(c).denominator) / s.sqrt() for c in v])
    return out


def ball_cross(a: list[arb], b: list[arb]) -> list[arb]:
    """a x b for balls (model.cross is over Q)."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def member_rotation(e: list[arb], u: Vector) -> list[list[arb]]:
    """R = E U^T with R u = e: E = (e / |e|, f, e / |e| x f), f = e x a normalised for the frame axis a least
    along e (module docstring)."""
    size = sum((x * x for x in e), arb(0)).sqrt()
    eh = [x / size for x in e]
    k = min(range(3), key=lambda i: abs(float(eh[i].mid())))
    a = [arb(int(i == k)) for i in range(3)]
    f = ball_cross(eh, a)
    fs = sum((x * x for x in f), arb(0)).sqrt()
    f = [x / fs for x in f]
    E = [eh, f, ball_cross(eh, f)]  # columns
    U = _frame(u)
    return [[sum((E[c][r] * U[c][s] for c in range(3)), arb(0)) for s in range(3)] for r in range(3)]


def member_point(es: list[list[arb]], axes: list[Vector]) -> CertifiedPoint:
    """The chain's point (rows 2 and 3 of each R_i) of the member through the critical point e, with radii that
    hold each ball (its radius and the rounding of its midpoint to a double)."""
    mids: list[complex] = []
    rads: list[float] = []
    for e, u in zip(es, axes):
        R = member_rotation(e, u)
        for row in R[1:]:
            for x in row:
                m = float(x.mid())
                mids.append(complex(m))
                rads.append(float(x.rad()) + abs(m) * 2.0**-52 + 2.0**-1074)
    return CertifiedPoint(tuple(mids), tuple(rads), True)


def _dyadic(x: arb) -> Fraction | None:
    """A simple rational with a power-of-two denominator inside the ball (exact as a double), or None."""
    q = Fraction(float(x.mid())).limit_denominator(1024)
    if q.denominator & (q.denominator - 1):
        return None
    return q if x.contains(arb(q.numerator) / q.denominator) else None


def _value(f, x: list[Fraction]) -> Fraction:
    return sum((c * np.prod([v**k for v, k in zip(x, m)]) for m, c in f.terms), Fraction(0))


def exact_member(
    system: System, point: CertifiedPoint, e: CertifiedPoint, axes: list[Vector]
) -> CertifiedPoint:
    """The member with radius 0 when a dyadic rational point in its balls (the signed permutations) satisfies the
    chain's equations exactly and its axes R_i u_i lie in the critical point's box (so it is on that family: the box
    holds one critical point); else the member as given. Exact members get exact verdicts (the pencil's spectrum
    decided exactly, where balls leave a double eigenvalue undecided)."""
    snapped = [_dyadic(arb(v.real, r)) for v, r in zip(point.midpoint, point.radius)]
    if any(q is None for q in snapped):
        return point
    x = [q for q in snapped if q is not None]
    if any(_value(f, x) != 0 for f in system.equations):
        return point
    for i, u in enumerate(axes):
        y, z = x[6 * i : 6 * i + 3], x[6 * i + 3 : 6 * i + 6]
        rows = [[y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]], y, z]
        for k, row in enumerate(rows):
            if not abs(float(dot(row, u)) - e.midpoint[3 * i + k].real) <= e.radius[3 * i + k]:
                return point
    return CertifiedPoint(tuple(complex(float(q)) for q in x), (0.0,) * len(x), True)


def turns_text(axes: list[Vector]) -> str:
    return "turns of " + " and of ".join(
        f"body {i + 1} about its axis {vector_text(u)}" for i, u in enumerate(axes)
    )


def direction_note(axes: list[Vector]) -> str:
    return (
        "every body turns freely about its own axis ("
        + "; ".join(f"body {i + 1} about {vector_text(u)}" for i, u in enumerate(axes))
        + "): the chain's potential is a quadratic polynomial in the axes' directions e_i = R_i u_i, and its "
        "equilibria are the critical points of V(e) on the spheres |e_i|^2 = u_i . u_i, solved exactly "
        "(mechanics.chain.directions); each real one is a family of dimension "
        f"{len(axes)} (every body turning about its axis), listed by one member; `complex_count` and the "
        "certificate count the critical points (e, nu), complex ones included"
    )


def proof_note(result) -> tuple[str, ...]:
    """What the critical points' count proves: every family listed when their system's solutions are complete."""
    if not result.complete:
        return ()
    degree = "" if result.degree is None else f"has degree {result.degree} and "
    return (
        f"every family is listed (proven): the critical points' system {degree}all {result.complex_count} of its "
        "solutions are certified, each real one a family here; `complete` stays false only because the equilibria "
        "are not finitely many",
    )


ORBITAL_TURNS = ((-1, -1, 1), (-1, 1, -1), (1, -1, -1))
"""The rotations by pi about the orbital Z, Y and X axes, as the signs they put on an axis' X, Y, Z components."""


def turns_are_symmetries(reduced: System, n: int) -> bool:
    """Each of ORBITAL_TURNS (on every axis' components, the multipliers kept) maps direction_system's equations to
    plus or minus themselves: checked exactly (SPEC's V is a polynomial in the products e_iY e_jY and e_iZ e_jZ with
    no X term, so it holds, but the orbits rest on it)."""
    return all(is_symmetry(reduced, tuple(signs) * n + (1,) * n) for signs in ORBITAL_TURNS)


def orbital_orbits(axes: list[list[list[arb]]]) -> tuple[int, ...]:
    """The orbit of each critical point's axes (balls e_1..e_n) under ORBITAL_TURNS, for a complete list of the
    critical points of V(e) whose turns are its symmetries (`turns_are_symmetries`): each turn maps a critical point
    onto one, which is listed, so its box meets the turned box. A point whose turned box meets exactly one listed box
    is joined to it; otherwise it is left in its own orbit (never a wrong join)."""
    parent = list(range(len(axes)))

    def root(k: int) -> int:
        while parent[k] != k:
            k = parent[k]
        return k

    for k, es in enumerate(axes):
        for signs in ORBITAL_TURNS:
            turned = [[s * x for s, x in zip(signs, e)] for e in es]
            hits = [
                j
                for j, other in enumerate(axes)
                if all(a.overlaps(b) for e, f in zip(turned, other) for a, b in zip(e, f))
            ]
            if len(hits) == 1:
                parent[root(hits[0])] = root(k)
    return tuple(root(k) for k in range(len(axes)))


def solve_directions(model: ChainModel, progress: Callable[[float], None] | None = None) -> ChainEquilibria:
    """Every equilibrium of a chain whose bodies all turn freely about their axes, as families through the critical
    points of V(e) (module docstring)."""
    axes = axes_of(model)
    if axes is None:
        raise ValueError("not every body of the chain turns freely about an axis of its own")
    reduced = direction_system(model, axes)
    if not velocity_rows(reduced, model.n):
        raise ArithmeticError("V depends on an axis' component along the orbital velocity: not SPEC.md's V")
    result = solve_by_velocity(reduced, model.n, progress)
    n = model.n
    own = chain_system(model)  # the chain's own equations: the members are checked on them
    members: list[ChainEquilibrium] = []
    directions: list[list[list[arb]]] = []
    with ctx.workprec(128):
        for p in result.real:
            balls = critical_balls(p)
            es = [balls[3 * i : 3 * i + 3] for i in range(n)]
            directions.append(es)
            members.append(equilibrium_of(model, exact_member(own, member_point(es, axes), p, axes)))
    verify(own, members)
    turns = turns_text(axes)
    families = [
        Component(
            dimension=n,
            equations=(f"{turns} through the member given",),
            real_sample=tuple(float(v) for R in e.matrices for v in np.asarray(R).ravel()),
        )
        for e in members
    ] + [
        Component(
            dimension=c.dimension + n,
            equations=("the axes' directions e_i = R_i u_i on", *c.equations, turns),
            zero_variables=c.zero_variables,
        )
        for c in result.components
    ]
    system = chain_system(model, gauge=True)
    sym = sign_symmetries(system)
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=(),
        complete=False,
        complex_count=result.complex_count,
        degree=result.degree,
        families=tuple(families),
        symmetries=sym,
        notes=(direction_note(axes), *proof_note(result), *result.notes, sym.describe()),
        isolated_complete=result.every_isolated_listed,
        family_members=tuple(members),
        method="basis",
        member_orbits=orbital_orbits(directions)
        if result.every_isolated_listed and turns_are_symmetries(reduced, n)
        else (),
    )
