"""SPEC.md measured fact at m1 = 3/10, m2 = -7/10, n1 = 1/2, n2 = 17/10: of 480 real equilibria, 16 pass the energy
test and 240 have an odd number of negative Hessian eigenvalues (needs the lead's exact solver)."""

from __future__ import annotations

import importlib.util
from fractions import Fraction as F

import pytest

from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.core.verdicts.stability import OUT_OF_REACH_DIMENSIONLESS, RULE_ENERGY, RULE_ODD
from mechanics.two_body.verdicts import dimensionless_verdict


def _solver_landed() -> bool:
    try:
        return importlib.util.find_spec("mechanics.two_body.equilibria") is not None
    except ModuleNotFoundError:
        return False


@pytest.mark.skipif(not _solver_landed(), reason="solver not landed yet")
def test_spec_point_16_energy_stable_240_odd():
    from mechanics.two_body.equilibria import solve_dimensionless

    m1, m2, n1, n2 = F(3, 10), F(-7, 10), F(1, 2), F(17, 10)
    sol = solve_dimensionless(m1, m2, n1, n2)
    assert len(sol.equilibria) == 480
    coeffs = dimensionless_coefficients(m1, m2, n1, n2, coupling_sign=1)
    verdicts = [dimensionless_verdict(coeffs, e.R1, e.R2) for e in sol.equilibria]
    assert sum(v.rule == RULE_ENERGY for v in verdicts) == 16
    assert sum(v.hessian.negative % 2 == 1 for v in verdicts if v.hessian.negative is not None) == 240
    assert sum(v.rule == RULE_ODD for v in verdicts) == 240
    assert all(v.verdict != "linearly_stable" for v in verdicts)  # no kinetic energy: never claimed
    assert all(OUT_OF_REACH_DIMENSIONLESS in v.out_of_reach for v in verdicts if v.verdict == "undetermined")
    # K -> -K turns V into -V: the 16 minima become maxima (6 negative eigenvalues), odd counts stay odd
    flipped = [
        dimensionless_verdict(dimensionless_coefficients(m1, m2, n1, n2, -1), e.R1, e.R2)
        for e in sol.equilibria
    ]
    assert sum(v.hessian.negative == 6 for v in flipped) == 16
    assert sum(v.rule == RULE_ODD for v in flipped) == 240
