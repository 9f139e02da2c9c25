"""Three hinged bodies in the orbital plane (seed 000): the system (10) and its groups (11)-(18).

The model's vocabulary: `Parameters` (the chain: two end bodies and the middle one), `coefficients` (L_i, N_i of
(5)), `system` (10) of the coefficients, `solve` (every group), `verdicts` (the spatial Lagrangian at each planar
equilibrium) and `Answer`.

>>> from fractions import Fraction as F
>>> from mechanics.core.geometry.parameters import Inertia
>>> rod = Inertia(F(0), F(1, 3), F(1, 3))
>>> chain = Parameters(EndBody(F(1), rod, F(1)), EndBody(F(1), rod, F(-1)), MiddleBody(F(1), rod, (F(-1), F(1))))
>>> len(system(coefficients(chain))), solve(coefficients(chain)).count
(6, 56)
"""

from mechanics.three_body.planar import (
    EndBody,
    MiddleBody,
    PlanarSolution,
    ThreeBodyChain,
    chain_coefficients,
    planar_equilibria,
    planar_system,
)
from mechanics.three_body.planar import ThreeBodyChain as Parameters
from mechanics.three_body.verdicts import hinged_chain, planar_verdict, planar_verdicts, three_body_chain

coefficients = chain_coefficients
system = planar_system
solve = planar_equilibria
verdicts = planar_verdicts
Answer = PlanarSolution

__all__ = [
    "Answer",
    "EndBody",
    "MiddleBody",
    "Parameters",
    "PlanarSolution",
    "ThreeBodyChain",
    "chain_coefficients",
    "coefficients",
    "hinged_chain",
    "planar_equilibria",
    "planar_system",
    "planar_verdict",
    "planar_verdicts",
    "solve",
    "system",
    "three_body_chain",
    "verdicts",
]
