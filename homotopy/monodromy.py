"""Monodromy loops in a family's parameters (Duff, Hill, Jensen, Lee, Leykin, Sommars, "Solving polynomial systems
via homotopy continuation and monodromy", IMA J. Numer. Anal. 39 (2019)): a loop p -> p_a -> p_b -> p through random
complex members permutes the solutions at p, and a path from a known solution may end at one not yet known.

    generic_solutions(...)   a generic member's solutions, found once: total degree, then loops (numerical starts)
    fill_up(...)             the solutions a parameter homotopy missed at the target, by loops there (certified)

The generic member's solutions are not certified: they are only start points, and their count N is evidence of the
generic root count, stated as such (Sommese-Wampler 2005, ch. 7). At the target every end of a loop is certified on
the exact system (homotopy.certification) before it is added, so the fill-up only adds certified solutions.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property, reduce

import numpy as np

from groebner.system import System
from homotopy.certification import ExactQuadratic
from homotopy.homotopies import Chart, Homotopy, Terms, between, projective, random_gamma, total_degree
from homotopy.paths import (
    Found,
    Progress,
    Signs,
    certified_orbits,
    equivariant,
    group_elements,
    refine,
    stage,
)
from homotopy.quadratic import Quadratic, total_degree_solutions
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


def within(x: np.ndarray, finite: float) -> np.ndarray:
    """The rows of x that are finite and below `finite` in every coordinate."""
    return x[np.all(np.isfinite(x), axis=1) & (np.max(np.abs(x), axis=1) < finite)]


def total_degree_roots(q: Quadratic, rng: np.random.Generator, finite: float = np.inf) -> np.ndarray:
    """The distinct solutions of q that a total-degree homotopy reaches (below `finite`: `generic_solutions`)."""
    h = total_degree(q, random_gamma(rng))
    x = ends(h, total_degree_solutions(q.shape[1]), q, Chart.random(q.shape[1], rng))
    return distinct(within(x, finite))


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
    finite: float = np.inf,
) -> Generic:
    """Solve a random complex member by total degree, then add monodromy loops until `quiet_loops` in a row find
    nothing new (or `max_loops` are run). Ends at or above `finite` in some coordinate are dropped: where a family
    has solutions at infinity at every member (a gauge slice's), paths to them end at huge points whose residual
    relative to (1 + |x|)^2 is small, and the loops would carry them on as if they were solutions."""
    rng = np.random.default_rng(seed)
    p0 = random_parameters(size, rng)
    q0 = system_at(p0)
    x0 = total_degree_roots(q0, rng, finite)
    history = [len(x0)]
    quiet = 0
    for _ in range(max_loops):
        if quiet >= quiet_loops:
            break
        pa, pb = random_parameters(size, rng), random_parameters(size, rng)
        x = x0
        for a, b in ((p0, pa), (pa, pb), (pb, p0)):
            x = within(ends(segment(a, b), x, system_at(b), Chart.random(x.shape[1], rng)), finite)
        new = distinct(x, x0)
        x0 = np.vstack([x0, new]) if len(new) else x0
        history.append(len(x0))
        quiet = 0 if len(new) else quiet + 1
    return Generic(p0, x0, tuple(history))


@dataclass(frozen=True)
class Coefficients:
    """The systems with q's monomials and any complex coefficients, p_k times q's k-th term (p = 1 is q): a
    coefficient-parameter family (Sommese-Wampler 2005, ch. 7) under every sign symmetry term by term of q."""

    q: Quadratic

    @cached_property
    def terms(self) -> Terms:
        return Homotopy((self.q,)).terms

    @property
    def size(self) -> int:
        return len(self.terms[0])

    @property
    def one(self) -> np.ndarray:
        return np.ones(self.size, complex)

    def at(self, p: np.ndarray) -> Quadratic:
        """The member p: q's terms c x_a x_b scaled by p."""
        eq, a, b, coef = self.terms
        v = coef[:, 0] * p
        m, n = self.q.shape
        c, L, H = np.zeros(m, complex), np.zeros((m, n), complex), np.zeros((m, n, n), complex)
        constant, linear, square = (a < 0), (a >= 0) & (b < 0), (a >= 0) & (a == b)
        mixed = (a >= 0) & (b >= 0) & (a != b)
        np.add.at(c, eq[constant], v[constant])
        np.add.at(L, (eq[linear], a[linear]), v[linear])
        np.add.at(H, (eq[square], a[square], a[square]), 2 * v[square])
        np.add.at(H, (eq[mixed], a[mixed], b[mixed]), v[mixed])
        np.add.at(H, (eq[mixed], b[mixed], a[mixed]), v[mixed])
        return Quadratic(c, L, H)

    def segment(self, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
        """F(x; (1 - t) p0 + t p1) = F(x; p0) + t (F(x; p1) - F(x; p0)): linear in t."""
        return between(self.at(p0), self.at(p1))

    def member(self, rng: np.random.Generator) -> np.ndarray:
        """A random complex member: each term's coefficient times a standard complex normal."""
        return random_parameters(self.size, rng)


Member = Callable[[np.random.Generator], np.ndarray]
"""A random complex member of the family: a corner of a loop."""


def at_end(h: Homotopy) -> Quadratic:
    """H(x, 1) = sum_k P_k(x): the system a homotopy ends at."""
    return reduce(Quadratic.plus, h.parts)


def orbit_midpoints(found: Found) -> np.ndarray:
    """One certified midpoint per orbit of the found points (the loops track orbit representatives only)."""
    first: dict[int, np.ndarray] = {}
    for p in found.points:
        first.setdefault(p.orbit, np.array(p.midpoint, complex))
    return np.array(list(first.values()), complex).reshape(len(first), -1)


def unknown(x: np.ndarray, found: Found) -> np.ndarray:
    """The rows of x not within SAME (relative to 1 + |x|) of a found point's midpoint: the ends worth certifying."""
    if not len(x) or not found.points:
        return np.arange(len(x))
    # imported here, not at the top: a cold solve that needs no loop does not load scipy
    from scipy.spatial import cKDTree

    mids = np.array([p.midpoint for p in found.points], complex)
    tree = cKDTree(np.hstack([mids.real, mids.imag]))
    dist, _ = tree.query(np.hstack([x.real, x.imag]), p=np.inf)
    return np.flatnonzero(dist > SAME * (1 + np.max(np.abs(x), axis=1)))


@dataclass(frozen=True)
class Caps:
    """The bounds of a fill-up: it stops after `quiet_loops` loops in a row add nothing, after `loops` loops, and
    starts no loop once `seconds` have passed."""

    quiet_loops: int = 2
    loops: int = 12
    seconds: float = 60.0


@dataclass(frozen=True)
class FillUp:
    """What the loops at the target did: the certified solutions each loop added, and why they stopped."""

    added: tuple[int, ...]
    stopped: str
    seconds: float

    @property
    def summary(self) -> str:
        """How many loops ran and what they added, in a clause."""
        if not self.added:
            return "no monodromy loop at the target ran"
        loops = f"{len(self.added)} monodromy loop" + ("s" if len(self.added) != 1 else "")
        return (
            f"{loops} at the target added {sum(self.added)} certified solutions "
            f"({', '.join(map(str, self.added))})"
        )

    @property
    def evidence(self) -> str:
        """The summary with how the loops ran and why they stopped."""
        if not self.added and self.stopped.startswith("all"):
            return "no monodromy loop at the target was needed"
        return (
            f"{self.summary} in {self.seconds:.1f} s (p1 -> pa -> pb -> p1 through random complex members, one path "
            f"per orbit, every end certified on the exact system); {self.stopped}"
        )


def fill_up(
    system: System,
    segment: Segment,
    p1: np.ndarray,
    member: Member,
    found: Found,
    bound: int,
    symmetries: Sequence[Signs] = (),
    seed: int = 0,
    caps: Caps = Caps(),
    progress: Progress = None,
) -> tuple[Found, FillUp]:
    """Loops p1 -> pa -> pb -> p1 from the certified solutions at p1 (Duff et al. 2019, sec. 2), each new end
    certified on `system` and added, until `bound` are certified or one of the caps is reached. The homotopies must
    be equivariant under the symmetries (checked): one path per orbit is tracked, and the images of a certified end
    are certified with it. Progress is told at each leg, as the share of the cap of loops run."""
    rng = np.random.default_rng(seed)
    exact, group = ExactQuadratic.of(system), group_elements(symmetries, system.nvars)
    began, stopped = time.perf_counter(), ""
    added: list[int] = []
    while not stopped:
        if len(found.points) >= bound:
            stopped = f"all {bound} certified"
        elif not found.points:
            stopped = "no certified solution at the target to start a loop from"
        elif 0 < caps.quiet_loops <= len(added) and max(added[-caps.quiet_loops :]) <= 0:
            stopped = f"stopped after {caps.quiet_loops} loops in a row added nothing"
        elif len(added) >= caps.loops:
            stopped = f"stopped at the cap of {caps.loops} loops"
        elif time.perf_counter() - began > caps.seconds:
            stopped = f"stopped at the cap of {caps.seconds:g} s"
        else:
            before = len(found.points)
            told = stage(progress, len(added) / caps.loops, (len(added) + 1) / caps.loops)
            found = _loop(system, exact, segment, p1, member, found, group, symmetries, rng, told)
            added.append(len(found.points) - before)
    return found, FillUp(tuple(added), stopped, time.perf_counter() - began)


def _loop(
    system: System,
    exact: ExactQuadratic,
    segment: Segment,
    p1: np.ndarray,
    member: Member,
    found: Found,
    group: list[np.ndarray],
    symmetries: Sequence[Signs],
    rng: np.random.Generator,
    progress: Progress,
) -> Found:
    """One triangle p1 -> pa -> pb -> p1 from one certified point per orbit; the new ends certified and added."""
    pa, pb = member(rng), member(rng)
    x = orbit_midpoints(found)
    for leg, (a, b) in enumerate(((p1, pa), (pa, pb), (pb, p1))):
        if progress is not None:
            progress(leg / 3)
        h = segment(a, b)
        if any(not equivariant(h, g) for g in symmetries):
            raise ValueError("a loop's homotopy is not equivariant under the symmetries")
        target = Quadratic.of(system) if b is p1 else at_end(h)
        x = ends(h, x, target, Chart.random(system.nvars, rng))
        x = x[np.all(np.isfinite(x), axis=1)]
    rows = unknown(x, found)
    new, owners = certified_orbits(exact, x[rows], rows, group, found)
    found.add(exact, new, owners)
    return found
