"""The multiplicity of a solution, exactly, from the implicit function theorem and a truncated local ring.

Let p solve a square system f = 0 in C^n whose Jacobian has corank c there, and let the minor without the
equations E and the coordinates T (|E| = |T| = c) be invertible. By the analytic implicit function theorem the
other n - c equations define the other coordinates near p as power series of t = x_T - p_T,
x(t) = p + (t on T) + phi(t), and they generate the ideal (x_l - x_l(t))_{l not in T} of the local ring; hence

    C{x} / (f)  =  C{t} / (psi),    psi(t) = f_E(x(t)),

and the multiplicity of p (the dimension of the local ring of Q[x]/I at p) is mu = dim C{t}/(psi) (for c = 1,
ord_t psi: the breadth-one case of Dayton, Li and Zeng, Math. Comp. 80 (2011)). The series are found order by
order: at order k the unknown phi_k enters the degree-k part of the other equations only through the invertible
minor, phi_k = -minor^(-1) [deg k] f'(x(t)). With A = C{t}/(psi) and m its maximal ideal, dim A/m^(N+1) =
dim C[t]/(psi_{<=N} + m^(N+1)) grows strictly with N until it reaches mu (Nakayama), so a value <= N is mu.

The arithmetic is exact, in the number field Q(theta) = Q[s]/(g) of the point: its stratum's rational
univariate representation (groebner.exact) writes every coordinate as r_k(theta), theta a root of an irreducible
factor g of chi. A conjugate point has the same multiplicity (the system's coefficients are rational), so g
alone is needed, and it is the factor one of whose roots the point's ball holds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import flint
import numpy as np

from groebner.evaluate import CompiledSystem
from groebner.exact import Representation, _horner, precision, representation
from groebner.system import Polynomial, System


@dataclass(frozen=True)
class NumberField:
    """Q[s]/(g) for an irreducible g: elements are polynomials of degree < deg g."""

    g: flint.fmpq_poly

    def mul(self, a: flint.fmpq_poly, b: flint.fmpq_poly) -> flint.fmpq_poly:
        return (a * b) % self.g

    def inverse(self, a: flint.fmpq_poly) -> flint.fmpq_poly:
        """1 / a, by the extended Euclidean algorithm (a != 0; g irreducible, so gcd(a, g) = 1)."""
        _, s, _ = a.xgcd(self.g)
        return s % self.g


Series = dict
"""A power series in t_1..t_c truncated after total degree N: exponent tuple -> coefficient (a field element)."""


def _monomials(c: int, k: int) -> list[tuple[int, ...]]:
    """The exponents of total degree k in c variables."""
    if c == 1:
        return [(k,)]
    return [(a,) + rest for a in range(k, -1, -1) for rest in _monomials(c - 1, k - a)]


def _product(F: NumberField, a: Series, b: Series, N: int) -> Series:
    """a b, truncated after total degree N."""
    out: Series = {}
    for alpha, u in a.items():
        for beta, v in b.items():
            gamma = tuple(i + j for i, j in zip(alpha, beta))
            if sum(gamma) <= N:
                out[gamma] = out.get(gamma, flint.fmpq_poly(0)) + F.mul(u, v)
    return {g: v for g, v in out.items() if not v.is_zero()}


def compose(F: NumberField, f: Polynomial, x: Sequence[Series], c: int, N: int) -> Series:
    """f(x(t)) truncated after total degree N: each monomial a product of powers of the coordinate series."""
    powers: dict[tuple[int, int], Series] = {}

    def power(var: int, e: int) -> Series:
        if (var, e) not in powers:
            powers[(var, e)] = x[var] if e == 1 else _product(F, power(var, e - 1), x[var], N)
        return powers[(var, e)]

    one = (0,) * c
    total: Series = {}
    for m, coeff in f.terms:
        term: Series = {one: flint.fmpq_poly([flint.fmpq(coeff.numerator, coeff.denominator)])}
        for var, e in enumerate(m):
            if e:
                term = _product(F, term, power(var, e), N)
        for g, v in term.items():
            total[g] = total.get(g, flint.fmpq_poly(0)) + v
    return {g: v for g, v in total.items() if not v.is_zero()}


def _inverse_matrix(F: NumberField, A: list[list[flint.fmpq_poly]]) -> list[list[flint.fmpq_poly]] | None:
    """A^(-1) over the field by Gauss-Jordan elimination; None when A is singular."""
    n = len(A)
    M = [list(row) + [flint.fmpq_poly(int(r == c)) for c in range(n)] for r, row in enumerate(A)]
    for col in range(n):
        pivot = next((r for r in range(col, n) if not M[r][col].is_zero()), None)
        if pivot is None:
            return None
        M[col], M[pivot] = M[pivot], M[col]
        inv = F.inverse(M[col][col])
        M[col] = [F.mul(inv, v) for v in M[col]]
        for r in range(n):
            if r != col and not M[r][col].is_zero():
                factor = M[r][col]
                M[r] = [v - F.mul(factor, w) for v, w in zip(M[r], M[col])]
    return [row[n:] for row in M]


def _pivots(J: np.ndarray, tol: float = 1e-8) -> tuple[list[int], list[int]]:
    """Rows and columns of a nearly singular matrix that leave its best-conditioned minor of full numerical rank.

    Of the c nearly null singular directions (singular values below tol times the largest), the rows where the
    left ones are largest (column-pivoted QR of their span) and the columns where the right ones are.
    """
    U, sv, Vh = np.linalg.svd(J)
    c = max(1, int(np.sum(sv <= tol * sv[0])))
    return sorted(pivoted_columns(U[:, -c:].conj().T, c)), sorted(pivoted_columns(Vh[-c:, :], c))


def pivoted_columns(X: np.ndarray, k: int) -> list[int]:
    """The first k column pivots of X's QR factorisation with column pivoting (Businger and Golub 1965, LAPACK's
    geqp3): each the column of largest norm once the columns chosen before are projected out, the pivot swapped
    with the first column not yet chosen (so a tie goes to the first in that order, as in geqp3).

    >>> pivoted_columns(np.array([[1.0, 0.0, 3.0], [0.0, 2.0, 0.0]]), 2)
    [2, 1]
    """
    R = np.array(X, dtype=complex)
    order = list(range(R.shape[1]))
    for i in range(min(k, *R.shape)):
        norms = np.linalg.norm(R[:, order[i:]], axis=0)
        j = i + int(np.argmax(norms))
        order[i], order[j] = order[j], order[i]
        top = norms[j - i]
        if top > 0:
            q = R[:, order[i]] / top
            R = R - np.outer(q, q.conj() @ R)
    return order[: min(k, *R.shape)]


CHECKPOINTS = (3, 8)
"""Orders N at which D_N is tried before `most` (most multiplicities are small; higher orders cost more)."""


def local_order(
    compiled: CompiledSystem,
    point: Sequence[flint.fmpq_poly],
    F: NumberField,
    pivots: tuple[list[int], list[int]],
    most: int,
) -> int | None:
    """mu at the point of Q(theta) with these coordinates (mu <= most), or None (minor singular, or higher).

    `pivots` = (E, T): equations E and coordinates T of the c = |T| that the minor leaves out. The others define
    x(t), t = x_T - p_T (implicit function theorem), and mu = dim C{t}/(psi), psi = f_E(x(t)). Its truncation
    D_N = dim K[t]/(psi_{<=N} + m^(N+1)) = dim A/m^(N+1) of the local ring A grows strictly until it reaches mu
    (Nakayama), so D_N <= N proves mu = D_N (_truncated_length). The series grow one order at a time and D_N is
    tried at the CHECKPOINTS and at `most`. Raises ArithmeticError when the point does not solve the system exactly.
    """
    system = compiled.system
    n = system.nvars
    E, T = pivots
    c = len(T)
    rows = [r for r in range(n) if r not in E]
    cols = [k for k in range(n) if k not in T]
    others = [system.equations[r] for r in rows]
    x: list[Series] = [{(0,) * c: v} if not v.is_zero() else {} for v in point]
    minor = [[_value(F, compiled.jacobian[r][k], x, c) for k in cols] for r in rows]
    inverse = _inverse_matrix(F, minor)
    if inverse is None:
        return None
    for a, k in enumerate(T):
        x[k][tuple(int(b == a) for b in range(c))] = flint.fmpq_poly(1)
    for N in range(1, most + 1):
        residual = [compose(F, g, x, c, N) for g in others]  # phi_N not yet in x: [deg N] is -minor phi_N
        if any((0,) * c in r for r in residual):
            raise ArithmeticError("the point does not solve the system")
        for alpha in _monomials(c, N):
            for row, col in enumerate(cols):
                v = -sum(
                    (
                        F.mul(inverse[row][s], residual[s].get(alpha, flint.fmpq_poly(0)))
                        for s in range(n - c)
                    ),
                    flint.fmpq_poly(0),
                )
                if not v.is_zero():
                    x[col][alpha] = v
        if N not in CHECKPOINTS and N != most:
            continue
        psi = [compose(F, system.equations[e], x, c, N) for e in E]
        if any((0,) * c in p for p in psi):
            raise ArithmeticError("the point does not solve the system")
        D = _truncated_length(F, psi, c, N)
        if D <= N:
            return D
    return None


def _value(F: NumberField, f: Polynomial, x: Sequence[Series], c: int) -> flint.fmpq_poly:
    """f at the point: the constant term of f(x(t))."""
    return compose(F, f, x, c, 0).get((0,) * c, flint.fmpq_poly(0))


def _truncated_length(F: NumberField, psi: Sequence[Series], c: int, N: int) -> int:
    """dim_K K[t]/(psi + m^(N+1)) = #monomials of degree <= N - rank_K of the rows t^beta psi_l mod m^(N+1).

    The rank over K = Q[s]/(g) is 1/deg g of the rank over Q of the same matrix with each entry a written as the
    deg g x deg g matrix of multiplication by a (a ring map from K to matrices, injective: the ranks correspond).
    """
    columns = [alpha for k in range(N + 1) for alpha in _monomials(c, k)]
    index = {alpha: i for i, alpha in enumerate(columns)}
    d = F.g.degree()
    rows: list[dict[int, flint.fmpq_poly]] = []
    for p in psi:
        for beta in columns:
            row = {}
            for alpha, v in p.items():
                gamma = tuple(i + j for i, j in zip(alpha, beta))
                if sum(gamma) <= N:
                    row[index[gamma]] = v
            if row:
                rows.append(row)
    if not rows:
        return len(columns)
    M = flint.fmpq_mat(len(rows) * d, len(columns) * d)
    for r, row in enumerate(rows):
        for col, v in row.items():
            for i in range(d):  # column i of the block: a s^i mod g in the basis 1, s, ..., s^(d-1)
                image = F.mul(v, flint.fmpq_poly([0] * i + [1])).coeffs()
                for k, q in enumerate(image):
                    M[r * d + k, col * d + i] = q
    return len(columns) - M.rank() // d


def multiplicity(
    stratum: System, keep: Sequence[int], compiled: CompiledSystem, ball: Sequence[flint.acb], most: int = 8
) -> int | None:
    """The multiplicity in `compiled.system` of the solution held by `ball`, a point of the stratum whose nonzero
    coordinates are `keep` (`stratum` is groebner.strata.stratum_system of it); None when not decided.

    The point is found among the stratum's representation's roots: the one root whose coordinates meet the ball
    on every coordinate (distinct roots are distinct points, so the ball's point is that root or a conjugate).
    """
    if most < 1:
        return None
    rep = representation(stratum, len(keep))
    if rep is None:
        return None
    found = _field_of(rep, keep, ball)
    if found is None:
        return None
    F = found
    point = [flint.fmpq_poly(0)] * compiled.system.nvars
    for k, c in enumerate(keep):
        point[c] = flint.fmpq_poly(list(rep.rur[k])) % F.g
    mid = np.array([complex(float(v.real.mid()), float(v.imag.mid())) for v in ball])
    return local_order(compiled, point, F, _pivots(compiled.jacobian_value(mid)), most)


def _field_of(rep: Representation, keep: Sequence[int], ball: Sequence[flint.acb]) -> NumberField | None:
    """The irreducible factor of chi with a root whose point meets the ball, when exactly one root does."""
    _, factors = rep.chi.factor()
    for bits in (256, 1024, 4096):
        with precision(bits):
            hits = []
            for g, _ in factors:
                for theta in g.complex_roots():
                    theta = theta[0] if isinstance(theta, tuple) else theta
                    if all(_horner(list(rep.rur[k]), theta).overlaps(ball[c]) for k, c in enumerate(keep)):
                        hits.append(g)
            if len(hits) == 1:
                return NumberField(flint.fmpq_poly(hits[0]))
    return None
