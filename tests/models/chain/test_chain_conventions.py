"""Conventions of the chain model: relabelling a body's axes moves its matrix columns and nothing else.

Body 2 of seed 001 described in new axes x' = P^T x (P a proper rotation, v_old = P v_new): its hinge point is
P^T (a2, 0, 0), its tensor P^T J P. Then R2' = R2 P, so with P e_y = e_x (hinge on the y axis) the new columns are
(-y, x, z) of the old ones, and the torques about the new axes are P^T times the old torques.
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import sympy as sp
from chain_strategies import cayley, hinged, preset_two
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mechanics.chain.model import ChainBody, ChainModel, Tensor, chain_system, principal
from mechanics.chain.solve import solve_chain
from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.two_body.equilibria import solve_two_body

P_SWAP = ((0, 1, 0), (-1, 0, 0), (0, 0, 1))
"""A proper rotation with P e_y = e_x: the hinge moves to the y axis, moments A, B swap."""


def _tensor(rows: list[list[F]]) -> Tensor:
    """A 3 x 3 list of rationals as the model's Tensor."""
    r = [(row[0], row[1], row[2]) for row in rows]
    return (r[0], r[1], r[2])


def relabelled(body1: HingedBody, body2: HingedBody, P) -> ChainModel:
    """Seed 001 with body 2 in the axes x' = P^T x."""
    Pm = sp.Matrix(P)
    i2 = body2.inertia
    J = Pm.T * sp.diag(i2.A, i2.B, i2.C) * Pm
    prev = Pm.T * sp.Matrix([body2.hinge, 0, 0])
    q = lambda x: F(int(sp.fraction(x)[0]), int(sp.fraction(x)[1]))  # noqa: E731
    i1 = body1.inertia
    return ChainModel(
        (
            ChainBody(body1.mass, principal(i1.A, i1.B, i1.C), None, (body1.hinge, F(0), F(0))),
            ChainBody(
                body2.mass,
                _tensor([[q(J[a, b]) for b in range(3)] for a in range(3)]),
                (q(prev[0]), q(prev[1]), q(prev[2])),
                None,
            ),
        )
    )


def _expr(f, xs):
    return sum(
        sp.Rational(c.numerator, c.denominator) * sp.prod([x**e for x, e in zip(xs, m)]) for m, c in f.terms
    )


small = st.fractions(min_value=-2, max_value=2, max_denominator=4)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hinged, hinged, st.one_of(st.just(None), st.tuples(small, small, small)))
def test_relabelled_system_is_seed_001_rotated(body1, body2, abc):
    """Rows y2' = y2 P, z2' = z2 P substituted: body 2's torques are P^T times seed 001's, the rest unchanged."""
    P = sp.Matrix(P_SWAP) if abc is None else cayley(*abc)
    old = chain_system(preset_two(body1, body2))
    new = chain_system(relabelled(body1, body2, P.tolist()))
    xs = sp.symbols(old.variables)
    y2, z2 = sp.Matrix([xs[6:9]]), sp.Matrix([xs[9:12]])
    y2n, z2n = y2 * P, z2 * P
    sub = {xs[6 + k]: y2n[k] for k in range(3)} | {xs[9 + k]: z2n[k] for k in range(3)}
    o = [_expr(f, xs) for f in old.equations]
    n = [sp.expand(_expr(f, xs).xreplace(sub)) for f in new.equations]
    for k in range(6):  # body 1: its torques and constraints see body 2 only through y2 . (a2, 0, 0)
        assert sp.expand(n[k] - o[k]) == 0
    torque_old = sp.Matrix(o[6:9])
    torque_new = P.T * torque_old
    for k in range(3):
        assert sp.expand(n[6 + k] - torque_new[k]) == 0
    for k in range(9, 12):  # unit rows and orthogonality are invariant
        assert sp.expand(n[k] - o[k]) == 0


def test_relabelled_answer_is_seed_001_with_columns_moved():
    """Solved both ways: body 2's matrices are R2 P (columns -y, x, z of seed 001's), body 1's unchanged. The chain
    is routed to the two-body engine (mechanics.chain.seed relabels body 2's axes back to seed 001's): well under
    a second, where the whole ideal took minutes."""
    body1 = HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1))
    body2 = HingedBody(F(60), Inertia(F(20), F(35), F(45)), F(-2))
    theirs = solve_two_body(two_body_coefficients(body1, body2))
    model = relabelled(body1, body2, P_SWAP)
    ours = solve_chain(model)
    assert ours.method == "strata" and ours.system == chain_system(model)
    assert ours.complete and theirs.complete and len(ours.equilibria) == len(theirs.equilibria)
    assert (ours.complex_count, ours.degree) == (theirs.complex_count, theirs.degree)
    P = np.array(P_SWAP, float)
    key = lambda R1, R2: tuple(np.round(np.concatenate([R1.ravel(), R2.ravel()]), 7) + 0.0)  # noqa: E731
    assert {key(*e.matrices) for e in ours.equilibria} == {key(e.R1, e.R2 @ P) for e in theirs.equilibria}
