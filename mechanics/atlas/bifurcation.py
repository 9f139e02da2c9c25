"""Where the number of equilibria changes: grid edges, bisection, and the known bifurcation conditions.

Between two grid neighbours whose counts differ there is a parameter value where solutions collide or escape;
bisection at exact rational midpoints (each midpoint one certified solve) shrinks the interval that holds it. The
interval is then matched against the conditions the papers give in closed form (each model's own, `AtlasModel.conditions`): a condition whose polynomial
vanishes in the interval (a sign change, or an exact zero at an end) is named, with its exact root on the segment.
A boundary that no known condition explains is reported as such, with its interval.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any, cast

import flint
import sympy

from mechanics.atlas.spec import AtlasPoint, AtlasSpec, Condition, CountMany, PointCount
from mechanics.core.numbers.rationals import to_fraction, to_sympy


@dataclass(frozen=True)
class Crossing:
    """A known condition that vanishes inside a boundary's interval, with its root there."""

    name: str
    source: str
    value: str
    """The exact root on the segment (a rational, or a sympy algebraic number)."""
    approx: float


@dataclass(frozen=True)
class Boundary:
    """A change of count between two neighbours, narrowed by bisection along one swept parameter."""

    axis: str
    between: tuple[tuple[int, ...], tuple[int, ...]]
    at: dict[str, Fraction]
    """The other swept parameters (fixed along the edge)."""
    interval: tuple[Fraction, Fraction]
    counts: tuple[PointCount, PointCount]
    crossings: tuple[Crossing, ...]
    solves: int
    kind: str = "change"
    """"change": the counts at the interval's ends differ; "point": the interval is one exact value whose counts
    differ from both grid neighbours' (found by `probe_conditions`)."""


def edges(spec: AtlasSpec, points: Sequence[AtlasPoint]) -> list[tuple[int, AtlasPoint, AtlasPoint]]:
    """Pairs of grid neighbours (axis, p, q) with p before q whose counts differ."""
    by_index = {p.index: p for p in points}
    out = []
    for p in points:
        for axis in range(len(spec.sweeps)):
            j = list(p.index)
            j[axis] += 1
            q = by_index.get(tuple(j))
            if q is not None and p.result.signature != q.result.signature:
                out.append((axis, p, q))
    return out


Terms = tuple[tuple[tuple[int, ...], Fraction], ...]


@lru_cache(maxsize=256)
def _parts(condition: sympy.Expr) -> tuple[tuple[str, ...], Terms, Terms] | None:
    """A condition as numerator and denominator over its symbols (exact terms), None if it is not rational in them."""
    names = tuple(sorted(str(v) for v in condition.free_symbols))
    if not names:
        return None
    gens = [sympy.Symbol(n) for n in names]
    try:
        polys = [sympy.Poly(e, *gens, domain="QQ") for e in sympy.fraction(sympy.together(condition))]
    except sympy.PolynomialError:
        return None
    terms = [tuple((m, to_fraction(c)) for m, c in p.terms()) for p in polys]
    return names, terms[0], terms[1]


def _restricted(
    names: tuple[str, ...], terms: Terms, params: Mapping[str, Fraction], axis: str
) -> flint.fmpq_poly:
    """The polynomial in `axis` alone, every other symbol at its value in params (exact)."""
    coefficients: dict[int, Fraction] = {}
    for monomial, c in terms:
        k = 0
        for name, e in zip(names, monomial):
            if name == axis:
                k = e
            elif e:
                c *= params[name] ** e
        coefficients[k] = coefficients.get(k, Fraction(0)) + c
    top = max(coefficients)
    return flint.fmpq_poly([_fmpq(coefficients.get(k, Fraction(0))) for k in range(top + 1)])


def _fmpq(q: Fraction) -> flint.fmpq:
    return flint.fmpq(q.numerator, q.denominator)


def segment_roots(
    condition: sympy.Expr, params: Mapping[str, Fraction], axis: str, lo: Fraction, hi: Fraction
) -> list[sympy.Expr]:
    """The exact real roots in [lo, hi] of a condition with every symbol but `axis` fixed at params: `_roots_in` of
    the restricted condition, found without sympy's symbolic substitution.

    Restricted to the segment, the condition is N / D (its numerator and denominator over all its symbols); in lowest
    terms its numerator is N / gcd(N, D) up to a constant, whose roots sympy then gives exactly. Most segments have
    none: FLINT's certified complex roots prove it first (no ball possibly real and in [lo, hi]). Anything not
    decided this way (a symbol not in params, N or D identically zero there) goes to `_roots_in` as it is.
    """
    t = sympy.Symbol(axis)
    parts = _parts(condition)
    if parts is None or any(n != axis and n not in params for n in parts[0]):
        return _roots_in(_substituted(condition, params, axis), t, lo, hi)
    names, numerator, denominator = parts
    N = _restricted(names, numerator, params, axis)
    D = _restricted(names, denominator, params, axis)
    if N.is_zero() or D.is_zero():
        return _roots_in(_substituted(condition, params, axis), t, lo, hi)
    P = N // N.gcd(D)
    if P.degree() < 1:
        return []
    segment = flint.arb(_fmpq((lo + hi) / 2), _fmpq((hi - lo) / 2))
    roots = cast(list[tuple[flint.acb, int]], P.complex_roots())  # (root, multiplicity); the stubs say acb
    if not any(r.imag.contains(0) and r.real.overlaps(segment) for r, _ in roots):
        return []
    coefficients = [sympy.Rational(int(c.p), int(c.q)) for c in reversed(P.coeffs())]
    L, H = to_sympy(lo), to_sympy(hi)
    return [r for r in sympy.Poly(coefficients, t).real_roots() if L <= r <= H]


def _substituted(condition: sympy.Expr, params: Mapping[str, Fraction], axis: str) -> sympy.Expr:
    return condition.subs({sympy.Symbol(k): to_sympy(v) for k, v in params.items() if k != axis})


def _roots_in(poly: sympy.Expr, t: sympy.Symbol, lo: Fraction, hi: Fraction) -> list[sympy.Expr]:
    """Exact real roots in [lo, hi] of a univariate polynomial, or of the numerator of a rational function (a
    condition composed with a rational map, in lowest terms: no root where only a denominator vanishes)."""
    expr = sympy.expand(poly)
    if not expr.is_polynomial(t):
        expr = sympy.expand(sympy.fraction(sympy.cancel(sympy.together(expr)))[0])
    if expr == 0 or not expr.has(t):
        return []
    roots = sympy.Poly(expr, t).real_roots()
    L, H = to_sympy(lo), to_sympy(hi)
    return [r for r in roots if L <= r <= H]


def crossings(
    conditions: Sequence[Condition], params: dict[str, Fraction], axis: str, lo: Fraction, hi: Fraction
) -> list[Crossing]:
    """The conditions vanishing on the segment where `axis` runs over [lo, hi], the rest fixed at params."""
    found = []
    for c in conditions:
        for r in segment_roots(c.polynomial, params, axis, lo, hi):
            found.append(Crossing(c.name, c.source, str(r), float(r)))
    return found


def probe_conditions(
    spec: AtlasSpec,
    conditions: Sequence[Condition],
    points: Sequence[AtlasPoint],
    count_many: CountMany,
    progress: Callable[[float], None] = lambda f: None,
) -> list[Boundary]:
    """One solve at each rational root of a known condition strictly between grid neighbours.

    Some bifurcations change the count only at the value itself: at m1 m2 = 4 solutions of (3.8) pass through
    infinity (the degree drops there, the real count around it need not change), at m1 m2 = 1 families appear.
    Bisection cannot see them; solving exactly at the condition's root does. Roots that are not rational are
    left to bisection (their points cannot be given exactly to the solver as rationals).
    """
    by_index = {p.index: p for p in points}
    probes = []  # (axis, p, q, root, condition)
    for axis, sweep in enumerate(spec.sweeps):
        if sweep.steps < 2:
            continue
        lo, hi = min(sweep.start, sweep.stop), max(sweep.start, sweep.stop)
        lines = {tuple(0 if k == axis else j for k, j in enumerate(p.index)) for p in points}
        for line in sorted(lines):
            params = spec.params(line)
            for c in conditions:
                for r in segment_roots(c.polynomial, params, sweep.name, lo, hi):
                    if not r.is_Rational:
                        continue
                    root = to_fraction(r)
                    k = next(
                        (
                            k
                            for k in range(sweep.steps - 1)
                            if min(sweep.value(k), sweep.value(k + 1))
                            < root
                            < max(sweep.value(k), sweep.value(k + 1))
                        ),
                        None,
                    )
                    if k is None:
                        continue
                    i = list(line)
                    i[axis] = k
                    j = list(i)
                    j[axis] = k + 1
                    probes.append((axis, by_index[tuple(i)], by_index[tuple(j)], root, c))
    if not probes:
        return []
    batch = []
    for axis, p, _, root, _ in probes:
        params = spec.params(p.index)
        params[spec.sweeps[axis].name] = root
        batch.append(params)
    results = count_many(batch, lambda done, total: progress(done / total))
    out = []
    for (axis, p, q, root, c), r in zip(probes, results):
        if r.signature == p.result.signature and r.signature == q.result.signature:
            continue
        name = spec.sweeps[axis].name
        out.append(
            Boundary(
                axis=name,
                between=(p.index, q.index),
                at={s.name: p.values[s.name] for s in spec.sweeps if s.name != name},
                interval=(root, root),
                counts=(r, r),
                crossings=(Crossing(c.name, c.source, str(root), float(root)),),
                solves=1,
                kind="point",
            )
        )
    return out


def _mid(a: Fraction, b: Fraction) -> Fraction:
    return (a + b) / 2


def refine_boundaries(
    spec: AtlasSpec,
    conditions: Sequence[Condition],
    points: Sequence[AtlasPoint],
    count_many: CountMany,
    depth: int,
    progress: Callable[[float], None] = lambda f: None,
) -> list[Boundary]:
    """Bisect every differing edge `depth` times, all intervals of one level in one batch; then name the crossings.

    A midpoint whose count differs from both ends splits its interval in two: each half holds a change. Two changes
    that cancel inside one interval (a count that goes down and back up) stay unseen at this resolution.
    """
    intervals: list[list[Any]] = []  # [axis, p, lo, r(lo), hi, r(hi), solves]
    for axis, p, q in edges(spec, points):
        name = spec.sweeps[axis].name
        intervals.append([axis, p, p.values[name], p.result, q.values[name], q.result, 0])
    for level in range(depth):
        if not intervals:
            break
        batch = []
        for axis, p, lo, _, hi, _, _ in intervals:
            params = spec.params(p.index)
            params[spec.sweeps[axis].name] = _mid(lo, hi)
            batch.append(params)

        def report(done: int, total: int, level: int = level) -> None:
            progress((level + done / total) / depth)

        results = count_many(batch, report)
        refined: list[list[Any]] = []
        for (axis, p, lo, rlo, hi, rhi, solves), r, params in zip(intervals, results, batch):
            mid = params[spec.sweeps[axis].name]
            if r.signature != rlo.signature:
                refined.append([axis, p, lo, rlo, mid, r, solves + 1])
            if r.signature != rhi.signature:
                refined.append([axis, p, mid, r, hi, rhi, solves + 1])
        intervals = refined
    out = []
    for axis, p, lo, rlo, hi, rhi, solves in intervals:
        name = spec.sweeps[axis].name
        j = list(p.index)
        j[axis] += 1
        params = spec.params(p.index)
        out.append(
            Boundary(
                axis=name,
                between=(p.index, tuple(j)),
                at={s.name: p.values[s.name] for s in spec.sweeps if s.name != name},
                interval=(lo, hi),
                counts=(rlo, rhi),
                crossings=tuple(crossings(conditions, params, name, lo, hi)),
                solves=solves,
            )
        )
    return out
