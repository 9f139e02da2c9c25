"""The monodromy fill-up at the target (homotopy.monodromy.fill_up): certified solutions taken away are found again
by loops through random members of the coefficient family, exactly those and no others; where the missing solutions
are at infinity the loops add nothing and say so."""

from __future__ import annotations

import numpy as np
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from groebner.certify import CertifiedPoint, pairwise_disjoint
from groebner.system import System
from homotopy.monodromy import Caps, Coefficients, fill_up
from homotopy.paths import Found
from homotopy.quadratic import Quadratic
from homotopy.solve import answer, solve_total_degree

FEW = settings(max_examples=8, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
"""Derandomized: a loop meets a given missing orbit with probability about 1/2 to 3/4 (measured: 1-4 loops for 2
unknowns, 1-2 for 3 and 4), so the examples are fixed and the loops given room (at most 2^-8 to miss one)."""


@st.composite
def even_quadrics(draw, n: int):
    """n quadrics in n unknowns with a constant and every x_i x_j, no linear term (so x -> -x is a symmetry), with
    integer coefficients up to 1000 drawn from a seed: 2^n simple solutions in 2^(n-1) orbits for all but a set of
    measure zero."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    xs = sp.symbols(f"x0:{n}")
    monos = [sp.Integer(1)] + [xs[i] * xs[j] for i in range(n) for j in range(i, n)]
    eqs = [sum(int(c) * m for c, m in zip(rng.integers(-1000, 1001, len(monos)), monos)) for _ in range(n)]
    return System.from_sympy(eqs, xs)


def _same(a: CertifiedPoint, b: CertifiedPoint) -> bool:
    """The boxes meet: certified boxes of one system hold one solution each, so they hold the same one."""
    return all(abs(u - v) <= ra + rb for u, v, ra, rb in zip(a.midpoint, b.midpoint, a.radius, b.radius))


def _found(points: list[CertifiedPoint]) -> Found:
    """A Found holding these points, their orbits renumbered from 0 (as the engine numbers them)."""
    found = Found()
    numbers: dict[int, int] = {}
    for p in points:
        if p.orbit not in numbers:
            numbers[p.orbit] = found.next_orbit()
        found.points.append(CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, numbers[p.orbit]))
        found.owners.append(numbers[p.orbit])
    return found


@FEW
@given(st.integers(min_value=3, max_value=4).flatmap(even_quadrics), st.integers(0, 2**31), st.data())
def test_dropped_solutions_are_found_again_and_only_they(system, seed, data):
    """All 2^n solutions certified, some orbits taken away: the loops certify again exactly the ones taken away
    (each box meets one dropped box, none meets a kept one), the whole orbit of each, and the answer passes the
    engine's invariants."""
    symmetries = [(-1,) * system.nvars]
    full = solve_total_degree(system, symmetries=symmetries)
    assert full.complete
    orbits = sorted({p.orbit for p in full.points})
    dropped = set(data.draw(st.sets(st.sampled_from(orbits), min_size=1, max_size=len(orbits) - 1)))
    kept = [p for p in full.points if p.orbit not in dropped]
    gone = [p for p in full.points if p.orbit in dropped]
    family = Coefficients(Quadratic.of(system))
    found, record = fill_up(
        system,
        family.segment,
        family.one,
        family.member,
        _found(kept),
        2**system.nvars,
        symmetries,
        seed=seed,
        caps=Caps(quiet_loops=8, loops=24),
    )
    new = found.points[len(kept) :]
    assert found.points[: len(kept)] == _found(kept).points  # nothing kept is lost or moved
    assert len(new) == len(gone) == sum(record.added) and record.stopped == f"all {2**system.nvars} certified"
    assert all(sum(_same(p, q) for q in gone) == 1 and not any(_same(p, q) for q in kept) for p in new)
    assert pairwise_disjoint(found.points)
    for orbit in {p.orbit for p in new}:
        assert sum(p.orbit == orbit for p in new) == 2
    answer(
        system, found, full.completeness, (), symmetries
    )  # groebner.invariants.check, raising on a violation


def test_solutions_at_infinity_are_not_found_and_the_loops_say_so():
    """x y = 1, x^2 = x has one solution of Bezout's 4 (the others at infinity): the loops through the dense
    family carry it to itself, add nothing, and stop after the quiet loops, saying how many ran."""
    x, y = sp.symbols("x y")
    system = System.from_sympy([x * y - 1, x**2 - x], [x, y])
    r = solve_total_degree(system)
    assert len(r.points) == 1
    family = Coefficients(Quadratic.of(system))
    found, record = fill_up(
        system, family.segment, family.one, family.member, _found(list(r.points)), 4, caps=Caps(quiet_loops=2)
    )
    assert len(found.points) == 1 and record.added == (0, 0)
    assert "2 loops in a row added nothing" in record.stopped and "2 monodromy loops" in record.evidence


def test_the_caps_bound_the_work():
    """No loop runs past the cap of loops, and none starts once the seconds are spent."""
    x, y = sp.symbols("x y")
    system = System.from_sympy([x * y - 1, x**2 - x], [x, y])
    family = Coefficients(Quadratic.of(system))
    start = _found(list(solve_total_degree(system).points))
    _, record = fill_up(
        system, family.segment, family.one, family.member, start, 4, caps=Caps(quiet_loops=9, loops=3)
    )
    assert record.added == (0, 0, 0) and "cap of 3 loops" in record.stopped
    _, record = fill_up(system, family.segment, family.one, family.member, start, 4, caps=Caps(seconds=0.0))
    assert record.added == () and "cap of 0 s" in record.stopped and "no monodromy loop" in record.evidence


def test_the_family_member_one_is_the_system():
    """Coefficients.at(1) is the system itself, and a member keeps the support (so the sign symmetries)."""
    x, y = sp.symbols("x y")
    q = Quadratic.of(System.from_sympy([3 * x**2 + x * y - 2 * y + 1, x * y + 5 * y**2 - x - 7], [x, y]))
    family = Coefficients(q)
    one = family.at(family.one)
    assert np.array_equal(one.c, q.c) and np.array_equal(one.L, q.L) and np.array_equal(one.H, q.H)
    other = family.at(family.member(np.random.default_rng(1)))
    assert np.array_equal(other.H != 0, q.H != 0) and np.array_equal(other.L != 0, q.L != 0)
