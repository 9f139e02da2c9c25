"""Families that lie in the gauge slice: a free body's row 2 along its free axis u.

A body free about u (mechanics.chain.model.free_axes, tilted_axes) turns on circles, and the gauge slice y . w1 = 0
(w1 normal to u) meets each circle twice, except the circles on which y is along u: the turn about u then moves only
its row 3, and the whole circle lies in the slice. Those are positive-dimensional components of the slice's
solutions, which continuation (isolated points only) does not reach. In general position there are none (with y and
the turn fixed, five torques on the other body's three unknowns); at special designs there are (the other body in
seed 001's geometry: 2 of a sphere's 226 families on a 30/40/50 box).

They are found exactly. With s^2 = u . u and r^2 = w1 . w1 (s, r of either sign: the body's four (y, z)),

    y = u / s,    z = w2 / (s r)      (w2 = u x w1, |w2| = |u| |w1|: the gauge z . w1 = 0 of the circle),

so the chain's torques and the other bodies' units, cleared of s and r in denominators, are polynomials over Q in
the other bodies' unknowns, s and r; the whole ideal (groebner.solve) gives every solution, each certified, or the
proof that there is none.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

from groebner import CertifiedPoint, Polynomial, System
from groebner.exact import NotZeroDimensional, precision, solve_zero_dimensional
from mechanics.chain.model import (
    SLICE_COLUMN,
    ChainModel,
    Vector,
    _unit,
    cross,
    free_axes,
    slice_normals,
    tilted_axes,
    torque_polynomials,
    variables,
)
from mechanics.core.numbers.intervals import to_arb

Monomial = tuple[int, ...]


@dataclass(frozen=True)
class FreeAxis:
    """A body free about u (integers), with the slice normals w1, w2 of its gauge (mechanics.chain.model)."""

    body: int
    u: Vector
    w1: Vector
    w2: Vector


def free_axis_of(model: ChainModel) -> FreeAxis | None:
    """The chain's one free body and its axis (a frame axis e_k, whose slice sets row 2's entry SLICE_COLUMN[k] to
    0, or its tilted axis); None unless exactly one body of a spatial chain turns freely."""
    if model.planar:
        return None
    found = []
    for j, (k, u) in enumerate(zip(free_axes(model), tilted_axes(model))):
        if k is not None:
            e = tuple(Fraction(int(a == k)) for a in range(3))
            w1 = tuple(Fraction(int(a == SLICE_COLUMN[k])) for a in range(3))
            found.append(FreeAxis(j, e, w1, cross(e, w1)))  # type: ignore[arg-type]
        elif u is not None:
            found.append(FreeAxis(j, u, *slice_normals(u)))
    return found[0] if len(found) == 1 else None


def axial_system(model: ChainModel, axis: FreeAxis) -> System:
    """The chain's torques and the other bodies' units with the free body's y = u / s, z = w2 / (s r) (each equation
    times s^2 r^2, its denominators cleared), and s^2 = u . u, r^2 = w1 . w1: unknowns the other bodies' rows, s, r."""
    n, j = model.n, axis.body
    names = variables(n, False)
    keep = [v for v in range(6 * n) if not 6 * j <= v < 6 * j + 6]
    value = list(axis.u) + list(axis.w2)  # the free body's y_a = u_a / s, z_a = w2_a / (s r)
    eqs = [_substituted(f, j, keep, value) for f in torque_polynomials(model)]
    for i, body in enumerate(_unit(n, False)):
        if i != j:
            eqs += [_substituted(f, j, keep, value) for f in body]
    m = len(keep)
    uu = sum((c * c for c in axis.u), Fraction(0))
    ww = sum((c * c for c in axis.w1), Fraction(0))
    eqs.append(Polynomial.from_terms({(0,) * m + (2, 0): Fraction(1), (0,) * (m + 2): -uu}))
    eqs.append(Polynomial.from_terms({(0,) * m + (0, 2): Fraction(1), (0,) * (m + 2): -ww}))
    return System(tuple(names[v] for v in keep) + ("s", "r"), tuple(f for f in eqs if not f.is_zero))


def _substituted(f: Polynomial, j: int, keep: Sequence[int], value: Sequence[Fraction]) -> Polynomial:
    """s^2 r^2 f with body j's y_a = value_a / s and z_a = value_(3 + a) / (s r)."""
    terms: dict[Monomial, Fraction] = {}
    for mono, c in f.terms:
        ey = sum(mono[6 * j + a] for a in range(3))
        ez = sum(mono[6 * j + 3 + a] for a in range(3))
        for a in range(6):
            c *= value[a] ** mono[6 * j + a]
        if c == 0:
            continue
        key = tuple(mono[v] for v in keep) + (2 - ey - ez, 2 - ez)
        terms[key] = terms.get(key, Fraction(0)) + c
    return Polynomial.from_terms(terms)


@dataclass(frozen=True)
class Axial:
    """What the exact solve of `axial_system` found: the members (points of the chain's gauge system, one per real
    solution), or that there are none (proven), or that they are not described (positive-dimensional)."""

    members: tuple[CertifiedPoint, ...]
    proven: bool
    """Every such family is among the members' (False: the axial system is not zero-dimensional)."""
    degree: int


def axial_members(model: ChainModel, axis: FreeAxis) -> Axial:
    """Each real solution of `axial_system` as a point of the chain's gauge system (chain_system with gauge=True):
    the free body's rows y = u / s, z = w2 / (s r) in ball arithmetic from the enclosures of s and r, the other
    bodies' rows as enclosed. The solutions are exact (groebner.exact.solve_zero_dimensional: a rational univariate
    representation, each ball proven to hold one root); the box holds the family's member, which is not isolated in
    the slice (the family lies in it)."""
    try:
        found = solve_zero_dimensional(axial_system(model, axis))
    except NotZeroDimensional:
        return Axial((), False, 0)
    n, j = model.n, axis.body
    out = []
    with precision(found.bits):
        for p in found.points:
            if not p.real:
                continue
            balls = [v.real for v in p.values]
            s, r = balls[-2], balls[-1]
            free = [to_arb(c) / s for c in axis.u] + [to_arb(c) / (s * r) for c in axis.w2]
            rest = iter(balls[:-2])
            values = [free[v - 6 * j] if 6 * j <= v < 6 * j + 6 else next(rest) for v in range(6 * n)]
            mids = tuple(complex(float(b.mid())) for b in values)
            out.append(CertifiedPoint(mids, _outward(values, mids), True, multiplicity=p.multiplicity))
    return Axial(tuple(out), True, found.degree)


def _outward(balls: Sequence[flint.arb], mids: Sequence[complex]) -> tuple[float, ...]:
    """Radii about the double midpoints that cover each ball (its radius, the midpoint's rounding, one ulp more)."""
    out = []
    for b, m in zip(balls, mids):
        lo, hi = b.lower(), b.upper()
        reach = max(abs(float(lo) - m.real), abs(float(hi) - m.real))
        out.append(float(np.nextafter(reach * (1 + 2**-50), np.inf)) + 2.0**-1070)
    return tuple(out)
