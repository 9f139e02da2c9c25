"""Chain verdicts: the Hessian from Q and the pencil from the chain's kinetic energy against the seed-001 derivations."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import sympy as sp
from chain_strategies import cayley, hinged, masses, moments, preset_two
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mechanics.chain.model import ChainBody, ChainModel, principal
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import chain_hessian, chain_pencil, chain_pencil_certified, chain_verdict
from mechanics.core.derivation.linearization import linearize, linearize_certified, potential_coefficients
from mechanics.core.derivation.potential import hessian
from mechanics.rigid_body.verdicts import rigid_body_chain
from mechanics.two_body.verdicts import two_body_chain

small = st.fractions(min_value=-2, max_value=2, max_denominator=5)
rotations = st.tuples(small, small, small).map(
    lambda abc: [
        [F(int(sp.fraction(x)[0]), int(sp.fraction(x)[1])) for x in row] for row in cayley(*abc).tolist()
    ]
)

SETTINGS = settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(hinged, hinged, rotations, rotations)
def test_hessian_is_seed_001_hessian(body1, body2, R1, R2):
    """At any exact rotations (not only equilibria) the Hessian from Q equals mechanics.core.derivation.potential's, exactly."""
    model = preset_two(body1, body2)
    ours = chain_hessian(model, [R1, R2])
    theirs = hessian(potential_coefficients(two_body_chain(body1, body2)), [R1, R2])
    assert ours == theirs


@SETTINGS
@given(hinged, hinged, rotations, rotations)
def test_pencil_is_seed_001_linearisation(body1, body2, R1, R2):
    """M and G from the chain's T equal mechanics.core.derivation.linearization's (seed 001 (1.2)) at any rotations."""
    model = preset_two(body1, body2)
    Rs = [np.array(R, float) for R in (R1, R2)]
    theirs = linearize(two_body_chain(body1, body2), Rs)
    ours = chain_pencil(model, Rs, theirs.K)
    scale = 1 + np.abs(theirs.M).max() + np.abs(theirs.G).max()
    assert np.abs(ours.M - theirs.M).max() < 1e-10 * scale
    assert np.abs(ours.G - theirs.G).max() < 1e-10 * scale


@SETTINGS
@given(hinged, hinged, rotations, rotations)
def test_certified_pencil_is_seed_001_certified_linearisation(body1, body2, R1, R2):
    """At exact rotations the chain's certified pencil is mechanics.core.derivation.linearization's exactly; at balls around them
    it encloses that (the verdicts' pencil: no floats, no step size)."""
    from flint import arb

    model = preset_two(body1, body2)
    theirs = linearize_certified(two_body_chain(body1, body2), [R1, R2])
    ours = chain_pencil_certified(model, [R1, R2], chain_hessian(model, [R1, R2]))
    assert ours.M == [list(r) for r in theirs.M] and ours.G == [list(r) for r in theirs.G]
    balls = [[[arb(float(x), 1e-12) for x in row] for row in R] for R in (R1, R2)]
    wide = chain_pencil_certified(model, balls, chain_hessian(model, balls))
    for X, Y in ((wide.M, ours.M), (wide.G, ours.G)):
        for a in range(6):
            for k in range(6):
                assert X[a][k].overlaps(arb(float(Y[a][k]), 1e-15 * (1 + abs(float(Y[a][k])))))


@SETTINGS
@given(masses, moments(), rotations)
def test_one_body_pencil_is_the_rigid_body(mass, inertia, R):
    model = ChainModel((ChainBody(mass, principal(inertia.A, inertia.B, inertia.C)),))
    Rf = np.array(R, float)
    theirs = linearize(rigid_body_chain(inertia), [Rf])
    ours = chain_pencil(model, [Rf], theirs.K)
    assert np.allclose(ours.M, theirs.M) and np.allclose(ours.G, theirs.G, atol=1e-10)


def test_rigid_body_verdicts_four_stable():
    """One body with distinct moments: 4 energy-stable (Lagrange), as SPEC.md says; the rest decided too."""
    result = solve_chain(ChainModel((ChainBody(F(1), principal(30, 40, 50)),)))
    verdicts = [chain_verdict(result.model, e).verdict for e in result.equilibria]
    assert verdicts.count("stable") == 4 and "undetermined" not in verdicts


def test_rigid_body_with_a_full_tensor_has_the_same_verdicts():
    """The same body in turned axes (tensor R^T J R): the verdict counts do not change."""
    P = cayley(F(1, 2), F(-1, 3), F(1, 4))
    J = P.T * sp.diag(30, 40, 50) * P
    tensor = tuple(
        tuple(F(int(sp.fraction(J[a, b])[0]), int(sp.fraction(J[a, b])[1])) for b in range(3))
        for a in range(3)
    )
    turned = solve_chain(ChainModel((ChainBody(F(1), tensor),)))
    plain = solve_chain(ChainModel((ChainBody(F(1), principal(30, 40, 50)),)))
    count = lambda r: sorted(chain_verdict(r.model, e).verdict for e in r.equilibria)  # noqa: E731
    assert count(turned) == count(plain)


def test_planar_verdicts_of_the_worked_example():
    """Two rods end to end in the orbital plane: the straight chain along the radius vector is energy-stable."""
    rod = principal(1, 2, 2)
    model = ChainModel(
        (ChainBody(F(1), rod, None, (F(1), 0, 0)), ChainBody(F(1), rod, (F(-1), 0, 0), None)), planar=True
    )
    result = solve_chain(model)
    assert result.complete and len(result.equilibria) == 16
    by_pitch = {
        tuple(round(float(np.arctan2(R[0, 2], R[0, 0])), 6) for R in e.matrices): chain_verdict(
            model, e
        ).verdict
        for e in result.equilibria
    }
    half = round(np.pi / 2, 6)
    assert by_pitch[(half, half)] == "stable" and by_pitch[(-half, -half)] == "stable"
    assert by_pitch[(0.0, 0.0)] == "unstable"  # the chain along the velocity
    assert list(by_pitch.values()).count("stable") == 4
    vertical = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    assert chain_hessian(model, [vertical, vertical], spatial=False) == [
        [6, 0],
        [0, 6],
    ]  # README's hand computation
