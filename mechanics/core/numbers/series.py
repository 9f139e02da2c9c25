"""Truncated multivariate polynomials (Taylor polynomials to a fixed total degree) over arb / acb balls.

A polynomial is a dict {exponent tuple: coefficient}; products drop every monomial above the degree `deg`.  Ball
arithmetic makes each coefficient an enclosure of the true Taylor coefficient (inclusion isotonicity), which is what
the Birkhoff normal form (mechanics.core.verdicts.birkhoff) needs from its Hamiltonian.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

Poly = dict[tuple[int, ...], Any]


def const(c: Any, nv: int) -> Poly:
    """The constant c in nv variables."""
    return {(0,) * nv: c}


def var(i: int, nv: int, c: Any = 1) -> Poly:
    """c x_i."""
    e = [0] * nv
    e[i] = 1
    return {tuple(e): c}


def add(*ps: Poly) -> Poly:
    """The sum of polynomials."""
    out: Poly = {}
    for p in ps:
        for e, c in p.items():
            out[e] = out[e] + c if e in out else c
    return out


def scale(p: Poly, c: Any) -> Poly:
    """c p."""
    return {e: c * x for e, x in p.items()}


def sub(a: Poly, b: Poly) -> Poly:
    """a - b."""
    return add(a, scale(b, -1))


def mul(a: Poly, b: Poly, deg: int) -> Poly:
    """a b truncated to total degree deg."""
    out: Poly = {}
    bd = [(e, sum(e), c) for e, c in b.items()]
    for ea, ca in a.items():
        da = sum(ea)
        if da > deg:
            continue
        for eb, db, cb in bd:
            if da + db > deg:
                continue
            e = tuple(x + y for x, y in zip(ea, eb))
            v = ca * cb
            out[e] = out[e] + v if e in out else v
    return out


def truncate(p: Poly, deg: int) -> Poly:
    """The terms of total degree <= deg."""
    return {e: c for e, c in p.items() if sum(e) <= deg}


def homogeneous(p: Poly, d: int) -> Poly:
    """The terms of total degree exactly d."""
    return {e: c for e, c in p.items() if sum(e) == d}


def diff(p: Poly, i: int) -> Poly:
    """d p / d x_i."""
    out: Poly = {}
    for e, c in p.items():
        if e[i]:
            f = list(e)
            f[i] -= 1
            out[tuple(f)] = c * e[i]
    return out


Matrix = list[list[Poly]]


def mat_mul(X: Sequence[Sequence[Poly]], Y: Sequence[Sequence[Poly]], deg: int) -> Matrix:
    """The product of two matrices of polynomials, truncated to degree deg."""
    n, m, k = len(X), len(Y[0]), len(Y)
    return [[add(*(mul(X[i][r], Y[r][j], deg) for r in range(k))) for j in range(m)] for i in range(n)]


def mat_add(*Xs: Sequence[Sequence[Poly]]) -> Matrix:
    """The sum of matrices of polynomials."""
    return [[add(*(X[i][j] for X in Xs)) for j in range(len(Xs[0][0]))] for i in range(len(Xs[0]))]


def mat_scale(X: Sequence[Sequence[Poly]], c: Any) -> Matrix:
    """c X."""
    return [[scale(x, c) for x in row] for row in X]


def transpose(X: Sequence[Sequence[Poly]]) -> Matrix:
    """X^T."""
    return [[X[i][j] for i in range(len(X))] for j in range(len(X[0]))]


def constant_matrix(C: Sequence[Sequence[Any]], nv: int) -> Matrix:
    """A matrix of numbers as constant polynomials (zeros left out)."""
    return [[const(c, nv) if c != 0 else {} for c in row] for row in C]


def identity(n: int, nv: int, one: Any = 1) -> Matrix:
    """The n x n identity."""
    return [[const(one, nv) if i == j else {} for j in range(n)] for i in range(n)]


def series_inverse(X: Sequence[Sequence[Poly]], deg: int, one: Any = 1) -> Matrix:
    """(I + X)^-1 = I - X + X^2 - ... to degree deg, for X without constant terms (a Neumann series)."""
    n = len(X)
    out = identity(n, _nvars(X), one)
    term = identity(n, _nvars(X), one)
    minus = mat_scale(X, -1)
    for _ in range(deg):
        term = mat_mul(term, minus, deg)
        out = mat_add(out, term)
    return out


def _nvars(X: Sequence[Sequence[Poly]]) -> int:
    for row in X:
        for p in row:
            for e in p:
                return len(e)
    raise ValueError("a zero matrix has no number of variables")


def exp_hat(theta: Sequence[Poly], deg: int, one: Any = 1) -> Matrix:
    """exp(theta^) = sum_n (theta^)^n / n! to degree deg (theta^ the skew matrix, theta^ v = theta x v)."""
    t1, t2, t3 = theta
    W = [[{}, scale(t3, -1), t2], [t3, {}, scale(t1, -1)], [scale(t2, -1), t1, {}]]
    nv = len(next(iter(t1)))
    out = identity(3, nv, one)
    term = identity(3, nv, one)
    for n in range(1, deg + 1):
        term = mat_scale(mat_mul(term, W, deg), one / n)
        out = mat_add(out, term)
    return out
