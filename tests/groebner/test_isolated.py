"""groebner.isolated: isolated points separated exactly from the families of a positive-dimensional system."""

from __future__ import annotations

import random
from fractions import Fraction as F

import flint
import hypothesis.strategies as st
import numpy as np
import pytest
import sympy
from hypothesis import Phase, example, given, settings

from groebner.basis import groebner_basis
from groebner.exact import ExactPoint
from groebner.isolated import closure, located, members, pieces, separate
from groebner.saturation import saturate_by_variable
from groebner.system import Polynomial, System

x, y, z = sympy.symbols("x y z")
RNG = random.Random(7)


def _sys(eqs, gens=(x, y)):
    return System.from_sympy(eqs, list(gens))


def _coords(p) -> tuple[float, ...]:
    """Midpoints, rounded (a ball around 0 may have a midpoint of 1e-38)."""
    return tuple(round(float(v.real.mid()), 12) + 0.0 for v in p.values)


def _holds(p, exact) -> bool:
    """The point's balls hold the exact rational coordinates."""
    return all(
        (v - flint.fmpq(F(c).numerator, F(c).denominator)).contains(0) for v, c in zip(p.values, exact)
    )


def test_pieces_cover_and_split_by_factors():
    """x y = 0, y (y - x - 1) = 0: the line y = 0 and the points of x = 0, y (y - 1) = 0."""
    split = pieces(_sys([x * y, y * (y - x - 1)]))
    dims = sorted(p.dimension for p in split)
    assert dims == [0, 1]


def test_a_point_off_the_line_is_a_candidate_and_a_point_on_it_a_member():
    """V = {y = 0} u {(0, 1)}; the finite piece x = 0 also meets the line at (0, 0), a member."""
    sep = separate(_sys([x * y, y * (y - x - 1)]), RNG)
    assert [_coords(p) for p in sep.points] == [(0.0, 1.0)]
    assert sep.undecided == (False,) and sep.members == 1 and len(sep.families) == 1


def test_embedded_point_is_not_a_candidate():
    """x^2 = x y = 0 is the line x = 0 with an embedded point at 0: no isolated point."""
    sep = separate(_sys([x**2, x * y]), RNG)
    assert sep.points == () and len(sep.families) == 1


def test_saturation_by_a_variable_removes_its_hyperplane():
    """<x y, x (x - 1)> : x^oo = <y, x - 1> (the line x = 0 removed), by Bayer's method."""
    polys = [{(1, 1): 1}, {(2, 0): 1, (1, 0): -1}]
    sat = saturate_by_variable(polys, 2, 0)
    gb = groebner_basis(
        System(("x", "y"), tuple(Polynomial.from_terms({m: F(c) for m, c in d.items()}) for d in sat))
    )
    assert sorted(str(g) for g in gb.polys) == ["x - 1", "y"]


def test_members_are_limits_of_the_family():
    """P: the parabola y = x^2; J0: x (x - 1) = 0, y = x: (0, 0) and (1, 1) are on it, both members."""
    J0 = _sys([x * (x - 1), y - x])
    pts = [ExactPoint((flint.acb(v), flint.acb(v)), 1, True) for v in (0, 1)]
    assert members(J0, pts, _sys([y - x**2]), RNG) == [True, True]
    # <x^2, x y> is the line x = 0 with an embedded point at the origin: the origin is a point of the line
    J1 = _sys([x, y])
    assert members(J1, [ExactPoint((flint.acb(0), flint.acb(0)), 1, True)], _sys([x**2, x * y]), RNG) == [
        True
    ]


def test_located_decides_by_balls_and_by_the_exact_count():
    """Points of x^2 = 1, y = 0: (1, 0) lies on x - 1 = 0 (exact count), (-1, 0) does not (balls)."""
    base = _sys([x**2 - 1, y])
    pts = [ExactPoint((flint.acb(s), flint.acb(0)), 1, True) for s in (1, -1)]
    assert located(base, pts, _sys([x - 1]), RNG) == [True, False]


def test_closure_of_a_stratum_reaches_the_other_strata():
    """y = x^2 on the torus: its closure holds the origin; (x - 1)(y) = 0 on the torus is x = 1, closed."""
    C = closure(_sys([y - x**2]), ())
    assert all(f.terms and all(any(m) for m, _ in f.terms) for f in C)  # vanish at the origin
    C = closure(_sys([(x - 1) * y]), ())
    origin = [flint.acb(0), flint.acb(0)]
    from groebner.isolated import excluded

    assert excluded(origin, C)


@settings(max_examples=25, deadline=None)
@given(
    line=st.tuples(*[st.integers(-5, 5)] * 3).filter(lambda t: t[0] or t[1]),
    q=st.tuples(st.integers(-4, 4), st.integers(-4, 4), st.integers(1, 3)),
)
def test_a_line_and_a_point_separated(line, q):
    """V = {a x + b y + c = 0} u {q}: q is the one candidate unless it lies on the line (then it is a member)."""
    a, b, c = line
    qx, qy = F(q[0], q[2]), F(q[1], q[2])
    f = a * x + b * y + c
    system = _sys([f * (x - qx), f * (y - qy)])
    sep = separate(system, RNG)
    on_line = a * qx + b * qy + c == 0
    if on_line:
        assert sep.points == ()
    else:
        assert len(sep.points) == 1 and _holds(sep.points[0], (qx, qy))
        assert sep.undecided == (False,)
    assert len(sep.families) == 1 and sep.families[0].dimension == 1


@settings(max_examples=15, deadline=None)
@given(r=st.integers(1, 4), k=st.integers(-3, 3), s=st.integers(1, 3))
def test_a_circle_through_points_in_space(r, k, s):
    """circle (x, y, z - q) = 0 and z (z - q) = 0: the circles x^2 + y^2 = r^2 at z = 0 and z = q, and (0, 0, q)."""
    zq = F(k, s)
    circle = x**2 + y**2 - r**2
    system = _sys([circle * x, circle * y, circle * (z - zq), z * (z - zq)], (x, y, z))
    sep = separate(system, RNG)
    assert len(sep.points) == 1 and _holds(sep.points[0], (0, 0, zq))
    assert len({tuple(str(g) for g in P.basis.polys) for P in sep.families}) == (2 if zq else 1)
    assert not any(sep.undecided)


FAMILY_CONDITIONS = ("m1 m2 = 4", "m1 m2 = 1", "n1 m2 = -1")
"""Parameter loci of seed 001 where the two-body system has one-parameter families (see tests/test_two_body.py)."""


@pytest.mark.slow
@settings(max_examples=5, deadline=None, derandomize=True, phases=[Phase.explicit, Phase.generate])
@given(
    condition=st.sampled_from(FAMILY_CONDITIONS),
    a=st.fractions(F(-5), F(5), max_denominator=7).filter(lambda v: abs(v) not in (0, 1, 2, F(1, 2))),
    n1=st.fractions(F(-5), F(5), max_denominator=9).filter(lambda v: abs(v) not in (0, 1)),
    n2=st.fractions(F(-5), F(5), max_denominator=9).filter(lambda v: abs(v) not in (0, 1)),
)
@example(condition="m1 m2 = 4", a=F(2), n1=F(3, 7), n2=F(-5, 3))  # 16 members with extra zeros
@example(condition="n1 m2 = -1", a=F(3, 2), n1=F(0), n2=F(5, 3))  # three family strata, 224 members
def test_two_body_families_members_lie_on_curves(condition, a, n1, n2):
    """On a family locus, what is left out is a family member and everything is decided.

    Independent of groebner.isolated: through each left-out real point, Gauss-Newton with the point moved by
    1e-5 along the Jacobian's kernel lands on another solution near it (a curve of solutions).
    """
    m1, m2 = a, {"m1 m2 = 4": 4 / a, "m1 m2 = 1": 1 / a, "n1 m2 = -1": a}[condition]
    if condition == "n1 m2 = -1":
        n1 = -1 / m2
    from groebner.evaluate import CompiledSystem
    from groebner.quotient import sign_symmetries
    from groebner.strata import solve_by_strata
    from mechanics.core.geometry.parameters import dimensionless_coefficients
    from mechanics.two_body import COLUMN_PAIRS, solve_dimensionless, two_body_system

    if m1 == -n1 or m2 == -n2 or abs(m2) == 1 or abs(n1) == 1:
        return  # an axisymmetric body (solved on a gauge slice) or a collision of solutions as well
    r = solve_dimensionless(m1, m2, n1, n2)
    assert r.families or condition != "m1 m2 = 4" or a != 2
    if (
        not r.families
    ):  # not every point of these loci has a family (only some of the alignment cases degenerate)
        assert r.complete or r.notes
        return
    assert any("every isolated solution is listed" in n for n in r.notes), r.notes
    system = two_body_system(dimensionless_coefficients(m1, m2, n1, n2))
    compiled = CompiledSystem.of(system)
    listed = [np.array([complex(v).real for v in e.point.midpoint]) for e in r.equilibria]
    sign_symmetries(system, COLUMN_PAIRS)
    strata = solve_by_strata(system, pairs=COLUMN_PAIRS)
    left = []
    for s in strata:
        for p in s.points:
            if not p.real:
                continue
            v = np.array([float(c.real.mid()) for c in p.values])
            if not any(np.allclose(v, w, atol=1e-9) for w in listed):
                left.append(v)
    for v in left:
        J = np.array(compiled.jacobian_value(v), dtype=float)
        _, sv, vt = np.linalg.svd(J)
        assert sv[-1] < 1e-8  # singular: a member of a family
        t = vt[-1]
        w = v + 1e-5 * t
        for _ in range(30):  # Gauss-Newton on F(w) = 0 and t . (w - v) = 1e-5
            Fw = np.append(np.array(compiled.value(w), dtype=float), t @ (w - v) - 1e-5)
            Jw = np.vstack([np.array(compiled.jacobian_value(w), dtype=float), t])
            w = w - np.linalg.lstsq(Jw, Fw, rcond=None)[0]
        assert np.abs(np.array(compiled.value(w), dtype=float)).max() < 1e-12
        assert 5e-6 < np.linalg.norm(w - v) < 1e-4
    assert left or a != 2
