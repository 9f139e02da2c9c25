"""Verdicts judged once per orbit of the sign group (issue 29, item 7) are the verdicts judged at each equilibrium.

`two_body_verdicts` judges the first point of each orbit and gives its verdict to the other points: a symmetry maps
V and the linearisation onto themselves, so every member has the same verdict, rule and spectrum's kind. Here every
equilibrium of random points is judged directly at its own certified balls and compared with what it was given.
"""

from __future__ import annotations

import random
from collections import Counter
from fractions import Fraction as F

import pytest

from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import (
    HingedBody,
    Inertia,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.core.verdicts.stability import StabilityVerdict
from mechanics.two_body.equilibria import solve_two_body
from mechanics.two_body.verdicts import dimensionless_verdict, physical_verdict, two_body_verdicts


def _body(rng: random.Random) -> HingedBody:
    """Random distinct moments (a triangle: C between |A - B| and A + B), mass and hinge."""
    A, B = rng.randint(2, 40), rng.randint(2, 40)
    C = rng.randint(abs(A - B) + 1, A + B - 1)
    return HingedBody(
        F(rng.randint(1, 60)), Inertia(F(A), F(B), F(C)), F(rng.choice([-3, -2, -1, 1, 2, 3]), 2)
    )


def _physical_points(n: int, seed: int) -> list[tuple[HingedBody, HingedBody]]:
    """n random pairs of bodies whose equilibria are isolated (families have no orbits to share)."""
    rng, out = random.Random(seed), []
    while len(out) < n:
        pair = (_body(rng), _body(rng))
        if not solve_two_body(two_body_coefficients(*pair)).families:
            out.append(pair)
    return out


def _kind(v: StabilityVerdict) -> tuple:
    """What every member of an orbit shares: verdict, rule, exactness, inertia, the spectrum's method and locations."""
    spectrum = None
    if v.spectrum is not None:
        spectrum = (v.spectrum.method, sorted(Counter(e.location for e in v.spectrum.eigenvalues).items()))
    h = v.hessian
    return (
        v.verdict,
        v.rule,
        v.exact_equilibrium,
        (h.negative, h.zero, h.positive),
        spectrum,
        v.out_of_reach,
    )


def _balls(e) -> tuple:
    return ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)


SEIDEL = (
    HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1)),
    HingedBody(F(10), Inertia(F(2), F(12), F(13)), F(-2)),
)
"""schemas.two_body.PHYSICAL_EXAMPLE's bodies: 576 equilibria in 48 orbits."""


@pytest.mark.slow
@pytest.mark.parametrize("seed", [None, 29, 2024], ids=["example", "random-29", "random-2024"])
def test_each_physical_equilibrium_has_the_verdict_judged_at_it(seed):
    bodies = SEIDEL if seed is None else _physical_points(1, seed)[0]
    answer = solve_two_body(two_body_coefficients(*bodies))
    given = two_body_verdicts(answer, bodies)
    orbits = Counter(e.point.orbit for e in answer.equilibria)
    assert len(orbits) < len(answer.equilibria)  # orbits were shared, so the transfer is what is tested
    for e, v in zip(answer.equilibria, given, strict=True):
        direct = physical_verdict(*bodies, *_balls(e))
        assert _kind(v) == _kind(direct), (e.point.orbit, v.rule, direct.rule)


def test_each_dimensionless_equilibrium_has_the_verdict_judged_at_it():
    rng = random.Random(7)
    m1, m2, n1, n2 = (F(rng.randint(2, 30), rng.randint(1, 9)) * rng.choice([-1, 1]) for _ in range(4))
    c = dimensionless_coefficients(m1, m2, n1, n2)
    answer = solve_two_body(c)
    given = two_body_verdicts(answer)
    assert answer.equilibria and len({e.point.orbit for e in answer.equilibria}) < len(answer.equilibria)
    for e, v in zip(answer.equilibria, given, strict=True):
        assert _kind(v) == _kind(dimensionless_verdict(c, *_balls(e)))


def test_members_of_an_orbit_share_one_verdict_object():
    """The transfer is a reference, not a copy: the answer converts each verdict once (`service.presenters`)."""
    answer = solve_two_body(two_body_coefficients(*SEIDEL))
    given = two_body_verdicts(answer, SEIDEL)
    first: dict[int, StabilityVerdict] = {}
    for e, v in zip(answer.equilibria, given):
        assert first.setdefault(e.point.orbit, v) is v
    assert len({id(v) for v in given}) == len(first) == 48
