"""Solutions split by zero pattern: V(I) is the disjoint union over S of the solutions with exactly x_S = 0.

Every solution has one zero set S, so V(I) = disjoint union of V_S, V_S = V(I + <x_S>) minus
{prod_{j not in S} x_j = 0} (Huber and Sturmfels 1997 split root counts the same way). A pattern
whose substituted system has an equation with a single term (a nonzero monomial in the nonzero
coordinates, or a nonzero constant) is empty at once; every other one is solved exactly as the
zero-dimensional ideal J_S = I|_{x_S = 0} + <t prod x_N - 1> (Rabinowitsch, CLO 4.4), written in
the invariant coordinates of a sign group (groebner.quotient), which divides its number of solutions
by the group's order. The union of exactly solved strata is complete by construction: no genericity
assumption is involved.
"""
from __future__ import annotations

import random
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

from groebner.exact import ExactPoint, NotZeroDimensional, solve_zero_dimensional
from groebner.linear import admissible, affine_variables, eliminate, from_mpoly_in, substitute_back
from groebner.quotient import F2Vector, Quotient, lift, quotient, sign_symmetries
from groebner.system import Polynomial, System

def _survivors(f: Polynomial, zero_mask: int) -> int:
    """Number of terms of f that survive setting the coordinates in zero_mask to 0."""
    return sum(1 for m, _ in f.terms if not any(e and (zero_mask >> i) & 1 for i, e in enumerate(m)))


def zero_patterns(system: System) -> Iterator[tuple[int, ...]]:
    """Every zero set S not excluded by a one-term equation, largest first (each is a candidate stratum)."""
    n = system.nvars
    supports = [[sum(1 << i for i, e in enumerate(m) if e) for m, _ in f.terms] for f in system.equations]
    masks = []
    for mask in range(1 << n):
        if all(sum(1 for s in sup if not s & mask) != 1 for sup in supports):
            masks.append(mask)
    masks.sort(key=lambda m: (-bin(m).count("1"), m))
    for mask in masks:
        yield tuple(i for i in range(n) if (mask >> i) & 1)


def stratum_system(system: System, zero: tuple[int, ...]) -> System:
    """J_S in the nonzero coordinates x_N and t: the system at x_S = 0 and t prod x_N = 1."""
    keep = [i for i in range(system.nvars) if i not in zero]
    eqs = []
    for f in system.equations:
        terms = {tuple(m[i] for i in keep) + (0,): c for m, c in f.terms if not any(m[i] for i in zero)}
        if terms:
            eqs.append(Polynomial.from_terms(terms))
    k = len(keep)
    eqs.append(Polynomial.from_terms({(1,) * (k + 1): Fraction(1), (0,) * (k + 1): Fraction(-1)}))
    return System(tuple(system.variables[i] for i in keep) + ("_t",), tuple(eqs))


@dataclass(frozen=True)
class Stratum:
    """The solutions with exactly the coordinates `zero` equal to 0; None when they are not finitely many."""

    zero: tuple[int, ...]
    points: tuple[ExactPoint, ...] | None
    degree: int | None


def saturated(system: System, extra: Sequence[Polynomial] = (), away: Sequence[Polynomial] = ()) -> System:
    """system + extra, saturated by t (prod of all variables) (prod of `away`) = 1, t a new last variable."""
    n = system.nvars
    sat = Polynomial.from_terms({(1,) * n: Fraction(1)})
    for g in away:
        sat = _multiply(sat, g)
    t_sat = Polynomial.from_terms({**{m + (1,): c for m, c in sat.terms}, (0,) * (n + 1): Fraction(-1)})
    eqs = tuple(Polynomial(tuple((m + (0,), c) for m, c in f.terms)) for f in tuple(system.equations) + tuple(extra))
    return System(system.variables + ("_t",), eqs + (t_sat,))


def _multiply(f: Polynomial, g: Polynomial) -> Polynomial:
    out: dict[tuple[int, ...], Fraction] = {}
    for m1, c1 in f.terms:
        for m2, c2 in g.terms:
            m = tuple(a + b for a, b in zip(m1, m2))
            out[m] = out.get(m, Fraction(0)) + c1 * c2
    return Polynomial.from_terms(out)


def _quotient_points(Q: Quotient, rng: random.Random) -> tuple[list[ExactPoint], int] | None:
    """The solutions of the quotient system (in y, z, r) and its degree; squares z eliminated where they occur affinely."""
    base = Q.base
    E = eliminate(base, affine_variables(base.equations, Q.squares), rng)
    if E is None:
        return _plain(Q, rng)
    try:
        main = solve_zero_dimensional(E.system, nvars=len(E.keep), rng=rng)
        decided = [admissible(E, list(p.values)) for p in main.points]
        if any(d is None for d in decided):
            return _plain(Q, rng)
        points = [
            ExactPoint(tuple(substitute_back(E, list(p.values), base.nvars)), p.multiplicity, p.real)
            for p, ok in zip(main.points, decided)
            if ok
        ]
        degree = sum(p.multiplicity for p in points)
        earlier: list[Polynomial] = []
        for phi in E.factors:
            f = from_mpoly_in(phi, E.keep, base.nvars)
            sol = solve_zero_dimensional(saturated(base, [f], earlier), nvars=base.nvars, rng=rng)
            points += list(sol.points)
            degree += sol.degree
            earlier.append(f)
    except NotZeroDimensional:
        return _plain(Q, rng)
    return points, degree


def _plain(Q: Quotient, rng: random.Random) -> tuple[list[ExactPoint], int] | None:
    """The quotient system saturated by all its variables, without elimination."""
    try:
        sol = solve_zero_dimensional(Q.system, nvars=Q.base.nvars, rng=rng)
    except NotZeroDimensional:
        return None
    return list(sol.points), sol.degree


def solve_stratum(
    system: System,
    zero: tuple[int, ...],
    rng: random.Random,
    pairs: Sequence[tuple[int, int]] = (),
    group: Sequence[F2Vector] = (),
) -> Stratum:
    """The points of one stratum, exactly: its quotient system solved, each solution lifted to its orbit."""
    Q = quotient(system, zero, pairs, group)
    found = _quotient_points(Q, rng)
    if found is None:
        return Stratum(zero, None, None)
    qpoints, degree = found
    points = tuple(p for pt in qpoints for p in lift(Q, pt))
    return Stratum(zero, points, degree * Q.order)


def solve_by_strata(
    system: System,
    pairs: Sequence[tuple[int, int]] = (),
    rng: random.Random | None = None,
    progress: Callable[[float], None] | None = None,
) -> list[Stratum]:
    """Every nonempty stratum of the system, each solved exactly (or marked not finite)."""
    rng = rng or random.Random(20261214)
    progress = progress or (lambda f: None)
    group = sign_symmetries(system, pairs)
    patterns = list(zero_patterns(system))
    out = []
    for k, zero in enumerate(patterns):
        st = solve_stratum(system, zero, rng, pairs, group)
        if st.points is None or st.points:
            out.append(st)
        progress((k + 1) / len(patterns))
    return out
