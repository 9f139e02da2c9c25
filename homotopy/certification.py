"""Krawczyk's test for a batch of approximate solutions of an exact quadratic system, in acb ball arithmetic.

For F over Q, a box X = m + [-r, r]^n (real and imaginary parts) and Y close to J(m)^-1, the Krawczyk operator
K(X) = m - Y F(m) + (I - Y J(X)) (X - m) inside the interior of X proves that X holds exactly one solution of
F = 0 (Krawczyk 1969; Moore 1977; Breiding-Rose-Timme 2020 for its use on homotopy endpoints). F is quadratic, so
J(X) = L + H X is evaluated exactly in ball arithmetic from one product per batch. A box whose midpoint is real is
its own complex conjugate; F has real coefficients, so the unique solution in it equals its conjugate: it is real.
Each box is tried at the radii of `RADII` (relative to 1 + |m|) until one holds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import flint
import numpy as np

from groebner.certify import SHRINK, CertifiedPoint
from groebner.exact import precision
from groebner.system import System

RADII = (1e-11, 1e-9, 1e-7)
REAL_TOLERANCE = 1e-9
"""An endpoint whose imaginary parts are below this (relative) is tried as a real box first."""


def _arb(c: Fraction) -> flint.arb:
    return flint.arb(flint.fmpq(c.numerator, c.denominator))


@dataclass(frozen=True)
class ExactQuadratic:
    """A square system of degree <= 2 as ball matrices: F = Mu(x) C, J(x) = [1, x] A (row vectors, flattened)."""

    system: System
    monomials: tuple[tuple[int, ...], ...]  # () for 1, (i,) for x_i, (i, j) for x_i x_j (i <= j)
    C: flint.arb_mat  # (len(monomials), m)
    A: flint.arb_mat  # (n + 1, m n): J_ej = A[0, e n + j] + sum_k A[1 + k, e n + j] x_k

    @staticmethod
    def of(system: System) -> ExactQuadratic:
        n, m = system.nvars, len(system.equations)
        monos: list[tuple[int, ...]] = [()] + [(i,) for i in range(n)]
        monos += [(i, j) for i in range(n) for j in range(i, n)]
        index = {mo: k for k, mo in enumerate(monos)}
        C = [[Fraction(0)] * m for _ in monos]
        A = [[Fraction(0)] * (m * n) for _ in range(n + 1)]
        for e, f in enumerate(system.equations):
            for mono, c in f.terms:
                idx = tuple(i for i, k in enumerate(mono) for _ in range(k))
                if len(idx) > 2:
                    raise ValueError("Krawczyk's batch takes systems of degree at most 2")
                C[index[idx]][e] += c
                if len(idx) == 1:
                    A[0][e * n + idx[0]] += c
                elif len(idx) == 2:
                    i, j = idx
                    A[1 + j][e * n + i] += c
                    A[1 + i][e * n + j] += c
        to = flint.arb_mat
        return ExactQuadratic(
            system,
            tuple(monos),
            to([[_arb(c) for c in row] for row in C]),
            to([[_arb(c) for c in row] for row in A]),
        )


def _double_inverse(J: np.ndarray) -> flint.acb_mat | None:
    """J^-1 in doubles as an exact acb_mat; None when J is singular in doubles."""
    try:
        Y = np.linalg.inv(J)
    except np.linalg.LinAlgError:
        return None
    return flint.acb_mat([[complex(v) for v in row] for row in Y]) if np.all(np.isfinite(Y)) else None


def _precise_inverse(m: list[flint.acb], q: ExactQuadratic) -> flint.acb_mat | None:
    """The midpoint of J(m)^-1, J(m) evaluated and inverted in ball arithmetic at the working precision; None when
    the inverse is not found there. At a large solution of a near-symmetric boom (|x| 9e4, cond J 2e13) J in doubles
    loses most of its digits to cancellation and I - Y J(m) has entries of 0.36, so no box contracts; this Y leaves
    about cond J 2^-prec."""
    n = len(m)
    J = _jacobian_ball(m, q)
    try:
        inv = J.inv()
    except (ZeroDivisionError, ValueError):
        return None
    return flint.acb_mat([[inv[i, j].mid() for j in range(n)] for i in range(n)])


def _jacobian_ball(m: list[flint.acb], q: ExactQuadratic) -> flint.acb_mat:
    """J(m) in ball arithmetic at the working precision."""
    n = len(m)
    row = (flint.acb_mat([[flint.acb(1)] + list(m)]) * q.A).tolist()[0]
    return flint.acb_mat([[row[e * n + j] for j in range(n)] for e in range(len(q.system.equations))])


def _monomials(m: list[flint.acb]) -> list[flint.acb]:
    """1, m_i, m_i m_j (i <= j): ExactQuadratic's monomials at m, the row that times C is F(m)."""
    n = len(m)
    return [flint.acb(1)] + list(m) + [m[i] * m[j] for i in range(n) for j in range(i, n)]


def _value_ball(m: list[flint.acb], q: ExactQuadratic) -> flint.acb_mat:
    """F(m) as a column, in ball arithmetic at the working precision."""
    return (flint.acb_mat([_monomials(m)]) * q.C).transpose()


def _acb(z: complex, r: float = 0.0) -> flint.acb:
    return flint.acb(flint.arb(z.real, r), flint.arb(z.imag, r))


def krawczyk_batch(
    q: ExactQuadratic, mids: np.ndarray, radii: np.ndarray, precise_inverse: bool = False
) -> np.ndarray:
    """For each row m of mids (B, n) and radius r: True when K(X) lies inside X = m + [-r, r]^n (re and im).

    Y is the inverse of J(m) in doubles, or with `precise_inverse` the midpoint of J(m)^-1 in ball arithmetic at
    FLINT's working precision (`_precise_inverse`)."""
    B, n = mids.shape
    if B == 0:
        return np.zeros(0, bool)
    m_eq = len(q.system.equations)
    M = [[_acb(complex(v)) for v in row] for row in mids]
    mu = flint.acb_mat([_monomials(row) for row in M])
    F = (mu * q.C).tolist()
    X = [[_acb(complex(v), float(r)) for v in row] for row, r in zip(mids, radii)]
    JX = (flint.acb_mat([[flint.acb(1)] + row for row in X]) * q.A).tolist()
    Jm = np.asarray(_float_jacobian(q, mids))
    ok = np.zeros(B, bool)
    ident = flint.acb_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])
    for b in range(B):
        Y = _precise_inverse(M[b], q) if precise_inverse else _double_inverse(Jm[b])
        if Y is None:
            continue
        Fb = flint.acb_mat([[F[b][e]] for e in range(m_eq)])
        Jb = flint.acb_mat([[JX[b][e * n + j] for j in range(n)] for e in range(m_eq)])
        r = float(radii[b])
        dX = flint.acb_mat([[_acb(0j, r)] for _ in range(n)])
        K = -(Y * Fb) + (ident - Y * Jb) * dX  # K(X) - m
        inner = _acb(0j, r * SHRINK)
        ok[b] = all(inner.contains(K[i, 0]) for i in range(n))
    return ok


def _float_jacobian(q: ExactQuadratic, x: np.ndarray) -> np.ndarray:
    """J at each row of x in doubles, from the same coefficients (only the preconditioner Y comes from it)."""
    A = np.array([[complex(float(v.mid()) if hasattr(v, "mid") else v) for v in row] for row in q.A.tolist()])
    B, n = x.shape
    m = len(q.system.equations)
    rows = np.hstack([np.ones((B, 1)), x]) @ A
    return rows.reshape(B, m, n)


def certify_points(q: ExactQuadratic, x: np.ndarray) -> list[CertifiedPoint | None]:
    """Certified boxes for the rows of x (approximate solutions of q.system), real ones proven real, or None.

    Rows that doubles do not certify are tried again at PRECISE_BITS (`certified_precisely`), then at HIGH_BITS
    (`certified_highly`)."""
    out = _certified(q, x)
    for second in (certified_precisely, certified_highly):
        again = [b for b, p in enumerate(out) if p is None and np.all(np.isfinite(x[b]))]
        if again:
            for b, p in zip(again, second(q.system, x[again])):
                out[b] = p
    return out


def _certified(
    q: ExactQuadratic, x: np.ndarray, radii: tuple[float, ...] = RADII, precise_inverse: bool = False
) -> list[CertifiedPoint | None]:
    """`certify_points` at the precision of q and FLINT's working precision: each row tried at each of `radii`
    (relative to 1 + |x|), a row with small imaginary parts as a real box first (`krawczyk_batch`'s
    `precise_inverse` as given)."""
    B, n = x.shape
    out: list[CertifiedPoint | None] = [None] * B
    scale = 1.0 + np.max(np.abs(x), axis=1) if B else np.zeros(0)
    near_real = np.max(np.abs(x.imag), axis=1) <= REAL_TOLERANCE * scale if B else np.zeros(0, bool)
    for real_first in (True, False):
        for rel in radii:
            todo = np.array([b for b in range(B) if out[b] is None and (near_real[b] or not real_first)], int)
            if not len(todo):
                continue
            mids = x[todo].real.astype(complex) if real_first else x[todo]
            boxes = rel * scale[todo]
            for b, good, mid, r in zip(todo, krawczyk_batch(q, mids, boxes, precise_inverse), mids, boxes):
                if good:
                    out[b] = CertifiedPoint(
                        midpoint=tuple(complex(v) for v in mid), radius=(float(r),) * n, real=real_first
                    )
    return out


PRECISE_BITS = 128
"""The working precision of the second try (`certified_precisely`)."""

PRECISE_STEPS = 10
"""At most this many Newton steps in the second try: each gains about -log10(cond(J) eps) digits (six at cond 1e10,
one or two at cond 5e13, where three left a relative error of 1e-13 and ten reach the rounding of doubles); a row
stops once its correction is below SETTLED."""

SETTLED = 1e-18
"""A correction (relative to 1 + |x|) below which a row's Newton steps stop: far below the rounding of doubles."""

PRECISE_REACH = 1e-6
"""How far (relative to 1 + |x|) the second try may move an end: it certifies the solution an end approximates, not
one Newton's method finds from afar (the ends of a bus with two appendages moved at most 1e-9)."""

LARGE_REACH = 1e-9
"""Beyond |x| = PRECISE_REACH / LARGE_REACH the reach (relative) is LARGE_REACH |x|: paths end on a projective chart
(homotopy.homotopies.projective) at the tracker's tolerance (1e-8), so an end of affine size |x| is accurate to
about that tolerance times |x| relative. A 0.1 kg appendage on a 5000 kg bus has complex solutions of |x| 4e5-1.2e6
whose ends were 5e-7 to 1e-4 (relative) from the solutions they approximate: 59 of 61 were out of a reach of 1e-6."""


def reach(x: np.ndarray) -> np.ndarray:
    """How far (absolute) the second try may move each row of x (PRECISE_REACH, LARGE_REACH)."""
    size = np.max(np.abs(x), axis=1)
    return np.maximum(PRECISE_REACH, LARGE_REACH * size) * (1 + size)


PRECISE_RADII = (1e-15, 1e-14, 1e-13, 1e-12) + RADII
"""The second try's radii: its midpoints are accurate to about 1e-16 before rounding, so boxes smaller than the
first try's can hold the solution, and an ill-conditioned J contracts only a small box (cond 1e10, |x| 5e3: not
one of 1e-11 relative). I - Y J(X) grows with cond J times the radius (relative), Y F(m) only with the rounding of
m: a 5 kg plate and a 5 kg boom on a 2 t bus have 128 large solutions (|x| 1.1e6, cond J 8e13, on the chart of the
largest coordinate too: they are nearly singular) that no box of 1e-13 holds and every box of 1e-15 does."""


def certified_precisely(system: System, x: np.ndarray) -> list[CertifiedPoint | None]:
    """`certify_points` for ends that doubles do not certify: ill-conditioned ones, such as the large complex
    solutions of a spatial chain of three (|x| about 5e3, cond J about 1e10, where Newton in doubles stops at a
    residual of 1e-7 and a 53-bit ball of F(m) is wider than any box that J contracts). Each row is refined by
    Newton's method with its residual F(x) evaluated at PRECISE_BITS from the exact coefficients and the correction
    solved in doubles (iterative refinement: it converges while cond J eps < 1), rounded to doubles, kept only if it
    moved less than its `reach`, and tested by Krawczyk at PRECISE_BITS with Y = J(m)^-1 at that precision (a Y
    from doubles leaves I - Y J(m) far from 0 where J's entries cancel): the box still has a double midpoint, and
    its radius (PRECISE_RADII) covers the rounding."""
    with precision(PRECISE_BITS):
        q = at_bits(system, PRECISE_BITS)
        y = refined_precisely(q, x)
        near = np.max(np.abs(y - x), axis=1) <= reach(x)
        out: list[CertifiedPoint | None] = [None] * len(x)
        for b, p in zip(np.flatnonzero(near), _certified(q, y[near], PRECISE_RADII, precise_inverse=True)):
            out[b] = p
        return out


@lru_cache(maxsize=8)
def at_bits(system: System, bits: int) -> ExactQuadratic:
    """ExactQuadratic.of(system), its coefficients as balls at `bits` (the working precision while it is called)."""
    with precision(bits):
        return ExactQuadratic.of(system)


HIGH_BITS = 256
"""The working precision of the third try (`certified_highly`)."""

HIGH_STEPS = 16
"""At most this many Newton steps in the third try, each solved in ball arithmetic at HIGH_BITS (quadratic
convergence from the end: 4-5 steps from a relative error of 1e-4 at cond J 1e30)."""

HIGH_RADII = (2e-16, 5e-16) + PRECISE_RADII
"""The third try's radii: a double midpoint is within 1.1e-16 (relative) of the solution it rounds, and at cond J
about 1e30 hardly a box larger than that contracts: a 50 g appendage on a 4.95 t bus, 36 of its 125 uncertified ends
at 256 bits, every one at 2e-16 (tests/models/chain/test_general.py, lighter_appendage_on_a_bus); the other 89
ends are not within their reach of a solution."""


def certified_highly(system: System, x: np.ndarray) -> list[CertifiedPoint | None]:
    """`certify_points` for ends neither doubles nor PRECISE_BITS certify: nearly singular ones, whose Jacobian has a
    condition number past 1e16 (a very light appendage on a heavy bus: mass ratio 1e-5, complex solutions of |x|
    1e6-1e7, cond J about 1e30, where I - Y J(m) at 128 bits has entries of 1e-6). Newton's method in ball
    arithmetic at HIGH_BITS, its correction solved there too (the second try's correction in doubles diverges once
    cond J eps > 1), rounded to doubles, kept only within its `reach`, then Krawczyk at HIGH_BITS with Y = J(m)^-1
    at that precision and the radii of HIGH_RADII: the box has a double midpoint, and its radius covers the
    rounding."""
    with precision(HIGH_BITS):
        q = at_bits(system, HIGH_BITS)
        y = newton_in_balls(q, x, reach(x))
        near = np.all(np.isfinite(y), axis=1) & (np.max(np.abs(y - x), axis=1) <= reach(x))
        out: list[CertifiedPoint | None] = [None] * len(x)
        for b, p in zip(np.flatnonzero(near), _certified(q, y[near], HIGH_RADII, precise_inverse=True)):
            out[b] = p
        return out


def newton_in_balls(
    q: ExactQuadratic, x: np.ndarray, reach: np.ndarray, steps: int = HIGH_STEPS
) -> np.ndarray:
    """Newton's method from each row of x with F(m) and J(m) in ball arithmetic at the working precision and the
    correction J(m)^-1 F(m) solved there; each iterate's midpoint kept. Rounded to complex doubles; NaN rows where
    J(m) could not be solved or an iterate left the row's `reach` (it would not be kept)."""
    out = np.full_like(x, np.nan)
    tiny = 2.0 ** -(flint.ctx.prec - 32)
    for b, row in enumerate(x):
        m = [_acb(complex(v)) for v in row]
        for _ in range(steps):
            try:
                d = _jacobian_ball(m, q).solve(_value_ball(m, q))
            except (ZeroDivisionError, ValueError):
                m = []
                break
            m = [(mi - d[i, 0]).mid() for i, mi in enumerate(m)]
            now = np.array([complex(v.mid()) for v in m])
            if np.max(np.abs(now - row)) > reach[b]:
                m = []
                break
            if max(abs(complex(d[i, 0].mid())) for i in range(len(m))) <= tiny * (1 + np.max(np.abs(now))):
                break
        if m:
            out[b] = [complex(v.mid()) for v in m]
    return out


def refined_precisely(q: ExactQuadratic, x: np.ndarray, steps: int = PRECISE_STEPS) -> np.ndarray:
    """Newton's method on q's system from the rows of x: F at FLINT's working precision, J^-1 F in doubles; the
    iterates kept as balls at that precision, returned rounded to complex doubles."""
    B, n = x.shape
    m_eq = len(q.system.equations)
    X = [[_acb(complex(v)) for v in row] for row in x]
    scale = 1 + np.max(np.abs(x), axis=1) if B else np.zeros(0)
    moving = list(range(B))
    for _ in range(steps):
        if not moving:
            break
        mu = flint.acb_mat([_monomials(X[b]) for b in moving])
        F = (mu * q.C).tolist()
        J = _float_jacobian(q, _doubles([X[b] for b in moving]))
        still = []
        for row, b in enumerate(moving):
            f = np.array([complex(F[row][e].mid()) for e in range(m_eq)])
            try:
                delta = np.linalg.solve(J[row], f)
            except np.linalg.LinAlgError:
                continue
            if np.all(np.isfinite(delta)):
                X[b] = [xi - _acb(complex(d)) for xi, d in zip(X[b], delta)]
                if np.max(np.abs(delta)) > SETTLED * scale[b]:
                    still.append(b)
        moving = still
    return _doubles(X)


def _doubles(X: list[list[flint.acb]]) -> np.ndarray:
    """Ball midpoints as complex doubles."""
    return np.array([[complex(v.mid()) for v in row] for row in X], complex).reshape(len(X), -1)


WIDE = 100 * PRECISE_RADII[0]
"""A box wider than this (relative to 1 + |x|) is one the second try may shrink a hundredfold or more (`tightened`).
At 10 times PRECISE_RADII[0] it refined more boxes for nothing: four free bodies' solve took 4.8-5.5 s against
3.2-3.9 s at this and 2.8-3.7 s untightened; at three random designs every family was judged at both."""


def tightened(system: System, listed: Sequence[CertifiedPoint]) -> list[CertifiedPoint]:
    """Every solution of the square quadratic `system`, listed in `listed` (each box proven to hold one, and every
    solution in some box), with each box wider than WIDE (1e-13) shrunk by the second try: Newton's residual at
    PRECISE_BITS, the coordinates p proves 0 kept exactly 0 (their proof needs the box symmetric), Krawczyk there at
    PRECISE_RADII. A box's radius is relative to its largest coordinate: where that is a large multiplier (four
    free bodies: 4e3), the axes' components of order 1 had boxes of 5e-8, and their members' verdicts stayed
    undetermined.

    The new box q holds one solution, which lies in some listed box (the list is complete); q is kept only when it
    meets p's box and no other, so that solution is p's (p's box holds one). Else p is kept as it is."""
    if not listed:
        return []
    mids = np.array([p.midpoint for p in listed], dtype=complex)
    rads = np.array([p.radius for p in listed], dtype=float)
    scale = 1 + np.max(np.abs(mids), axis=1)
    wide = [k for k in range(len(listed)) if float(np.max(rads[k])) > WIDE * scale[k]]
    out = list(listed)
    if not wide:
        return out
    with precision(PRECISE_BITS):
        q = at_bits(system, PRECISE_BITS)
        y = refined_precisely(q, mids[wide])
        for row, k in zip(y, wide):
            row[list(listed[k].zeros)] = 0
        near = np.max(np.abs(y - mids[wide]), axis=1) <= reach(mids[wide])
        rows = [k for k, ok in zip(wide, near) if ok]
        for k, box in zip(rows, _certified(q, y[near], PRECISE_RADII, precise_inverse=True)):
            p = listed[k]
            if box is None or box.real != p.real:
                continue
            gap = np.abs(mids - np.array(box.midpoint)) - (rads + np.array(box.radius)) * (1 + 1e-12)
            if list(np.flatnonzero(np.all(gap <= 0, axis=1))) == [k]:
                out[k] = CertifiedPoint(box.midpoint, box.radius, p.real, p.zeros, p.orbit, p.multiplicity)
    return out
