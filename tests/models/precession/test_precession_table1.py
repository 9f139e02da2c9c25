"""Seed 002, Table 1: the boundaries of the parametric-resonance tongues for small e, term by term.

Each tongue is located on the monodromy matrix at two eccentricities e and 2e (mechanics.precession.tongues:
the edge function vanishes on its edges), and the coefficient of e^k is extracted by Richardson extrapolation,
removing the next even term.  alpha_0 is the exact generating point, so no printed digit enters the computation.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from mechanics.precession.circular import lower_stability_bound
from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.monodromy import fundamental_solution
from mechanics.precession.resonance import generating_points
from mechanics.precession.tongues import edge_value, tongue

ALPHA_0 = {  # row of Table 1 -> its alpha_0: closed forms, or our root for the omega_1 - omega_2 = N rows
    2: float((3 * sp.sqrt(494) - 37) / 34),
    6: float((sp.sqrt(4414) - 39) / 22),
    7: generating_points(1, 1, 2)[0].alpha0,
    8: float((sp.sqrt(70) + 1) / 6),
    9: float((3 * sp.sqrt(665) - 43) / 22),
    10: generating_points(1, 1, 3)[0].alpha0,
    11: float((3 * sp.sqrt(2566) - 79) / 38),
}
RELATION = {
    2: (2, 0, 3),
    6: (2, 0, 5),
    7: (1, 1, 2),
    8: (0, 2, -1),
    9: (2, 0, 6),
    10: (1, 1, 3),
    11: (2, 0, 7),
}


def _richardson(f, e):
    """f(0) from f(e), f(2e) when f(e) = f(0) + c e^2 + O(e^4)."""
    return (4 * f(e) - f(2 * e)) / 3


def _tongue(row, e, below=0.5, above=0.1):
    """Row's tongue at e, searched for in alpha_0 - below e^2 < alpha < alpha_0 + above e^2."""
    a0 = ALPHA_0[row]
    return tongue(*RELATION[row], e, a0 - below * e * e, a0 + above * e * e)


def test_row2_narrowest_printed_tongue_alpha2_pm():
    """alpha_2^+- = 0.872892 + 0.06143 e^2 +- 0.000756 e^3: the narrowest tongue whose width Table 1 prints."""
    t = {e: _tongue(2, e) for e in (0.05, 0.1)}
    centre = _richardson(lambda e: (t[e].centre - ALPHA_0[2]) / e**2, 0.05)
    half = _richardson(lambda e: t[e].width / 2 / e**3, 0.05)
    assert centre == pytest.approx(0.06143, abs=1e-5)
    assert half == pytest.approx(0.000756, rel=2e-3)


def test_row10_alpha10_pm_with_e3_term():
    """alpha_10^+- = 1.790815 - 0.352016 e^2 +- 0.071064 e^3."""
    t = {e: _tongue(10, e) for e in (0.05, 0.1)}
    assert _richardson(lambda e: (t[e].centre - ALPHA_0[10]) / e**2, 0.05) == pytest.approx(
        -0.352016, abs=5e-6
    )
    assert _richardson(lambda e: t[e].width / 2 / e**3, 0.05) == pytest.approx(0.071064, rel=1e-4)


def test_row7_two_e2_edges():
    """alpha_7^+ = 1.342021 + 0.063727 e^2, alpha_7^- = 1.342021 - 0.406342 e^2."""
    t = {e: _tongue(7, e, below=0.6, above=0.2) for e in (0.05, 0.1)}
    lower = _richardson(lambda e: (t[e].edges[0] - ALPHA_0[7]) / e**2, 0.05)
    upper = _richardson(lambda e: (t[e].edges[1] - ALPHA_0[7]) / e**2, 0.05)
    assert lower == pytest.approx(-0.406342, abs=5e-6)
    assert upper == pytest.approx(0.063727, abs=5e-6)


def test_row8_linear_tongue():
    """alpha_8^+- = 1.561100 +- 0.175856 e: the only tongue that opens linearly (2 omega_2 = 1)."""
    t = {e: tongue(*RELATION[8], e, ALPHA_0[8] - 0.3 * e, ALPHA_0[8] + 0.3 * e) for e in (0.01, 0.02)}
    assert _richardson(lambda e: t[e].width / 2 / e, 0.01) == pytest.approx(0.175856, abs=2e-6)


@pytest.mark.parametrize("row, alpha2", [(6, -0.085515), (9, -0.178069), (11, -0.272971)])
def test_single_equation_rows_centre(row, alpha2):
    """Rows 6, 9, 11 print one equation: the tongue is thinner than the e^3 order, its centre moves as alpha2 e^2.

    At e = 0.05, 0.1 these tongues are closed to the integration's resolution; the centre is where the edge
    function is least (it touches zero there), which moves with the tongue.
    """
    t = {e: _tongue(row, e) for e in (0.05, 0.1)}
    assert _richardson(lambda e: (t[e].centre - ALPHA_0[row]) / e**2, 0.05) == pytest.approx(alpha2, abs=1e-5)


@pytest.mark.parametrize("row, e, N", [(6, 0.2, 5), (9, 0.2, 6), (11, 0.3, 7)])
def test_single_equation_rows_are_higher_order(row, e, N):
    """The widths of the tongues 2 omega_1 = N grow like e^k with k > 3 ('+ 0 e^3' in Table 1); for N = 5, k = 5.

    The tongue 2 omega_1 = N is opened by the N-th harmonic of rho = 1 + e cos nu, which enters at order e^N;
    the measured exponent between e and 1.5 e is 5.0 for N = 5, 5.4 for N = 6 and 6.4 for N = 7 (the next
    terms of the width series still matter at these e).
    """
    w = [_tongue(row, x, below=0.6).width for x in (e, 1.5 * e)]
    exponent = np.log(w[1] / w[0]) / np.log(1.5)
    assert exponent > 4.5
    if N == 5:
        assert exponent == pytest.approx(5.0, abs=0.1)


def test_row1_lower_boundary_alpha1():
    """alpha_1 = 0.8706225 + 0.0647509 e^2 + 0 e^3: the edge omega_1 = omega_2 (a Krein collision)."""
    a0 = lower_stability_bound()

    def coefficient(e):
        root = brentq(lambda a: edge_value(1, 1, 0, a, e), a0 - 0.01 * e * e, a0 + 0.2 * e * e, xtol=1e-15)
        return (root - a0) / e**2

    assert _richardson(coefficient, 0.025) == pytest.approx(0.0647509, abs=1e-7)


def test_row12_upper_boundary_alpha12():
    """alpha_12 = 2 - 3/4 e^2 + 0 e^3: the edge 2 omega_2 = 0 (a multiplier +1)."""

    def coefficient(e):
        root = brentq(lambda a: edge_value(0, 2, 0, a, e), 2 - 2 * e * e, 2 - 1e-12, xtol=1e-15)
        return (root - 2) / e**2

    assert _richardson(coefficient, 0.025) == pytest.approx(-0.75, abs=1e-6)


@pytest.mark.parametrize("e", [0.1, 0.5, 0.9])
def test_rows3_to_5_alpha_1_is_a_line_of_identity_monodromy(e):
    """alpha_{3,4,5} = 1 for every e: X(2 pi) = I on the whole line, so all three resonances hold there at once.

    Independent reason: at C = A the body is a sphere, the gravity torque vanishes and the absolute angular
    velocity w is constant; with beta = -1 the body turns by -2 pi per orbit.  exp is critical at a rotation by
    2 pi (d exp_X Y keeps only the part of Y along X), so a perturbation of w across the axis changes the
    orientation after one orbit only at second order: the linear system (2) has X(2 pi) = I for every e.
    """
    X = fundamental_solution(PrecessionParameters(1.0, e), rtol=1e-12, samples=2).monodromy
    assert np.max(np.abs(X - np.eye(4))) < 1e-8
    for alpha in (
        0.99,
        1.01,
    ):  # just beside the line the edge functions are already positive (no open tongue)
        for rel in ((2, 0, 4), (0, 2, -2), (1, 1, 1)):
            assert edge_value(*rel, alpha, e) > 0, (alpha, rel)
