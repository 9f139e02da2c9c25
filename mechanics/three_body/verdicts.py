"""Verdicts for the three-body chain of seed 000 at its planar equilibria: the chain's Lagrangian (5) judged by the
core rules, at pitch matrices whose sines are exact and whose cosines are balls around +-sqrt(1 - sin^2)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from mechanics.core.derivation.linearization import HingedChain, linearize_certified
from mechanics.core.geometry.orientation import pitch_matrix
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.numbers.intervals import to_arb
from mechanics.core.numbers.rationals import quotient
from mechanics.core.verdicts.families import cyclic_coordinates, family_verdict
from mechanics.core.verdicts.scope import spherical
from mechanics.core.verdicts.stability import StabilityVerdict, hinged_chain_verdict, in_plane_instability
from mechanics.three_body.planar import PlanarEquilibrium, PlanarSolution, ThreeBodyChain

PITCH = (1, 4, 7)
"""The pitch coordinates (each body about its y axis) among the nine."""

SCOPE = spherical(3)
"""Seed 000 (24): planar equilibria judged in space, over alpha_i, beta_i, gamma_i of all three bodies."""


def three_body_chain(masses: Sequence, inertias: Sequence[Inertia], a1, a2, s1, s2) -> HingedChain:
    """Seed 000 (5): L_1..L_3 and N_1 (pair 2-3), N_2 (pair 3-1), N_3 (pair 1-2); body 3 is the middle body."""
    m1, m2, m3 = masses
    m = m1 + m2 + m3
    L = (
        (1 - quotient(m1, m)) * m1 * a1**2,
        (1 - quotient(m2, m)) * m2 * a2**2,
        m1 * s1**2 + m2 * s2**2 - quotient(m1 * s1 + m2 * s2, m) * (m1 * s1 + m2 * s2),
    )
    N1 = (m1 * s1 - (m1 + m3) * s2) * quotient(m2, m) * a2
    N2 = (m2 * s2 - (m2 + m3) * s1) * quotient(m1, m) * a1
    N3 = -quotient(m1 * m2, m) * a1 * a2
    return HingedChain(
        A=tuple(i.A for i in inertias),
        B=tuple(i.B for i in inertias),
        C=tuple(i.C for i in inertias),
        L=L,
        N=(((1, 2), N1), ((0, 2), N2), ((0, 1), N3)),
    )


def hinged_chain(chain: ThreeBodyChain) -> HingedChain:
    """The chain's inertial data (5) for the Lagrangian (body 3 in the middle)."""
    return three_body_chain(
        (chain.body1.mass, chain.body2.mass, chain.body3.mass),
        (chain.body1.inertia, chain.body2.inertia, chain.body3.inertia),
        chain.body1.hinge,
        chain.body2.hinge,
        *chain.body3.hinges,
    )


def pitch_balls(e: PlanarEquilibrium) -> list[list[list[Any]]]:
    """The equilibrium's three pitch matrices (1.1) as balls: exact sines, cos alpha a ball around +-sqrt(cos^2)."""
    cos = [sg * to_arb(q).sqrt() for sg, q in zip(e.cos_sign, e.cos2)]
    return [pitch_matrix(to_arb(s), c) for s, c in zip(e.sin, cos)]


def planar_verdict(chain: ThreeBodyChain, e: PlanarEquilibrium) -> StabilityVerdict:
    """The verdict of seed 000's chain at a planar equilibrium (in space: all three bodies free to turn).

    A body symmetric about its x axis (B = C, A > 0) spins freely about it in space: the planar equilibrium is then a
    member of a family of spatial equilibria, judged modulo that spin (mechanics.core.verdicts.families)."""
    hinged, Rs = hinged_chain(chain), pitch_balls(e)
    v = family_verdict(hinged, Rs) if cyclic_coordinates(hinged) else hinged_chain_verdict(hinged, Rs)
    if v.verdict != "undetermined":
        return v
    return in_plane_instability(v, linearize_certified(hinged, Rs), PITCH)


def planar_verdicts(chain: ThreeBodyChain, solution: PlanarSolution) -> list[StabilityVerdict]:
    """One verdict per isolated equilibrium of `solution`, in its order.

    Three equal rods hinged end to end (seed 000): 56 isolated planar equilibria, 4 of them stable.

    >>> from collections import Counter
    >>> from fractions import Fraction as F
    >>> from mechanics.three_body.planar import EndBody, MiddleBody, chain_coefficients, planar_equilibria
    >>> rod = Inertia(F(0), F(1, 3), F(1, 3))
    >>> chain = ThreeBodyChain(EndBody(F(1), rod, F(1)), EndBody(F(1), rod, F(-1)), MiddleBody(F(1), rod, (F(-1), F(1))))
    >>> solution = planar_equilibria(chain_coefficients(chain))
    >>> solution.count, solution.complete
    (56, True)
    >>> sorted(Counter(v.verdict for v in planar_verdicts(chain, solution)).items())
    [('stable', 4), ('unstable', 52)]
    """
    return [planar_verdict(chain, e) for e in solution.equilibria]
