"""One rigid body on a circular orbit: the classical 24 equilibria (SPEC.md 'Model: one rigid body')."""

from mechanics.rigid_body.equilibria import (
    COLUMN_PAIRS,
    SIGN_GENERATORS,
    VARIABLES,
    RigidBodyEquilibria,
    RigidBodyEquilibrium,
    rigid_body_system,
    solve_rigid_body,
)

__all__ = [
    "COLUMN_PAIRS",
    "SIGN_GENERATORS",
    "VARIABLES",
    "RigidBodyEquilibria",
    "RigidBodyEquilibrium",
    "rigid_body_system",
    "solve_rigid_body",
]
