"""A calibration no client can move (issue 29, item 2).

Before: every synchronous two-body solve went into the median that scales every estimate, so two requests of a
slow class (m1 m2 = 1 and n1 n2 = 1 with the mirror m1 = -n2: 36 s against 3 s of the model) moved a fresh server's
factor from 0.38 to 25.7, and then examples/atlas.json (7 points) was refused with 413. Now only the calibration
measures the machine; a solve re-estimates its own cost class, with votes for the machine's factor, within bounds,
and is forgotten after a while.
"""

from __future__ import annotations

import concurrent.futures
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from service.cost import Speed, request_estimate
from service.gate import recorder

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TWO_BODY = "/v1/two-body/equilibria"
BUDGET = 10.0

MIRROR = {"dimensionless": {"m1": "2", "m2": "1/2", "n1": "-1/2", "n2": "-2", "coupling_sign": 1}}
"""m1 m2 = 1 and n1 n2 = 1 with m1 = -n2: 36 s of wall time in the issue, against 3 s of the model."""
MIRROR_SECONDS = 36.0
GENERIC = {"dimensionless": {"m1": "17/10", "m2": "1/2", "n1": "1/3", "n2": "5/7"}}
CALIBRATION_RATIO = 0.38


class Flown:
    """A flight that has ended: its answer's status and its wall time (what the gate's recorder reads)."""

    def __init__(self, status: int, seconds: float):
        self.seconds = seconds
        self.future: concurrent.futures.Future = concurrent.futures.Future()
        self.future.set_result((status, [], b"{}"))


def calibrated_speed(clock=None) -> Speed:
    """A fresh server's speed after its calibration measured 0.38 (the generic point: 2 s of the model)."""
    speed = Speed() if clock is None else Speed(clock=clock)
    speed.record("two-body", 2.0, 2.0 * CALIBRATION_RATIO)
    return speed


def answered(speed: Speed, request: dict, seconds: float, status: int = 200) -> None:
    """A synchronous two-body answer of `seconds` as the gate records it."""
    estimate = request_estimate(TWO_BODY, request, speed)
    flight = Flown(status, seconds)
    recorder(speed, TWO_BODY, estimate, flight)(flight.future)  # type: ignore[arg-type]


def atlas_seconds(speed: Speed) -> float:
    estimate = request_estimate("/v1/atlas", json.loads((EXAMPLES / "atlas.json").read_text()), speed)
    assert estimate is not None
    return estimate.seconds


def generic_seconds(speed: Speed) -> float:
    estimate = request_estimate(TWO_BODY, GENERIC, speed)
    assert estimate is not None
    return estimate.seconds


@pytest.mark.parametrize("slow_requests", [1, 2, 10, 100])
def test_slow_requests_do_not_move_the_machines_factor(slow_requests):
    speed = calibrated_speed()
    atlas, generic = atlas_seconds(speed), generic_seconds(speed)
    for _ in range(slow_requests):
        answered(speed, MIRROR, MIRROR_SECONDS)
    assert speed.factor("two-body") == pytest.approx(CALIBRATION_RATIO)  # before: 25.7 after two
    assert speed.factor("rigid-body") == pytest.approx(CALIBRATION_RATIO / Speed.BUILD_MACHINE)
    assert atlas_seconds(speed) == pytest.approx(atlas) and atlas < BUDGET  # atlas.json is still answered
    assert generic_seconds(speed) == pytest.approx(generic)


def test_a_slow_class_re_estimates_itself_only_within_bounds_and_is_forgotten():
    now = [0.0]
    speed = calibrated_speed(clock=lambda: now[0])
    estimate = request_estimate(TWO_BODY, MIRROR, speed)
    assert estimate is not None and estimate.case is not None
    before = estimate.seconds
    for _ in range(Speed.PRIOR - 1):  # fewer than the machine's votes: the class does not move yet
        answered(speed, MIRROR, MIRROR_SECONDS)
    assert request_estimate(TWO_BODY, MIRROR, speed).seconds == pytest.approx(before)
    for _ in range(Speed.WINDOW):
        answered(speed, MIRROR, MIRROR_SECONDS)
    slow = request_estimate(TWO_BODY, MIRROR, speed).seconds
    assert slow > BUDGET > before  # the slow class now goes to a job before it runs
    assert speed.factor("two-body", estimate.case) <= CALIBRATION_RATIO * Speed.CLASS_RANGE[1] + 1e-12
    assert generic_seconds(speed) == pytest.approx(2.0 * CALIBRATION_RATIO)
    now[0] += Speed.MAX_AGE + 1
    assert request_estimate(TWO_BODY, MIRROR, speed).seconds == pytest.approx(before)


def test_only_answers_teach_and_a_failure_teaches_nothing():
    speed = calibrated_speed()
    for status in (413, 422, 500):
        for _ in range(10):
            answered(speed, MIRROR, MIRROR_SECONDS, status=status)
    assert speed.snapshot()["two-body"]["classes"] == {}


def test_the_calibration_sets_the_machine():
    speed = Speed()
    assert speed.factor("two-body") == 1.0  # nothing calibrated: the model's seconds
    speed.record("two-body", 2.0, 1.0)
    assert speed.factor("two-body") == pytest.approx(0.5)
    # a model timed in the build machine's own seconds: the calibration relative to that machine's
    assert speed.factor("atlas-anything") == speed.factor("chain") == pytest.approx(0.5 / Speed.BUILD_MACHINE)


@given(st.lists(st.floats(0.02, 50), min_size=1, max_size=15))
def test_a_chains_factor_is_the_calibration_relative_to_the_build_machine(ratios):
    """Session 27: the chain's costs are the build machine's seconds, the two-body model's carry a margin; the chain
    took the calibration's factor itself, and its estimates were 2-3 times short on the build machine. Now a
    calibration at the build machine's factor leaves the chain's costs as they are, and the chain's factor moves
    with the calibration's, in proportion."""
    speed = Speed()
    for r in ratios:
        speed.record("two-body", 1.0, r)
    two_body = speed.factor("two-body")
    assert speed.factor("chain") == pytest.approx(two_body / Speed.BUILD_MACHINE)
    at_build = Speed()
    at_build.record("two-body", 1.0, Speed.BUILD_MACHINE)
    assert at_build.factor("chain") == pytest.approx(1.0)


CASES = st.sampled_from(["generic parameters", "m1 m2 = 1 (families of equilibria)", "K = 0", "x"])


@given(
    st.lists(
        st.tuples(CASES, st.floats(0.01, 100), st.floats(0, 1e9)),
        max_size=60,
    )
)
def test_no_sequence_of_solves_moves_the_machine_or_a_class_out_of_bounds(solves):
    speed = calibrated_speed()
    for case, estimated, measured in solves:
        speed.record("two-body", estimated, measured, case)
    assert speed.factor("two-body") == pytest.approx(CALIBRATION_RATIO)
    low, high = Speed.CLASS_RANGE
    for case in {c for c, _, _ in solves}:
        factor = speed.factor("two-body", case)
        assert CALIBRATION_RATIO * low - 1e-12 <= factor <= CALIBRATION_RATIO * high + 1e-12
