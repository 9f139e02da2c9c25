"""The multiplicity of a solution of corank at most one, exactly, from the implicit function theorem.

Let p solve a square system f = 0 in C^n, and let the Jacobian of f at p without row i and column j be
invertible (so rank Df(p) >= n - 1). By the analytic implicit function theorem the other n - 1 equations
define the other coordinates near p as power series of t = x_j - p_j, x(t) = p + t e_j + phi(t), and they
generate the ideal (x_l - x_l(t))_{l != j} of the local ring; hence

    C{x} / (f)  =  C{t} / (psi),    psi(t) = f_i(x(t)),

and the multiplicity of p (the dimension of the local ring of Q[x]/I at p) is ord_t psi: a curve cut by one
more equation (Dayton, Li and Zeng, Math. Comp. 80 (2011), the breadth-one case of the dual space). The
coefficients are found order by order: at order k the unknown phi_k enters the t^k coefficient of the other
equations only through the invertible minor, phi_k = -minor^(-1) [t^k] f'(x(t)).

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

from groebner.evaluate import derivative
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


Series = list
"""A power series in t truncated after t^K: its K + 1 coefficients (field elements)."""


def _product(F: NumberField, a: Series, b: Series) -> Series:
    """a b, truncated at the length of a."""
    K = len(a)
    out = [flint.fmpq_poly(0)] * K
    for i, ai in enumerate(a):
        if ai.is_zero():
            continue
        for j in range(K - i):
            if not b[j].is_zero():
                out[i + j] = out[i + j] + F.mul(ai, b[j])
    return out


def compose(F: NumberField, f: Polynomial, x: Sequence[Series]) -> Series:
    """f(x(t)) truncated at the series' length: each monomial a product of powers of the coordinate series."""
    K = len(x[0])
    powers: dict[tuple[int, int], Series] = {}

    def power(var: int, e: int) -> Series:
        if (var, e) not in powers:
            powers[(var, e)] = x[var] if e == 1 else _product(F, power(var, e - 1), x[var])
        return powers[(var, e)]

    total = [flint.fmpq_poly(0)] * K
    for m, c in f.terms:
        term: Series = [flint.fmpq_poly([flint.fmpq(c.numerator, c.denominator)])] + [flint.fmpq_poly(0)] * (
            K - 1
        )
        for var, e in enumerate(m):
            if e:
                term = _product(F, term, power(var, e))
        total = [s + v for s, v in zip(total, term)]
    return total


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


def _pivots(J: np.ndarray) -> tuple[int, int]:
    """Row i and column j whose removal leaves the best-conditioned minor of a matrix of corank (about) one.

    With J ~ sigma u v^* + ..., the cofactor of (i, j) is about u_i v_j times the product of the other singular
    values: the largest entries of the left and right singular vectors of the smallest singular value.
    """
    U, _, Vh = np.linalg.svd(J)
    return int(np.argmax(np.abs(U[:, -1]))), int(np.argmax(np.abs(Vh[-1, :])))


def local_order(
    system: System, point: Sequence[flint.fmpq_poly], F: NumberField, pivots: tuple[int, int], most: int
) -> int | None:
    """ord_t psi at the point of Q(theta) with these coordinates (mu <= most), or None (minor singular, or higher).

    Raises ArithmeticError when the point does not solve the system exactly (a wrong field or representation).
    """
    n = system.nvars
    i, j = pivots
    x: list[Series] = [[point[c]] + [flint.fmpq_poly(0)] * most for c in range(n)]
    x[j][1] = flint.fmpq_poly(1)
    rows = [r for r in range(n) if r != i]
    cols = [c for c in range(n) if c != j]
    others = [system.equations[r] for r in rows]
    minor = [[_linear_part(F, g, x, c) for c in cols] for g in others]
    inverse = _inverse_matrix(F, minor)
    if inverse is None:
        return None
    for k in range(1, most + 1):
        residual = [compose(F, g, x) for g in others]
        if any(not r[0].is_zero() for r in residual):
            raise ArithmeticError("the point does not solve the system")
        for row, c in enumerate(cols):
            x[c][k] = -sum((F.mul(inverse[row][s], residual[s][k]) for s in range(n - 1)), flint.fmpq_poly(0))
    psi = compose(F, system.equations[i], x)
    if not psi[0].is_zero():
        raise ArithmeticError("the point does not solve the system")
    return next((k for k in range(1, most + 1) if not psi[k].is_zero()), None)


def _linear_part(F: NumberField, f: Polynomial, x: Sequence[Series], c: int) -> flint.fmpq_poly:
    """d f / d x_c at the point (the constant terms of the series x)."""
    return compose(F, derivative(f, c), [[v[0]] for v in x])[0]


def multiplicity(
    stratum: System, keep: Sequence[int], system: System, ball: Sequence[flint.acb], most: int = 8
) -> int | None:
    """The multiplicity in `system` of the solution held by `ball`, a point of the stratum whose nonzero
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
    point = [flint.fmpq_poly(0)] * system.nvars
    for k, c in enumerate(keep):
        point[c] = flint.fmpq_poly(list(rep.rur[k])) % F.g
    J = np.array(
        [[complex(_derivative_at(f, ball, c)) for c in range(system.nvars)] for f in system.equations]
    )
    return local_order(system, point, F, _pivots(J), most)


def _derivative_at(f: Polynomial, ball: Sequence[flint.acb], c: int) -> complex:
    """d f / d x_c at the ball's midpoint, in floating point (it only chooses the minor)."""
    mid = [complex(float(v.real.mid()), float(v.imag.mid())) for v in ball]
    total = 0j
    for m, coeff in f.terms:
        if m[c]:
            term = complex(float(coeff) * m[c])
            for k, e in enumerate(m):
                term *= mid[k] ** (e - (k == c))
            total += term
    return total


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
