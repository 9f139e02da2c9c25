"""Seed 002, Figure 1 and Table 2: the regions I..X of stability in the first approximation, region X included.

The figure is not in the seed's text; what the text says of X is that it has no point on the alpha axis and
touches VII.  These tests derive where it is from the monodromy alone (see mechanics/precession/regions.py):
the strip between tongue 9 (2 lambda_1 = 6) and tongue 8 (2 lambda_2 = -1) beyond the cusp e ~ 0.657, touching
VII at the coexistence point where tongue 9 closes.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize

from mechanics.precession.floquet_grid import krein_positive_vectors, lambdas_at
from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.lambdas import floquet_modes
from mechanics.precession.monodromy import fundamental_solution, monodromy_grid
from mechanics.precession.regions import TABLE_2, TOUCH_POINT, VI_X_SPLIT_E, table2_row
from mechanics.precession.stability import (
    analyse_linear,
    characteristic_coefficients,
    lambdas_and_region,
    stability_margin,
)
from mechanics.precession.tongues import edge_function, edge_value

ROW = {row.region: row for row in TABLE_2}


def _lambdas(alpha, e):
    """The Lambdas (with the region) at one point, None if it is not stable in the first approximation."""
    p = PrecessionParameters(alpha, e)
    found = lambdas_and_region(p, analyse_linear(p, samples=512))
    return None if found is None else found[0]


# Points of X and VII.  X: inside the strip below the thin tongue 9 at e = 0.80, 0.85, 0.93 (its alpha range there is
# (1.4770, 1.4888), (1.466, 1.482), (1.443, 1.46) on our map); VII: above it, and one point of VII's e = 0 interval
# (3 sqrt(665) - 43)/22 < alpha < 1.790815 of Table 2 continued to e = 0.3.
X_POINTS = [(1.480, 0.80), (1.470, 0.85), (1.450, 0.93)]
VII_POINTS = [(1.550, 0.80), (1.500, 0.88), (1.600, 0.30), (1.495, 0.80)]


@pytest.mark.parametrize("alpha, e", X_POINTS)
def test_points_of_x(alpha, e):
    lam = _lambdas(alpha, e)
    assert lam is not None and lam.region == "X", lam
    assert "X" in lam.region_note
    assert lam.lambda1 < 3 < lam.lambda1 + 0.5 and -0.5 < lam.lambda2 < 0


@pytest.mark.parametrize("alpha, e", VII_POINTS)
def test_points_of_vii(alpha, e):
    lam = _lambdas(alpha, e)
    assert lam is not None and lam.region == "VII", lam
    assert 3 < lam.lambda1 < 3.5 and -0.5 < lam.lambda2 < 0 and lam.lambda1 + lam.lambda2 < 3


@pytest.mark.parametrize(
    "name, alpha, e", [("VII", 1.55, 0.8), ("X", 1.47, 0.85), ("VI", 1.5618, 0.003), ("II", 0.93, 0.5)]
)
def test_table2_formulas_give_the_continued_lambdas(name, alpha, e):
    """The row read off the lambdas reproduces them through z1, z2 (Table 2's formulas) to integration accuracy.

    In X that row is VI's, not VII's as the text says: VII's formula 3 + arccos(z1)/2pi misses lambda_1 there.
    """
    lam = _lambdas(alpha, e)
    row = ROW["VI" if name == "X" else name]
    assert lam.region == name
    assert row.lambdas(lam.z1, lam.z2) == pytest.approx((lam.lambda1, lam.lambda2), abs=1e-7)
    if name == "X":
        vii = ROW["VII"].lambdas(lam.z1, lam.z2)
        assert abs(vii[0] - lam.lambda1) > 0.05


def test_x_touches_vii_at_a_coexistence_point():
    """Tongue 9 closes at one point: X(2 pi) - I has a two-dimensional kernel (two multipliers 1, no Jordan block).

    Just above it is VII, just below it X; lambda_1 - 3 changes sign there linearly (lambda_1 is smooth through the
    touching point), so the continuation from VII into X is lambda_1 = 3 - arccos(z1)/2pi, not VII's formula,
    whose |.| would have a kink.
    """

    def second_smallest_singular_value(x):
        X = fundamental_solution(PrecessionParameters(x[1], x[0]), rtol=1e-13, samples=2).monodromy
        return np.linalg.svd(X - np.eye(4), compute_uv=False)[-2]

    start = [0.889, 1.4793]
    simplex = [start, [0.891, 1.4793], [0.889, 1.4797]]
    found = minimize(
        second_smallest_singular_value,
        start,
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-14, "initial_simplex": simplex},
    )
    e, alpha = found.x
    assert found.fun < 1e-10
    assert (e, alpha) == pytest.approx(TOUCH_POINT, abs=2e-6)
    delta = 0.002
    above, below = _lambdas(alpha + delta, e), _lambdas(alpha - delta, e)
    assert above.region == "VII" and below.region == "X"
    up, down = above.lambda1 - 3, below.lambda1 - 3
    assert up > 0 > down
    assert -up / down == pytest.approx(1.0, abs=0.1)


def _upper_edge_of_tongue_8(e):
    """The alpha where tongue 8 (2 lambda_2 = -1) ends upwards at eccentricity e: the edge function P(-1) turns positive."""
    lo, hi = (1.5611 - 0.3 * e - 1e-4, 1.5611 + 0.3 * e + 1e-4) if e < 0.05 else (1.40, 1.60)
    a = np.linspace(lo, hi, 401)
    g = edge_function(0, 2, -1)(
        *characteristic_coefficients(monodromy_grid(a, np.full_like(a, e), steps=1024))
    )
    i = next(i for i in range(400) if g[i] < 0 < g[i + 1])
    return brentq(lambda x: edge_value(0, 2, -1, x, e), a[i], a[i + 1], xtol=1e-14)


@pytest.mark.parametrize(
    "e, region",
    [
        (0.002, "VI"),
        (0.0045, "VI"),
        (0.005, "VII"),
        (0.1, "VII"),
        (0.6, "VII"),
        (0.65, "VII"),
        (0.66, "X"),
        (0.75, "X"),
    ],
)
def test_vi_and_x_are_the_two_ends_of_tongue_8s_upper_edge(e, region):
    """Just above tongue 8, lambda_1 < 3 (VI's row) only for e < 0.0047 (VI's corner, where alpha_8^+ = alpha_9; the
    series of Table 1 give 0.0048) and for e > 0.657 (X's cusp); in between tongue 9 lies inside tongue 8.
    VI_X_SPLIT_E lies between the two, so the same row is VI near the axis and X far from it.
    """
    lam = _lambdas(_upper_edge_of_tongue_8(e) + 3e-5, e)
    assert lam.region == region, lam
    assert abs(lam.lambda2 + 0.5) < 0.005  # just above the edge 2 lambda_2 = -1
    assert (lam.lambda1 < 3) == (region in ("VI", "X"))
    assert 0.005 < VI_X_SPLIT_E < 0.65


@pytest.mark.parametrize("e", [0.01, 0.2, 0.4, 0.6])
def test_no_point_has_vis_row_between_the_corner_and_the_cusp(e):
    alpha = np.linspace(1.40, 1.70, 601)
    X = monodromy_grid(alpha, np.full_like(alpha, e), steps=1024)
    stable = stability_margin(*characteristic_coefficients(X)) > 0
    lam = lambdas_at(alpha[stable], np.full(stable.sum(), e), steps=1024)
    rows = [table2_row(a, b) for a, b in zip(lam.lambda1, lam.lambda2)]
    assert stable.sum() > 100 and all(r is not None for r in rows)
    assert not any(r.region == "VI" for r in rows)


def test_vectorised_lambdas_agree_with_one_point_winding():
    rng = np.random.default_rng(5)
    alpha, e = rng.uniform(0.87, 2.0, 40), rng.uniform(0.0, 0.9, 40)
    grid = lambdas_at(alpha, e, steps=2048)
    compared = 0
    for k in range(alpha.size):
        p = PrecessionParameters(alpha[k], e[k])
        linear = analyse_linear(p, samples=512)
        modes = floquet_modes(linear.solution, p) if linear.first_approximation.stable else None
        if modes is None:
            continue
        compared += 1
        assert (grid.lambda1[k], grid.lambda2[k]) == pytest.approx(modes.lambdas, abs=1e-6), (alpha[k], e[k])
    assert compared > 10


def _fractions_along(a0, e0, a1, e1, samples=33):
    """Krein-positive multiplier arguments / 2 pi along the segment, matched by continuity; None if it leaves
    the stable set or if a fraction meets 0 or 1/2 or the two meet in modulus (a second-order resonance)."""
    t = np.linspace(0, 1, samples)
    a, e = a0 + t * (a1 - a0), e0 + t * (e1 - e0)
    X = monodromy_grid(a, e, steps=1024)
    if not (stability_margin(*characteristic_coefficients(X)) > 1e-6).all():
        return None
    values, _, elliptic = krein_positive_vectors(X)
    if not elliptic.all():
        return None
    f = np.angle(values) / (2 * np.pi)
    for k in range(1, samples):
        if np.abs(f[k] - f[k - 1]).sum() > np.abs(f[k, ::-1] - f[k - 1]).sum():
            f[k] = f[k, ::-1]
    steps = np.abs(np.diff(f, axis=0))
    far = np.minimum(np.abs(f), 0.5 - np.abs(f))
    order = np.sign(np.abs(f[:, 0]) - np.abs(f[:, 1]))
    if (
        steps.max() > 0.02
        or far.min() < 0.002
        or np.ptp(order) != 0
        or np.abs(np.abs(f[:, 0]) - np.abs(f[:, 1])).min() < 0.002
    ):
        return None
    return f


FAILING_MOVE = dict(alpha=1.5, e=0.8984375, da=0.00390625, de=0.0)
"""A move inside VII near its corner with X, where one entry of Z of lambda_1's solution loses two turns (the old
rule read lambda_1 = 1.067 at alpha = 1.5 and 1.873 at 1.5039; both points are VII, lambda_1 = 3.067, 3.086)."""


@settings(max_examples=25, deadline=None)
@given(
    alpha=st.floats(0.872, 1.999),
    e=st.floats(0.0, 0.93),
    da=st.floats(-0.004, 0.004),
    de=st.floats(-0.004, 0.004),
)
@example(**FAILING_MOVE)
def test_region_is_constant_along_moves_that_cross_no_boundary(alpha, e, da, de):
    """Along a segment that stays stable and meets no second-order resonance value, the region does not change, and
    each lambda moves by exactly what its multiplier's argument moved along the segment (no integer jump, no swap)."""
    e1 = min(max(e + de, 0.0), 0.93)
    f = _fractions_along(alpha, e, alpha + da, e1)
    assume(f is not None)
    start, end = _lambdas(alpha, e), _lambdas(alpha + da, e1)
    assert start is not None and end is not None
    assert start.region is not None and start.region == end.region, (alpha, e, da, de, start, end)
    first = int(np.argmin([abs(np.angle(np.exp(2j * np.pi * (start.lambda1 - x)))) for x in f[0]]))
    moved = f[-1] - f[0]  # the fractions stay away from 1/2 along the segment: no wrap
    expected = (start.lambda1 + moved[first], start.lambda2 + moved[1 - first])
    assert (end.lambda1, end.lambda2) == pytest.approx(expected, abs=1e-4), (alpha, e, da, de, start, end)


@settings(max_examples=25, deadline=None)
@given(alpha=st.floats(0.872, 1.999), e=st.floats(0.0, 0.93))
@example(alpha=FAILING_MOVE["alpha"], e=FAILING_MOVE["e"])
@example(alpha=FAILING_MOVE["alpha"] + FAILING_MOVE["da"], e=FAILING_MOVE["e"])
def test_every_stable_point_has_a_row_of_table_2(alpha, e):
    """Each point stable in the first approximation lies in one of the regions I..X, and that row's formulas of
    Table 2 give its lambdas; the old rule left (1.5, 0.898) with lambda_1 = 1.067, which no row fits."""
    lam = _lambdas(alpha, e)
    assume(lam is not None and min(lam.z1 - lam.z2, 1 - lam.z1, lam.z2 + 1) > 1e-4)
    assert lam.region is not None, (alpha, e, lam)
    row = ROW["VI" if lam.region == "X" else lam.region]
    assert row.lambdas(lam.z1, lam.z2) == pytest.approx((lam.lambda1, lam.lambda2), abs=1e-5), (alpha, e, lam)


def test_vii_continues_across_its_stable_interval_near_the_corner_with_x():
    """At e = 0.8984 the stable interval between tongue 9 (alpha ~ 1.4777) and the combination tongue
    lambda_1 + lambda_2 = 3 (~ 1.5048) is one piece of VII: on a fine path in alpha the lambdas move continuously,
    lambda_1 from 3 upwards, and every point reads VII."""
    e = FAILING_MOVE["e"]
    alpha = np.linspace(1.4785, 1.5045, 105)
    X = monodromy_grid(alpha, np.full_like(alpha, e), steps=1024)
    assert (stability_margin(*characteristic_coefficients(X)) > 0).all()
    lam = lambdas_at(alpha, np.full_like(alpha, e), steps=1024)
    assert np.abs(np.diff(lam.lambda1)).max() < 0.003 and np.abs(np.diff(lam.lambda2)).max() < 0.01
    assert 3 < lam.lambda1.min() and lam.lambda1.max() < 3.1
    assert {table2_row(a, b).region for a, b in zip(lam.lambda1, lam.lambda2)} == {"VII"}


def test_chart_regions_agree_with_one_point_regions():
    """The chart names regions from lambda mod 1 alone (signs and order of the fractions, side of alpha = 1)."""
    from mechanics.precession.chart import chart_grid

    grid = chart_grid((0.0, 0.9), (0.87, 2.0), 12, 40, steps=512)
    i, j = np.nonzero(grid.stable)
    named = np.array([grid.region[a, b] is not None for a, b in zip(i, j)])
    assert named.mean() > 0.97
    assert {"II", "III", "IV", "V", "VII", "VIII", "IX"} <= set(
        grid.region[grid.stable].tolist()
    )  # I, VI are thin
    pick = np.random.default_rng(3).choice(np.nonzero(named)[0], 30, replace=False)
    for k in pick:
        a, b = i[k], j[k]
        lam = _lambdas(grid.alpha[a], grid.e[b])
        assert lam is not None and lam.region == grid.region[a, b], (grid.alpha[a], grid.e[b], lam)
