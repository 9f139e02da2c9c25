"""Seed 002, Table 3: the fourth-order resonance curves leave the alpha axis at alpha^(0) with the printed alpha^(2)."""

from __future__ import annotations

import numpy as np
import pytest

from mechanics.precession.resonance import resonance_curve, table3

ALPHA_2 = [  # Table 3, column alpha^(2), rows 1..29 as printed
    0.063882,
    0.053448,
    0.06086,
    0.054451,
    0.047893,
    0.041725,
    0.036215,
    -0.041378,
    -0.05373,
    -0.0733296,
    0.010792,
    -0.052969,
    -0.180541,
    -0.116361,
    -0.13129,
    -0.293554,
    -0.090612,
    -0.196473,
    8.666139,
    -8.888501,
    -0.223782,
    -0.334593,
    -0.172509,
    -0.225413,
    -0.327226,
    -0.621367,
    -0.588486,
    -0.865985,
    -0.590403,
]
MISPRINTS = {11: -0.107920}
"""Row 11 (lambda_1 + 3 lambda_2 = 0): printed 0.010792, computed -0.107920 (sign and a decimal place lost)."""

STEEP = {19, 20}
"""Rows 19, 20 start inside region VI, which closes at e ~ 0.005: their curves are followed at e <= 0.001 only."""


def test_table3_alpha2_of_every_curve():
    """alpha(e) on each curve by Newton on the continued lambdas; Richardson on e, 2e removes the e^4 term.

    Independent of the paper's numbers: alpha^(0) is our own root of n1 omega_1 - n2 omega_2 = N, alpha(e) our own
    integration.  Rows 19, 20 have alpha^(4) ~ 7e4 (the curves start next to the multiple point of tongues 8, 9),
    so only e = 0.0005, 0.001 fit and the comparison is to 1e-3.
    """
    rows = table3()
    assert len(rows) == len(ALPHA_2)
    k = np.arange(1, len(rows) + 1)
    e = np.where(np.isin(k, list(STEEP)), 0.0005, 0.02)
    n1, n2, N, a0 = (np.array([getattr(p, f) for p in rows], float) for f in ("n1", "n2", "N", "alpha0"))
    both = lambda v: np.stack([v, v])  # noqa: E731
    alpha = resonance_curve(
        both(n1), both(n2), both(N), both(a0), np.stack([e, 2 * e]), steps=2048, iterations=3
    )
    d = (alpha - a0) / np.stack([e, 2 * e]) ** 2
    alpha2 = (4 * d[0] - d[1]) / 3
    for row, value, printed in zip(k, alpha2, ALPHA_2):
        expected = MISPRINTS.get(int(row), printed)
        rel = 1e-3 if row in STEEP else 2e-4
        assert value == pytest.approx(expected, rel=rel), (row, rows[row - 1], value, printed)
    assert alpha2[10] == pytest.approx(
        -10 * ALPHA_2[10], rel=1e-4
    )  # the digits of the misprint are ours, shifted


SAME_SIGN_ROWS = [3, 5, 9, 11, 13, 16, 22, 26, 29]
"""Curves with n1 n2 >= 0 (where formal stability is not automatic), from regions II, III, V, VII, VIII, IX."""


@pytest.fixture(scope="module")
def points_on_curves():
    """(row, relation, alpha) on each curve at e = 0.1, located on the continued lambdas."""
    rows = table3()
    chosen = [rows[k - 1] for k in SAME_SIGN_ROWS]
    alpha = resonance_curve(
        [p.n1 for p in chosen],
        [p.n2 for p in chosen],
        [p.N for p in chosen],
        [p.alpha0 for p in chosen],
        0.1,
        steps=2048,
    )
    return {k: ((p.n1, p.n2, p.N), float(a)) for k, p, a in zip(SAME_SIGN_ROWS, chosen, alpha)}


@pytest.mark.parametrize("row", SAME_SIGN_ROWS)
def test_fourth_order_resonance_curves_are_stable_to_fourth_order(row, points_on_curves):
    """Section 3: 'on all fourth-order resonance curves there is stability with terms up to fourth order'.

    The one-point analysis (DOP853, winding lambdas) must find the same resonance within 1e-6 at the point the
    vectorised continuation put on the curve, and Markeev's inequality must come out the stable way.
    """
    from mechanics.precession.hamiltonian import PrecessionParameters
    from mechanics.precession.stability import analyse_stability

    relation, alpha = points_on_curves[row]
    nl = analyse_stability(PrecessionParameters(alpha, 0.1)).nonlinear
    assert nl.resonance is not None and (nl.resonance.n1, nl.resonance.n2, nl.resonance.N) == relation
    assert abs(nl.resonance.detuning) < 1e-8
    assert nl.verdict == "stable_fourth_order_resonance", nl.explanation
    assert nl.resonance_G > nl.resonance_bound
