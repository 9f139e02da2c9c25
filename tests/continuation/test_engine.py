"""The homotopy engine on systems we can check by other means: random quadrics against msolve's real roots and
Bezout's count, the compiled evaluation against numpy's, Krawczyk's test refusing boxes without a solution, and
systems below Bezout's bound never claimed complete."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions

from groebner.certify import pairwise_disjoint
from groebner.system import System
from homotopy.certification import ExactQuadratic, certify_points, krawczyk_batch
from homotopy.homotopies import Chart, Homotopy, projective, random_gamma, total_degree
from homotopy.kernel import _evaluate
from homotopy.paths import equivariant
from homotopy.quadratic import Quadratic
from homotopy.solve import solve_total_degree

FEW = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def quadrics(draw, n: int):
    """A square system of n dense quadrics with integer coefficients up to 1000 drawn from a seed: generic but for
    a set of measure zero (hypothesis would shrink small coefficients towards the degenerate zero system)."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    xs = sp.symbols(f"x0:{n}")
    monos = [sp.Integer(1)] + list(xs) + [xs[i] * xs[j] for i in range(n) for j in range(i, n)]
    eqs = [sum(int(c) * m for c, m in zip(rng.integers(-1000, 1001, len(monos)), monos)) for _ in range(n)]
    return System.from_sympy(eqs, xs)


def _value(system: System, x: np.ndarray) -> np.ndarray:
    return Quadratic.of(system).value(np.asarray(x, complex)[None, :])[0]


def _term_sizes(system: System, x: np.ndarray) -> np.ndarray:
    """Per equation, the sum of |c x^a| over its terms at x (the scale its value is rounded at)."""
    return np.array(
        [
            sum(abs(float(c)) * np.prod(np.abs(x) ** np.array(mono)) for mono, c in f.terms)
            for f in system.equations
        ]
    )


@FEW
@given(st.integers(min_value=1, max_value=4).flatmap(quadrics), st.integers(0, 2**31))
def test_compiled_evaluation_is_numpy_reference(system, seed):
    """The compiled tracker's H, H_x, H_t (from the term list) equal the parts' own evaluation, projective too."""
    rng = np.random.default_rng(seed)
    h = total_degree(Quadratic.of(system), random_gamma(rng))
    for hh in (h, projective(h, Chart.random(system.nvars, rng))):
        n = hh.parts[0].shape[1]
        x = rng.normal(size=(3, n)) + 1j * rng.normal(size=(3, n))
        t = rng.random(3)
        H, J, Ht = hh.evaluate(x, t)
        eq, a, b, coef = hh.terms
        for k in range(3):
            h1, j1, t1 = np.zeros(n, complex), np.zeros((n, n), complex), np.zeros(n, complex)
            _evaluate(eq, a, b, coef, x[k].copy(), t[k], h1, j1, t1)
            assert np.allclose(h1, H[k]) and np.allclose(j1, J[k]) and np.allclose(t1, Ht[k])


@FEW
@given(st.integers(min_value=1, max_value=4).flatmap(quadrics))
def test_total_degree_reaches_bezout_on_random_quadrics(system):
    """Random dense quadrics have 2^n simple solutions: all certified, disjoint, each solving the system."""
    r = solve_total_degree(system)
    n = system.nvars
    assert r.complete and r.completeness is not None and r.completeness.proven
    assert len(r.points) == 2**n == r.completeness.bound == r.degree
    assert pairwise_disjoint(list(r.points))
    for p in r.points:
        # relative to the size of the terms at the point: a solution of |x| 4e4 with coefficients of 1e3 has
        # terms of 1e12, and its double midpoint a residual of 1e-4 (the box itself is proven by Krawczyk's test)
        m = np.array(p.midpoint)
        assert np.all(np.abs(_value(system, m)) <= 1e-9 * _term_sizes(system, m))
        if p.real:
            assert all(v.imag == 0 for v in p.midpoint)


@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(min_value=2, max_value=3).flatmap(quadrics))
def test_real_solutions_are_msolves(system):
    """Every real root msolve isolates lies in exactly one of our real boxes, and we have no other real box."""
    r = solve_total_degree(system)
    boxes, _ = real_solutions(system)
    ours = [np.array(p.values) for p in r.real]
    assert len(ours) == len(boxes)
    for box in boxes:
        mid = np.array([(lo + hi) / 2 for lo, hi in box])
        width = max(hi - lo for lo, hi in box)
        near = [x for x in ours if np.max(np.abs(x - mid)) <= 1e-6 + width]
        assert len(near) == 1


def test_a_box_without_a_solution_is_refused():
    """Krawczyk's test must fail where there is no solution: x^2 - 2 = 0 has none near 1.5 or 1.3."""
    x = sp.Symbol("x")
    q = ExactQuadratic.of(System.from_sympy([x**2 - 2], [x]))
    ok = krawczyk_batch(
        q, np.array([[1.5 + 0j], [1.3 + 0j], [np.sqrt(2) + 0j]]), np.array([1e-3, 1e-3, 1e-9])
    )
    assert list(ok) == [False, False, True]


def test_fewer_solutions_than_bezout_is_not_complete():
    """x y = 1, x^2 = x has one solution (x = y = 1) of Bezout's 4 (the others are at infinity): it is certified,
    and the answer is never claimed complete."""
    x, y = sp.symbols("x y")
    r = solve_total_degree(System.from_sympy([x * y - 1, x**2 - x], [x, y]))
    assert len(r.points) == 1 and not r.complete and not r.isolated_complete
    assert r.completeness is not None and not r.completeness.proven and r.completeness.certified == 1


def test_real_boxes_are_real_and_complex_ones_are_not():
    """x^2 = -1, y^2 = 2 has no real solution (every box excluded from the real axis); x^2 = 1, y^2 = 2 has four,
    each proven real."""
    x, y = sp.symbols("x y")
    r = solve_total_degree(System.from_sympy([x**2 + 1, y**2 - 2], [x, y]))
    assert r.complete and len(r.points) == 4 and not r.real
    assert all(p.is_real_excluded() for p in r.points)
    r = solve_total_degree(System.from_sympy([x**2 - 1, y**2 - 2], [x, y]))
    assert r.complete and len(r.real) == 4
    assert sorted(round(abs(v), 6) for p in r.real for v in p.values) == [1.0] * 4 + [1.414214] * 4


def test_equivariance_is_checked_term_by_term():
    """x -> -x keeps x^2 - 1, turns x y + 3 x into its negative (equivariant), but mixes the terms of x^2 + x - 1
    and of x y - 2."""
    x, y = sp.symbols("x y")
    even = Quadratic.of(System.from_sympy([x**2 - 1, x * y + 3 * x], [x, y]))
    odd = Quadratic.of(System.from_sympy([x**2 + x - 1, x * y + 3 * x], [x, y]))
    mixed = Quadratic.of(System.from_sympy([x**2 - 1, x * y - 2], [x, y]))
    assert equivariant(Homotopy((even,)), (-1, 1))
    assert not equivariant(Homotopy((odd,)), (-1, 1))
    assert not equivariant(Homotopy((mixed,)), (-1, 1))


def test_symmetric_tracking_gives_the_same_solutions():
    """With the sign symmetry x -> -x (both coordinates) only half the paths are tracked, and the set is the same."""
    x, y = sp.symbols("x y")
    s = System.from_sympy([x**2 + 3 * x * y - y**2 - 2, 2 * x**2 - x * y + F(1, 2)], [x, y])
    plain = solve_total_degree(s)
    halved = solve_total_degree(s, symmetries=[(-1, -1)])
    assert plain.complete and halved.complete
    key = lambda r: sorted((round(v.real, 9), round(v.imag, 9)) for p in r.points for v in p.midpoint)  # noqa: E731
    assert key(plain) == key(halved)
    assert len({p.orbit for p in halved.points}) == 2


def test_certify_points_rejects_non_solutions():
    """Points that are not near any solution get no box."""
    x, y = sp.symbols("x y")
    q = ExactQuadratic.of(System.from_sympy([x**2 - 1, y**2 - 4], [x, y]))
    boxes = certify_points(q, np.array([[1, 2], [1.1, 2], [-1, -2]], complex))
    assert boxes[0] is not None and boxes[1] is None and boxes[2] is not None and boxes[0].real


def test_a_process_forked_after_the_threads_started_still_tracks():
    """numba's workqueue is not fork-safe: a child forked after its parent ran the parallel loop would wait for
    threads it does not have (the service forks a child per request). The child uses the serial loop and answers."""
    import os
    import signal
    import time

    x, y = sp.symbols("x y")
    s = System.from_sympy([x**2 + 3 * x * y - y**2 - 2, 2 * x**2 - x * y + F(1, 2)], [x, y])
    assert solve_total_degree(s).complete  # the parent has started numba's threads
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: answer through the pipe, then leave without running the parent's atexit work
        try:
            os.write(write, str(len(solve_total_degree(s).points)).encode())
        finally:
            os._exit(0)
    os.close(write)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        time.sleep(0.05)
    else:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        raise AssertionError("the forked child hung in the path tracker")
    assert os.read(read, 16) == b"4"
