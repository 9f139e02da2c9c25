"""The whole ideal's finite route: its basis solved numerically (groebner.numeric), then exactly if that left clusters.

When the numerical route cannot prove completeness (multiple or clustered solutions), the whole ideal's rational
univariate representation (groebner.exact) lists every solution with its multiplicity, complete by construction.
"""

from __future__ import annotations

import random
from collections.abc import Callable

from groebner.basis import GroebnerBasis, QuotientTooLarge
from groebner.certify import CertifiedPoint, from_ball
from groebner.evaluate import CompiledSystem
from groebner.exact import solve_zero_dimensional
from groebner.invariants import InvariantViolated, check
from groebner.numeric import solve_finite
from groebner.orbits import orbits
from groebner.solutions import Solutions, ordered
from groebner.symmetry import SignGroup
from groebner.system import System

MAX_EXACT_DEGREE = 4000
"""Above this deg I the whole ideal's exact representation is not attempted (dense matrices of that size)."""
MAX_EXACT_BITS = 64
"""Nor above this coefficient size (bits of the largest numerator or denominator): 100-bit coefficients took 5 min."""


def solve_whole(
    system: System,
    gb: GroebnerBasis,
    compiled: CompiledSystem | None,
    group: SignGroup,
    rng: random.Random,
    progress: Callable[[float], None],
) -> Solutions:
    """Every solution of a zero-dimensional ideal from its basis `gb`, certified; exactly when clusters are left."""
    try:
        points, degree, proven = solve_finite(gb, compiled, group, rng, progress)
    except QuotientTooLarge:
        return Solutions(
            system.variables, (), None, False, notes=("quotient too large for the dense solver",)
        )
    if not proven and compiled is not None and degree <= MAX_EXACT_DEGREE and _bits(system) <= MAX_EXACT_BITS:
        exact = _solve_whole_exactly(system, group, degree)  # the missing ones hunted, exactly
        if exact is not None:
            return exact
    notes = (
        ()
        if proven
        else (
            f"{len(points)} of {degree} solutions (counted with multiplicity) certified: "
            "multiple or clustered solutions are not resolved",
        )
    )
    if compiled is None:
        notes = ("the system is not square: solutions are not certified",)
    result = Solutions(system.variables, tuple(ordered(points)), degree, proven, notes=notes)
    check(result, group, tight=False)
    return result


def _bits(system: System) -> int:
    """The bit size of the system's largest coefficient numerator or denominator."""
    return max(
        (
            max(abs(c.numerator).bit_length(), c.denominator.bit_length())
            for f in system.equations
            for _, c in f.terms
        ),
        default=0,
    )


def _solve_whole_exactly(system: System, group: SignGroup, degree: int) -> Solutions | None:
    """Every solution of the whole ideal by its rational univariate representation (groebner.exact), with its
    multiplicity (a root's multiplicity in chi_J, Stickelberger): complete by construction."""
    try:
        sol = solve_zero_dimensional(system)
    except ArithmeticError:
        return None
    points = []
    for p in sol.points:
        zeros = tuple(i for i, v in enumerate(p.values) if v.real == 0 and v.imag == 0)
        points.append(from_ball(p.values, zeros, p.real, p.multiplicity))  # exact: a separating form's chi_J
    try:
        orbit = orbits(points, group) if points else []
    except InvariantViolated:  # e.g. coordinates beyond double range: the numerical answer stands, incomplete
        return None
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, orbit[i], p.multiplicity)
        for i, p in enumerate(points)
    ]
    total = sum(p.multiplicity or 0 for p in points)
    notes = (
        "the whole ideal solved exactly (rational univariate representation) after the numerical route left "
        f"clustered solutions: {len(points)} distinct, multiplicities adding to deg I = {sol.degree}",
    )
    result = Solutions(
        system.variables, tuple(ordered(points)), sol.degree, total == sol.degree == degree, notes=notes
    )
    try:
        check(result, group, tight=False)
    except InvariantViolated:  # e.g. coordinates beyond double range: the numerical answer stands, incomplete
        return None
    return result
