"""One rigid body on a circular orbit: the classical 24 equilibria (SPEC.md 'Model: one rigid body')."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import flint
import numpy as np

from groebner import CertifiedPoint, Component, System, solve
from mechanics.core.geometry.alignment import Alignment, classify
from mechanics.core.geometry.orientation import Angles, angles, complete_rotation, cross_radius
from mechanics.core.geometry.parameters import Inertia

VARIABLES = ("a21", "a22", "a23", "a31", "a32", "a33")


def _signs(negated: set[str]) -> tuple[int, ...]:
    return tuple(-1 if v in negated else 1 for v in VARIABLES)


SIGN_GENERATORS = (
    _signs({"a21", "a22", "a23"}),  # row 2
    _signs({"a31", "a32", "a33"}),  # row 3
    _signs({"a21", "a31"}),  # column x
    _signs({"a22", "a32"}),  # column y
)
"""A body turned by pi about a principal axis, or the orbital frame reflected, keeps V: order 16."""


COLUMN_PAIRS = ((0, 3), (1, 4), (2, 5))
"""(a2n, a3n): a turn by pi about a body axis negates both entries of the other two columns (groebner.quotient)."""


def rigid_body_system(inertia: Inertia) -> System:
    """(C-B)(a22 a23 - 3 a32 a33) = (A-C)(a23 a21 - 3 a33 a31) = (B-A)(a21 a22 - 3 a31 a32) = 0, rows 2, 3 orthonormal."""
    a21, a22, a23, a31, a32, a33 = flint.fmpq_mpoly_ctx.get(VARIABLES, "degrevlex").gens()
    q = lambda v: flint.fmpq(v.numerator, v.denominator)
    A, B, C = q(inertia.A), q(inertia.B), q(inertia.C)
    eqs = [
        (C - B) * (a22 * a23 - 3 * a32 * a33),
        (A - C) * (a23 * a21 - 3 * a33 * a31),
        (B - A) * (a21 * a22 - 3 * a31 * a32),
        a21**2 + a22**2 + a23**2 - 1,
        a31**2 + a32**2 + a33**2 - 1,
        a21 * a31 + a22 * a32 + a23 * a33,
    ]
    return System.from_flint(eqs, VARIABLES)


@dataclass(frozen=True)
class RigidBodyEquilibrium:
    R: np.ndarray
    radius: np.ndarray
    angles: Angles
    alignment: Alignment
    point: CertifiedPoint = field(repr=False)


@dataclass(frozen=True)
class RigidBodyEquilibria:
    inertia: Inertia
    equilibria: tuple[RigidBodyEquilibrium, ...]
    complete: bool
    complex_count: int
    degree: int | None
    families: tuple[Component, ...]
    notes: tuple[str, ...]
    method: str = "basis"
    """How the solutions were found and proven: see groebner.solver."""
    isolated_complete: bool | None = None
    """Every real isolated equilibrium is listed (proven), families or not; None: as `complete`."""


def _equilibrium(p: CertifiedPoint) -> RigidBodyEquilibrium:
    v, r = np.array(p.values), np.array(p.radius)
    R = complete_rotation(v[:3], v[3:])
    radius = np.vstack([cross_radius(v[:3], v[3:], r[:3], r[3:]), r[:3], r[3:]])
    zeros = {(1 + i // 3, i % 3) for i in p.zeros}
    return RigidBodyEquilibrium(R, radius, angles(R), classify([zeros]), p)


def solve_rigid_body(
    inertia: Inertia, progress: Callable[[float], None] | None = None
) -> RigidBodyEquilibria:
    """All real equilibria of one body, certified; families (equal moments) reported as components.

    >>> from fractions import Fraction as F
    >>> answer = solve_rigid_body(Inertia(F(30), F(40), F(50)))
    >>> answer.complete, len(answer.equilibria), answer.complex_count
    (True, 24, 24)
    >>> solve_rigid_body(Inertia(F(30), F(40), F(40))).families != ()
    True
    """
    system = rigid_body_system(inertia)
    square = len(system.equations) == system.nvars
    result = solve(
        system,
        symmetries=list(SIGN_GENERATORS) if square else [],
        progress=progress,
        pairs=COLUMN_PAIRS if square else None,
    )
    notes = list(result.notes)
    if not square:
        notes.append(
            "two principal moments are equal: the body turns freely about its symmetry axis (families)"
        )
    return RigidBodyEquilibria(
        inertia,
        tuple(_equilibrium(p) for p in result.real),
        result.complete,
        result.complex_count,
        result.degree,
        result.components,
        tuple(notes),
        result.method,
        result.every_isolated_listed,
    )
