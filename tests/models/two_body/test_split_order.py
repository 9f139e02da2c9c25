"""The order in which a family piece's product orders are tried (groebner.equidimensional.tried_first, issue 29):
past limits none met, the orders that came closest go first. Only the work may change: any order found within the
limits gives a valid split, so every equilibrium, family, count and note must be those of the old sequence (the
independent sets with the last variables first, at every limit).
"""

from __future__ import annotations

from fractions import Fraction as F

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from two_body_answers import answer_of, ratios

import groebner.equidimensional as E
from groebner.strata import forget
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body import solve_two_body


def _old_sequence(count: int, partial: E.Partial) -> list[int]:
    return list(range(count - 1, -1, -1))


def _both_sequences(
    monkeypatch: pytest.MonkeyPatch, point: tuple[F, F, F, F], krull: bool = True
) -> tuple[tuple, tuple, bool]:
    """The answer with the new sequence and with the old one, and whether the new one reordered any piece; without
    `krull`, no piece is settled by Krull's certificate (fewer_generators), so every one is split by the orders."""
    reordered = []
    new = E.tried_first

    def spy(count: int, partial: E.Partial) -> list[int]:
        order = new(count, partial)
        reordered.append(order != _old_sequence(count, partial))
        return order

    c = dimensionless_coefficients(*point)
    with monkeypatch.context() as patch:
        patch.setattr(E, "tried_first", spy)
        if not krull:
            patch.setattr(E, "fewer_generators", lambda system, second=True: False)
        forget()
        ours = solve_two_body(c)
    with monkeypatch.context() as patch:
        patch.setattr(E, "tried_first", _old_sequence)
        if not krull:
            patch.setattr(E, "fewer_generators", lambda system, second=True: False)
        forget()
        old = solve_two_body(c)
    return answer_of(ours), answer_of(old), any(reordered)


def test_the_closest_orders_go_first_once_a_limit_was_met_by_none():
    assert E.tried_first(4, {}) == [3, 2, 1, 0]
    partial = {3: (957, 192, 18), 2: (17, 22, 19), 1: (690, 919, 35), 0: (17, 22, 19)}
    assert E.tried_first(4, partial) == [2, 0, 1, 3]  # ties keep the old sequence


def test_the_mirror_class_with_one_family_is_reordered_and_answered_as_before(monkeypatch):
    """m1 = -n2 and n1 n2 = 1 at (3, 5/7, -1/3, -3): its 11-variable family pieces meet no first limit, and the
    reordered second limits find the same split-off points (Krull's certificate, which now settles those pieces
    first, left out: the orders are what is tested)."""
    ours, old, reordered = _both_sequences(monkeypatch, (F(3), F(5, 7), F(-1, 3), F(-3)), krull=False)
    assert reordered
    assert ours == old
    assert len(ours[0]) == 288


@settings(
    max_examples=3,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(ratios(), ratios(), st.sampled_from(["n1n2=1, m1=-n2", "both, m1=-n2", "m1m2=1, m1=-n2"]))
def test_degenerate_classes_are_answered_as_with_the_old_sequence(monkeypatch, a, b, kind):
    """The slow classes of bench/points.py, random points: the same answer whichever sequence is used."""
    point = {
        "n1n2=1, m1=-n2": (a, b, -1 / a, -a),
        "both, m1=-n2": (a, 1 / a, -1 / a, -a),
        "m1m2=1, m1=-n2": (a, 1 / a, b, -a),
    }[kind]
    ours, old, _ = _both_sequences(monkeypatch, point)
    assert ours == old


@settings(
    max_examples=3,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(ratios(), ratios(), st.sampled_from(["n1n2=1, m1=-n2", "m1m2=1, m1=-n2"]))
def test_krulls_certificate_gives_the_answer_the_splits_give(monkeypatch, a, b, kind):
    """Where a curve's pieces are settled by Krull's certificate (a generator dropped on a stopped run's remainder,
    tried first since session 26), the answer is the one the product orders' splits give without it."""
    point = {"n1n2=1, m1=-n2": (a, b, -1 / a, -a), "m1m2=1, m1=-n2": (a, 1 / a, b, -a)}[kind]
    c = dimensionless_coefficients(*point)
    forget()
    ours = answer_of(solve_two_body(c))
    with monkeypatch.context() as patch:
        patch.setattr(E, "fewer_generators", lambda system, second=True: False)
        forget()
        split = answer_of(solve_two_body(c))
    assert ours == split
