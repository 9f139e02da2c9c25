"""Two bodies joined by a spherical hinge on their x-axes (seed 001): the system (2.1)-(2.2) and its solutions.

The model's vocabulary: `Parameters` (the coefficients D1, D2, D3, K of V; from physical bodies by
`two_body_coefficients`, from the paper's m1, m2, n1, n2 by `dimensionless_coefficients`), `system`, `solve`,
`verdicts` (one per equilibrium, judged once per orbit; with the bodies, the linearisation too) and `Answer`.

>>> from fractions import Fraction as F
>>> c = dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10))
>>> len(system(c).equations), system(c).nvars
(12, 12)
"""

from mechanics.core.geometry.parameters import HingedBody, dimensionless_coefficients, two_body_coefficients
from mechanics.core.geometry.parameters import TwoBodyCoefficients as Parameters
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
from mechanics.two_body.verdicts import dimensionless_verdict, physical_verdict, two_body_verdicts

system = two_body_system
solve = solve_two_body
verdicts = two_body_verdicts
Answer = TwoBodyEquilibria

__all__ = [
    "COLUMN_PAIRS",
    "SIGN_GENERATORS",
    "VARIABLES",
    "Answer",
    "HingedBody",
    "Parameters",
    "TwoBodyEquilibria",
    "TwoBodyEquilibrium",
    "dimensionless_coefficients",
    "dimensionless_verdict",
    "physical_verdict",
    "solve",
    "solve_dimensionless",
    "solve_physical",
    "solve_two_body",
    "system",
    "two_body_coefficients",
    "two_body_system",
    "two_body_verdicts",
    "verdicts",
]
