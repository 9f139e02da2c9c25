"""The chain model: its derivation against SPEC.md's formula, and the seed models as special cases (set to set)."""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from chain_strategies import hinged, masses, moments, nonzero, preset_two, rationals
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    chain_system,
    description_symbols,
    principal,
    q_matrix,
    rows_of,
    spec_potential,
    torque_polynomials,
    variables,
)
from mechanics.chain.solve import solve_chain
from mechanics.chain.symmetry import sign_symmetries, verified
from mechanics.core.derivation.potential import two_body_potential_coefficients
from mechanics.core.derivation.symbolic import potential_expr, rotation_symbols
from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.rigid_body.equilibria import rigid_body_system
from mechanics.three_body import planar as tb
from mechanics.two_body.equilibria import SIGN_GENERATORS, solve_two_body, two_body_system

FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def tensors(draw):
    """A physical inertia tensor: a rotation of principal moments plus small products of inertia, its principal
    moments distinct (products can make two equal: [[12, 0, 0], [0, 7, 1], [0, 1, 59/5]] has 12 twice, a body that
    turns freely about an axis, whose equilibria are families)."""
    i = draw(moments())
    off = [draw(st.fractions(min_value=-1, max_value=1, max_denominator=4)) for _ in range(3)]
    J = [[i.A + 6, off[0], off[1]], [off[0], i.B + 6, off[2]], [off[1], off[2], i.C + 6]]
    J = [[F(x) for x in row] for row in J]
    assume(_discriminant(J) != 0)
    return tuple(tuple(row) for row in J)


def _discriminant(J) -> F:
    """The discriminant of det(x I - J): zero exactly when two principal moments are equal."""
    a = -(J[0][0] + J[1][1] + J[2][2])
    b = sum(J[i][i] * J[k][k] - J[i][k] ** 2 for i, k in ((0, 1), (0, 2), (1, 2)))
    c = -(
        J[0][0] * (J[1][1] * J[2][2] - J[1][2] ** 2)
        - J[0][1] * (J[0][1] * J[2][2] - J[1][2] * J[0][2])
        + J[0][2] * (J[0][1] * J[1][2] - J[1][1] * J[0][2])
    )
    return 18 * a * b * c - 4 * a**3 * c + a**2 * b**2 - 4 * b**3 - 27 * c**2


vectors = st.tuples(rationals, rationals, rationals)


@st.composite
def chains(draw, n: int, planar: bool = False):
    """A chain of n bodies with general tensors and hinge points off the axes."""
    bodies = []
    for i in range(n):
        bodies.append(
            ChainBody(
                draw(masses),
                draw(tensors()),
                draw(vectors) if i else None,
                draw(vectors) if i < n - 1 else None,
            )
        )
    return ChainModel(tuple(bodies), planar)


# ------------------------------------------------------------------------------------------- the derivation


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 3).flatmap(lambda n: chains(n)))
def test_q_form_is_spec_potential(model):
    """Y^T Q Y - 3 Z^T Q Z is SPEC.md's 2V (centres by the recursion) as a polynomial, for random descriptions."""
    n = model.n
    syms = {
        "m": [b.mass for b in model.bodies],
        "J": [sp.Matrix(b.inertia) for b in model.bodies],
        "prev": [sp.Matrix(b.prev) if b.prev else None for b in model.bodies],
        "next": [sp.Matrix(b.next) if b.next else None for b in model.bodies],
    }
    Rs = rotation_symbols(n)
    Q = sp.Matrix(q_matrix(model))
    Y = sp.Matrix([R[1, k] for R in Rs for k in range(3)])
    Z = sp.Matrix([R[2, k] for R in Rs for k in range(3)])
    ours = (Y.T * Q * Y - 3 * Z.T * Q * Z)[0]
    assert sp.expand(ours - spec_potential(n, syms, Rs)) == 0


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 3).flatmap(lambda n: chains(n)))
def test_torques_are_derivatives_of_v(model):
    """The system's torques are dV/dtheta of SPEC.md's V along R_i -> R_i exp(theta e_k^), term by term."""
    n = model.n
    syms = {
        "m": [b.mass for b in model.bodies],
        "J": [sp.Matrix(b.inertia) for b in model.bodies],
        "prev": [sp.Matrix(b.prev) if b.prev else None for b in model.bodies],
        "next": [sp.Matrix(b.next) if b.next else None for b in model.bodies],
    }
    ys, zs, xs = rows_of(n, False)
    Rs = [sp.Matrix([[0, 0, 0], list(y), list(z)]) for y, z in zip(ys, zs)]
    V = spec_potential(n, syms, Rs) / 2
    expected = []
    for y, z in zip(ys, zs):
        for k in range(3):
            e = sp.Matrix([int(j == k) for j in range(3)])
            dy, dz = y.cross(e), z.cross(e)
            expected.append(
                sp.expand(sum(sp.diff(V, y[j]) * dy[j] + sp.diff(V, z[j]) * dz[j] for j in range(3)))
            )
    got = torque_polynomials(model)
    for f, g in zip(got, expected):
        assert sp.expand(sum(c * sp.prod([x**e for x, e in zip(xs, m)]) for m, c in f.terms) - g) == 0


# ------------------------------------------------------------------------------------------- seed 001


@FAST
@given(hinged, hinged)
def test_two_body_preset_is_seed_001_term_by_term(body1, body2):
    """Hinges on the x axes, principal axes: the 12 equations are those of (2.1)-(2.2), coefficient by coefficient."""
    ours = chain_system(preset_two(body1, body2))
    theirs = two_body_system(two_body_coefficients(body1, body2))
    assert ours.variables == theirs.variables
    assert ours.equations == theirs.equations


@FAST
@given(hinged, hinged)
def test_two_body_preset_potential_is_twice_seed_001(body1, body2):
    """2V of the chain minus 2x seed 001's V is a constant on SO(3)^2 (the rows' unit lengths substituted)."""
    model = preset_two(body1, body2)
    Rs = rotation_symbols(2)
    Q = sp.Matrix(q_matrix(model))
    Y = sp.Matrix([R[1, k] for R in Rs for k in range(3)])
    Z = sp.Matrix([R[2, k] for R in Rs for k in range(3)])
    ours = (Y.T * Q * Y - 3 * Z.T * Q * Z)[0]
    c = two_body_potential_coefficients(two_body_coefficients(body1, body2))
    q = lambda x: sp.Rational(x.numerator, x.denominator)  # noqa: E731
    seed = potential_expr(
        Rs, [q(x) for x in c.D1], [q(x) for x in c.D3], [q(-two_body_coefficients(body1, body2).K)]
    )
    unit = {}
    for R in Rs:
        unit[R[1, 2] ** 2] = 1 - R[1, 0] ** 2 - R[1, 1] ** 2
        unit[R[2, 2] ** 2] = 1 - R[2, 0] ** 2 - R[2, 1] ** 2
    difference = sp.expand(sp.expand(ours - 2 * seed).subs(unit))
    assert difference.free_symbols == set()


def _matrices(equilibria, key) -> set:
    return {tuple(np.round(np.concatenate([m.ravel() for m in key(e)]), 7) + 0.0) for e in equilibria}


@pytest.mark.slow
@pytest.mark.parametrize(
    "body1, body2",
    [
        (
            HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1)),
            HingedBody(F(60), Inertia(F(20), F(35), F(45)), F(-2)),
        ),
        (
            HingedBody(F(7), Inertia(F(5), F(3), F(4)), F(3, 2)),
            HingedBody(F(2), Inertia(F(1), F(2), F(8, 3)), F(1, 3)),
        ),
    ],
)
def test_two_body_preset_solutions_are_seed_001(body1, body2):
    """The whole answer, set to set: every certified equilibrium matrix pair, the counts and the proof."""
    ours = solve_chain(preset_two(body1, body2))
    theirs = solve_two_body(two_body_coefficients(body1, body2))
    assert ours.complete == theirs.complete and ours.complex_count == theirs.complex_count
    assert ours.degree == theirs.degree
    assert _matrices(ours.equilibria, lambda e: e.matrices) == _matrices(
        theirs.equilibria, lambda e: (e.R1, e.R2)
    )


@FAST
@given(hinged, hinged)
def test_seed_001_sign_group_is_found(body1, body2):
    """SPEC.md's order-32 group is inside the group found over GF(2) (which also has the column reflections)."""
    system = chain_system(preset_two(body1, body2))
    found = sign_symmetries(system)
    for g in SIGN_GENERATORS:
        assert verified(system, g)
    assert found.order >= 32 and len(found.orbital) == 2


# ------------------------------------------------------------------------------------------- one body


@FAST
@given(masses, moments())
def test_one_body_is_the_rigid_body(mass, inertia):
    model = ChainModel((ChainBody(mass, principal(inertia.A, inertia.B, inertia.C)),))
    assert chain_system(model).equations == rigid_body_system(inertia).equations
    result = solve_chain(model)
    assert result.complete and len(result.equilibria) == 24 and result.degree == 24


@FAST
@given(masses, tensors())
def test_one_body_with_a_full_tensor_has_24(mass, J):
    """A tensor with products of inertia: still 24 equilibria, each with the principal axes on the orbital axes."""
    result = solve_chain(ChainModel((ChainBody(mass, J),)))
    assert result.complete and len(result.equilibria) == 24
    w, E = np.linalg.eigh(np.array(J, float))
    for e in result.equilibria:
        P = e.matrices[0] @ E  # principal axes in orbital coordinates
        assert np.allclose(np.sort(np.abs(P), axis=None)[-3:], 1.0, atol=1e-7)


# ------------------------------------------------------------------------------------------- seed 000, planar


def seed_000_as_chain(chain: tb.ThreeBodyChain) -> ChainModel:
    """Body 1, body 3, body 2: body 3's prev = (s1, 0, 0), next = (s2, 0, 0) (issue 17)."""
    b1, b2, b3 = chain.body1, chain.body2, chain.body3
    ax = lambda a: (F(a), F(0), F(0))  # noqa: E731
    p = lambda i: principal(i.A, i.B, i.C)  # noqa: E731
    return ChainModel(
        (
            ChainBody(b1.mass, p(b1.inertia), None, ax(b1.hinge)),
            ChainBody(b3.mass, p(b3.inertia), ax(b3.hinges[0]), ax(b3.hinges[1])),
            ChainBody(b2.mass, p(b2.inertia), ax(b2.hinge), None),
        ),
        planar=True,
    )


seed_000 = st.builds(
    tb.ThreeBodyChain,
    st.builds(tb.EndBody, masses, moments(), nonzero),
    st.builds(tb.EndBody, masses, moments(), nonzero),
    st.builds(tb.MiddleBody, masses, moments(), st.tuples(nonzero, nonzero)),
)

PAPER_ORDER = (0, 2, 1)
"""Chain position of the paper's bodies 1, 2, 3."""


@FAST
@given(seed_000)
def test_three_planar_system_is_seed_000_10(chain):
    """Each torque is 3 x the paper's equation (10) of the same body (s, c renamed to chain order)."""
    ours = chain_system(seed_000_as_chain(chain))
    xs = sp.symbols(ours.variables)
    rename = {}
    for paper, pos in enumerate(PAPER_ORDER):
        rename[tb.S[paper]] = xs[2 * pos]
        rename[tb.C[paper]] = xs[2 * pos + 1]
    theirs = [sp.expand(e.xreplace(rename)) for e in tb.planar_system(tb.chain_coefficients(chain))]
    as_expr = lambda f: sum(c * sp.prod([x**e for x, e in zip(xs, m)]) for m, c in f.terms)  # noqa: E731
    eqs = [as_expr(f) for f in ours.equations]
    for paper, pos in enumerate(PAPER_ORDER):
        assert sp.expand(eqs[2 * pos] - 3 * theirs[paper]) == 0
        assert sp.expand(eqs[2 * pos + 1] - theirs[3 + paper]) == 0


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed_000)
def test_three_planar_solutions_are_seed_000(chain):
    """The planar equilibria, set to set, against groups (11)-(18) (pitch angles in the paper's body order)."""
    theirs = tb.planar_equilibria(tb.chain_coefficients(chain))
    assume(theirs.complete and not theirs.families)
    ours = solve_chain(seed_000_as_chain(chain))
    assert ours.complete and len(ours.equilibria) == theirs.count
    got = set()
    for e in ours.equilibria:
        alpha = [math.atan2(R[0, 2], R[0, 0]) for R in e.matrices]
        got.add(
            tuple(round(math.sin(alpha[p]), 7) + 0.0 for p in PAPER_ORDER)
            + tuple(round(math.cos(alpha[p]), 7) + 0.0 for p in PAPER_ORDER)
        )
    want = {
        tuple(round(float(s), 7) + 0.0 for s in e.sin) + tuple(round(c, 7) + 0.0 for c in e.cos)
        for e in theirs.equilibria
    }
    assert got == want


# ------------------------------------------------------------------------------------------- symmetries


@FAST
@given(st.integers(1, 3).flatmap(lambda n: chains(n)))
def test_orbital_rotations_always_act(model):
    """Rotations by pi about the orbital axes are symmetries of every chain, found and verified."""
    system = chain_system(model)
    found = sign_symmetries(system)
    assert len(found.orbital) == 2
    for g in found.generators:
        assert verified(system, g)


@settings(max_examples=10, deadline=None)
@given(st.integers(2, 4).flatmap(lambda n: chains(n, planar=True)))
def test_planar_symmetries(model):
    system = chain_system(model)
    found = sign_symmetries(system)
    assert found.orbital == ((-1,) * system.nvars,)
    assert all(verified(system, g) for g in found.generators)


def test_a_non_symmetry_is_refused():
    model = ChainModel(
        (
            ChainBody(F(1), principal(1, 2, 3), None, (F(1), F(1, 2), F(0))),
            ChainBody(F(2), principal(2, 3, 4), (F(1), F(0), F(1, 3)), None),
        )
    )
    system = chain_system(model)
    assert not verified(system, tuple(-1 if v == "a21" else 1 for v in system.variables))


def test_planar_variables_and_unknown_counts():
    assert variables(2, True) == ("s1", "c1", "s2", "c2")
    assert len(variables(6, False)) == 36
    model = ChainModel(
        tuple(
            ChainBody(
                F(1), principal(1, 2, F(5, 2)), (F(1), 0, 0) if i else None, (F(1), 0, 0) if i < 5 else None
            )
            for i in range(6)
        )
    )
    assert chain_system(model).nvars == 36 and len(chain_system(model).equations) == 36


def test_description_symbols_order():
    syms = description_symbols(2)
    assert syms["prev"][0] is None and syms["next"][1] is None
