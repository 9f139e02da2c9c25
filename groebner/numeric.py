"""A zero-dimensional basis solved numerically, every point certified (Stetter; Cox, Little, O'Shea, UAG ch. 2).

1. the standard monomials of the reduced Groebner basis give deg I = dim_Q Q[x]/I, the number of complex
   solutions counted with multiplicity;
2. the matrix of multiplication by a random linear form on Q[x]/I: its left eigenvectors are the evaluation
   vectors (b(xi))_b of the solutions xi;
3. each approximate solution is polished by Newton's method and certified by the Krawczyk test in ball
   arithmetic (real boxes for real solutions);
4. completeness: certified boxes that are pairwise disjoint hold distinct solutions; if there are deg I of
   them, no solution (real or complex) is missing and every solution is simple.
"""

from __future__ import annotations

import random
from collections.abc import Callable

import flint
import numpy as np

from groebner.basis import GroebnerBasis
from groebner.certify import CertifiedPoint, certify, pairwise_disjoint
from groebner.clashes import disjoint
from groebner.evaluate import CompiledSystem, newton
from groebner.symmetry import SignGroup

MAX_DENSE_DEGREE = 6000
"""Largest quotient dimension solved by dense eigenvectors."""


def _multiplication_matrix(gb: GroebnerBasis, std: list, weights: list[int]) -> np.ndarray:
    """Matrix of multiplication by l = sum w_i x_i on the standard monomial basis (column j = NF(l b_j))."""
    n = len(gb.variables)
    ctx = gb.ctx
    marker = ctx.gens()[n]
    vec = flint.fmpz_mpoly_vec(list(gb.polys), ctx)
    index = {m: i for i, m in enumerate(std)}
    M = np.zeros((len(std), len(std)))
    for j, b in enumerate(std):
        shifted = {b[:i] + (b[i] + 1,) + b[i + 1 :]: w for i, w in enumerate(weights) if w}
        if all(m in index for m in shifted):  # l b is already a combination of standard monomials
            for m, w in shifted.items():
                M[index[m], j] = w
            continue
        lb = ctx.from_dict({m + (0,): w for m, w in shifted.items()})
        r = (lb + marker).reduction_primitive_part(vec).to_dict()  # type: ignore[attr-defined]
        scale = next(int(c) for m, c in r.items() if m[n])
        for m, c in r.items():
            if not m[n]:
                M[index[tuple(m[:n])], j] = int(c) / scale
    return M


def _approximate(gb: GroebnerBasis, std: list, rng: random.Random) -> np.ndarray:
    """Approximate coordinates of all solutions from the eigenvectors of a multiplication matrix."""
    n = len(gb.variables)
    weights = [rng.randint(1, 1 << 20) for _ in range(n)]
    M = _multiplication_matrix(gb, std, weights)
    _, V = np.linalg.eig(M.T)
    index = {m: i for i, m in enumerate(std)}
    one = index[(0,) * n]
    coords = []
    for i in range(n):
        e = tuple(int(j == i) for j in range(n))
        if e in index:
            coords.append(V[index[e], :] / V[one, :])
        else:
            # x_i is not standard: its normal form is a combination of standard monomials
            nf = gb.normal_form(e)
            coords.append(sum(float(c) * V[index[m], :] for m, c in nf.items()) / V[one, :])
    return np.array(coords).T


def stabilizer_zeros(x: np.ndarray, group: SignGroup, tol: float = 1e-9) -> tuple[int, ...]:
    """Coordinates negated by a group element that fixes x (to tol): candidates for exact zeros."""
    scale = 1 + float(np.max(np.abs(x)))
    zeros: set[int] = set()
    for element in group.elements:
        s = np.asarray(element)
        if np.max(np.abs(s * x - x)) <= tol * scale:
            zeros.update(int(i) for i in np.nonzero(s < 0)[0])
    return tuple(sorted(zeros))


def _certify_one(compiled: CompiledSystem, x: np.ndarray, group: SignGroup) -> CertifiedPoint | None:
    """Polish and certify one approximate solution; zeros forced by its stabilizer are proven exactly.

    With the coordinates negated by a stabilizing g set to 0 in the midpoint, the box is g-invariant;
    the unique solution xi in it then satisfies g(xi) = xi, so those coordinates of xi are exactly 0.
    """
    real_like = np.max(np.abs(x.imag)) < 1e-7 * (1 + np.max(np.abs(x)))
    candidates = [x.real, x] if real_like else [x]
    for start in candidates:
        y = newton(compiled, start)
        zeros = stabilizer_zeros(y, group)
        y = np.array(y)
        y[list(zeros)] = 0
        cp = certify(compiled, y)
        if cp is not None:
            return CertifiedPoint(cp.midpoint, cp.radius, cp.real, zeros)
    return None


def _certify_all(
    compiled: CompiledSystem, approx: np.ndarray, group: SignGroup, progress: Callable[[float], None]
) -> list[CertifiedPoint]:
    """Certify every approximate solution, one orbit of the sign group at a time."""
    pool = list(range(len(approx)))
    done: list[CertifiedPoint] = []
    seen = set()
    total = max(1, len(approx))
    while pool:
        i = pool.pop(0)
        cp = _certify_one(compiled, approx[i], group)
        if cp is None:
            continue
        mid = np.array(cp.midpoint)
        orbit = len({q.orbit for q in done})
        for s in group.elements:
            img = np.asarray(s) * mid
            key = tuple(np.round(np.concatenate([img.real, img.imag]), 9) + 0.0)
            if key in seen:
                continue
            seen.add(key)
            done.append(CertifiedPoint(tuple(complex(v) for v in img), cp.radius, cp.real, cp.zeros, orbit))
            if pool:
                d = np.max(np.abs(approx[pool] - img), axis=1)
                j = int(np.argmin(d))
                if d[j] < 1e-5 * (1 + np.max(np.abs(img))):
                    pool.pop(j)
        progress(min(1.0, len(done) / total))
    return done


def solve_finite(
    gb: GroebnerBasis, compiled: CompiledSystem | None, group: SignGroup, rng: random.Random, progress
) -> tuple[list[CertifiedPoint], int, bool]:
    """Certified solutions of a zero-dimensional basis (its first variables are the system's); count and proof."""
    std = gb.standard_monomials(limit=MAX_DENSE_DEGREE)
    degree = len(std)
    if degree == 0:
        return [], 0, True
    if compiled is None:
        return [], degree, False
    n = compiled.system.nvars
    points: list[CertifiedPoint] = []
    for _ in range(2):
        approx = _approximate(gb, std, rng)[:, :n]
        points = _certify_all(compiled, approx, group, progress)
        if len(points) == degree and pairwise_disjoint(points):
            return points, degree, True
    return disjoint(compiled, points), degree, False
