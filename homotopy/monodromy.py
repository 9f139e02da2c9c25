"""The solutions of a generic member of a family, found once: total degree, then monodromy loops to fill gaps.

Numerical, not certified: these are only start points. What is certified are the ends at the requested member,
and the count N found here is evidence of the generic root count, stated as such (Sommese-Wampler 2005, ch. 7;
monodromy as in Duff, Hill, Jensen, Lee, Leykin, Sommars, "Solving polynomial systems via homotopy continuation
and monodromy", IMA J. Numer. Anal. 39 (2019)): a loop p0 -> p_a -> p_b -> p0 in the parameters permutes the
solutions at p0, and a path from a known solution may end at one not yet known.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from homotopy.homotopies import Chart, Homotopy, projective, random_gamma, total_degree
from homotopy.quadratic import Quadratic, total_degree_solutions
from homotopy.solve import refine
from homotopy.tracker import DONE, track

Segment = Callable[[np.ndarray, np.ndarray], Homotopy]
"""The family's homotopy from parameters p0 (t = 0) to p1 (t = 1)."""

SAME = 1e-8
"""Two numerical solutions are one when they agree to this, relative to 1 + |x|."""


def distinct(x: np.ndarray, known: np.ndarray | None = None) -> np.ndarray:
    """The rows of x not within SAME of each other or of a row of `known`."""
    out: list[np.ndarray] = []
    pool = [] if known is None else list(known)
    for row in x:
        scale = SAME * (1 + np.max(np.abs(row)))
        if pool and np.min(np.max(np.abs(np.asarray(pool) - row), axis=1)) <= scale:
            continue
        pool.append(row)
        out.append(row)
    return np.array(out, complex).reshape(-1, x.shape[1])


def ends(h: Homotopy, start: np.ndarray, target: Quadratic, chart: Chart) -> np.ndarray:
    """The refined, good ends of the paths from `start` (affine; in start order; NaN rows where a path gave nothing),
    tracked on the projective chart."""
    r = track(projective(h, chart), chart.lift(start))
    out = np.full_like(start, np.nan)
    done = r.status == DONE
    x = refine(target, Chart.drop(r.x[done]))
    f = target.value(x) if len(x) else x
    ok = np.all(np.isfinite(x), axis=1)
    if len(x):
        ok &= np.max(np.abs(f), axis=1) < 1e-9 * (1 + np.max(np.abs(x), axis=1)) ** 2
    rows = np.flatnonzero(done)[ok]
    out[rows] = x[ok]
    return out


def total_degree_roots(q: Quadratic, rng: np.random.Generator) -> np.ndarray:
    """The distinct solutions of q that a total-degree homotopy reaches."""
    h = total_degree(q, random_gamma(rng))
    x = ends(h, total_degree_solutions(q.shape[1]), q, Chart.random(q.shape[1], rng))
    return distinct(x[np.all(np.isfinite(x), axis=1)])


@dataclass(frozen=True)
class Generic:
    """A generic member p0 of the family and its solutions, with how they were found."""

    p0: np.ndarray
    x0: np.ndarray
    history: tuple[int, ...]
    """Solutions known after the total-degree run and after each monodromy loop."""


def random_parameters(size: int, rng: np.random.Generator) -> np.ndarray:
    return rng.normal(size=size) + 1j * rng.normal(size=size)


def generic_solutions(
    system_at: Callable[[np.ndarray], Quadratic],
    segment: Segment,
    size: int,
    seed: int = 0,
    quiet_loops: int = 3,
    max_loops: int = 30,
) -> Generic:
    """Solve a random complex member by total degree, then add monodromy loops until `quiet_loops` in a row find
    nothing new (or `max_loops` are run)."""
    rng = np.random.default_rng(seed)
    p0 = random_parameters(size, rng)
    q0 = system_at(p0)
    x0 = total_degree_roots(q0, rng)
    history = [len(x0)]
    quiet = 0
    for _ in range(max_loops):
        if quiet >= quiet_loops:
            break
        pa, pb = random_parameters(size, rng), random_parameters(size, rng)
        x = x0
        for a, b in ((p0, pa), (pa, pb), (pb, p0)):
            x = ends(segment(a, b), x, system_at(b), Chart.random(x.shape[1], rng))
            x = x[np.all(np.isfinite(x), axis=1)]
        new = distinct(x, x0)
        x0 = np.vstack([x0, new]) if len(new) else x0
        history.append(len(x0))
        quiet = 0 if len(new) else quiet + 1
    return Generic(p0, x0, tuple(history))
