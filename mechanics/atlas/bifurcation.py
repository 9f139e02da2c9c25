"""Where the number of equilibria changes: grid edges, bisection, and the known bifurcation conditions.

Between two grid neighbours whose counts differ there is a parameter value where solutions collide or escape;
bisection at exact rational midpoints (each midpoint one certified solve) shrinks the interval that holds it. The
interval is then matched against the conditions the papers give in closed form: a condition whose polynomial
vanishes in the interval (a sign change, or an exact zero at an end) is named, with its exact root on the segment.
A boundary that no known condition explains is reported as such, with its interval.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import sympy

from mechanics.atlas.grid import AtlasPoint, AtlasSpec, CountMany, PointCount

m1, m2, n1, n2, A, B, C = sympy.symbols("m1 m2 n1 n2 A B C")


@dataclass(frozen=True)
class Condition:
    """A bifurcation condition `polynomial = 0` in the model's parameters, and where it comes from."""

    name: str
    polynomial: sympy.Expr
    source: str


def _p(m_a, m_b):
    """p0 + p1 a^2 + p2 of (3.7) at a^2 = 1 (p1 with a23^2, the corrected reading), for body a's own parameter."""
    p0 = 64 * (m_a * m_b - 4) * (m_a * m_b - 1)
    p1 = -32 * (m_a**2 + 2) * (m_a * m_b - 4) * (m_a * m_b - 1)
    p2 = 9 * m_a**2 * ((2 * m_a * m_b - 4) ** 2 - (m_a + m_b) ** 2)
    return p0, p1, p2


def _case5(x, y, label: str, case: str) -> list[Condition]:
    """Conditions of case 5 (seed 001 (3.5)-(3.8)) in the pair (x, y) = (m1, m2), or case 6 with (n1, n2)."""
    p0, p1, p2 = _p(x, y)
    q0, q1, q2 = _p(y, x)
    return [
        Condition(
            f"{label}1 {label}2 = 1", x * y - 1, f"{case}: families; (3.8) has (m1 m2 - 1) under the root"
        ),
        Condition(f"{label}1 {label}2 = 4", x * y - 4, f"{case}: (3.8) real only for m1 m2 < 1 or m1 m2 > 4"),
        Condition(
            f"(2 {label}1 {label}2 - 4)^2 = ({label}1 + {label}2)^2",
            sympy.expand((2 * x * y - 4) ** 2 - (x + y) ** 2),
            f"{case}: p2 of (3.7) vanishes, a root of (3.8) reaches 0",
        ),
        Condition(
            f"P2(1) = 0 (body 1, {label})", sympy.factor(p0 + p1 + p2), f"{case}: a root of (3.8) reaches 1"
        ),
        Condition(f"P2(1) = 0 (body 2, {label})", sympy.factor(q0 + q1 + q2), f"{case}: the same for body 2"),
        Condition(
            f"2 {label}1^3 {label}2 - 5 {label}1 ({label}1 + {label}2) + 8 = 0",
            2 * x**3 * y - 5 * x * (x + y) + 8,
            f"{case}: the two roots of (3.8) coincide",
        ),
    ]


TWO_BODY_CONDITIONS: tuple[Condition, ...] = (
    *_case5(m1, m2, "m", "case 5 (axes y || Y)"),
    *_case5(n1, n2, "n", "case 6 (axes z || Y)"),
    Condition(
        "n1 m2 = -1",
        n1 * m2 + 1,
        "families found by the general solver (not in seed 001): body 1 z || Y, body 2 y || Y",
    ),
    Condition(
        "m1 n2 = -1",
        m1 * n2 + 1,
        "families found by the general solver (not in seed 001): body 1 y || Y, body 2 z || Y",
    ),
    Condition("m1 + n1 = 0", m1 + n1, "D3_1 = -K (m1 + n1) / (m1 n1) = 0: body 1 axisymmetric, on families"),
    Condition("m2 + n2 = 0", m2 + n2, "D3_2 = 0: body 2 axisymmetric, on families"),
    Condition("m1^2 = 1", m1**2 - 1, "(3.2): solutions 1.3 exist for |m1| < 1"),
    Condition("m2^2 = 1", m2**2 - 1, "(3.2): solutions 1.2 exist for |m2| < 1"),
    Condition("n1^2 = 1", n1**2 - 1, "(3.4): solutions 2.3 exist for |n1| < 1"),
    Condition("n2^2 = 1", n2**2 - 1, "(3.4): solutions 2.2 exist for |n2| < 1"),
)

RIGID_BODY_CONDITIONS: tuple[Condition, ...] = (
    Condition("A = B", A - B, "two equal moments: a circle of equilibria"),
    Condition("B = C", B - C, "two equal moments: a circle of equilibria"),
    Condition("C = A", C - A, "two equal moments: a circle of equilibria"),
    Condition("A + B = C", A + B - C, "edge of the triangle inequalities: a flat body"),
    Condition("B + C = A", B + C - A, "edge of the triangle inequalities: a flat body"),
    Condition("C + A = B", C + A - B, "edge of the triangle inequalities: a flat body"),
)

CONDITIONS = {"two-body": TWO_BODY_CONDITIONS, "rigid-body": RIGID_BODY_CONDITIONS}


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


def _roots_in(poly: sympy.Expr, t: sympy.Symbol, lo: Fraction, hi: Fraction) -> list[sympy.Expr]:
    """Exact real roots of a univariate polynomial in [lo, hi]."""
    expr = sympy.expand(poly)
    if expr == 0 or not expr.has(t):
        return []
    roots = sympy.Poly(expr, t).real_roots()
    L, H = sympy.Rational(lo.numerator, lo.denominator), sympy.Rational(hi.numerator, hi.denominator)
    return [r for r in roots if L <= r <= H]


def crossings(
    model: str, params: dict[str, Fraction], axis: str, lo: Fraction, hi: Fraction
) -> list[Crossing]:
    """The known conditions vanishing on the segment where `axis` runs over [lo, hi], the rest fixed at params."""
    t = sympy.Symbol(axis)
    subs = {
        sympy.Symbol(k): sympy.Rational(v.numerator, v.denominator) for k, v in params.items() if k != axis
    }
    found = []
    for c in CONDITIONS.get(model, ()):
        restricted = c.polynomial.subs(subs)
        for r in _roots_in(restricted, t, lo, hi):
            found.append(Crossing(c.name, c.source, str(r), float(r)))
    return found


def probe_conditions(
    spec: AtlasSpec,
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
        t = sympy.Symbol(sweep.name)
        lo, hi = min(sweep.start, sweep.stop), max(sweep.start, sweep.stop)
        lines = {tuple(0 if k == axis else j for k, j in enumerate(p.index)) for p in points}
        for line in sorted(lines):
            params = spec.params(line)
            subs = {
                sympy.Symbol(k): sympy.Rational(v.numerator, v.denominator)
                for k, v in params.items()
                if k != sweep.name
            }
            for c in CONDITIONS.get(spec.model, ()):
                for r in _roots_in(c.polynomial.subs(subs), t, lo, hi):
                    if not r.is_Rational:
                        continue
                    root = Fraction(int(r.p), int(r.q))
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
    points: Sequence[AtlasPoint],
    count_many: CountMany,
    depth: int,
    progress: Callable[[float], None] = lambda f: None,
) -> list[Boundary]:
    """Bisect every differing edge `depth` times, all intervals of one level in one batch; then name the crossings.

    A midpoint whose count differs from both ends splits its interval in two: each half holds a change. Two changes
    that cancel inside one interval (a count that goes down and back up) stay unseen at this resolution.
    """
    intervals = []  # [axis, p, lo, r(lo), hi, r(hi), solves]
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
        results = count_many(batch, lambda done, total, level=level: progress((level + done / total) / depth))
        refined = []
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
                crossings=tuple(crossings(spec.model, params, name, lo, hi)),
                solves=solves,
            )
        )
    return out
