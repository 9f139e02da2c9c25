"""Two bodies joined by a spherical hinge on their x-axes (seed 001): the system (2.1)-(2.2) and its solutions."""

from mechanics.two_body.equilibria import (
    COLUMN_PAIRS,
    SIGN_GENERATORS,
    VARIABLES,
    TwoBodyEquilibria,
    TwoBodyEquilibrium,
    solve_dimensionless,
    solve_physical,
    solve_two_body,
    two_body_system,
)

__all__ = [
    "COLUMN_PAIRS",
    "SIGN_GENERATORS",
    "VARIABLES",
    "TwoBodyEquilibria",
    "TwoBodyEquilibrium",
    "solve_dimensionless",
    "solve_physical",
    "solve_two_body",
    "two_body_system",
]
