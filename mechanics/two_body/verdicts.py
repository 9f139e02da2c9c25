"""Verdicts for the two hinged bodies of seed 001: physical input gets the energy test and the linearisation;
dimensionless input (m1, m2, n1, n2) fixes V but not T, so only the energy test (the rest is out of reach)."""

from __future__ import annotations

from typing import Any

from mechanics.core.derivation.linearization import HingedChain
from mechanics.core.derivation.potential import two_body_potential_coefficients
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import HingedBody, TwoBodyCoefficients, reduced_mass
from mechanics.core.verdicts.orbits import one_per_orbit
from mechanics.core.verdicts.scope import spherical
from mechanics.core.verdicts.stability import StabilityVerdict, hinged_chain_verdict, potential_verdict
from mechanics.two_body.equilibria import TwoBodyEquilibria


def two_body_chain(body1: HingedBody, body2: HingedBody) -> HingedChain:
    """Seed 001 (1.2): L_i = M a_i^2, N_12 = -M a1 a2 with M = M1 M2 / (M1 + M2)."""
    M = reduced_mass(body1.mass, body2.mass)
    b = (body1, body2)
    return HingedChain(
        A=tuple(x.inertia.A for x in b),
        B=tuple(x.inertia.B for x in b),
        C=tuple(x.inertia.C for x in b),
        L=tuple(M * x.hinge**2 for x in b),
        N=(((0, 1), -M * body1.hinge * body2.hinge),),
    )


def physical_verdict(
    body1: HingedBody, body2: HingedBody, R1: Any, R2: Any, beyond_linear: bool = True
) -> StabilityVerdict:
    """Verdict at (R1, R2) for physical bodies: energy test and gyroscopic linearisation (SPEC.md)."""
    return hinged_chain_verdict(two_body_chain(body1, body2), [R1, R2], beyond_linear)


def dimensionless_verdict(c: TwoBodyCoefficients, R1: Any, R2: Any) -> StabilityVerdict:
    """Verdict at (R1, R2) from the coefficients of V alone (e.g. dimensionless_coefficients(m1, m2, n1, n2, sign)):
    the energy test; linearly_stable and unstable-by-linearisation are reported out of reach."""
    return potential_verdict(two_body_potential_coefficients(c), [R1, R2], None, dimensionless=True)


SCOPE = spherical(2)
"""Seed 001: two bodies on a spherical hinge, judged in space (the 6 x 6 Hessian over both bodies' angles)."""


def two_body_verdicts(
    answer: TwoBodyEquilibria, bodies: tuple[HingedBody, HingedBody] | None = None, beyond_linear: bool = True
) -> list[StabilityVerdict]:
    """One verdict per equilibrium of `answer`, judged once per orbit of the sign group, at its certified balls;
    with `bodies` (physical input) by `physical_verdict`, else from the answer's coefficients.

    SPEC.md's point m = (3/10, -7/10), n = (1/2, 17/10): 480 equilibria, 16 stable by the energy test; without T
    the linearisation is out of reach, so 224 stay undetermined.

    >>> from collections import Counter
    >>> from fractions import Fraction as F
    >>> from mechanics.core.geometry.parameters import dimensionless_coefficients
    >>> from mechanics.two_body.equilibria import solve_two_body
    >>> answer = solve_two_body(dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10)))
    >>> answer.complete, len(answer.equilibria), answer.complex_count
    (True, 480, 960)
    >>> sorted(Counter(v.verdict for v in two_body_verdicts(answer)).items())
    [('stable', 16), ('undetermined', 224), ('unstable', 240)]
    """
    eqs = answer.equilibria
    chain = None if bodies is None else two_body_chain(*bodies)  # one chain for every orbit

    def judge(k: int) -> StabilityVerdict:
        R1, R2 = ball_matrix(eqs[k].R1, eqs[k].radius1), ball_matrix(eqs[k].R2, eqs[k].radius2)
        if chain is None:
            return dimensionless_verdict(answer.coefficients, R1, R2)
        return hinged_chain_verdict(chain, [R1, R2], beyond_linear)

    return one_per_orbit([e.point.orbit for e in eqs], judge)
