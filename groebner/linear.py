"""Variables that occur affinely, eliminated by Cramer's rule, with the singular case kept as its own system.

Let z_1..z_k occur in the equations E_Z only affinely (no term has degree 2 in them jointly) and in no
other equation: E_Z reads A(w) z = b(w), A an m x k matrix (m >= k) of polynomials in the other
variables w. Choose k rows A_0 with Delta = det A_0 not the zero polynomial (those of lowest degree: few
factors of Delta, few singular cases). Where Delta(w) != 0,
Cramer gives z_i = N_i(w) / Delta(w) (N_i = det A_0 with column i replaced by b_0), and the other rows
hold iff A_1 N = b_1 Delta: a system in w alone, which is what the Groebner basis is asked for (its
solutions with Delta = 0, or with some z_i = 0 where the stratum needs z != 0, are discarded). Where
Delta(w) = 0 the original system is solved with phi = 0 added, one irreducible factor phi of Delta at a
time (and the earlier factors saturated away, so the cases are disjoint). Nothing is lost: every
solution has Delta != 0 or makes exactly one first factor vanish. Determinants are fraction-free
(Bareiss 1968) on FLINT's fmpq_mpoly.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from fractions import Fraction

import flint

from groebner.system import Polynomial, System


@dataclass(frozen=True)
class Elimination:
    """The system in w (saturated by t prod w prod phi, phi the irreducible factors of Delta), and z = N / Delta.

    z_i != 0 is not saturated away (the numerators' high degree would cost the basis far more than it
    saves): solutions where some z_i = 0 (outside the stratum) are dropped after the lift."""

    system: System
    keep: tuple[int, ...]
    """Indices (in the original variables) of w, in the order of the new system's variables."""
    eliminated: tuple[int, ...]
    A0: tuple[tuple[flint.fmpq_mpoly, ...], ...]
    b0: tuple[flint.fmpq_mpoly, ...]
    delta: flint.fmpq_mpoly
    ctx: flint.fmpq_mpoly_ctx
    factors: tuple[flint.fmpq_mpoly, ...]
    """The irreducible factors of Delta that are not monomials: the singular cases, solved separately."""


def affine_variables(equations: tuple[Polynomial, ...], candidates: tuple[int, ...]) -> tuple[int, ...]:
    """The candidates that occur, jointly, with degree at most 1 in every term of every equation."""
    chosen = list(candidates)
    changed = True
    while changed:
        changed = False
        for f in equations:
            for m, _ in f.terms:
                if sum(m[i] for i in chosen) > 1:
                    worst = max(chosen, key=lambda i: m[i])
                    chosen.remove(worst)
                    changed = True
                    break
            if changed:
                break
    return tuple(i for i in chosen if any(m[i] for f in equations for m, _ in f.terms))


def _to_mpoly(f: Polynomial, ctx: flint.fmpq_mpoly_ctx, keep: tuple[int, ...]) -> flint.fmpq_mpoly:
    return ctx.from_dict(
        {tuple(m[i] for i in keep): flint.fmpq(c.numerator, c.denominator) for m, c in f.terms}
    )


def bareiss_det(M: list[list[flint.fmpq_mpoly]]) -> flint.fmpq_mpoly:
    """det M by fraction-free elimination (every division exact), rows swapped past zero pivots."""
    M = [row[:] for row in M]
    n = len(M)
    if n == 0:
        raise ValueError("empty matrix")
    ctx = M[0][0].context()
    sign, prev = 1, ctx.from_dict({(0,) * ctx.nvars(): 1})
    for k in range(n - 1):
        piv = next((i for i in range(k, n) if not M[i][k].is_zero()), None)
        if piv is None:
            return ctx.from_dict({})
        if piv != k:
            M[k], M[piv] = M[piv], M[k]
            sign = -sign
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                M[i][j] = (M[i][j] * M[k][k] - M[i][k] * M[k][j]) / prev
        prev = M[k][k]
    return M[n - 1][n - 1] * sign


@dataclass(frozen=True)
class AffineBlock:
    """The equations E_Z that hold the affine variables z, as A(w) z = b(w) over fmpq_mpoly in w; E_0 the others."""

    z: tuple[int, ...]
    A: tuple[tuple[flint.fmpq_mpoly, ...], ...]
    b: tuple[flint.fmpq_mpoly, ...]
    E0: tuple[Polynomial, ...]
    keep: tuple[int, ...]
    ctx: flint.fmpq_mpoly_ctx


def affine_block(system: System, z: tuple[int, ...]) -> AffineBlock | None:
    """The affine block of the variables z (None when there are fewer equations holding them than variables)."""
    n = system.nvars
    if not z:
        return None
    affine = [any(m[i] for m, _ in f.terms for i in z) for f in system.equations]
    EZ = [f for f, a in zip(system.equations, affine) if a]
    E0 = tuple(f for f, a in zip(system.equations, affine) if not a)
    k, m = len(z), len(EZ)
    if m < k:
        return None
    keep = tuple(i for i in range(n) if i not in z)
    if not keep:
        return None
    ctx = flint.fmpq_mpoly_ctx.get(tuple(system.variables[i] for i in keep), "degrevlex")
    zero = ctx.from_dict({})
    A = [[zero] * k for _ in range(m)]
    b = [zero] * m
    for r, f in enumerate(EZ):
        parts: dict[int, dict] = {}
        for mono, c in f.terms:
            col = next((j for j, i in enumerate(z) if mono[i]), -1)
            parts.setdefault(col, {})[tuple(mono[i] for i in keep)] = flint.fmpq(c.numerator, c.denominator)
        for col, terms in parts.items():
            p = ctx.from_dict(terms)
            if col < 0:
                b[r] = -p
            else:
                A[r][col] = p
    return AffineBlock(z, tuple(tuple(row) for row in A), tuple(b), E0, keep, ctx)


def cramer_rows(block: AffineBlock, rng: random.Random) -> tuple[int, ...] | None:
    """k rows of A whose determinant is not the zero polynomial (independent at a random rational point), the rows of
    lowest degree first, or None: the only random choice of an elimination.

    Rows of low degree give a Delta of low degree, with fewer irreducible factors: each is a singular case Delta = 0
    solved on its own, and the saturation by their product raises the degree of the eliminated system. At the
    two-body strata rows (1, 1), (r0, r1) give r1 - r0 where (1, 1), (r0^2, r1^2) give (r1 - r0)(r1 + r0), and the
    cases r_a + r_b = 0 were the costly ones (taking the rows in their order: 53 ms of singular cases and 79 ms of
    eliminated systems at a fresh two-body point, mean of 42; lowest degree first: 7 ms and 51 ms).

    >>> import sympy
    >>> z1, z2, r0, r1 = sympy.symbols("z1 z2 r0 r1")
    >>> S = System.from_sympy([z1 + z2 - 1, r0**2 * z1 + r1**2 * z2 - 2, r0 * z1 + r1 * z2 - 3], [z1, z2, r0, r1])
    >>> block = affine_block(S, (0, 1))
    >>> rows = cramer_rows(block, random.Random(1))
    >>> rows, str(bareiss_det([list(block.A[r]) for r in rows]))
    ((0, 2), '-r0 + r1')
    """
    rows = _independent_rows([list(row) for row in block.A], len(block.z), rng)
    return None if rows is None else tuple(rows)


def eliminate_rows(system: System, block: AffineBlock, rows: tuple[int, ...]) -> Elimination:
    """Cramer elimination of the block's z with the rows A_0 = A[rows] (their determinant not the zero polynomial)."""
    A, b, E0, keep, ctx, z = (
        [list(row) for row in block.A],
        list(block.b),
        block.E0,
        block.keep,
        block.ctx,
        block.z,
    )
    m = len(A)
    A0 = [A[r] for r in rows]
    b0 = [b[r] for r in rows]
    delta = bareiss_det(A0)
    others = [r for r in range(m) if r not in rows]
    eqs = [_to_mpoly(f, ctx, keep) for f in E0]
    for r in others:
        # sum_i A_ri N_i - b_r Delta, by Laplace along the last row: the bordered determinant
        bordered = [row + [b0[j]] for j, row in enumerate(A0)] + [A[r] + [b[r]]]
        eqs.append(_coprime_to(bareiss_det(bordered), delta))
    eqs = [e for e in eqs if not e.is_zero()]
    factors = tuple(f for f, _ in delta.factor()[1] if len(f.to_dict()) > 1)
    sat = ctx.from_dict({(0,) * ctx.nvars(): 1})
    for g in ctx.gens():
        sat = sat * g
    for phi in factors:
        sat = sat * phi
    nw = len(keep)
    new = [from_mpoly_in(e, tuple(range(nw)), nw + 1) for e in eqs]  # t, the last variable, absent
    t_sat = {tuple(mono) + (1,): Fraction(int(c.p), int(c.q)) for mono, c in sat.to_dict().items()}
    t_sat[(0,) * (nw + 1)] = t_sat.get((0,) * (nw + 1), Fraction(0)) - 1
    new.append(Polynomial.from_terms(t_sat))
    return Elimination(
        system=System(tuple(system.variables[i] for i in keep) + ("_t",), tuple(new)),
        keep=keep,
        eliminated=z,
        A0=tuple(tuple(row) for row in A0),
        b0=tuple(b0),
        delta=delta,
        ctx=ctx,
        factors=factors,
    )


def _coprime_to(f: flint.fmpq_mpoly, delta: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """f with every factor it shares with Delta removed: where Delta != 0 it vanishes exactly where f does."""
    if f.is_zero():
        return f
    g = f.gcd(delta)
    while not g.is_constant():
        f = f / g
        g = f.gcd(delta)
    return f


def row_degree(row) -> int:
    """The sum of the total degrees of a row's nonzero entries."""
    return sum(e.total_degree() for e in row if not e.is_zero())


def _independent_rows(A, k: int, rng: random.Random) -> list[int] | None:
    """k rows of A independent at a random rational point (so their determinant is not the zero polynomial), taken
    in the order of their degree (row_degree, then their index), returned in their order in A."""
    ctx = A[0][0].context()
    point = [flint.fmpq(rng.randint(-(10**6), 10**6), rng.randint(1, 10**6)) for _ in range(ctx.nvars())]
    rows: list[int] = []
    basis: list[tuple[list[flint.fmpq], int]] = []
    for r in sorted(range(len(A)), key=lambda r: row_degree(A[r])):
        vec = [e(*point) if not e.is_zero() else flint.fmpq(0) for e in A[r]]
        for bvec, piv in basis:
            if vec[piv] != 0:
                f = vec[piv] / bvec[piv]
                vec = [a - f * c for a, c in zip(vec, bvec)]
        lead = next((j for j, a in enumerate(vec) if a != 0), None)
        if lead is not None:
            basis.append((vec, lead))
            rows.append(r)
            if len(rows) == k:
                return sorted(rows)
    return None


def substitute_back(E: Elimination, w_values: list[flint.acb], n: int) -> list[flint.acb] | None:
    """The full coordinates (w, z) with A_0(w) z = b_0(w) solved in ball arithmetic; None if A_0(w) is not proven invertible."""
    out = [flint.acb(0)] * n
    for i, v in zip(E.keep, w_values):
        out[i] = v
    k = len(E.eliminated)
    A = flint.acb_mat(k, k, [_evaluate(e, w_values) for row in E.A0 for e in row])
    b = flint.acb_mat(k, 1, [_evaluate(e, w_values) for e in E.b0])
    try:
        z = A.solve(b)
    except ZeroDivisionError:
        return None
    for j, i in enumerate(E.eliminated):
        out[i] = z[j, 0]
    return out


def _evaluate(p: flint.fmpq_mpoly, values: list[flint.acb]) -> flint.acb:
    total = flint.acb(0)
    for mono, c in p.to_dict().items():
        t = flint.acb(c)
        for v, e in zip(values, mono):
            if e:
                t = t * v**e
        total += t
    return total


def from_mpoly_in(p: flint.fmpq_mpoly, keep: tuple[int, ...], n: int) -> Polynomial:
    """A polynomial in w (the kept variables) as a Polynomial in all n original variables."""
    terms = {}
    for mono, c in p.to_dict().items():
        full = [0] * n
        for i, e in zip(keep, mono):
            full[i] = e
        terms[tuple(full)] = Fraction(int(c.p), int(c.q))
    return Polynomial.from_terms(terms)
