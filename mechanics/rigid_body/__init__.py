"""One rigid body on a circular orbit: the classical 24 equilibria (SPEC.md 'Model: one rigid body').

The model's vocabulary: `Parameters` (principal moments A, B, C), `system`, `solve`, `verdicts` (one per
equilibrium, judged once per orbit of the sign group) and the answer type `Answer`.

>>> from fractions import Fraction as F
>>> body = Parameters(F(30), F(40), F(50))
>>> len(system(body).equations), len(solve(body).equilibria)
(6, 24)
"""

from mechanics.core.geometry.parameters import Inertia as Parameters
from mechanics.rigid_body.equilibria import (
    COLUMN_PAIRS,
    SIGN_GENERATORS,
    VARIABLES,
    RigidBodyEquilibria,
    RigidBodyEquilibrium,
    rigid_body_system,
    solve_rigid_body,
)
from mechanics.rigid_body.verdicts import rigid_body_verdict, rigid_body_verdicts

system = rigid_body_system
solve = solve_rigid_body
verdicts = rigid_body_verdicts
Answer = RigidBodyEquilibria

__all__ = [
    "COLUMN_PAIRS",
    "SIGN_GENERATORS",
    "VARIABLES",
    "Answer",
    "Parameters",
    "RigidBodyEquilibria",
    "RigidBodyEquilibrium",
    "rigid_body_system",
    "rigid_body_verdict",
    "rigid_body_verdicts",
    "solve",
    "solve_rigid_body",
    "system",
    "verdicts",
]
