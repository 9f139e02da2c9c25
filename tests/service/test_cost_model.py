"""One cost model (issue 15) in this machine's seconds (issue 18): a two-body atlas point costs what the same
two-body request costs, an atlas sums its points' cases, and `Speed` turns the model's seconds into measured ones."""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.models import MODELS
from mechanics.two_body.cost import FAMILY_CONDITION_SECONDS, GENERIC_SECONDS, point_seconds, solve_cost
from service.cost import Speed, request_estimate, two_body_estimate

NONZERO = st.fractions(min_value=-5, max_value=5, max_denominator=10**8).filter(lambda x: x != 0)


def dimensionless(m1, m2, n1, n2, sign=1) -> dict:
    return {"m1": str(m1), "m2": str(m2), "n1": str(n1), "n2": str(n2), "coupling_sign": sign}


@given(NONZERO, NONZERO, NONZERO, NONZERO, st.sampled_from([1, -1]))
def test_an_atlas_point_costs_what_the_same_request_costs(m1, m2, n1, n2, sign):
    p = {"m1": m1, "m2": m2, "n1": n1, "n2": n2, "coupling_sign": F(sign)}
    model = solve_cost(dimensionless_coefficients(m1, m2, n1, n2, sign)).seconds
    assert MODELS["two-body"].seconds_per_point(p) == point_seconds(p) == model
    request = request_estimate(
        "/v1/two-body/equilibria", {"dimensionless": dimensionless(m1, m2, n1, n2, sign)}, Speed()
    )
    assert request is not None and request.seconds == pytest.approx(model) and request.model_seconds == model


def test_an_atlas_is_costed_by_the_cases_of_its_points():
    """m1 from 1/2 to 3 with m2 = 2: m1 = 1/2 is on m1 m2 = 1 (families), the rest generic."""
    generic = {"model": "two-body", "fixed": {"m2": "2", "n1": "1/3", "n2": "5/7"}, "refine": 0}
    crossing = {**generic, "sweep": [{"name": "m1", "from": "1/2", "to": "3", "steps": 6}]}
    away = {**generic, "sweep": [{"name": "m1", "from": "3/5", "to": "3", "steps": 6}]}
    speed = Speed()
    on = request_estimate("/v1/atlas", crossing, speed)
    off = request_estimate("/v1/atlas", away, speed)
    assert off.seconds == pytest.approx(6 * GENERIC_SECONDS)
    assert on.seconds == pytest.approx(5 * GENERIC_SECONDS + FAMILY_CONDITION_SECONDS)


def test_a_point_where_m_is_zero_is_excluded_and_costs_nothing():
    assert point_seconds({"m1": F(0), "m2": F(1, 2), "n1": F(1, 3), "n2": F(5, 7)}) == 0


@given(st.lists(st.floats(min_value=0.05, max_value=10), min_size=1, max_size=40))
def test_the_factor_is_the_median_of_the_recent_ratios(ratios):
    speed = Speed(window=15)
    for r in ratios:
        speed.record("two-body", 2.0, 2.0 * r)
    recent = sorted(ratios[-15:])
    n = len(recent)
    median = recent[n // 2] if n % 2 else (recent[n // 2 - 1] + recent[n // 2]) / 2
    assert speed.factor("two-body") == pytest.approx(median)
    # not measured: the machine's factor, relative to the build machine's (the rigid body's costs are its seconds)
    assert speed.factor("rigid-body") == pytest.approx(median / Speed.BUILD_MACHINE)
    assert Speed().factor("two-body") == 1.0  # nothing measured: the model's seconds


def test_estimates_are_in_the_measured_seconds():
    c = dimensionless_coefficients(F(17, 10), F(1, 2), F(1, 3), F(5, 7))
    speed = Speed()
    speed.record("two-body", 2.0, 0.5)
    speed.record("two-body", 2.0, 0.7)
    speed.record("two-body", 2.0, 0.6)
    assert two_body_estimate(c, speed).seconds == pytest.approx(solve_cost(c).seconds * 0.3)
    body = {"dimensionless": dimensionless(F(17, 10), F(1, 2), F(1, 3), F(5, 7))}
    assert request_estimate("/v1/two-body/equilibria", body, speed).seconds == pytest.approx(0.6)
    speed.record("two-body", 2.0, 1e9)  # a stalled solve is clipped, and one of many
    assert speed.factor("two-body") == pytest.approx((0.3 + 0.35) / 2)
