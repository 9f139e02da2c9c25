"""Verdicts for one rigid body: the chain of one body (L = 0, no coupling) judged by the core rules (SPEC.md)."""

from __future__ import annotations

from typing import Any

from mechanics.core.derivation.linearization import HingedChain
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.orbits import one_per_orbit
from mechanics.core.verdicts.scope import RIGID_BODY
from mechanics.core.verdicts.stability import StabilityVerdict, hinged_chain_verdict
from mechanics.rigid_body.equilibria import RigidBodyEquilibria

SCOPE = RIGID_BODY
"""One rigid body, judged over its three small rotations."""


def rigid_body_chain(inertia: Inertia) -> HingedChain:
    """One rigid body: L = 0, no coupling."""
    return HingedChain(A=(inertia.A,), B=(inertia.B,), C=(inertia.C,), L=(0,))


def rigid_body_verdict(inertia: Inertia, R: Any, beyond_linear: bool = True) -> StabilityVerdict:
    """Verdict for one rigid body (moments A, B, C) at the equilibrium R (a matrix or its balls; SPEC.md)."""
    return hinged_chain_verdict(rigid_body_chain(inertia), [R], beyond_linear)


def rigid_body_verdicts(
    inertia: Inertia, answer: RigidBodyEquilibria, beyond_linear: bool = True
) -> list[StabilityVerdict]:
    """One verdict per equilibrium of `answer`, judged once per orbit of the sign group, at its certified balls.

    >>> from collections import Counter
    >>> from fractions import Fraction as F
    >>> from mechanics.rigid_body.equilibria import solve_rigid_body
    >>> body = Inertia(F(30), F(40), F(50))
    >>> sorted(Counter(v.verdict for v in rigid_body_verdicts(body, solve_rigid_body(body))).items())
    [('stable', 4), ('unstable', 20)]
    """
    eqs = answer.equilibria
    return one_per_orbit(
        [e.point.orbit for e in eqs],
        lambda k: rigid_body_verdict(inertia, ball_matrix(eqs[k].R, eqs[k].radius), beyond_linear),
    )
