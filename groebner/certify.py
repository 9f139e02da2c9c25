"""Certified solutions: the Krawczyk test in ball arithmetic (Moore, Kearfott; Rump's formulation).

For a square system F, a box X with midpoint m and a real matrix Y close to
J(m)^-1, K(X) = m - Y F(m) + (I - Y J(X)) (X - m). If K(X) lies in the interior
of X, then X contains exactly one solution of F = 0, and J is nonsingular on X
(R. Krawczyk 1969; R. E. Moore, SIAM J. Numer. Anal. 14 (1977)). Real boxes
give real solutions; a complex box that excludes the real axis in some
coordinate holds a non-real solution.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from itertools import islice
from typing import Any

import flint
import numpy as np

from groebner.evaluate import CompiledSystem

SHRINK = 0.999
"""K(X) must lie in the box of radii SHRINK * r: strictly inside X."""


@dataclass(frozen=True)
class CertifiedPoint:
    """A box proven to hold exactly one solution: midpoints and radii per coordinate."""

    midpoint: tuple[complex, ...]
    radius: tuple[float, ...]
    real: bool
    zeros: tuple[int, ...] = ()
    """Coordinates proven exactly zero: the box is invariant under a sign symmetry negating them."""
    orbit: int = -1
    """Points with the same orbit number are images of one another under the verified sign symmetries."""
    multiplicity: int | None = 1
    """Multiplicity in the ideal: 1 when the Jacobian is proven nonsingular; None when not determined."""

    @property
    def values(self) -> tuple[float, ...]:
        return tuple(float(v.real) for v in self.midpoint)

    def is_real_excluded(self) -> bool:
        """True if some coordinate's box does not meet the real axis (the solution is not real)."""
        return any(abs(v.imag) > r for v, r in zip(self.midpoint, self.radius))


def _ball(mid: float, rad: float) -> flint.arb:
    return flint.arb(mid, rad)


def krawczyk(compiled: CompiledSystem, x: np.ndarray, radius: float) -> CertifiedPoint | None:
    """Try to certify the solution near x in the box of the given radius (real or complex by the type of x).

    K(X) = m - Y F(m) + (I - Y J(X)) (X - m) inside the interior of X proves one solution in X (Krawczyk 1969).

    >>> import sympy
    >>> from groebner.system import System
    >>> x, y = sympy.symbols("x y")
    >>> c = CompiledSystem.of(System.from_sympy([x**2 + y**2 - 1, x - y], [x, y]))
    >>> krawczyk(c, np.array([0.7071, 0.7071]), 1e-3) is not None  # a box around (1, 1)/sqrt(2)
    True
    >>> krawczyk(c, np.array([0.5, 0.5]), 1e-3) is None  # no solution in that box
    True
    """
    n = compiled.system.nvars
    if len(compiled.system.equations) != n:
        raise ValueError("Krawczyk needs a square system")
    is_real = bool(not np.iscomplexobj(x) or np.all(np.asarray(x).imag == 0))
    x = np.asarray(x)
    x = np.real(x).astype(float) if is_real else x.astype(complex)
    J = compiled.jacobian_value(x)
    try:
        Yf = np.linalg.inv(J)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(Yf)):
        return None
    # real boxes are arb balls, complex ones acb balls: the same Krawczyk step on either type
    zero: Any
    mid: list[Any]
    box: list[Any]
    inner: list[Any]
    Y: Any
    mat: Any
    ident: Any
    if is_real:
        zero = flint.arb(0)
        mid = [flint.arb(float(v)) for v in x]
        box = [_ball(float(v), radius) for v in x]
        inner = [_ball(float(v), radius * SHRINK) for v in x]
        Y = flint.arb_mat([[float(v) for v in row] for row in Yf])
        mat, ident = (
            flint.arb_mat,
            flint.arb_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)]),
        )
    else:
        zero = flint.acb(0)
        mid = [flint.acb(complex(v).real, complex(v).imag) for v in x]
        box = [flint.acb(_ball(complex(v).real, radius), _ball(complex(v).imag, radius)) for v in x]
        inner = [
            flint.acb(_ball(complex(v).real, radius * SHRINK), _ball(complex(v).imag, radius * SHRINK))
            for v in x
        ]
        Y = flint.acb_mat([[complex(v) for v in row] for row in Yf])
        mat, ident = (
            flint.acb_mat,
            flint.acb_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)]),
        )
    F = mat([[v] for v in compiled.value_ball(mid, zero)])
    JX = mat(compiled.jacobian_ball(box, zero))
    dX = mat([[b - m] for b, m in zip(box, mid)])
    K = mat([[m] for m in mid]) - Y * F + (ident - Y * JX) * dX
    for i in range(n):
        if not inner[i].contains(K[i, 0]):
            return None
    return CertifiedPoint(
        midpoint=tuple(complex(v) for v in x),
        radius=tuple(radius for _ in range(n)),
        real=is_real,
    )


def certify(
    compiled: CompiledSystem, x: np.ndarray, radii=(1e-13, 1e-10, 1e-8, 1e-6, 1e-4)
) -> CertifiedPoint | None:
    """Certify with the smallest radius that works."""
    scale = 1.0 + float(np.max(np.abs(x)))
    for r in radii:
        cp = krawczyk(compiled, x, r * scale)
        if cp is not None:
            return cp
    return None


def from_ball(
    values, zeros: tuple[int, ...] = (), real: bool = False, multiplicity: int | None = 1
) -> CertifiedPoint:
    """A certified point from acb enclosures: double midpoints, radii covering the ball and the rounding.

    A double nearest to a ball's midpoint m is within |m| 2^-52 of it (or 2^-1074 below the normal range), so
    radius = rad + |mid| 2^-52, rounded up by a factor 1 + 2^-50 and 2^-1074 for the double arithmetic itself.
    """
    mids, rads = [], []
    ulp = 2.0**-52
    for v in values:
        a = v.real
        re = float(a)
        ra = float(a.rad())
        if real:
            im, r = 0.0, ra + abs(re) * ulp
        else:
            b = v.imag
            im = float(b)
            rb = float(b.rad())
            if not rb and not b.rad().is_zero():
                rb = 5e-324
            r = ra + rb + (abs(re) + abs(im)) * ulp
        if not ra and not a.rad().is_zero():
            r += 5e-324  # an arb's radius may lie below the doubles' range
        mids.append(complex(re, im))
        rads.append(r * (1 + 2**-50) + 5e-324 if r else 0.0)
    return CertifiedPoint(tuple(mids), tuple(rads), real, zeros, -1, multiplicity)


class TooClose(ValueError):
    """Distinct solutions whose boxes in doubles still meet: closer than a double tells apart (about 1e-16 relative),
    so that as doubles they would be listed twice. An honest limit of the answer's form, not a wrong answer."""


def refuse_if_too_close(points: list[CertifiedPoint], balls: list[tuple[flint.acb, ...]]) -> None:
    """TooClose when some boxes meet and the balls (in working precision) of every such pair are disjoint: the
    solutions are distinct, and only their doubles coincide. A pair whose balls meet too is left to the checks
    (groebner.invariants), as the contradiction it is."""
    pairs = list(islice(meeting_pairs(points), 1000))
    if not pairs or not all(_balls_apart(balls[i], balls[j]) for i, j in pairs):
        return
    gap = min(_relative_gap(balls[i], balls[j]) for i, j in pairs)
    raise TooClose(
        f"{len(pairs)} pair(s) of distinct solutions agree to double precision (the closest {gap:.1e} apart, "
        "relative), so that in doubles they would be listed twice: the parameters lie very near a bifurcation, where "
        "solutions merge (within about the square of that distance). Solve at the bifurcation itself, with its exact "
        "values, or farther from it"
    )


def _balls_apart(a: tuple[flint.acb, ...], b: tuple[flint.acb, ...]) -> bool:
    return any(not u.overlaps(v) for u, v in zip(a, b))


def _relative_gap(a: tuple[flint.acb, ...], b: tuple[flint.acb, ...]) -> float:
    return max(float(abs(u - v).mid()) / (1 + float(abs(u).mid())) for u, v in zip(a, b))


def pairwise_disjoint(
    points: list[CertifiedPoint], mids: np.ndarray | None = None, rads: np.ndarray | None = None
) -> bool:
    """True when no two certified boxes meet, so they hold distinct solutions (`meeting_pairs` finds none).

    `mids` and `rads`: the points' midpoints and radii as arrays, when the caller has them.
    """
    return next(meeting_pairs(points, mids, rads), None) is None


def meeting_pairs(
    points: list[CertifiedPoint], mids: np.ndarray | None = None, rads: np.ndarray | None = None
) -> Iterator[tuple[int, int]]:
    """The pairs (i, j) of points whose certified boxes meet, lazily.

    Boxes are sorted by a projection p(x) = w . x; two boxes can meet only if their projections are within the sum
    of their reaches |w| . r, widened by the rounding of the floating projections (at most gamma_m |w| . |x| each,
    m terms: Higham, Accuracy and Stability of Numerical Algorithms, 3.1). Each box's window of possible partners is
    found by one binary search for all boxes at once, and compared with the box in one step.
    """
    if len(points) < 2:
        return
    mids = np.array([p.midpoint for p in points], dtype=complex) if mids is None else mids
    rads = (np.array([p.radius for p in points], dtype=float) if rads is None else rads) + 1e-300
    flat = np.concatenate([mids.real, mids.imag], axis=1)
    w = np.random.default_rng(7).uniform(0.5, 1.5, flat.shape[1])
    proj = flat @ w
    reach = np.concatenate([rads, rads], axis=1) @ w
    m = flat.shape[1] + 2
    gamma = m * 2.0**-53 / (1 - m * 2.0**-53)
    slack = 2 * gamma * (np.abs(flat) @ w + reach) + 2.0**-52 * np.abs(proj) + 1e-300
    order = np.argsort(proj)
    proj, reach, slack, mids, rads = proj[order], reach[order], slack[order], mids[order], rads[order]
    window = (reach + float(reach.max()) + slack + float(slack.max())) * (1 + 2.0**-40)
    ends = np.searchsorted(proj, proj + window, side="right")
    for i in np.nonzero(ends > np.arange(1, len(points) + 1))[0]:
        partners = slice(i + 1, int(ends[i]))  # every box of i's window at once
        d_re = np.abs(mids[partners].real - mids[i].real)
        d_im = np.abs(mids[partners].imag - mids[i].imag)
        reach_sum = rads[partners] + rads[i]
        apart = np.any((d_re > reach_sum) | (d_im > reach_sum), axis=1)
        for j in np.nonzero(~apart)[0]:
            yield int(order[i]), int(order[i + 1 + j])


@dataclass(frozen=True)
class Completeness:
    """How the answer's completeness was settled: the bound N on isolated solutions (with multiplicity), how N is
    known, how many distinct solutions are certified, and whether that is a proof (certified == N, N proven)."""

    method: str
    """'groebner' (the degree of the ideal over Q), 'bezout' (the product of the degrees), 'generic-count' (N
    from a generic member of the family, by monodromy: evidence, not a proof)."""
    bound: int | None
    certified: int
    proven: bool
    evidence: str
