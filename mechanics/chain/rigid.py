"""A chain of one body with principal axes is the rigid body: solved by its engine and judged by its verdicts, so
/v1/chain and /v1/rigid-body give one satellite one answer (issue 28), families and their verdicts included.

The chain's system of one body (mechanics.chain.model.chain_system) and the rigid body's (1.1)-(1.3) of
mechanics.rigid_body.equilibria are the same equations up to a nonzero factor each (`same_equations`, checked
exactly before solving): the same ideal and the same Jacobian up to row scaling, so the rigid body's certified boxes,
multiplicities, degree and families are the chain's.
"""

from __future__ import annotations

from collections import Counter
from fractions import Fraction

from groebner.system import Polynomial, System, integer_primitive
from mechanics.chain.model import ChainEquilibria, ChainModel, adopted_answer, chain_system
from mechanics.core.geometry.parameters import Inertia

RIGID_NOTE = "a chain of one body with principal axes: solved and judged as the rigid body (/v1/rigid-body)"


def rigid_inertia(model: ChainModel) -> Inertia | None:
    """The principal moments of a spatial chain of one body whose tensor is diagonal, else None."""
    if model.n != 1 or model.planar:
        return None
    J = model.bodies[0].inertia
    if any(J[a][c] != 0 for a in range(3) for c in range(3) if a != c):
        return None
    return Inertia(Fraction(J[0][0]), Fraction(J[1][1]), Fraction(J[2][2]))


def _primitive(f: Polynomial) -> tuple:
    """f's primitive integer form with a positive first coefficient: equal for f and any nonzero multiple of f."""
    terms = sorted(integer_primitive(f).items())
    sign = 1 if terms[0][1] > 0 else -1
    return tuple((m, sign * c) for m, c in terms)


def same_equations(ours: System, theirs: System) -> bool:
    """The two systems' equations agree one to one up to a nonzero factor each, in the same unknowns."""
    if ours.variables != theirs.variables:
        return False
    return Counter(map(_primitive, ours.equations)) == Counter(map(_primitive, theirs.equations))


def solve_one_body(model: ChainModel, progress=None) -> ChainEquilibria | None:
    """The rigid body's answer as the chain's (None when the chain is not one body with principal axes)."""
    from mechanics.rigid_body.equilibria import rigid_body_system, solve_rigid_body
    from mechanics.rigid_body.families import rigid_body_family_judgements
    from mechanics.rigid_body.verdicts import rigid_body_verdicts

    inertia = rigid_inertia(model)
    if inertia is None:
        return None
    system = chain_system(model)
    if not same_equations(system, rigid_body_system(inertia)):
        return None
    result = solve_rigid_body(inertia, progress)
    return adopted_answer(
        model,
        system,
        result,
        (RIGID_NOTE,),
        judged=lambda: rigid_body_verdicts(inertia, result),
        judged_families=lambda: rigid_body_family_judgements(inertia, result),
    )
