"""Bodies symmetric about an axis through their hinge points (the common appendage) turn freely: every equilibrium
lies on a family, found through a gauge slice, each member given as every body's matrix and checked here to be an
equilibrium along the whole turn."""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    chain_system,
    free_axes,
    principal,
    solve_by_basis,
    symmetry_axis,
)
from mechanics.chain.solve import solve_chain

FAST = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])

moment = st.fractions(min_value=1, max_value=20, max_denominator=5)
length = st.fractions(min_value=F(1, 4), max_value=3, max_denominator=4).map(lambda x: x)
sign = st.sampled_from([1, -1])


def symmetric(axis: int, along: F, across: F) -> tuple:
    """Principal moments with the two moments across `axis` equal (B = C for x, A = C for y, A = B for z)."""
    m = [across] * 3
    m[axis] = along
    return principal(*m)


def on_axis(axis: int, d: F) -> tuple:
    v = [F(0)] * 3
    v[axis] = d
    return tuple(v)


def rows_vector(model: ChainModel, mats: list[np.ndarray]) -> list[float]:
    """The system's unknowns at these matrices: rows 2, 3 per body, or s_i, c_i (R = pitch matrix) if planar."""
    if model.planar:
        return [v for R in mats for v in (R[0, 2], R[0, 0])]
    return [v for R in mats for v in (*R[1], *R[2])]


def residual(model: ChainModel, mats: list[np.ndarray]) -> float:
    """Largest value of the chain's equations (torques and orthonormality, no slice) at these matrices."""
    x = rows_vector(model, mats)
    return max(
        abs(sum(float(c) * math.prod(x[i] ** e for i, e in enumerate(mono)) for mono, c in f.terms))
        for f in chain_system(model).equations
    )


def turned(R: np.ndarray, axis: int, angle: float) -> np.ndarray:
    """R exp(angle e_axis^): the body turned about its own axis."""
    c, s = math.cos(angle), math.sin(angle)
    a, b = [k for k in range(3) if k != axis]
    E = np.eye(3)
    E[a, a], E[a, b], E[b, a], E[b, b] = c, -s, s, c
    return R @ E


def members(answer) -> list[list[np.ndarray]]:
    n = answer.model.n
    return [
        [np.array(f.real_sample[9 * i : 9 * i + 9]).reshape(3, 3) for i in range(n)]
        for f in answer.families
        if f.real_sample is not None
    ]


def check_families(model: ChainModel, angle: float) -> int:
    """Every member is an equilibrium, and stays one turned by `angle` about each free body's axis (the whole-ideal
    route with its gauge slice: a chain of one body is answered by the rigid body's engine, this checks it apart)."""
    answer = solve_by_basis(model)
    assert answer.equilibria == () and answer.isolated_complete and not answer.complete
    found = members(answer)
    assert found and len(found) % 2 == 0  # each family meets the slice 2^k times (turns by pi)
    free = [(i, k) for i, k in enumerate(free_axes(model)) if k is not None]
    for mats in found:
        assert residual(model, mats) < 1e-9
        moved = list(mats)
        for i, k in free:
            moved[i] = turned(moved[i], k, angle)
        assert residual(model, moved) < 1e-9
    return len(found)


@FAST
@given(st.integers(0, 2), moment, moment, st.floats(0.1, 3.0))
def test_one_symmetric_body(axis, along, across, angle):
    """One body with two equal moments, about any of its axes: 8 members of circles, 1 circle inside the slice."""
    if along == across:
        return
    model = ChainModel((ChainBody(F(1), symmetric(axis, along, across)),))
    assert free_axes(model) == (axis,)
    assert check_families(model, angle) == 8


@FAST
@given(moment, moment, moment, length, length, st.floats(0.1, 3.0))
def test_planar_chain_with_a_free_body(A1, B1, C1, a1, a2, angle):
    """A planar chain whose last body has A = C and its hinge on its y axis: its pitch is free."""
    if len({A1, B1, C1}) < 3 or A1 > B1 + C1 or B1 > A1 + C1 or C1 > A1 + B1:
        return
    model = ChainModel(
        (
            ChainBody(F(2), principal(A1, B1, C1), None, (a1, F(0), F(0))),
            ChainBody(F(1), principal(2, 1, 2), (F(0), a2, F(0)), None),
        ),
        planar=True,
    )
    M = F(2, 3)  # reduced mass: body 1 is free too when A1 = C1 + M a1^2 (its chain moments equal)
    assert free_axes(model) == ((1 if A1 == C1 + M * a1**2 else None), 1)
    check_families(model, angle)


def test_free_by_the_chain_moments():
    """Body 1 of a planar chain with A1 = C1 + M a1^2 (M = 2/3 the reduced mass, hinge on x) and body 2 free: the
    torque of body 1 vanishes too, so both turn: one 2-parameter family met 4 times (hypothesis found this case)."""
    model = ChainModel(
        (
            ChainBody(F(2), principal(13, 5, F(23, 2)), None, (F(3, 2), F(0), F(0))),
            ChainBody(F(1), principal(2, 1, 2), (F(0), F(1, 4), F(0)), None),
        ),
        planar=True,
    )
    assert free_axes(model) == (1, 1)
    assert check_families(model, 0.4) == 4
    assert "vanishes identically" in " ".join(solve_chain(model).notes)


def test_what_is_free():
    """Equal moments with the hinge off the symmetry axis, a product of inertia, or a sphere: not a free turn."""
    x = (F(1), F(0), F(0))
    assert symmetry_axis(ChainBody(F(1), principal(1, 2, 2), None, x)) == 0
    assert symmetry_axis(ChainBody(F(1), principal(1, 2, 2), None, (F(1), F(1, 2), F(0)))) is None
    assert symmetry_axis(ChainBody(F(1), principal(2, 2, 1), None, x)) is None
    assert symmetry_axis(ChainBody(F(1), principal(2, 2, 1), None, (F(0), F(0), F(-1)))) == 2
    J = ((F(1), F(0), F(0)), (F(0), F(2), F(1, 3)), (F(0), F(1, 3), F(2)))
    assert symmetry_axis(ChainBody(F(1), J, None, x)) is None
    assert symmetry_axis(ChainBody(F(1), principal(2, 2, 2))) is None  # free about every axis: not one turn
    rod = ChainModel(
        (ChainBody(F(1), principal(1, 2, 2), None, x), ChainBody(F(1), principal(1, 2, 2), x, None)), True
    )
    assert free_axes(rod) == (None, None)  # planar chains turn only about y
    assert free_axes(ChainModel((ChainBody(F(1), principal(2, 2, 2)),))) == (
        None,
    )  # every axis: not one turn


def test_two_free_bodies():
    """Both bodies of a planar chain free (A = C, hinges on y): one 2-parameter family, met 4 times by the slice."""
    y = (F(0), F(1), F(0))
    body = principal(2, 1, 2)
    model = ChainModel((ChainBody(F(1), body, None, y), ChainBody(F(3), body, y, None)), planar=True)
    answer = solve_chain(model)
    assert free_axes(model) == (1, 1)
    assert [f.dimension for f in answer.families] == [2] * 4
    assert check_families(model, 0.7) == 4
