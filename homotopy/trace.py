"""The trace test: are the known solutions of a generic member all of them? (Leykin, Rodriguez, Sottile, "Trace
test", Arnold Math. J. 4 (2018) 113-125; the construction of del Campo and Rodriguez, "Critical points via monodromy
and local methods", J. Symb. Comput. 79 (2017) 559-574, as HomotopyContinuation.jl's verify_solution_completeness
uses it.)

A line F(x; lambda) = F0(x) + lambda Fv(x) of a family through its member F0 (`Line`) sweeps out a curve
C = {(x, lambda)}. With y = lambda x, C is the curve C' of 2n quadrics in z = (x, y, lambda) (`curve`), and the
hyperplanes a . y - lambda + t = 0 of a pencil meet it in deg C' points each. At t = 0 the hyperplane is
lambda (a . x - 1) = 0 on C': the solutions W0 of F0 (lambda = 0, y = 0) and the points W1 where a . x = 1. The sum of
the points of C' on the t-th hyperplane (their trace) is an affine-linear function of t when all of them are summed
(Leykin-Rodriguez-Sottile: the trace of a complete witness set of a curve along a general pencil of parallel
hyperplanes), and a missing point's own path is not linear in t: so W0 + W1 tracked to two more values of t, and the
defect of linearity of their trace, tell whether W0 holds every solution of F0 (`trace_test`). W1 is found from W0
(paths from a fiber of lambda to the hyperplane, `seeds`, from a new fiber each round) and by monodromy loops in a
(`loop`), until the trace is linear.

Numerical evidence, not a proof: every step tracks paths in doubles, and "linear" is a relative defect below
TOLERANCE. How sharp the test is at a member is measured too: `TraceTest.weakest`, the smallest defect that leaving
out one solution of W0 would leave.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from homotopy.homotopies import Chart, between
from homotopy.monodromy import distinct, ends, random_parameters
from homotopy.quadratic import Quadratic

TOLERANCE = 1e-9
"""A trace whose defect of linearity (relative to its slope) is at most this is linear. Two bodies in space at the
kept generic member (N = 960): 5e-11 and 1e-10 once W1 was complete (3 456 points), 2e-7 while 3-5 of them were
missing, 6e-4 with one solution of W0 left out; one body free about y: 1.2e-9 and 8e-9 with 1 119 of its 1 120
points of W1 (seed 0; seed 1 found all 1 120: 1.6e-12), so not less strict than this."""

SEPARATION = 10.0
"""The test passes only when leaving out any one solution would leave a defect at least this times TOLERANCE: then
a missing solution would have been seen. Two bodies in space: 3.5e-6 and 9.7e-7 at two runs (other lines, other
hyperplanes), the trace of all linear to 5e-11 and 1e-10."""

QUIET_LOOPS = 15
"""The rounds stop after this many in a row find no new point of W1. Some points are rare ends of a loop: one body
(N = 24) reached its 36th point of W1 after 4 loops in a row that found none."""

OFF_FIBER = 1e-6
"""A point of the hyperplane a . y = lambda with |lambda| below this (relative to 1 + |z|) is on the fiber lambda = 0:
a solution of F0, not of W1."""

Round = Callable[[int, float], None] | None
"""Told |W1| and the trace's defect after the seeds and after each round."""


@dataclass(frozen=True)
class Line:
    """F(x; lambda) = F0(x) + lambda Fv(x): a line of a family through its member F0, linear in lambda."""

    F0: Quadratic
    Fv: Quadratic

    @property
    def n(self) -> int:
        return self.F0.shape[1]

    def at(self, lam: complex) -> Quadratic:
        return self.F0.plus(self.Fv.scaled(lam))


@dataclass(frozen=True)
class TraceTest:
    """The outcome: |W0|, |W1|, the trace's defect of linearity (relative), the smallest defect that one solution of
    W0 carries alone (leaving it out of W0 would leave the trace this far from linear), and |W1| and the defect after
    the seeds and after each loop."""

    solutions: int
    witnesses: int
    residual: float
    weakest: float
    history: tuple[int, ...]
    residuals: tuple[float, ...]
    seconds: float

    @property
    def passed(self) -> bool:
        """The trace is linear, and leaving out any one solution would have been seen (`SEPARATION`)."""
        return self.residual <= TOLERANCE and self.weakest >= SEPARATION * TOLERANCE

    @property
    def evidence(self) -> str:
        """The outcome as a clause of an answer's evidence."""
        verdict = "linear" if self.passed else "not shown linear"
        return (
            f"trace test (Leykin-Rodriguez-Sottile) over a line of the family through the member: {self.solutions} "
            f"solutions and {self.witnesses} further witness points, the trace {verdict} to {self.residual:.1e} "
            f"(relative; leaving out any one of the {self.solutions} would leave at least {self.weakest:.1e}), "
            f"{len(self.history) - 1} rounds of a monodromy loop and new seeds"
        )


def curve(line: Line) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The 2n equations of C' in z = (x, y, lambda), as (c, L, H): F0(x) + lambda Fv(x) with lambda x = y, and
    y - lambda x = 0. Every term of lambda Fv is quadratic in z: lambda c_v, L_v y, y^T H_v x / 2."""
    n = line.n
    N = 2 * n + 1
    x, y, lam = slice(0, n), slice(n, 2 * n), 2 * n
    F0, Fv = line.F0, line.Fv
    c, L, H = np.zeros(2 * n, complex), np.zeros((2 * n, N), complex), np.zeros((2 * n, N, N), complex)
    c[:n] = F0.c
    L[:n, x], L[:n, y], L[:n, lam] = F0.L, Fv.L, Fv.c
    H[:n, x, x] = F0.H
    H[:n, x, y] = H[:n, y, x] = Fv.H / 2
    for i in range(n):
        L[n + i, n + i] = 1.0
        H[n + i, lam, i] = H[n + i, i, lam] = -1.0
    return c, L, H


def with_row(line: Line, c: complex, row: np.ndarray) -> Quadratic:
    """C' with the linear equation c + row . z = 0 as its last."""
    c2, L, H = curve(line)
    N = 2 * line.n + 1
    return Quadratic(
        np.concatenate([c2, [c]]),
        np.vstack([L, row[None, :]]),
        np.concatenate([H, np.zeros((1, N, N), complex)]),
    )


def pencil(line: Line, a: np.ndarray, t: complex = 0.0) -> Quadratic:
    """C' on the hyperplane a . y - lambda + t = 0."""
    n = line.n
    row = np.zeros(2 * n + 1, complex)
    row[n : 2 * n], row[2 * n] = a, -1.0
    return with_row(line, t, row)


def lifted(x: np.ndarray, lam: complex) -> np.ndarray:
    """Points x of the fiber lambda as points z = (x, lambda x, lambda) of C'."""
    return np.hstack([x, lam * x, np.full((len(x), 1), lam, complex)])


def _good(z: np.ndarray) -> np.ndarray:
    return z[np.all(np.isfinite(z), axis=1)]


def _off_fiber(z: np.ndarray) -> np.ndarray:
    return z[np.abs(z[:, -1]) > OFF_FIBER * (1 + np.max(np.abs(z), axis=1))]


def seeds(line: Line, x0: np.ndarray, a: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Points of W1: the solutions x0 of F0 carried to a random fiber lambda1 of C, then that fiber's hyperplane
    gamma (lambda - lambda1) = 0 moved to a . y = lambda (gamma random, the gamma trick); the ends off lambda = 0."""
    n = line.n
    lam1 = np.exp(2j * np.pi * rng.random())
    x1 = _good(ends(between(line.F0, line.at(lam1)), x0, line.at(lam1), Chart.random(n, rng)))
    if not len(x1):
        return np.zeros((0, 2 * n + 1), complex)
    gamma = np.exp(2j * np.pi * rng.random())
    row = np.zeros(2 * n + 1, complex)
    row[2 * n] = gamma
    fiber, target = with_row(line, -gamma * lam1, row), pencil(line, a)
    z = _good(ends(between(fiber, target), lifted(x1, lam1), target, Chart.random(2 * n + 1, rng)))
    return distinct(_off_fiber(z))


def loop(line: Line, W1: np.ndarray, a: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """W1 carried around a -> a1 -> a2 -> a (random complex a1, a2): a permutation of W1 (Duff et al. 2019), whose
    ends not yet in W1 are new points of it. W0 stays put: it lies on every hyperplane of the loop."""
    n = line.n
    corners = [a, random_parameters(n, rng), random_parameters(n, rng), a]
    z = W1
    for u, v in zip(corners, corners[1:]):
        if not len(z):
            break
        target = pencil(line, v)
        z = _off_fiber(_good(ends(between(pencil(line, u), target), z, target, Chart.random(2 * n + 1, rng))))
    return distinct(z, W1)


PENCIL = 0.5
"""|t| of the two further hyperplanes of the pencil the witness set is tracked to (t = 0 is the first), their
arguments random each round: a path that meets a point at infinity on the way to one pair is not met on the next."""


RETRIES = 2
"""A path to t1 or t2 (`defects`) that gives nothing is tracked again this many times, each on a new chart."""


def moved(line: Line, W: np.ndarray, a: np.ndarray, t: complex, rng: np.random.Generator) -> np.ndarray:
    """The points W of the hyperplane at 0 carried to the one at t (NaN rows where a path gave nothing)."""
    start, target = pencil(line, a), pencil(line, a, t)
    z = np.full_like(W, np.nan)
    todo = np.arange(len(W))
    for _ in range(1 + RETRIES):
        if not len(todo):
            break
        z[todo] = ends(between(start, target), W[todo], target, Chart.random(2 * line.n + 1, rng))
        todo = np.flatnonzero(~np.all(np.isfinite(z), axis=1))
    return z


def defects(
    line: Line, W: np.ndarray, a: np.ndarray, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Per point w of W, its path's defect of linearity d_w = (w(t2) - w(0)) / t2 - (w(t1) - w(0)) / t1 (a vector in
    z, NaN where a path gave nothing), and the slope of each path (w(t1) - w(0)) / t1; t1, t2 random (`PENCIL`)."""
    t1, t2 = PENCIL * np.exp(2j * np.pi * rng.random(2))
    s1, s2 = ((moved(line, W, a, t, rng) - W) / t for t in (t1, t2))
    return s2 - s1, s1


def relative(defect: np.ndarray, slope: np.ndarray) -> float:
    """The size of a trace's defect relative to its slope (largest coordinates)."""
    return float(np.abs(defect).max() / max(float(np.abs(slope).max()), np.finfo(float).tiny))


def trace_test(
    line: Line,
    x0: np.ndarray,
    rng: np.random.Generator,
    max_loops: int = 60,
    seconds: float = 3600.0,
    each_round: Round = None,
) -> TraceTest:
    """Whether x0 (rows: solutions of line.F0) is every solution of F0, by the trace of W0 + W1 (module docstring):
    W1 seeded from x0, then rounds of a loop and new seeds until the trace is linear, QUIET_LOOPS rounds in a row
    find nothing, `max_loops` rounds have run or `seconds` have passed."""
    began = time.perf_counter()
    a = random_parameters(line.n, rng)
    W0 = lifted(x0, 0.0)
    W1 = seeds(line, x0, a, rng)
    history, residuals, quiet = [len(W1)], [], 0
    while True:
        d, slope = defects(line, np.vstack([W0, W1]), a, rng)
        went = np.all(np.isfinite(d), axis=1)
        # a point of W1 whose path gave nothing is left out (it is only a witness: without it, if it is one, the
        # trace is not linear); a solution's is not, and no verdict is then given
        lost = not went[: len(W0)].all()
        keep = went | (np.arange(len(went)) < len(W0))
        W1, d, slope = W1[went[len(W0) :]], d[keep], slope[keep]
        residual = np.inf if lost else relative(d.sum(axis=0), slope.sum(axis=0))
        residuals.append(residual)
        if each_round is not None:
            each_round(len(W1), residual)
        done = residual <= TOLERANCE or quiet >= QUIET_LOOPS or len(history) > max_loops
        if done or time.perf_counter() - began > seconds:
            break
        new = loop(line, W1, a, rng) if len(W1) else np.zeros((0, 2 * line.n + 1), complex)
        new = np.vstack([new, distinct(seeds(line, x0, a, rng), np.vstack([W1, new]))])
        W1 = np.vstack([W1, new])
        history.append(len(W1))
        quiet = quiet + 1 if not len(new) else 0
    weakest = np.inf
    if not lost:
        total, rate = d.sum(axis=0), slope.sum(axis=0)
        weakest = min((relative(total - d[k], rate) for k in range(len(W0))), default=np.inf)
    return TraceTest(
        len(W0), len(W1), residual, weakest, tuple(history), tuple(residuals), time.perf_counter() - began
    )
