"""A chain that is exactly seed 001's satellite, solved by the two-body strata engine (mechanics.two_body).

Seed 001's geometry as a chain: two bodies, spatial, principal axes (diagonal tensors), body 1's `next` = (a1, 0, 0)
and body 2's `prev` = (a2', 0, 0) on their x axes, a1, a2' nonzero. The chain's whole-ideal Groebner route
(mechanics.chain.model.solve_by_basis) runs out of memory there, while the strata engine of the same 12 quadrics answers
in well under a second; `solve_seed_chain` is that engine's answer in the chain's dataclasses.

Which a_i is which (sign conventions). Write x_i = R_i e_x for body i's x axis in orbital axes, so (x_i)_Y = x21 and
(x_i)_Z = x31 (x = a for body 1, b for body 2). The chain's recursion gives d = p_2 - p_1 = R_1 next_1 - R_2 prev_2 =
a1 x_1 - a2' x_2, and with the centre of mass at the origin r_1 = -M2 d / (M1 + M2), r_2 = M1 d / (M1 + M2), so the
orbital part of SPEC.md's chain potential (mechanics.chain.model.spec_potential) is

    sum_i m_i (r_iY^2 - 3 r_iZ^2) = M (d_Y^2 - 3 d_Z^2),        M = M1 M2 / (M1 + M2),
        = M a1^2 (a21^2 - 3 a31^2) + M a2'^2 (b21^2 - 3 b31^2) - 2 M a1 a2' (a21 b21 - 3 a31 b31).

Seed 001's 2V (SPEC.md) couples the bodies by -2K (a21 b21 - 3 a31 b31) with K = M a1 a2, so a2 = a2' = prev_2's x
component, with no change of sign, and a1 = next_1's x component. The squares are the -M a_i^2 of D1_i: they add
M a^2 x21^2 - 3 M a^2 x31^2 = -(-M a^2) x21^2 + 3 (-M a^2) x31^2. With J = diag(A, B, C), x23^2 = 1 - x21^2 - x22^2
and x33^2 = 1 - x31^2 - x32^2, the inertia part 3 z J z^T - y J y^T is -(A - C) x21^2 + (C - B) x22^2 + 3 (A - C)
x31^2 - 3 (C - B) x32^2 up to a constant: so 2V(chain) = 2V(seed 001) + const with D1 = A - C - M a^2, D2 = B - A +
M a^2, D3 = C - B, K = M a1 a2 (`mechanics.core.geometry.parameters.two_body_coefficients`). Geometrically the same: seed 001
puts the hinge at O_1 + R_1 (a1, 0, 0) = O_2 + R_2 (a2, 0, 0), i.e. O_2 - O_1 = R_1 a1 e_x - R_2 a2 e_x, the chain's
recursion with prev_2 = (a2, 0, 0). Bodies end to end (the hinge between the centres) have a1 a2 < 0, K < 0: README's
example, hinge 1 and hinge -2, is next_1 = (1, 0, 0), prev_2 = (-2, 0, 0).

The torques are then (2.1) term by term: for a diagonal block Q_ii = diag(q) the torque about x is (q_y - q_z)
(x22 x23 - 3 x32 x33) = D3 (...), and Q_12 = -M next_1 prev_2^T = -K e_x e_x^T gives the K terms. So the chain's
system `chain_system(model)` and seed 001's `two_body_system(c)` are the same polynomials in the same unknowns
(a21..a33, b21..b33, in the same order), and `solve_seed_chain` checks that equality before it solves: the
certified points (balls, proven zeros, multiplicities, orbits) of the two-body engine are then certificates for the
chain's own system, unchanged. Checked numerically in tests/models/chain/test_seed_route.py (spec_potential against
seed 001's V, and every equilibrium a zero of chain_system and a critical point of spec_potential).

Axes relabelled. A chain whose tensors are diagonal and whose hinge points each lie on one axis of their body (any
axis, any sign; `seed_relabelling`) is seed 001 in other axes: with P_i the cyclic permutation taking body i's hinge
axis e_k to e_x (`axis_relabelling`), J_i' = P_i^T J_i P_i, hinge' = P_i^T hinge, and R_i = R_i' P_i^T (2V(R) =
2V'(R P), since R v = R' v' and y J y^T = y' J' y'^T). Rows y = y' P^T move the unknowns with their signs
(`variable_map`; cyclic: no sign), so the chain's system is the relabelled chain's, equation by equation up to order
and sign (`same_up_to_relabelling`, checked exactly), and the cyclic choice makes the seed's gauge slice x23 = 0 the
chain's own (a free body, B = C about its hinge axis, is free about that axis). `solve_seed_chain` solves the
relabelled chain and maps every point (midpoint, radius, zeros), matrix, radius and family sample back, on the
chain's own system, each mapped point checked against it (`verify`).

A hinge at the body's centre of mass, (0, 0, 0), lies on every axis of the body: it is seed 001's a_i = 0, so K = 0
and the bodies are uncoupled (each a rigid body about its own centre: 24 x 24 orientations in general). Its axis
of symmetry, if it has one, is put on x (`centre_axis`), so that a body that turns freely about it is seed 001's
free body (B = C about x, on the same gauge slice). A sphere hinged at its centre turns about every axis: it goes to
mechanics.chain.sphere instead.

The example satellite of README.md as a chain:

>>> from fractions import Fraction as F
>>> from mechanics.chain.model import principal
>>> x = lambda a: (F(a), F(0), F(0))
>>> body1 = ChainBody(F(100), principal(30, 40, 50), None, x(1))
>>> body2 = ChainBody(F(10), principal(2, 12, 13), x(-2), None)
>>> [b.hinge for b in seed_two_body(ChainModel((body1, body2)))]
[Fraction(1, 1), Fraction(-2, 1)]
>>> answer = solve_seed_chain(ChainModel((body1, body2)))
>>> len(answer.equilibria), answer.complete, answer.degree
(576, True, 960)

The same satellite with body 2's hinge on its y axis (its axes relabelled: moments 12 about x, 2 about y):

>>> body2 = ChainBody(F(10), principal(12, 2, 13), (F(0), F(-2), F(0)), None)
>>> relabelled = solve_seed_chain(ChainModel((body1, body2)))
>>> len(relabelled.equilibria), relabelled.complete, relabelled.degree, relabelled.system.variables[6:9]
(576, True, 960, ('b21', 'b22', 'b23'))
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Callable
from dataclasses import replace
from fractions import Fraction

import numpy as np

from groebner import CertifiedPoint, Component, Polynomial, System
from mechanics.chain.model import (
    AXIS_NAMES,
    ChainBody,
    ChainEquilibria,
    ChainEquilibrium,
    ChainModel,
    Tensor,
    Vector,
    adopted_answer,
    at_centre,
    chain_system,
    check_model,
    equilibrium_of,
    free_axes,
    verify,
)
from mechanics.chain.symmetry import sign_symmetries
from mechanics.core.geometry.alignment import classify
from mechanics.core.geometry.parameters import HingedBody, Inertia, TwoBodyCoefficients, two_body_coefficients
from mechanics.two_body.equilibria import TwoBodyEquilibria, solve_two_body
from mechanics.two_body.system import VARIABLES, two_body_system

SEED_NOTE = (
    "seed 001's geometry (two bodies, principal axes, hinge points on the x axes): solved as the two-body model "
    "of seed 001 by its exact engine (same 12 equations (2.1)-(2.2), checked term by term), with next_1 = (a1, 0, 0), "
    "prev_2 = (a2, 0, 0), K = M a1 a2; its orbits are those of seed 001's sign group of order 32"
)


def diagonal_moments(J: Tensor) -> Inertia | None:
    """(A, B, C) of a diagonal tensor J = diag(A, B, C) (principal axes, seed 001 section 1), else None."""
    if any(J[a][c] != 0 for a in range(3) for c in range(3) if a != c):
        return None
    return Inertia(Fraction(J[0][0]), Fraction(J[1][1]), Fraction(J[2][2]))


def x_offset(v: Vector | None) -> Fraction | None:
    """a of a hinge point v = (a, 0, 0) on the body's x axis (seed 001's (a_i, 0, 0); a = 0 is the hinge at the
    body's centre of mass, K = M a1 a2 = 0: the bodies uncoupled), else None."""
    if v is None or v[1] != 0 or v[2] != 0:
        return None
    return Fraction(v[0])


def hinged_body(body: ChainBody, hinge: Vector | None) -> HingedBody | None:
    """The seed 001 body (M_i, A_i, B_i, C_i, a_i) of a chain body with its hinge point `hinge`, else None."""
    moments, a = diagonal_moments(body.inertia), x_offset(hinge)
    if moments is None or a is None:
        return None
    return HingedBody(Fraction(body.mass), moments, a)


def hinge_pair(model: ChainModel) -> tuple[ChainBody, Vector, ChainBody, Vector] | None:
    """(body 1, next_1, body 2, prev_2) of a spatial chain of two bodies, else None (seed 001's shape)."""
    if model.n != 2 or model.planar:
        return None
    first, second = model.bodies
    if first.prev is not None or second.next is not None or first.next is None or second.prev is None:
        return None
    return first, first.next, second, second.prev


def seed_two_body(model: ChainModel) -> tuple[HingedBody, HingedBody] | None:
    """Seed 001's bodies of a chain in its geometry: a1 = next_1's x, a2 = prev_2's x (no sign; module docstring)."""
    pair = hinge_pair(model)
    if pair is None:
        return None
    body1, body2 = hinged_body(pair[0], pair[1]), hinged_body(pair[2], pair[3])
    if body1 is None or body2 is None:
        return None
    return body1, body2


def free_bodies(c: TwoBodyCoefficients) -> tuple[int | None, ...]:
    """Each body's free axis in seed 001: x (0) where D3_i = 0 (B_i = C_i turns freely about x), else None."""
    return tuple(0 if d == 0 else None for d in c.D3)


def same_system(system: System, c: TwoBodyCoefficients, gauge: bool) -> bool:
    """The chain's system is (2.1)-(2.2) at c, equation by equation in the same unknowns (module docstring)."""
    theirs = two_body_system(c, gauge=gauge)
    return system.variables == theirs.variables == VARIABLES and system.equations == theirs.equations


def _verdicts_of(seed: ChainModel, result: TwoBodyEquilibria) -> Callable[[], list]:
    """The two-body engine's verdicts of its equilibria (physical: the seed chain's bodies), judged when asked: the
    same satellite gets the same verdicts from /v1/chain as from /v1/two-body. A relabelling of the body axes
    changes no verdict (the motion is the same)."""
    from mechanics.two_body.verdicts import two_body_verdicts

    return lambda: two_body_verdicts(result, seed_two_body(seed))


def _family_judgements_of(seed: ChainModel, result: TwoBodyEquilibria, members: bool) -> Callable[[], list]:
    """The two-body engine's family verdicts, judged when asked (the same families get the same verdicts as from
    /v1/two-body); without `members` (axes relabelled) each member given is the chain's own mapped sample."""
    from mechanics.core.verdicts.families import FamilyJudgement
    from mechanics.two_body.family_verdicts import two_body_family_judgements

    def judged() -> list:
        out = two_body_family_judgements(result, seed_two_body(seed))
        return out if members else [FamilyJudgement(None, j.verdict) for j in out]

    return judged


def chain_answer(model: ChainModel, system: System, result: TwoBodyEquilibria) -> ChainEquilibria:
    """The two-body engine's answer to (2.1)-(2.2) as the chain's: its points mapped one to one (same unknowns)."""
    return adopted_answer(
        model,
        system,
        result,
        (SEED_NOTE,),
        judged=_verdicts_of(model, result),
        judged_families=_family_judgements_of(model, result, members=True),
    )


# ---------------------------------------------------------------------------------------------------------------
# Seed 001's geometry up to relabelling each body's axes

Relabelling = tuple[tuple[int, int, int], tuple[int, int, int], tuple[int, int, int]]
"""A proper signed permutation P (integer rows, det +1) of a body's axes: x' = P^T x, so v = P v', J' = P^T J P and
R = R' P^T (R' = R P: column d of R' is s times column c of R when P e_d = s e_c)."""

IDENTITY: Relabelling = ((1, 0, 0), (0, 1, 0), (0, 0, 1))


def hinge_axis(v: Vector | None) -> int | None:
    """k when the hinge point v lies on the body's axis e_k, v = a e_k with a != 0 (one nonzero coordinate), else None."""
    if v is None:
        return None
    nonzero = [k for k in range(3) if v[k] != 0]
    return nonzero[0] if len(nonzero) == 1 else None


def axis_relabelling(k: int) -> Relabelling:
    """The cyclic P with P e_x = e_k, P e_y = e_(k+1), P e_z = e_(k+2) (indices mod 3): seed 001's axis d is the body's
    axis (k + d) mod 3, no sign changed. Cyclic, among the signed permutations taking e_k to e_x, so that the seed's
    gauge slice of a free body (x23 = 0: row 2, column z') is the chain's own, row 2's column SLICE_COLUMN[k] =
    (k + 2) mod 3 (mechanics.chain.model.slice_variable)."""

    def row(c: int) -> tuple[int, int, int]:
        return (int(c == k), int(c == (k + 1) % 3), int(c == (k + 2) % 3))

    return (row(0), row(1), row(2))


def centre_axis(moments: Inertia) -> int:
    """The axis seed 001's x is put on for a body hinged at its centre: its axis of symmetry e_k (the other two
    moments equal: it turns freely about e_k, as seed 001's body with B = C does about x) when it has one, else x.
    A sphere (three equal moments) is not met here: mechanics.chain.sphere takes it first."""
    J = (moments.A, moments.B, moments.C)
    axes = [k for k in range(3) if J[(k + 1) % 3] == J[(k + 2) % 3]]
    return axes[0] if len(axes) == 1 else 0


def body_relabelling(body: ChainBody, hinge: Vector | None) -> Relabelling | None:
    """P of a body with a diagonal tensor and its hinge point on one of its axes, or at its centre
    (`axis_relabelling` of `centre_axis`), else None."""
    moments = diagonal_moments(body.inertia)
    if moments is None:
        return None
    k = centre_axis(moments) if at_centre(hinge) else hinge_axis(hinge)
    return None if k is None else axis_relabelling(k)


def seed_relabelling(model: ChainModel) -> tuple[Relabelling, Relabelling] | None:
    """(P_1, P_2) when the chain is seed 001 up to relabelling each body's axes, else None: two bodies, spatial,
    body 1 without prev and body 2 without next, both tensors diagonal, next_1 and prev_2 each with exactly one
    nonzero coordinate (on one axis of its body, any axis, any sign). (IDENTITY, IDENTITY): `seed_two_body`'s
    geometry, both hinge points on the x axes."""
    pair = hinge_pair(model)
    if pair is None:
        return None
    P1, P2 = body_relabelling(pair[0], pair[1]), body_relabelling(pair[2], pair[3])
    if P1 is None or P2 is None:
        return None
    return P1, P2


def centred(model: ChainModel) -> tuple[bool, ...]:
    """Per body of a two-body chain, whether its hinge point (next_1, prev_2) is its centre of mass (`at_centre`)."""
    pair = hinge_pair(model)
    return () if pair is None else (at_centre(pair[1]), at_centre(pair[3]))


def seed_bodies(model: ChainModel) -> tuple[HingedBody, HingedBody] | None:
    """Seed 001's bodies of a chain that is seed 001 up to relabelling (`seed_relabelling`): `seed_two_body` of the
    relabelled chain, the hinge offsets a_i the nonzero coordinates of next_1 and prev_2; else None."""
    Ps = seed_relabelling(model)
    return None if Ps is None else seed_two_body(relabelled_model(model, Ps))


def relabelled_vector(P: Relabelling, v: Vector | None) -> Vector | None:
    """v' = P^T v."""
    if v is None:
        return None
    w = tuple(sum((P[c][d] * Fraction(v[c]) for c in range(3)), Fraction(0)) for d in range(3))
    return (w[0], w[1], w[2])


def relabelled_tensor(P: Relabelling, J: Tensor) -> Tensor:
    """J' = P^T J P."""
    rows = tuple(
        tuple(
            sum((P[a][d] * Fraction(J[a][b]) * P[b][e] for a in range(3) for b in range(3)), Fraction(0))
            for e in range(3)
        )
        for d in range(3)
    )
    r = tuple((row[0], row[1], row[2]) for row in rows)
    return (r[0], r[1], r[2])


def relabelled_model(model: ChainModel, Ps: tuple[Relabelling, ...]) -> ChainModel:
    """The chain with body i described in the axes x' = P_i^T x: tensor P^T J P, hinge points P^T v."""
    return ChainModel(
        tuple(
            ChainBody(
                b.mass,
                relabelled_tensor(P, b.inertia),
                relabelled_vector(P, b.prev),
                relabelled_vector(P, b.next),
            )
            for b, P in zip(model.bodies, Ps)
        ),
        model.planar,
    )


def column_of(P: Relabelling, d: int) -> tuple[int, int]:
    """(c, s) with P e_d = s e_c: the relabelled axis d is s times the body's axis c."""
    for c in range(3):
        if P[c][d]:
            return c, P[c][d]
    raise ValueError("not a signed permutation")


def variable_map(Ps: tuple[Relabelling, ...]) -> tuple[tuple[int, int], ...]:
    """Per unknown of the relabelled chain (a21..a33, b21..b33 in order), (j, s): the chain's unknown j is s times it.
    Rows y = y' P^T, so y_c = s y'_d when P e_d = s e_c (rows 3 likewise)."""
    out = []
    for i, P in enumerate(Ps):
        for r in (0, 1):
            for d in range(3):
                c, s = column_of(P, d)
                out.append((6 * i + 3 * r + c, s))
    return tuple(out)


def transformed(f: Polynomial, vmap: tuple[tuple[int, int], ...]) -> Polynomial:
    """A polynomial in the relabelled unknowns written in the chain's: x'_k = s x_j for vmap[k] = (j, s)."""
    terms: dict[tuple[int, ...], Fraction] = {}
    for m, c in f.terms:
        e = [0] * len(m)
        negative = False
        for k, (j, s) in enumerate(vmap):
            e[j] = m[k]
            negative ^= s < 0 and m[k] % 2 == 1
        terms[tuple(e)] = -c if negative else c
    return Polynomial.from_terms(terms)


def _up_to_sign(f: Polynomial) -> Polynomial:
    return f if not f.terms or f.terms[0][1] > 0 else Polynomial(tuple((m, -c) for m, c in f.terms))


def same_up_to_relabelling(ours: System, theirs: System, vmap: tuple[tuple[int, int], ...]) -> bool:
    """The chain's equations are the relabelled chain's in the chain's unknowns, up to order and sign (exact): the
    same ideal, and the same Jacobian up to signed permutations of its rows and columns, so the relabelled chain's
    certified boxes, multiplicities, degree and completeness hold for the chain's system once mapped."""
    if ours.variables != theirs.variables or len(vmap) != ours.nvars:
        return False
    mine = Counter(_up_to_sign(f) for f in ours.equations)
    return mine == Counter(_up_to_sign(transformed(g, vmap)) for g in theirs.equations)


def mapped_point(p: CertifiedPoint, vmap: tuple[tuple[int, int], ...]) -> CertifiedPoint:
    """A certified point of the relabelled chain as the chain's: coordinates moved and signs changed by vmap, radii
    moved, proven zeros moved; real, orbit and multiplicity unchanged."""
    n = len(vmap)
    mid: list[complex] = [0j] * n
    rad = [0.0] * n
    for k, (j, s) in enumerate(vmap):
        mid[j] = -p.midpoint[k] if s < 0 else p.midpoint[k]
        rad[j] = p.radius[k]
    return replace(
        p, midpoint=tuple(mid), radius=tuple(rad), zeros=tuple(sorted(vmap[k][0] for k in p.zeros))
    )


def mapped_matrix(M: np.ndarray, P: Relabelling, signed: bool = True) -> np.ndarray:
    """R = R' P^T: column c of R is s times column d of R' when P e_d = s e_c (radii: signed=False, moved only)."""
    M = np.asarray(M, float)
    out = np.empty_like(M)
    for d in range(3):
        c, s = column_of(P, d)
        out[:, c] = -M[:, d] if signed and s < 0 else M[:, d]
    return out


def mapped_sample(sample: tuple[float, ...] | None, Ps: tuple[Relabelling, ...]) -> tuple[float, ...] | None:
    """A family's real sample (each body's matrix, rows X, Y, Z, 9 numbers a body) in the chain's axes."""
    if sample is None:
        return None
    mats = [mapped_matrix(np.reshape(sample[9 * i : 9 * i + 9], (3, 3)), P) for i, P in enumerate(Ps)]
    return tuple(float(v) for R in mats for v in R.ravel())


def mapped_equilibrium(e: ChainEquilibrium, Ps: tuple[Relabelling, ...], vmap) -> ChainEquilibrium:
    """An equilibrium of the relabelled chain as the chain's: matrices R' P^T, radii moved alike, the point mapped,
    the alignment of the chain's own axes (from the moved zeros)."""
    point = mapped_point(e.point, vmap)
    zeros = [
        {(1 + (k - 6 * i) // 3, (k - 6 * i) % 3) for k in point.zeros if 6 * i <= k < 6 * i + 6}
        for i in (0, 1)
    ]
    return ChainEquilibrium(
        tuple(mapped_matrix(R, P) for R, P in zip(e.matrices, Ps)),
        tuple(mapped_matrix(r, P, signed=False) for r, P in zip(e.radii, Ps)),
        classify(zeros),
        point,
    )


def mapped_family(
    f: Component, Ps: tuple[Relabelling, ...], vmap, theirs: tuple[str, ...], ours: tuple[str, ...]
) -> Component:
    """A family of the relabelled chain as the chain's: unknowns renamed in its equations (a sign written as (-x)),
    its zero unknowns renamed, its sample mapped."""
    rename = {theirs[k]: ours[j] if s > 0 else f"(-{ours[j]})" for k, (j, s) in enumerate(vmap)}
    token = re.compile(r"\b(" + "|".join(map(re.escape, theirs)) + r")\b")
    zero = sorted(vmap[theirs.index(v)][0] for v in f.zero_variables)
    return Component(
        dimension=f.dimension,
        equations=tuple(token.sub(lambda m: rename[m.group(1)], text) for text in f.equations),
        zero_variables=tuple(ours[j] for j in zero),
        real_sample=mapped_sample(f.real_sample, Ps),
    )


def _seed_solution(
    seed: ChainModel, progress: Callable[[float], None] | None
) -> tuple[System, bool, TwoBodyEquilibria] | None:
    """The chain's system, whether it is the gauge slice (a body free), and the two-body engine's answer, for a chain
    in seed 001's geometry whose system is (2.1)-(2.2) equation by equation; None otherwise."""
    bodies = seed_two_body(seed)
    if bodies is None:
        return None
    c = two_body_coefficients(*bodies)
    free = free_bodies(c)
    gauge = any(k is not None for k in free)
    if free_axes(seed) != free:
        return None
    system = chain_system(seed, gauge=gauge)
    if not same_system(system, c, gauge):
        return None
    return system, gauge, solve_two_body(c, progress)


def relabelling_note(Ps: tuple[Relabelling, ...], hinged_at_centre: tuple[bool, ...] = ()) -> str:
    """What was relabelled, in words; `hinged_at_centre`: per body, whether it is hinged at its centre (its axis of
    symmetry is then put on seed 001's x, `centre_axis`), as `centred` tells."""

    def why(i: int, P: Relabelling) -> str:
        axis = AXIS_NAMES[column_of(P, 0)[0]]
        if hinged_at_centre and hinged_at_centre[i]:
            return f"body {i + 1} is hinged at its centre and symmetric about its {axis} axis"
        return f"body {i + 1}'s hinge is on its {axis} axis"

    moved = [
        why(i, P)
        + ": seed 001's axes x, y, z are its "
        + ", ".join(("-" if s < 0 else "") + AXIS_NAMES[c] for c, s in (column_of(P, d) for d in range(3)))
        for i, P in enumerate(Ps)
        if P != IDENTITY
    ]
    return (
        "; ".join(moved)
        + " (a proper rotation of the body's axes): the relabelled chain is seed 001's geometry, solved "
        "as above, and every point, family and sample is mapped back to this chain's unknowns; its equations are "
        "this chain's up to order and sign (checked exactly) and every mapped point satisfies them (checked); the "
        "notes above name seed 001's axes and unknowns"
    )


def relabelled_answer(
    model: ChainModel,
    Ps: tuple[Relabelling, Relabelling],
    seed: ChainModel,
    theirs: System,
    gauge: bool,
    result: TwoBodyEquilibria,
) -> ChainEquilibria:
    """The relabelled chain's answer (its system `theirs`, gauge slice or not) as the chain's, on the chain's own
    system of the same kind (and its sign group)."""
    system = chain_system(model, gauge=gauge)
    vmap = variable_map(Ps)
    if not same_up_to_relabelling(system, theirs, vmap):
        raise ArithmeticError("the relabelled chain's equations are not the chain's up to order and sign")
    sym = sign_symmetries(system)
    eqs = tuple(mapped_equilibrium(equilibrium_of(seed, e.point), Ps, vmap) for e in result.equilibria)
    members = tuple(
        mapped_equilibrium(equilibrium_of(seed, e.point), Ps, vmap) for e in result.family_members
    )
    verify(system, eqs + members)
    families = [mapped_family(f, Ps, vmap, theirs.variables, system.variables) for f in result.families]
    free = [(i, k) for i, k in enumerate(free_axes(model)) if k is not None]
    names = " and ".join(f"body {i + 1} about its {AXIS_NAMES[k]} axis" for i, k in free)
    for j in range(len(members)):
        families[j] = replace(families[j], equations=(f"turns of {names} through the member given",))
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=eqs,
        complete=result.complete,
        complex_count=result.complex_count,
        degree=result.degree,
        families=tuple(families),
        symmetries=sym,
        notes=(*result.notes, SEED_NOTE, relabelling_note(Ps, centred(model)), sym.describe()),
        isolated_complete=result.isolated_complete,
        family_members=members,
        method=result.method,
        judged=_verdicts_of(seed, result),
        judged_families=_family_judgements_of(seed, result, members=False),
    )


def solve_seed_chain(
    model: ChainModel, progress: Callable[[float], None] | None = None
) -> ChainEquilibria | None:
    """Every real equilibrium of a chain that is seed 001 up to relabelling each body's axes (`seed_relabelling`),
    by the two-body engine (seed 001 (2.1)-(2.2)); None for any other chain, or when the free axes of the chain and
    of the relabelled chain do not correspond (the caller keeps its own route)."""
    check_model(model)
    Ps = seed_relabelling(model)
    if Ps is None:
        return None
    seed = relabelled_model(model, Ps)
    mapped_free = tuple(None if d is None else column_of(P, d)[0] for P, d in zip(Ps, free_axes(seed)))
    if free_axes(model) != mapped_free:
        return None
    solved = _seed_solution(seed, progress)
    if solved is None:
        return None
    system, gauge, result = solved
    if Ps == (IDENTITY, IDENTITY):
        answer = chain_answer(model, system, result)
        verify(system, answer.equilibria + answer.family_members)
        return answer
    return relabelled_answer(model, Ps, seed, system, gauge, result)
