"""A body symmetric about a tilted axis of its frame with its hinge points on it (a sphere hinged off its axes, a boom
described in a frame that is not its own): it turns freely about that line (mechanics.chain.model.tilted_axis). Two
such bodies' chains were 413 "families not described"; now the gauge slice y . w1 = 0 makes their equilibria
isolated and the homotopy engine reaches them from the kept start of the family free about x, the body turned onto x
in the paths (mechanics.chain.family.Turn). Checked against msolve, a potential derived separately, the same
satellite described in the body's own frame, and the turns that make each equilibrium a family."""

from __future__ import annotations

from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions
from test_free_general import N, solved_on_the_slice
from test_general import assert_critical, tensors, vectors

from mechanics.chain.families import chain_family_judgements
from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    chain_system,
    free_axes,
    principal,
    slice_normals,
    tilted_axes,
    tilted_axis,
    turns_off_its_axes,
)
from mechanics.chain.solve import solve_chain

FEW = settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])

BUS = ((F(1200), F(-20), F(15)), (F(-20), F(1500), F(8)), (F(15), F(8), F(1800)))

off_axes = st.tuples(*[st.fractions(-3, 3, max_denominator=5)] * 3).filter(
    lambda v: sum(1 for c in v if c) >= 2
)


def cayley(a: tuple[F, F, F]) -> sp.Matrix:
    """The rational rotation (I - S)^-1 (I + S), S the cross-product matrix of a."""
    S = sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]).applyfunc(sp.Rational)
    return (sp.eye(3) - S).inv() * (sp.eye(3) + S)


def _fractions(M: sp.Matrix) -> tuple:
    return tuple(
        tuple(F(int(sp.fraction(x)[0]), int(sp.fraction(x)[1])) for x in M.row(i)) for i in range(M.rows)
    )


def in_frame(body: ChainBody, R0: sp.Matrix) -> ChainBody:
    """The same body described in a frame turned by R0: J -> R0 J R0^T, hinge points -> R0 v."""
    J = R0 * sp.Matrix(body.inertia).applyfunc(sp.Rational) * R0.T

    def turned(v):
        return None if v is None else _fractions((R0 * sp.Matrix(v).applyfunc(sp.Rational)).T)[0]

    return ChainBody(body.mass, _fractions(J), turned(body.prev), turned(body.next))


def axis_turn(R: np.ndarray, u: np.ndarray, angle: float) -> np.ndarray:
    """R exp(angle u^): the body turned about its own axis u (Rodrigues)."""
    u = u / np.linalg.norm(u)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return R @ (np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K)


def test_a_tilted_axis_is_found_exactly():
    """A sphere hinged at (3, -4, 0) turns about (3, -4, 0); a boom in a turned frame about its turned axis; not when
    the hinge points are not parallel, the moments about the normals differ, or the hinge lies on a frame axis."""
    sphere = principal(F(7), F(7), F(7))
    assert tilted_axis(ChainBody(F(1), sphere, (F(3), F(-4), F(0)))) == (3, -4, 0)
    assert tilted_axis(ChainBody(F(1), sphere, (F(-3, 2), F(2), F(0)))) == (3, -4, 0)
    assert tilted_axis(ChainBody(F(1), sphere, (F(3), F(-4), F(0)), (F(1), F(1), F(0)))) is None
    assert tilted_axis(ChainBody(F(1), sphere, (F(-2), F(0), F(0)))) is None  # free_axes' case
    R0 = cayley((F(1, 3), F(-1, 2), F(1, 5)))
    boom = in_frame(ChainBody(F(1), principal(F(1, 2), F(40), F(40)), (F(-2), F(0), F(0))), R0)
    u = tilted_axis(boom)
    assert u is not None and np.allclose(np.cross(np.array(u, float), np.array(R0[:, 0], float).ravel()), 0)
    uneven = in_frame(ChainBody(F(1), principal(F(1, 2), F(40), F(41)), (F(-2), F(0), F(0))), R0)
    assert tilted_axis(uneven) is None
    for v in [(F(3), F(-4), F(0)), (F(1), F(2), F(3)), (F(0), F(5), F(-1))]:
        w1, w2 = slice_normals(v)
        dots = [sum(a * b for a, b in zip(x, y)) for x, y in ((v, w1), (v, w2), (w1, w2))]
        assert dots == [0, 0, 0] and any(w1) and any(w2)


@FEW
@given(tensors(), vectors, off_axes, st.fractions(1, 60, max_denominator=3))
def test_every_real_solution_of_the_slice_is_a_family_of_equilibria(bus, hinge, point, moment):
    """A sphere hinged at a random point off its frame's axes on a body in general position: routed to the homotopy
    engine, all N solutions of the gauge slice certified (msolve's degree of the slice's ideal modulo a prime is N),
    each real one on the slice y . w1 = 0, a critical point of SPEC.md's V (derived separately), and still critical
    when the sphere is turned about the line through its hinge by any angle."""
    model = ChainModel(
        (ChainBody(F(5), bus, None, hinge), ChainBody(F(2), principal(moment, moment, moment), point, None))
    )
    u = tilted_axes(model)[1]
    assert u is not None and free_axes(model) == (None, None) and not turns_off_its_axes(model)
    r = solved_on_the_slice(model)
    w1 = np.array(slice_normals(u)[0], float)
    members = [e.matrices for e in r.family_members]
    assert all(abs(np.asarray(R[1])[1] @ w1) < 1e-9 for R in members)
    assert_critical(model, members)
    rng = np.random.default_rng(0)
    for R in members[:20]:
        moved = (R[0], axis_turn(np.asarray(R[1]), np.array(u, float), float(rng.uniform(0, 2 * np.pi))))
        assert_critical(model, [moved])
    if msolve_binary() is not None:
        from msolve_oracle import degree_mod_p

        assert degree_mod_p(chain_system(model, gauge=True), 120)[0] == N


def boom_on_a_bus(R0: sp.Matrix | None = None) -> ChainModel:
    """A bus with products of inertia and an off-axis hinge, a boom (1/2, 400, 400) hinged on its axis, described in
    its own frame or (R0) in a frame turned by R0."""
    boom = ChainBody(F(10), principal(F(1, 2), F(400), F(400)), (F(-2), F(0), F(0)), None)
    return ChainModel(
        (
            ChainBody(F(500), BUS, None, (F(1, 2), F(3, 10), F(-1, 5))),
            boom if R0 is None else in_frame(boom, R0),
        )
    )


@pytest.mark.slow
def test_a_boom_described_in_a_turned_frame_is_the_same_satellite():
    """The boom in its own frame (free about x: the gauge slice of its frame axis) and in a frame turned by a rational
    rotation R0 (free about its tilted axis): two routes, two slices, one satellite. Each member of the turned
    answer, taken back by R0, lies on a family of the other (the boom's two matrices differ by a turn about x), and
    the families' verdicts agree in number."""
    R0 = cayley((F(1, 3), F(-1, 2), F(1, 5)))
    own, turned = solve_chain(boom_on_a_bus()), solve_chain(boom_on_a_bus(R0))
    assert len(own.family_members) == len(turned.family_members) > 0
    R0f = np.array(R0.evalf(), float)
    for e in turned.family_members:
        A1, A2 = np.asarray(e.matrices[0]), np.asarray(e.matrices[1]) @ R0f
        on = 0
        for f in own.family_members:
            X = np.asarray(f.matrices[1]).T @ A2  # a turn about x when on f's family
            if np.abs(A1 - np.asarray(f.matrices[0])).max() < 1e-7 and np.abs(X[0] - [1, 0, 0]).max() < 1e-7:
                on += 1
        assert on == 2  # each family is listed twice by either slice
    count = lambda r: Counter(j.verdict.verdict for j in chain_family_judgements(r))  # noqa: E731
    assert count(own) == count(turned)


@pytest.mark.slow
@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
def test_a_sphere_hinged_off_its_axes_is_msolves():
    """A sphere hinged at (1/3, -1, 1/4) on the bus (|hinge| irrational: no rational frame has it on an axis): the
    families' members are msolve's real roots of the gauge slice, one to one."""
    sphere = ChainBody(F(50), principal(F(100), F(100), F(100)), (F(1, 3), F(-1), F(1, 4)), None)
    model = ChainModel((ChainBody(F(500), BUS, None, (F(1, 2), F(3, 10), F(-1, 5))), sphere))
    r = solve_chain(model)
    boxes, _ = real_solutions(chain_system(model, gauge=True))
    ours = np.array([e.point.values for e in r.family_members])
    assert len(boxes) == len(ours) > 0
    for box in boxes:
        mid = np.array([(lo + hi) / 2 for lo, hi in box])
        assert np.sum(np.max(np.abs(ours - mid), axis=1) < 1e-6) == 1


def test_families_that_lie_in_the_slice_are_found_exactly():
    """A sphere hinged off its axes on a 30/40/50 box in seed 001's geometry: besides the slice's isolated
    solutions, families on which the sphere's row 2 is along its free axis (the turn moves only its row 3, so the
    circle lies in the slice y . w1 = 0, which continuation does not see). mechanics.chain.axial finds them exactly:
    msolve's real roots of the same axial system one to one, each member a critical point of V, still critical when
    turned about the axis, and the answer lists each such family twice with its member. On a bus in general
    position there are none, proven (1 in the axial ideal)."""
    from mechanics.chain.axial import axial_members, axial_system, free_axis_of

    box = ChainBody(F(10), principal(F(30), F(40), F(50)), None, (F(1), F(0), F(0)))
    sphere = ChainBody(F(1), principal(F(41), F(41), F(41)), (F(1, 3), F(-1), F(1, 4)), None)
    model = ChainModel((box, sphere))
    axis = free_axis_of(model)
    assert axis is not None and axis.body == 1
    found = axial_members(model, axis)
    assert found.proven and len(found.members) > 0
    u = np.array([float(c) for c in axis.u])
    members = [tuple(np.asarray(R) for R in _matrices(model, p)) for p in found.members]
    for R in members:
        assert np.linalg.norm(np.cross(R[1][1], u)) < 1e-9  # row 2 along the axis
        assert_critical(model, [R])
        assert_critical(model, [(R[0], axis_turn(R[1], u, 1.234))])
    if msolve_binary() is not None:
        boxes, _ = real_solutions(axial_system(model, axis), timeout=120)
        assert len(boxes) == len(found.members)
    r = solve_chain(model)
    listed = [f for f in r.families if "row 2 along" in f.equations[0]]
    assert len(listed) == len(found.members) == r.in_slice
    bus = ChainModel((ChainBody(F(500), BUS, None, (F(1, 2), F(3, 10), F(-1, 5))), sphere))
    none = axial_members(bus, free_axis_of(bus))
    assert none.proven and none.members == ()


def _matrices(model: ChainModel, p):
    from mechanics.chain.model import equilibrium_of

    return equilibrium_of(model, p).matrices
