"""Seed 001's geometry as a chain, solved by the two-body engine (mechanics.chain.seed), against the chain's own model:
its potential (spec_potential), its equations (chain_system) and its endpoint's presenter; the same geometry with
each body's axes relabelled (hinge on its y or z axis) mapped back; other chains are refused."""

from __future__ import annotations

import itertools
import json
import time
from dataclasses import replace
from fractions import Fraction as F
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from chain_strategies import hinged, masses, moments, nonzero, preset_two
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from groebner import System, solve
from mechanics.chain import seed as seed_module
from mechanics.chain.model import (
    ChainBody,
    ChainEquilibria,
    ChainEquilibrium,
    ChainModel,
    chain_system,
    description_symbols,
    description_values,
    free_axes,
    parameter_list,
    principal,
    spec_potential,
)
from mechanics.chain.seed import (
    IDENTITY,
    column_of,
    relabelled_model,
    seed_bodies,
    seed_relabelling,
    seed_two_body,
    solve_seed_chain,
)
from mechanics.chain.symmetry import sign_symmetries
from mechanics.core.geometry.parameters import HingedBody, Inertia, TwoBodyCoefficients, two_body_coefficients
from mechanics.two_body.equilibria import solve_two_body
from mechanics.two_body.family import emptiness

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"

PAIRS = tuple((6 * i + k, 6 * i + 3 + k) for i in (0, 1) for k in range(3))
"""(x2n, x3n) of each body and column: what the sign symmetries negate together (groebner.solve's `pairs`)."""

TOL = 1e-9

FAST = settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# ------------------------------------------------------------------------------------------- numeric helpers


@cache
def potential_functions():
    """spec_potential (2V) of two bodies and its 18 partial derivatives in the matrix entries, as float functions."""
    syms = description_symbols(2)
    Rs = [sp.Matrix(3, 3, lambda r, c, l=l: sp.Symbol(f"{l}{r + 1}{c + 1}")) for l in "ab"]
    entries = [x for R in Rs for x in R]
    V2 = spec_potential(2, syms, Rs)
    args = parameter_list(syms) + entries
    return sp.lambdify(args, V2), sp.lambdify(args, [sp.diff(V2, x) for x in entries])


def _arguments(model: ChainModel, R1: np.ndarray, R2: np.ndarray) -> list:
    """The description's values, then the 18 matrix entries (arrays over points when R1, R2 are stacks)."""
    entries = [R[..., r, c] for R in (R1, R2) for r in range(3) for c in range(3)]
    return [float(v) for v in description_values(model)] + entries


def potential(model: ChainModel, R1: np.ndarray, R2: np.ndarray) -> float:
    """The chain's 2V (SPEC.md, centres by the recursion) at (R1, R2)."""
    V, _ = potential_functions()
    return float(V(*_arguments(model, R1, R2)))


def torques(model: ChainModel, R1: np.ndarray, R2: np.ndarray) -> np.ndarray:
    """d(2V)/dtheta along R_i -> R_i exp(theta [e_k]x), k = x, y, z, of both bodies (spec_potential differentiated),
    at a stack of matrix pairs: points x 6."""
    _, grad = potential_functions()
    g = [np.broadcast_to(np.asarray(d, float), R1.shape[:-2]) for d in grad(*_arguments(model, R1, R2))]
    G = np.stack(g, axis=-1).reshape(*R1.shape[:-2], 2, 3, 3)
    out = []
    for i, R in enumerate((R1, R2)):
        for k in range(3):
            cross = np.array([np.cross(np.eye(3)[k], e) for e in np.eye(3)]).T  # [e_k]x: columns e_k x e_j
            out.append(np.sum(G[..., i, :, :] * (R @ cross), axis=(-2, -1)))
    return np.stack(out, axis=-1)


def seed_v(c: TwoBodyCoefficients, R1: np.ndarray, R2: np.ndarray) -> float:
    """Seed 001's V as SPEC.md writes it: sum of -D1/2 x21^2 + D3/2 x22^2 + 3 D1/2 x31^2 - 3 D3/2 x32^2, minus the
    coupling K (a21 b21 - 3 a31 b31)."""
    out = 0.0
    for i, X in enumerate((R1, R2)):
        D1, D3 = float(c.D1[i]), float(c.D3[i])
        out += (
            -D1 / 2 * X[1, 0] ** 2
            + D3 / 2 * X[1, 1] ** 2
            + 3 * D1 / 2 * X[2, 0] ** 2
            - 3 * D3 / 2 * X[2, 1] ** 2
        )
    return out - float(c.K) * (R1[1, 0] * R2[1, 0] - 3 * R1[2, 0] * R2[2, 0])


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A random proper rotation (QR of a Gaussian matrix, det +1)."""
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def residuals(system: System, X: np.ndarray) -> np.ndarray:
    """|f(x)| of every equation at every row of X (points x unknowns), relative to the equation's largest coefficient."""
    out = []
    for f in system.equations:
        scale = max(abs(float(c)) for _, c in f.terms)
        value = sum(float(c) * np.prod(X ** np.array(m), axis=1) for m, c in f.terms)
        out.append(np.abs(value) / scale)
    return np.array(out).T


def rows23(e: ChainEquilibrium) -> np.ndarray:
    """The unknowns a21..a33, b21..b33 of an equilibrium's matrices."""
    return np.concatenate([np.asarray(R)[1:].ravel() for R in e.matrices])


def key(values) -> tuple[float, ...]:
    """A point as a dict key, rounded to 9 digits (both answers compute it from the same certified point)."""
    return tuple(np.round(np.asarray(values, float), 9) + 0.0)


def matched(ours: list[np.ndarray], theirs: list[np.ndarray]) -> bool:
    """Both lists are the same set of points, each within 1e-9 of exactly one of the other's."""
    if len(ours) != len(theirs):
        return False
    if not ours:
        return True
    A, B = np.array(ours), np.array(theirs)
    d = np.max(np.abs(A[:, None, :] - B[None, :, :]), axis=2)
    close = d < TOL
    return bool(np.all(close.sum(axis=1) == 1) and np.all(close.sum(axis=0) == 1))


def check_equilibria(model: ChainModel, system: System, eqs: list[ChainEquilibrium]) -> None:
    """Each is a proper rotation pair, a zero of the chain's system and a critical point of spec_potential (to 1e-9),
    with its proven zeros exactly zero in its matrices."""
    if not eqs:
        return
    R1, R2 = (np.array([np.asarray(e.matrices[i], float) for e in eqs]) for i in (0, 1))
    for R in (R1, R2):
        assert np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(3), atol=TOL)
        assert np.all(np.abs(np.linalg.det(R) - 1) < TOL)
    scale = max(1.0, *(abs(float(c)) for f in system.equations for _, c in f.terms))
    X = np.array([rows23(e) for e in eqs])
    assert np.all(residuals(system, X) < TOL)
    assert np.all(np.abs(torques(model, R1, R2)) < TOL * scale)
    assert all(X[j, k] == 0.0 for j, e in enumerate(eqs) for k in e.point.zeros)


# ------------------------------------------------------------------------------------------- the derivation


@FAST
@given(hinged, hinged, st.integers(0, 2**32 - 1))
def test_chain_potential_is_twice_seed_001_with_a2_prev2(body1, body2, seed):
    """spec_potential - 2 V(seed 001) is one constant over SO(3)^2 with a1 = next_1's x, a2 = prev_2's x; with the
    other sign of a2 (K -> -K) it is not: the translation's sign convention, checked numerically."""
    model = preset_two(body1, body2)
    bodies = seed_two_body(model)
    assert bodies == (body1, body2)
    c = two_body_coefficients(*bodies)
    flipped = two_body_coefficients(body1, replace(body2, hinge=-body2.hinge))
    rng = np.random.default_rng(seed)
    pairs = [(random_rotation(rng), random_rotation(rng)) for _ in range(6)]
    chain = np.array([potential(model, R1, R2) for R1, R2 in pairs])
    diff = chain - np.array([2 * seed_v(c, R1, R2) for R1, R2 in pairs])
    assert np.ptp(diff) < TOL * max(1.0, float(np.max(np.abs(chain))))
    wrong = np.array([potential(model, R1, R2) - 2 * seed_v(flipped, R1, R2) for R1, R2 in pairs])
    assert np.ptp(wrong) > 1e-3 * abs(float(c.K))


# ------------------------------------------------------------------------------------------- seed chains solved


axisymmetric = st.builds(
    lambda a, b: Inertia(a, b, b),
    st.fractions(min_value=1, max_value=30, max_denominator=5),
    st.fractions(min_value=1, max_value=30, max_denominator=5),
).filter(lambda i: i.A <= 2 * i.B and i.A != i.B)
"""B = C (D3 = 0), physical (A <= B + C): the body turns freely about its x axis."""

bodies = st.builds(HingedBody, masses, st.one_of(moments(), moments(), axisymmetric), nonzero)


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hinged, bodies)
def test_translated_solve_is_the_chain_systems_solution_set(body1, body2):
    """Random seed-001 geometries: the answer's equilibria (and family members) are zeros of the chain's own system
    and critical points of spec_potential, and they are, to 1e-9, the real solutions of chain_system(model) solved
    as it stands by groebner.solve (the chain's own sign group found over GF(2), no two-body code or eliminants)."""
    model = preset_two(body1, body2)
    answer = solve_seed_chain(model)
    assert isinstance(answer, ChainEquilibria) and answer.model == model
    free = 0 in two_body_coefficients(body1, body2).D3
    event("a free body (gauge slice)" if free else "no free body")
    assert answer.system == chain_system(model, gauge=free)
    listed = list(answer.equilibria) + list(answer.family_members)
    check_equilibria(model, answer.system, listed)
    reference = solve(answer.system, symmetries=list(sign_symmetries(answer.system).generators), pairs=PAIRS)
    assert matched([rows23(e) for e in listed], [np.array(p.values) for p in reference.real])
    assert (answer.complete, answer.complex_count, answer.degree) == (
        reference.complete,
        reference.complex_count,
        reference.degree,
    )
    if free:
        assert answer.equilibria == () and not answer.complete and answer.isolated_complete
        assert len(answer.families) >= len(answer.family_members) > 0
    else:
        assert answer.complete and answer.complex_count <= answer.degree <= 960


def test_points_are_the_two_body_engines_certificates():
    """The certified points are the two-body engine's own (balls, zeros, orbits, multiplicities), one to one."""
    body1 = HingedBody(F(7), Inertia(F(5), F(3), F(4)), F(3, 2))
    body2 = HingedBody(F(2), Inertia(F(1), F(2), F(8, 3)), F(1, 3))
    answer = solve_seed_chain(preset_two(body1, body2))
    assert answer is not None and answer.method == "strata"
    theirs = solve_two_body(two_body_coefficients(body1, body2))
    assert [e.point for e in answer.equilibria] == [e.point for e in theirs.equilibria]
    for e, t in zip(answer.equilibria, theirs.equilibria):
        assert np.array_equal(e.matrices[0], t.R1) and np.array_equal(e.matrices[1], t.R2)
        assert np.array_equal(e.radii[0], t.radius1) and np.array_equal(e.radii[1], t.radius2)
        assert e.alignment == t.alignment
    assert answer.notes[: len(theirs.notes)] == theirs.notes


def test_families_at_m1_m2_one():
    """m1 m2 = 1 (M = 1, K = -1, D1 = (-2, -1/2): D1_1 D1_2 = K^2): the two-body engine's families and isolated
    equilibria, the isolated ones zeros of the chain's system and critical points of spec_potential."""
    body1 = HingedBody(F(2), Inertia(F(3), F(5), F(4)), F(1))
    body2 = HingedBody(F(2), Inertia(F(5), F(3), F(9, 2)), F(-1))
    c = two_body_coefficients(body1, body2)
    assert c.K**2 == c.D1[0] * c.D1[1]
    model = preset_two(body1, body2)
    answer = solve_seed_chain(model)
    theirs = solve_two_body(c)
    assert answer is not None and answer.families == theirs.families and len(answer.families) > 0
    assert not answer.complete and answer.isolated_complete
    assert len(answer.equilibria) == len(theirs.equilibria) > 0
    check_equilibria(model, answer.system, list(answer.equilibria))


# ------------------------------------------------------------------------------------------- README's example


def readme_requests() -> tuple[dict, dict]:
    """examples/two-body-equilibria.json, and the same satellite as a chain: next_1 = (a1, 0, 0), prev_2 = (a2, 0, 0)."""
    two = json.loads((EXAMPLES / "two-body-equilibria.json").read_text())
    b1, b2 = two["body1"], two["body2"]
    chain = {
        "bodies": [
            {"mass": b1["mass"], "inertia": b1["inertia"], "next": [b1["hinge"], 0, 0]},
            {"mass": b2["mass"], "inertia": b2["inertia"], "prev": [b2["hinge"], 0, 0]},
        ]
    }
    return two, chain


def test_readme_example_as_a_chain_is_the_two_body_answer():
    """README's bodies (100 kg, 30/40/50, hinge 1; 10 kg, 2/12/13, hinge -2) sent as a chain: the chain endpoint's
    presenter gives the two-body pipeline's count, proof, matrices, verdicts and feasibility; the solve in under 5 s."""
    from schemas.chain import ChainRequest
    from schemas.two_body import TwoBodyRequest
    from service.budget import Budget
    from service.inputs import chain_model
    from service.pipelines import two_body
    from service.pipelines.chain import response_of

    two_json, chain_json = readme_requests()
    req = ChainRequest.model_validate(chain_json)
    emptiness()  # the learned eliminants, read from the machine's cache (README: learned once at install)
    start = (
        time.process_time()
    )  # CPU time: the machine's other load does not count (its wall time is bench/'s)
    answer = solve_seed_chain(chain_model(req))
    seconds = time.process_time() - start
    assert answer is not None and seconds < 5.0
    ours = response_of(req, answer, seconds)
    theirs = two_body.answer(TwoBodyRequest.model_validate(two_json), Budget(float("inf")))
    assert (ours.count, ours.complete, ours.complex_count, ours.degree) == (
        theirs.count,
        theirs.complete,
        theirs.complex_count,
        theirs.degree,
    )
    assert ours.count == 576 and ours.complete
    assert ours.certificate == theirs.certificate
    chain_side = {key(np.ravel(e.direction_cosines)): e for e in ours.equilibria}
    two_side = {
        key(np.ravel([e.direction_cosines.body1, e.direction_cosines.body2])): e for e in theirs.equilibria
    }
    assert chain_side.keys() == two_side.keys() and len(chain_side) == 576
    for k, e in chain_side.items():
        t = two_side[k]
        assert e.stability.verdict == t.stability.verdict and e.feasible == t.feasible
        assert e.exact_zeros == t.exact_zeros and e.alignment.case == t.alignment.case


# ------------------------------------------------------------------------------------------- other chains refused


X = (F(1), F(0), F(0))
ROD = principal(F(1), F(2), F(2))
BOX = principal(F(3), F(4), F(5))
SEED = ChainModel((ChainBody(F(2), BOX, None, X), ChainBody(F(1), ROD, (F(-1), F(0), F(0)), None)))


def with_body(model: ChainModel, i: int, **changes) -> ChainModel:
    """`model` with body i's fields changed."""
    bodies = list(model.bodies)
    bodies[i] = replace(bodies[i], **changes)
    return replace(model, bodies=tuple(bodies))


@pytest.mark.parametrize(
    "model",
    [
        pytest.param(with_body(SEED, 0, next=(F(1), F(1, 2), F(0))), id="next off the axis"),
        pytest.param(with_body(SEED, 1, prev=(F(-1), F(0), F(1, 3))), id="prev off the axis"),
        pytest.param(with_body(SEED, 1, prev=(F(0), F(-1), F(1, 2))), id="prev on no single axis"),
        pytest.param(
            with_body(SEED, 0, inertia=((F(3), F(1, 4), F(0)), (F(1, 4), F(4), F(0)), (F(0), F(0), F(5)))),
            id="a product of inertia",
        ),
        pytest.param(replace(SEED, planar=True), id="planar"),
        pytest.param(
            ChainModel(
                (
                    ChainBody(F(2), BOX, None, X),
                    ChainBody(F(1), BOX, (F(-1), F(0), F(0)), X),
                    ChainBody(F(1), ROD, (F(-1), F(0), F(0)), None),
                )
            ),
            id="three bodies",
        ),
        pytest.param(ChainModel((ChainBody(F(2), BOX),)), id="one body"),
    ],
)
def test_other_chains_are_not_seed_001(model):
    """Only seed 001's geometry, up to relabelling each body's axes, is translated: the caller keeps its own route
    for the rest (None, nothing solved)."""
    assert seed_two_body(model) is None
    assert seed_relabelling(model) is None and seed_bodies(model) is None
    assert solve_seed_chain(model) is None


def test_the_seed_preset_is_seed_001():
    """The reference chain of the refusals above is itself translated: masses, moments, a1 = 1, a2 = -1."""
    assert seed_two_body(SEED) == (
        HingedBody(F(2), Inertia(F(3), F(4), F(5)), F(1)),
        HingedBody(F(1), Inertia(F(1), F(2), F(2)), F(-1)),
    )


# ------------------------------------------------------------------------------------------- axes relabelled


PROPER = tuple(
    Q
    for perm in itertools.permutations(range(3))
    for signs in itertools.product((1, -1), repeat=3)
    if round(
        np.linalg.det(Q := tuple(tuple(signs[r] * int(perm[r] == c) for c in range(3)) for r in range(3)))
    )
    == 1
)
"""The 24 proper signed permutations (rotations taking the axes to axes)."""


def relabel_body(body: ChainBody, Q: np.ndarray) -> ChainBody:
    """The body described in the axes x' = Q^T x (v = Q v'): tensor Q^T J Q, hinge points Q^T v (by hand, not by
    mechanics.chain.seed); its matrices are then R' = R Q (tests/models/chain/test_chain_conventions.py)."""
    q = [[int(v) for v in row] for row in Q]

    def vec(v):
        if v is None:
            return None
        w = [sum((q[c][d] * v[c] for c in range(3)), F(0)) for d in range(3)]
        return (w[0], w[1], w[2])

    J = body.inertia
    entry = lambda d, e: sum((q[a][d] * J[a][b] * q[b][e] for a in range(3) for b in range(3)), F(0))  # noqa: E731
    r = [(entry(d, 0), entry(d, 1), entry(d, 2)) for d in range(3)]
    return ChainBody(body.mass, (r[0], r[1], r[2]), vec(body.prev), vec(body.next))


def relabel(model: ChainModel, Qs) -> ChainModel:
    return ChainModel(tuple(relabel_body(b, Q) for b, Q in zip(model.bodies, Qs)), model.planar)


def flat(matrices) -> np.ndarray:
    return np.concatenate([np.asarray(R, float).ravel() for R in matrices])


def turned(R: np.ndarray, S: np.ndarray, k: int | None) -> bool:
    """R = S, or (k a free axis) R = S exp(theta e_k^) for some theta: S^T R a rotation about e_k."""
    if k is None:
        return bool(np.max(np.abs(R - S)) < TOL)
    return abs(float((S.T @ R)[k, k]) - 1.0) < TOL


moved = (
    st.tuples(st.sampled_from(PROPER), st.sampled_from(PROPER))
    .filter(lambda Qs: any(Q[0][0] == 0 for Q in Qs))
    .map(lambda Qs: tuple(np.array(Q) for Q in Qs))
)
"""Q_1, Q_2 with at least one hinge moved off its body's x axis (row 0 of Q is where Q^T e_x points)."""


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hinged, bodies, moved)
def test_relabelled_axes_are_seed_001_mapped_back(body1, body2, Qs):
    """Seed 001 with each body's axes relabelled by a proper signed permutation Q_i (hinge on its y or z axis): the
    answer is on the chain's own system, its equilibria are seed 001's with R_i Q_i (to 1e-9), its counts and proof
    are seed 001's, and every matrix pair is a zero of the chain's system and a critical point of spec_potential.
    With a free body, each family member is one of seed 001's mapped and turned about the free axis."""
    seed = preset_two(body1, body2)
    model = relabel(seed, Qs)
    event("hinges on axes " + ", ".join("xyz"[int(np.flatnonzero(Q[0])[0])] for Q in Qs))
    Ps = seed_relabelling(model)
    assert Ps is not None and Ps != (IDENTITY, IDENTITY)
    assert seed_bodies(model) is not None
    answer, theirs = solve_seed_chain(model), solve_seed_chain(seed)
    assert answer is not None and theirs is not None
    assert answer.model == model and answer.method == "strata" == theirs.method
    free = free_axes(model)
    assert free == tuple(
        None if k is None else int(np.flatnonzero(Q[0])[0]) for k, Q in zip(free_axes(seed), Qs)
    )
    gauge = any(k is not None for k in free)
    event("a free body (gauge slice)" if gauge else "no free body")
    assert answer.system == chain_system(model, gauge=gauge)
    assert (
        len(answer.equilibria),
        len(answer.family_members),
        len(answer.families),
        answer.complete,
        answer.isolated_complete,
        answer.complex_count,
        answer.degree,
    ) == (
        len(theirs.equilibria),
        len(theirs.family_members),
        len(theirs.families),
        theirs.complete,
        theirs.isolated_complete,
        theirs.complex_count,
        theirs.degree,
    )
    mapped = [flat(R @ Q for R, Q in zip(e.matrices, Qs)) for e in theirs.equilibria]
    assert matched([flat(e.matrices) for e in answer.equilibria], mapped)
    check_equilibria(model, answer.system, list(answer.equilibria) + list(answer.family_members))
    if mapped:  # the same orbits (their numbers are labels): points matched one to one share orbits alike
        A = np.array([flat(e.matrices) for e in answer.equilibria])
        to = np.argmin(np.max(np.abs(A[:, None, :] - np.array(mapped)[None, :, :]), axis=2), axis=1)
        ours_orbit = np.array([e.orbit for e in answer.equilibria])
        their_orbit = np.array([theirs.equilibria[j].orbit for j in to])
        assert np.array_equal(ours_orbit[:, None] == ours_orbit, their_orbit[:, None] == their_orbit)
    ref = [[np.asarray(R) @ Q for R, Q in zip(e.matrices, Qs)] for e in theirs.family_members]
    ours = [[np.asarray(R) for R in e.matrices] for e in answer.family_members]
    on = lambda a, b: all(turned(R, S, k) for R, S, k in zip(a, b, free))  # noqa: E731
    assert all(any(on(a, b) for b in ref) for a in ours) and all(any(on(a, b) for a in ours) for b in ref)
    names = answer.system.variables
    for f, e in zip(answer.families, answer.family_members):
        assert f.real_sample is not None and np.allclose(f.real_sample, flat(e.matrices), atol=0, rtol=0)
        assert f.zero_variables == tuple(names[i] for i in e.point.zeros)


def test_relabelled_points_are_the_engines_certificates_moved():
    """Body 2's hinge on its z axis, body 1's on its y axis: the answer's points are the relabelled chain's (the
    two-body engine's own) with coordinates moved (cyclically, no sign), radii and zeros moved alike, orbits and
    multiplicities kept, matrices R' P^T exactly."""
    body1 = ChainBody(F(7), principal(F(3), F(5), F(4)), None, (F(0), F(3, 2), F(0)))
    body2 = ChainBody(F(2), principal(F(8, 3), F(1), F(2)), (F(0), F(0), F(1, 3)), None)
    model = ChainModel((body1, body2))
    Ps = seed_relabelling(model)
    assert Ps is not None
    seed = relabelled_model(model, Ps)
    assert seed_two_body(seed) == (
        HingedBody(F(7), Inertia(F(5), F(4), F(3)), F(3, 2)),
        HingedBody(F(2), Inertia(F(2), F(8, 3), F(1)), F(1, 3)),
    )
    ours, theirs = solve_seed_chain(model), solve_seed_chain(seed)
    assert ours is not None and theirs is not None and len(ours.equilibria) == len(theirs.equilibria) > 0
    where = [6 * i + 3 * r + column_of(P, d)[0] for i, P in enumerate(Ps) for r in (0, 1) for d in range(3)]
    assert sorted(where) == list(range(12)) and all(column_of(P, d)[1] == 1 for P in Ps for d in range(3))
    for e, t in zip(ours.equilibria, theirs.equilibria):
        p, q = e.point, t.point
        assert all(
            p.midpoint[where[k]] == q.midpoint[k] and p.radius[where[k]] == q.radius[k] for k in range(12)
        )
        assert p.zeros == tuple(sorted(where[k] for k in q.zeros))
        assert (p.orbit, p.multiplicity, p.real) == (q.orbit, q.multiplicity, q.real)
        for R, r, S, s, P in zip(e.matrices, e.radii, t.matrices, t.radii, Ps):
            Pm = np.array(P, float)
            assert np.array_equal(R, S @ Pm.T) and np.array_equal(r, s @ np.abs(Pm).T)
    assert ours.system == chain_system(model) and ours.symmetries.order == theirs.symmetries.order
    check_equilibria(model, ours.system, list(ours.equilibria))


def test_free_axes_that_do_not_correspond_are_refused(monkeypatch):
    """When the chain's free axes are not the relabelled chain's moved (the guard; never so for a true relabelling),
    the seed route declines and the caller keeps its own route."""
    model = with_body(SEED, 1, prev=(F(0), F(-1), F(0)), inertia=principal(F(2), F(1), F(2)))
    assert free_axes(model) == (None, 1)
    monkeypatch.setattr(seed_module, "free_axes", lambda m: (None, None) if m == model else free_axes(m))
    assert solve_seed_chain(model) is None


def test_a_wrongly_mapped_point_is_never_returned(monkeypatch):
    """A mapping that moved a coordinate wrongly fails the check against the chain's own system: ArithmeticError."""
    model = with_body(SEED, 1, prev=(F(0), F(0), F(-1)))

    def swapped(p, vmap):
        q = real_mapped(p, vmap)
        mid = list(q.midpoint)
        mid[6], mid[7] = mid[7], mid[6]
        return replace(q, midpoint=tuple(mid))

    real_mapped = seed_module.mapped_point
    assert solve_seed_chain(model) is not None
    monkeypatch.setattr(seed_module, "mapped_point", swapped)
    with pytest.raises(ArithmeticError):
        solve_seed_chain(model)


def test_relabelled_readme_example_has_seed_001s_verdicts():
    """README's satellite with body 1's hinge on its z axis and body 2's on its y axis (the same bodies, axes turned):
    the verdicts (mechanics.chain.stability, on the chain's own unknowns) are seed 001's, point for point."""
    from mechanics.chain.stability import chain_verdicts

    x = lambda a: (F(a), F(0), F(0))  # noqa: E731
    seed = ChainModel(
        (
            ChainBody(F(100), principal(30, 40, 50), None, x(1)),
            ChainBody(F(10), principal(2, 12, 13), x(-2), None),
        )
    )
    model = ChainModel(
        (
            ChainBody(F(100), principal(40, 50, 30), None, (F(0), F(0), F(1))),
            ChainBody(F(10), principal(12, 2, 13), (F(0), F(-2), F(0)), None),
        )
    )
    Q1 = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0]])  # Q^T e_x = e_z: seed (x, y, z) -> (z, x, y)
    Q2 = np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]])  # Q^T e_x = e_y: seed (x, y, z) -> (y, -x, z)
    assert relabel(seed, (Q1, Q2)) == model
    ours, theirs = solve_seed_chain(model), solve_seed_chain(seed)
    assert ours is not None and theirs is not None and len(ours.equilibria) == len(theirs.equilibria) == 576
    verdicts = {key(flat(e.matrices)): v.verdict for e, v in zip(ours.equilibria, chain_verdicts(ours))}
    seed_verdicts = {
        key(flat(R @ Q for R, Q in zip(e.matrices, (Q1, Q2)))): v.verdict
        for e, v in zip(theirs.equilibria, chain_verdicts(theirs))
    }
    assert verdicts == seed_verdicts
    assert sorted(set(verdicts.values())) == ["stable", "unstable"]


# ------------------------------------------------------------------------------------------- a hinge at the centre

CENTRE = (F(0), F(0), F(0))


def at_centre(model: ChainModel, which: tuple[bool, bool]) -> ChainModel:
    """The chain with next_1 (which[0]) and prev_2 (which[1]) moved to their bodies' centres of mass."""
    first, second = model.bodies
    return ChainModel(
        (
            replace(first, next=CENTRE) if which[0] else first,
            replace(second, prev=CENTRE) if which[1] else second,
        )
    )


@FAST
@given(hinged, hinged, st.sampled_from([(True, False), (False, True), (True, True)]), st.integers(0, 2))
def test_a_hinge_at_the_centre_is_seed_001_with_the_bodies_uncoupled(body1, body2, which, axis):
    """A hinge point at a body's centre of mass lies on all its axes: seed 001's a_i = 0, K = 0, so the chain goes to
    the two-body engine (exact, complete), its other hinge on any axis (relabelled). The bodies are then uncoupled:
    each is one rigid body about its own centre (the other's mass a point at its hinge), so where each has three
    distinct moments there (D1, D2, D3 nonzero) the equilibria are the pairs of each body's 24, every one a critical
    point of spec_potential, and 4 x 4 of them energy-stable (the classical count for one rigid body)."""
    from mechanics.chain.engines import engine_for
    from mechanics.chain.solve import solve_chain
    from mechanics.chain.stability import chain_verdicts

    model = at_centre(preset_two(body1, body2), which)
    if not which[1]:  # body 2's hinge on its y or z axis: its axes relabelled
        moved = [Q for Q in PROPER if Q[0][0] == 0]
        model = relabel(model, (np.eye(3, dtype=int), np.array(moved[5 * axis])))
    c = two_body_coefficients(*seed_bodies(model))
    assert c.K == 0 and engine_for(model) == "strata"
    answer = solve_chain(model)
    assert answer.method == "strata" and answer.isolated_complete
    check_equilibria(model, answer.system, list(answer.equilibria) + list(answer.family_members))
    if any(d == 0 for d in c.D1 + c.D2 + c.D3):
        event("a body with two equal moments about its centre: families")
        return
    event("both bodies with distinct moments")
    assert answer.complete and len(answer.equilibria) == 24 * 24 == answer.degree
    assert sum(v.verdict == "stable" for v in chain_verdicts(answer)) == 4 * 4


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_an_axisymmetric_body_hinged_at_its_centre_turns_about_its_own_axis(axis):
    """Body 2 symmetric about its axis e_k and hinged at its centre turns freely about e_k: e_k is put on seed 001's x
    (mechanics.chain.seed.centre_axis), so the two-body engine sees its B = C and solves on the gauge slice. Every
    equilibrium is then one of 24 x 6 circles (body 1's 24 orientations, body 2's axis along one of the six orbital
    half-axes, turned about it): each listed member is a critical point of spec_potential, turned about e_k it stays
    one, and its axis e_k is an orbital axis."""
    from mechanics.chain.engines import engine_for
    from mechanics.chain.solve import solve_chain

    moments = [F(12)] * 3
    moments[axis] = F(2)
    body1 = ChainBody(F(100), principal(30, 40, 50), None, (F(1), F(0), F(0)))
    model = ChainModel((body1, ChainBody(F(10), principal(*moments), CENTRE, None)))
    assert free_axes(model) == (None, axis) and engine_for(model) == "strata"
    answer = solve_chain(model)
    assert answer.method == "strata" and answer.isolated_complete and not answer.equilibria
    if axis:
        assert any(
            f"body 2 is hinged at its centre and symmetric about its {'xyz'[axis]} axis" in n
            for n in answer.notes
        )
    members = list(answer.family_members)
    assert members
    check_equilibria(model, answer.system, members)
    turn = Rotation.from_rotvec(0.7 * np.eye(3)[axis]).as_matrix()
    turned_members = [
        replace(e, matrices=(np.asarray(e.matrices[0]), np.asarray(e.matrices[1]) @ turn)) for e in members
    ]
    R1, R2 = (np.array([np.asarray(e.matrices[i], float) for e in turned_members]) for i in (0, 1))
    assert np.all(np.abs(torques(model, R1, R2)) < 1e-9 * 100)
    u = np.array(
        [np.asarray(e.matrices[1], float)[:, axis] for e in members]
    )  # body 2's axis in orbital axes
    assert np.allclose(np.sort(np.abs(u), axis=1), [0, 0, 1], atol=TOL)
    assert len({tuple(np.round(e.matrices[0], 9).ravel()) for e in members}) == 24
