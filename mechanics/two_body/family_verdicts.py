"""Verdicts for the families of two hinged bodies (seed 001) with an axisymmetric body (D3_i = 0, B_i = C_i).

Such a body turns freely about its x axis, so every equilibrium lies on a family, listed once per meeting with the
gauge slice x23 = 0 (mechanics.two_body.equilibria); each listing's certified member is judged on the family's
normal space: physical input by mechanics.core.verdicts.families.family_verdict (the spins Routh-reduced), dimensionless
input by the energy test on the normal space alone (family_energy_verdict: no kinetic energy).  The sign group maps
families onto families with the same verdict, so one member per orbit is judged.  A spin family the slice does not
cut (the body's x along Y) is listed by its equations: judged at an exact rational member when one exists and the
spins are checked to generate it.  Families the solver finds on bifurcation values (n1 m2 = -1, ...), which no
symmetry generates, are NotJudged with the reason.
"""

from __future__ import annotations

from mechanics.core.derivation.potential import two_body_potential_coefficients
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import HingedBody
from mechanics.core.verdicts.families import (
    FamilyJudgement,
    component_judgement,
    family_energy_verdict,
    family_verdict,
)
from mechanics.core.verdicts.orbits import one_per_orbit
from mechanics.two_body.equilibria import VARIABLES, TwoBodyEquilibria
from mechanics.two_body.verdicts import two_body_chain


def two_body_family_judgements(
    answer: TwoBodyEquilibria, bodies: tuple[HingedBody, HingedBody] | None = None
) -> list[FamilyJudgement]:
    """One FamilyJudgement per family of `answer` (in its order): a member and its verdict, judged once per orbit."""
    members = answer.family_members
    cyclic = tuple(3 * i for i in (0, 1) if answer.coefficients.D3[i] == 0)
    chain = two_body_chain(*bodies) if bodies is not None else None
    coeffs = two_body_potential_coefficients(answer.coefficients)

    def judge(k: int):
        e = members[k]
        Rs = [ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)]
        return family_verdict(chain, Rs) if chain is not None else family_energy_verdict(coeffs, Rs, cyclic)

    verdicts = one_per_orbit([e.point.orbit for e in members], judge)
    out = [FamilyJudgement((e.R1, e.R2), v) for e, v in zip(members, verdicts)]
    return out + [component_judgement(c, VARIABLES, chain, coeffs) for c in answer.families[len(members) :]]
