"""The families of one rigid body with equal moments: an exact member of each and its verdict on the normal space.

With two equal moments the body turns freely about the third axis (SPEC.md 'Model: one rigid body'; the classical
circles of equilibria), and the solver lists each family by its equations (groebner.Component).  A member with
rational entries always exists (mechanics.core.verdicts.members: signed permutations turned by (cos, sin) = (3/5, 4/5)); it is
checked exactly against the family's equations and against grad V = 0.  Its verdict is mechanics.core.verdicts.families.family_verdict: the
spin about the symmetry axis Routh-reduced, `stable` meaning stable modulo that spin.
"""

from __future__ import annotations

from fractions import Fraction

from groebner import Component
from mechanics.core.derivation.potential import gradient, rigid_body_coefficients
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.families import (
    NOT_A_SYMMETRY_FAMILY,
    FamilyJudgement,
    NotJudged,
    family_verdict,
    symmetry_axes,
)
from mechanics.core.verdicts.members import rational_member, spin_generated
from mechanics.rigid_body.equilibria import VARIABLES, RigidBodyEquilibria
from mechanics.rigid_body.verdicts import rigid_body_chain

NO_MEMBER = "no rational member found among the candidates (mechanics.core.verdicts.members.candidates)"


def family_member(inertia: Inertia, c: Component) -> list[list[Fraction]] | None:
    """An exact rational member of the family c: on its equations and an exact equilibrium (grad V = 0), or None."""
    coeffs = rigid_body_coefficients(inertia)
    found = rational_member(c, VARIABLES, lambda Rs: all(g == 0 for g in gradient(coeffs, Rs)))
    return found[0] if found is not None else None


def rigid_body_family_judgements(inertia: Inertia, answer: RigidBodyEquilibria) -> list[FamilyJudgement]:
    """Each family of `answer` with an exact member and its verdict on the normal space (family_verdict)."""
    chain = rigid_body_chain(inertia)
    spins = [(0, a) for a in symmetry_axes(chain, 0)]
    out = []
    for c in answer.families:
        R = family_member(inertia, c)
        if R is None:
            out.append(FamilyJudgement(None, NotJudged(NO_MEMBER)))
        elif spins and not spin_generated(c, VARIABLES, [R], spins):
            out.append(FamilyJudgement((R,), NotJudged(NOT_A_SYMMETRY_FAMILY)))
        else:
            out.append(FamilyJudgement((R,), family_verdict(chain, [R])))
    return out
