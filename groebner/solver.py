"""solve: a system in, every solution certified out (System -> Groebner basis -> quotient -> certified points).

Pipeline for a zero-dimensional ideal I (Stetter; Cox, Little, O'Shea, Using
Algebraic Geometry, ch. 2):
1. the reduced Groebner basis of I over Q, exactly; its standard monomials give
   deg I = dim_Q Q[x]/I, the number of complex solutions counted with multiplicity;
2. the matrix of multiplication by a random linear form on Q[x]/I: its left
   eigenvectors are the evaluation vectors (b(xi))_b of the solutions xi;
3. each approximate solution is polished by Newton's method and certified by
   the Krawczyk test in ball arithmetic (real boxes for real solutions);
4. completeness: certified boxes that are pairwise disjoint hold distinct
   solutions; if there are deg I of them, no solution (real or complex) is
   missing and every solution is simple. That is the proof `complete` stands for.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from collections.abc import Callable

import numpy as np

from groebner.basis import GroebnerBasis, QuotientTooLarge, groebner_basis
from groebner.certify import CertifiedPoint, certify, pairwise_disjoint
from groebner.evaluate import CompiledSystem, newton
from groebner.symmetry import SignGroup, Signs
from groebner.system import Polynomial, System, format_polynomial

MAX_DENSE_DEGREE = 6000
"""Largest quotient dimension solved by dense eigenvectors."""


@dataclass(frozen=True)
class Component:
    """A positive-dimensional set of solutions, described by its equations."""

    dimension: int
    equations: tuple[str, ...]
    zero_variables: tuple[str, ...] = ()
    real_sample: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Solutions:
    """What solve returns: certified points, the degree bound, and whether completeness is proven."""

    variables: tuple[str, ...]
    points: tuple[CertifiedPoint, ...]
    degree: int | None
    complete: bool
    components: tuple[Component, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def real(self) -> tuple[CertifiedPoint, ...]:
        return tuple(p for p in self.points if p.real)

    @property
    def complex_count(self) -> int:
        return len(self.points)


def _multiplication_matrix(gb: GroebnerBasis, std: list, weights: list[int]) -> np.ndarray:
    """Matrix of multiplication by l = sum w_i x_i on the standard monomial basis (column j = NF(l b_j))."""
    import flint

    n = len(gb.variables)
    ctx = gb.ctx
    marker = ctx.gens()[n]
    vec = flint.fmpz_mpoly_vec(list(gb.polys), ctx)
    index = {m: i for i, m in enumerate(std)}
    M = np.zeros((len(std), len(std)))
    for j, b in enumerate(std):
        lb = ctx.from_dict({b[:i] + (b[i] + 1,) + b[i + 1:] + (0,): w for i, w in enumerate(weights) if w})
        r = (lb + marker).reduction_primitive_part(vec).to_dict()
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


def _certify_all(
    compiled: CompiledSystem, approx: np.ndarray, group: SignGroup, progress: Callable[[float], None]
) -> list[CertifiedPoint]:
    """Certify every approximate solution, one orbit of the sign group at a time."""
    pool = list(range(len(approx)))
    done: list[CertifiedPoint] = []
    seen_boxes = set()
    total = max(1, len(approx))
    while pool:
        i = pool.pop(0)
        x = approx[i]
        if np.max(np.abs(x.imag)) < 1e-7 * (1 + np.max(np.abs(x))):
            x = newton(compiled, x.real)
            cp = certify(compiled, x.real)
            if cp is None:
                xc = newton(compiled, approx[i])
                cp = certify(compiled, xc)
        else:
            x = newton(compiled, x)
            cp = certify(compiled, x)
        if cp is None:
            continue
        mid = np.array(cp.midpoint)
        for s in group.elements:
            img = np.asarray(s) * mid
            key = tuple(np.round(np.concatenate([img.real, img.imag]), 9))
            if key in seen_boxes:
                continue
            seen_boxes.add(key)
            done.append(CertifiedPoint(tuple(complex(v) for v in img), cp.radius, cp.real))
            # drop the approximation this image stands for
            if pool:
                d = np.max(np.abs(approx[pool] - img), axis=1)
                j = int(np.argmin(d))
                if d[j] < 1e-5 * (1 + np.max(np.abs(img))):
                    pool.pop(j)
        progress(min(1.0, len(done) / total))
    return done


def solve(
    system: System,
    symmetries: list[Signs] = (),
    progress: Callable[[float], None] | None = None,
    seed: int = 20261213,
) -> Solutions:
    """All solutions of a polynomial system over Q, each certified, with a proof of completeness when it holds."""
    progress = progress or (lambda f: None)
    group = SignGroup.generated_by(system, list(symmetries))
    gb = groebner_basis(system)
    progress(0.3)
    if gb.is_unit:
        return Solutions(system.variables, (), 0, True, notes=("the equations are inconsistent: no solution",))
    dim = gb.dimension()
    if dim > 0:
        return Solutions(
            system.variables,
            (),
            None,
            False,
            components=(Component(dim, tuple(format_polynomial(p, system.variables) for p in gb.polynomials())),),
            notes=(f"the solution set has dimension {dim}",),
        )
    try:
        std = gb.standard_monomials(limit=MAX_DENSE_DEGREE)
    except QuotientTooLarge:
        return Solutions(system.variables, (), None, False, notes=("quotient too large for the dense solver",))
    degree = len(std)
    rng = random.Random(seed)
    compiled = CompiledSystem.of(_square(system, gb))
    points: list[CertifiedPoint] = []
    for attempt in range(3):
        approx = _approximate(gb, std, rng)
        progress(0.5)
        points = _certify_all(compiled, approx, group, lambda f: progress(0.5 + 0.5 * f))
        if len(points) == degree and pairwise_disjoint(points):
            break
    complete = len(points) == degree and pairwise_disjoint(points)
    notes = ()
    if not complete:
        notes = (
            f"{len(points)} of {degree} solutions (with multiplicity) certified: "
            "multiple or clustered solutions are not yet resolved",
        )
    points.sort(key=lambda p: (not p.real, tuple(round(v.real, 12) for v in p.midpoint)))
    progress(1.0)
    return Solutions(system.variables, tuple(points), degree, complete, notes=notes)


def _square(system: System, gb: GroebnerBasis) -> System:
    """A square subsystem for Krawczyk: the given equations if square; otherwise the basis itself is not used."""
    if len(system.equations) == system.nvars:
        return system
    raise ValueError("the certifier needs a square system (as many equations as unknowns)")
