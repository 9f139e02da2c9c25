"""A body hinged at its centre of mass: the chain splits into that body alone and the chain without it.

Let body j of a spatial chain have every hinge point at its centre. Every hinge force on it then passes through its
centre, and its potential term 3 z J z^T - y J y^T (SPEC.md's V) depends on R_j alone, while its mass enters V only
through its centre, which is the hinge point h of its neighbour k (body j - 1, or body 2 when j is first). So
V = V_j(R_j) + V'(the others), where V_j is the rigid body's with body j's own tensor J_j (any tensor, products of
inertia included) and V' is the chain without body j in which body k carries a point mass m_j at h. Body k then has

    mass m_k + m_j,   centre c = m_j h / (m_k + m_j)   (in its frame, from its own centre),
    inertia J_k + m_k P(-c) + m_j P(h - c),   P(v) = |v|^2 I - v v^T (Huygens-Steiner),

its hinge points moved by -c; a body between two joins them at the point it sat on (the next body keeps its hinge
point there): `without_body`. The kinetic energy splits the same way (body j's centre moves with body k), so the
linearisation is block diagonal too.

The torque equations then fall apart: those of body j are the one-body chain's in its six unknowns, the others are
the shorter chain's in theirs (`solve_split` checks this exactly, equation by equation, before it uses it). The ideal
is the sum of two ideals in disjoint unknowns: its solutions are the pairs of solutions, deg I = deg I' deg I_j, and
a product of two isolating boxes isolates (the Jacobian is block diagonal: each block's proof is a proof for the
pair). A sphere (mechanics.chain.sphere) is the case J_j = A I, where the body alone turns about every axis.

Before (session 24): a body with products of inertia hinged at its centre, on a bus in general position, went to the
parameter homotopy of two bodies in general position, where the coupling -M a_1 a_2^T is 0: 576 of N = 960 certified,
384 paths lost, `complete: false`, 2 s; now 24 x 24 = 576, each factor proven by its degree, `complete: true`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import cast

import numpy as np

from groebner import CertifiedPoint, Component
from groebner.certify import Completeness
from groebner.invariants import InvariantViolated
from groebner.orbits import orbits
from groebner.symmetry import SignGroup
from groebner.system import Polynomial, System
from mechanics.chain.model import (
    ChainBody,
    ChainEquilibria,
    ChainEquilibrium,
    ChainModel,
    Tensor,
    Vector,
    at_centre,
    chain_system,
    equilibrium_of,
    turns_freely,
    variables,
)
from mechanics.chain.rigid import same_equations
from mechanics.chain.symmetry import SignSymmetries, sign_symmetries

Solver = Callable[[ChainModel, Callable[[float], None] | None], ChainEquilibria]


def hinged_at_centre(body: ChainBody) -> bool:
    """Every hinge point of the body (one at least) at its centre of mass."""
    hinges = [h for h in (body.prev, body.next) if h is not None]
    return bool(hinges) and all(at_centre(h) for h in hinges)


def centred_body(model: ChainModel) -> int | None:
    """The first body of a spatial chain of two or more hinged at its centre (`hinged_at_centre`), else None."""
    if model.planar or model.n < 2:
        return None
    return next((j for j, b in enumerate(model.bodies) if hinged_at_centre(b)), None)


def alone(body: ChainBody) -> ChainModel:
    """The body as a chain of one: its mass and tensor, no hinge (the rigid body of V_j)."""
    return ChainModel((ChainBody(body.mass, body.inertia),))


def _huygens(v: Vector) -> list[list[Fraction]]:
    """P(v) = |v|^2 I - v v^T: a unit point mass's inertia about a point at -v from it."""
    s = sum(x * x for x in v)
    return [[(s if a == b else Fraction(0)) - v[a] * v[b] for b in range(3)] for a in range(3)]


def _minus(p: Vector, c: Vector) -> Vector:
    return (p[0] - c[0], p[1] - c[1], p[2] - c[2])


def carrying(body: ChainBody, h: Vector, m: Fraction) -> tuple[ChainBody, Vector]:
    """Body k with a point mass m at its point h: the body (centre moved to c, its inertia about c, its hinge points
    from c) and c (module docstring)."""
    M = body.mass + m
    c: Vector = (m * h[0] / M, m * h[1] / M, m * h[2] / M)
    back, ahead = _huygens(c), _huygens(_minus(h, c))  # P(-c) = P(c)
    J = cast(
        Tensor,
        tuple(
            tuple(body.inertia[a][b] + body.mass * back[a][b] + m * ahead[a][b] for b in range(3))
            for a in range(3)
        ),
    )
    prev = None if body.prev is None else _minus(body.prev, c)
    nxt = None if body.next is None else _minus(body.next, c)
    return ChainBody(M, J, prev, nxt), c


def without_body(model: ChainModel, j: int) -> ChainModel:
    """The chain without its body j (hinged at its centre), its mass a point at the hinge it sat on (module
    docstring)."""
    bodies = list(model.bodies)
    gone = bodies[j]
    k = j - 1 if j > 0 else j + 1
    neighbour = bodies[k]
    h = neighbour.next if k < j else neighbour.prev
    assert h is not None
    carried, _ = carrying(neighbour, h, gone.mass)
    if j == model.n - 1:  # body j was last: body k is now
        carried = replace(carried, next=None)
    elif j == 0:  # first: body 2 is now
        carried = replace(carried, prev=None)
    bodies[k] = carried
    del bodies[j]
    return ChainModel(tuple(bodies), model.planar)


def placed(n: int, j: int) -> list[int]:
    """Where each body of the chain without body j sits in the chain of n: body r at r, or r + 1 from j on."""
    return [r + (r >= j) for r in range(n - 1)]


def embedded(f: Polynomial, where: list[int], n: int) -> Polynomial:
    """A polynomial in the six unknowns per body of a shorter chain as one in the chain of n, body r at where[r]."""
    terms = {}
    for m, c in f.terms:
        e = [0] * (6 * n)
        for r, k in enumerate(where):
            e[6 * k : 6 * k + 6] = m[6 * r : 6 * r + 6]
        terms[tuple(e)] = c
    return Polynomial.from_terms(terms)


def joined(rest: System, own: System, j: int, n: int) -> System:
    """The shorter chain's system and the body's own, in the unknowns of the chain of n (the sum of the ideals)."""
    eqs = [embedded(f, placed(n, j), n) for f in rest.equations] + [
        embedded(f, [j], n) for f in own.equations
    ]
    return System(variables(n, False), tuple(eqs))


def renaming(where: list[int], n: int) -> dict[str, str]:
    """A shorter chain's unknowns (a21, ..., b21, ...) and bodies ("body 1", ...) -> those of the chain of n, body r
    at where[r]."""
    full, own = variables(n, False), variables(len(where), False)
    names = {own[6 * r + i]: full[6 * k + i] for r, k in enumerate(where) for i in range(6)}
    return names | {f"body {r + 1}": f"body {k + 1}" for r, k in enumerate(where)}


def renamed(text: str, names: dict[str, str]) -> str:
    """Every unknown and body named in `text` by its name in the chain (all at once: none renamed twice)."""
    return re.sub(r"\b([a-f][23][123]|body \d+)\b", lambda m: names.get(m.group(0), m.group(0)), text)


def pair(p: CertifiedPoint, q: CertifiedPoint, j: int) -> CertifiedPoint:
    """The chain's point from the shorter chain's point p and the body's own q (its six unknowns at 6 j): the
    product of two isolating boxes of decoupled systems isolates (module docstring)."""
    at = 6 * j
    mult = None if p.multiplicity is None or q.multiplicity is None else p.multiplicity * q.multiplicity
    return CertifiedPoint(
        midpoint=(*p.midpoint[:at], *q.midpoint, *p.midpoint[at:]),
        radius=(*p.radius[:at], *q.radius, *p.radius[at:]),
        real=p.real and q.real,
        zeros=tuple(sorted([k + 6 * (k >= at) for k in p.zeros] + [at + k for k in q.zeros])),
        multiplicity=mult,
    )


def paired(a: Piece, b: Piece, j: int) -> CertifiedPoint | None:
    """`pair` of the pieces' points; None when either has none (a family listed by its equations)."""
    return None if a.point is None or b.point is None else pair(a.point, b.point, j)


@dataclass(frozen=True)
class Piece:
    """An equilibrium of one factor, or one of its families (with its certified member, or listed by equations)."""

    point: CertifiedPoint | None
    sample: tuple[float, ...] | None
    """Nine numbers per body: the point's matrices, or the family's real sample."""
    family: Component | None = None
    counted: bool = True
    """Among the solutions the factor's complex_count counts (a family lying in the gauge slice is not)."""


def pieces(answer: ChainEquilibria) -> list[Piece]:
    """The factor's equilibria, then its families with members (those lying in the slice last), then the others."""

    def matrices(e: ChainEquilibrium) -> tuple[float, ...]:
        return tuple(float(v) for R in e.matrices for v in np.asarray(R).ravel())

    members = answer.family_members
    out = [Piece(e.point, matrices(e)) for e in answer.equilibria]
    out += [
        Piece(e.point, f.real_sample, f, i < len(members) - answer.in_slice)
        for i, (f, e) in enumerate(zip(answer.families, members))
    ]
    return out + [Piece(None, f.real_sample, f, False) for f in answer.families[len(members) :]]


def product_family(a: Piece, b: Piece, j: int, n: int) -> Component:
    """The family of the pair (a of the chain without body j, b of body j alone; one of them a family at least)."""
    names = (renaming(placed(n, j), n), renaming([j], n))
    parts: list[str] = []
    zeros: list[str] = []
    for piece, rename, who in zip((a, b), names, ("the other bodies", f"body {j + 1}")):
        if piece.family is None:
            parts.append(f"{who} at the certified equilibrium of the member given")
            continue
        parts += [renamed(t, rename) for t in piece.family.equations]
        zeros += [rename[v] for v in piece.family.zero_variables]
    sample = (
        None if a.sample is None or b.sample is None else (*a.sample[: 9 * j], *b.sample, *a.sample[9 * j :])
    )
    dimension = sum(p.family.dimension for p in (a, b) if p.family is not None)
    return Component(dimension, tuple(parts), tuple(zeros), sample)


def bound_of(answer: ChainEquilibria) -> int | None:
    """The factor's bound N on isolated solutions: its completeness record's, else its degree."""
    return answer.degree if answer.completeness is None else answer.completeness.bound


def product_completeness(
    rest: ChainEquilibria, own: ChainEquilibria, j: int, complete: bool
) -> Completeness | None:
    """The record of the pair when a factor was solved by continuation (None: both by their degree)."""
    records = [f.completeness for f in (rest, own) if f.method == "homotopy" and f.completeness is not None]
    if not records:
        return None
    b1, b2 = bound_of(rest), bound_of(own)
    methods = [r.method for r in records]
    evidence = "; ".join(
        f"{who}: N = {bound_of(f)} ({'its degree' if f.completeness is None else f.completeness.method}"
        f"{'' if f.completeness is None else ': ' + f.completeness.evidence})"
        for f, who in ((rest, f"the chain without body {j + 1}"), (own, f"body {j + 1} alone"))
    )
    return Completeness(
        method="generic-count" if "generic-count" in methods else methods[0],
        bound=None if b1 is None or b2 is None else b1 * b2,
        certified=rest.complex_count * own.complex_count,
        proven=complete,
        evidence=f"N is the product of the decoupled factors' bounds (the solutions are the pairs): {evidence}",
    )


def split_note(j: int, n: int) -> str:
    """What the answer says of the split, and of the numbering in the notes after it."""
    return (
        f"body {j + 1} is hinged at its centre of mass: every hinge force passes through its centre, so its "
        "equations involve its own orientation alone (a rigid body with its own tensor) and the others' do not "
        f"involve it; solved as body {j + 1} alone and the chain without it, body {j + 1}'s mass a point at the "
        "hinge it sits on (mechanics.chain.centred), each equilibrium a pair of theirs (checked exactly: the "
        "equations are the two systems' own); the notes of the chain without it number its bodies in that chain"
    )


def solve_split(
    model: ChainModel, solve: Solver, progress: Callable[[float], None] | None = None
) -> ChainEquilibria | None:
    """Every equilibrium of a chain with a body hinged at its centre, as the pairs of the body's own (alone) and the
    chain's without it, both by `solve` (mechanics.chain.solve.solve_chain); None when the chain's system is not
    exactly the two systems' (then another engine answers)."""
    j = centred_body(model)
    assert j is not None
    n = model.n
    shorter, single = without_body(model, j), alone(model.bodies[j])
    system = chain_system(model, gauge=turns_freely(model))
    expected = (
        chain_system(shorter, gauge=turns_freely(shorter)),
        chain_system(single, gauge=turns_freely(single)),
    )
    if not same_equations(system, joined(*expected, j, n)):
        return None
    rest, own = solve(shorter, progress), solve(single, None)
    if (rest.system, own.system) != expected:
        return None
    A, B = pieces(rest), pieces(own)
    sym = sign_symmetries(system)
    isolated = [paired(a, b, j) for a in A for b in B if a.family is None and b.family is None]
    points = with_orbits([p for p in isolated if p is not None], system, sym)
    both = [(a, b, paired(a, b, j)) for a in A for b in B if a.family is not None or b.family is not None]
    membered = sorted(
        (t for t in both if t[2] is not None),
        key=lambda t: not (t[0].counted and t[1].counted),  # stable: those lying in the slice last
    )
    listed = [t for t in both if t[2] is None]
    complete = rest.complete and own.complete
    listed_all = lambda f: f.complete if f.isolated_complete is None else f.isolated_complete  # noqa: E731
    completeness = product_completeness(rest, own, j, complete)
    notes = [
        split_note(j, n),
        *(f"the chain without body {j + 1}: {t}" for t in rest.notes),
        *(f"body {j + 1} alone: {t}" for t in own.notes),
        sym.describe(),
    ]
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=tuple(equilibrium_of(model, p) for p in points),
        complete=complete,
        complex_count=rest.complex_count * own.complex_count,
        degree=None if rest.degree is None or own.degree is None else rest.degree * own.degree,
        families=tuple(product_family(a, b, j, n) for a, b, _ in membered + listed),
        symmetries=sym,
        notes=tuple(notes),
        isolated_complete=listed_all(rest) and listed_all(own),
        family_members=tuple(equilibrium_of(model, p) for _, _, p in membered if p is not None),
        method="basis" if completeness is None else "homotopy",
        completeness=completeness,
        in_slice=sum(1 for a, b, _ in membered if not (a.counted and b.counted)),
    )


def with_orbits(points: list[CertifiedPoint], system: System, sym: SignSymmetries) -> list[CertifiedPoint]:
    """The points with their orbits under the chain's sign group (groebner.orbits: each image matched box to box);
    every point on its own (orbit -1) when an image is not among them (a factor not complete)."""
    if not points:
        return points
    try:
        orbit = orbits(points, SignGroup.generated_by(system, list(sym.generators)))
    except InvariantViolated:
        return points
    return [replace(p, orbit=o) for p, o in zip(points, orbit)]
