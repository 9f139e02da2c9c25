"""Exact solutions of a zero-dimensional ideal: a rational univariate representation, roots isolated by FLINT.

For a zero-dimensional ideal J with reduced Groebner basis G and standard monomials B
(d = |B| = dim_Q Q[x]/J, Cox, Little, O'Shea, Using Algebraic Geometry, ch. 2):

1. M_l, the matrix of multiplication by a linear form l on Q[x]/J, is exact (normal forms over Z).
   Its characteristic polynomial is prod (T - l(xi))^mult(xi) over the solutions xi (Stickelberger).
2. If chi = charpoly(M_l) is square-free, l separates the solutions and each is simple in J. Otherwise
   the radical is formed (Seidenberg: sqrt J = J + <sqfree(minpoly(x_i))(x_i)>), where a new l is
   square-free; the multiplicity of each solution in J is its multiplicity as a root of chi_J.
3. With l separating and J radical, 1, l, ..., l^(d-1) is a basis of Q[x]/J, so x_i = r_i(l) for
   rational polynomials r_i (the rational univariate representation, Rouillier 1999).
4. The roots theta of chi are isolated by FLINT (arb_fmpz_poly_complex_roots: real roots are returned
   with exactly zero imaginary part, the others with an imaginary part that excludes zero), and
   x_i = r_i(theta) is evaluated in ball arithmetic. Every ball is a proof: it holds the solution.
"""

from __future__ import annotations

import random
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache

import flint

from groebner.basis import GroebnerBasis, groebner_basis
from groebner.system import Monomial, Polynomial, System


@dataclass(frozen=True)
class ExactPoint:
    """One solution: an acb ball per coordinate that provably holds it, its multiplicity in J, realness."""

    values: tuple[flint.acb, ...]
    multiplicity: int
    real: bool


@dataclass(frozen=True)
class ExactSolutions:
    """All distinct solutions of a zero-dimensional ideal, and dim_Q Q[x]/J (their multiplicities' sum)."""

    points: tuple[ExactPoint, ...]
    degree: int
    bits: int = 128
    """The working precision at which the enclosures met their target (later arithmetic should use at least this)."""


class NotZeroDimensional(ValueError):
    """The ideal has positive-dimensional components: finitely many points do not describe it."""

    def __init__(self, message: str, dimension: int = 1):
        super().__init__(message)
        self.dimension = dimension


@contextmanager
def precision(bits: int):
    """FLINT's working precision, restored afterwards."""
    old = flint.ctx.prec
    flint.ctx.prec = bits
    try:
        yield
    finally:
        flint.ctx.prec = old


def _vector(gb: GroebnerBasis, poly: flint.fmpz_mpoly, index: dict[Monomial, int]) -> list[flint.fmpq]:
    """The coordinates of NF(poly) on the standard monomials."""
    nf, scale = gb.scaled_normal_form(poly)
    v = [flint.fmpq(0)] * len(index)
    for m, c in nf.items():
        v[index[m]] = flint.fmpq(c, scale)
    return v


def _lift(gb: GroebnerBasis, terms: dict[Monomial, int]) -> flint.fmpz_mpoly:
    return gb.ctx.from_dict({m + (0,): c for m, c in terms.items()})


def multiplication_matrix(
    gb: GroebnerBasis, std: list[Monomial], factor: dict[Monomial, int]
) -> flint.fmpq_mat:
    """M_f on the standard monomials, exactly: column j is NF(f b_j) (CLO, Using Algebraic Geometry, 2.4)."""
    index = {m: i for i, m in enumerate(std)}
    d = len(std)
    cols = []
    for b in std:
        prod = {tuple(x + y for x, y in zip(m, b)): c for m, c in factor.items()}
        if all(m in index for m in prod):
            col = [flint.fmpq(0)] * d
            for m, c in prod.items():
                col[index[m]] += c
        else:
            col = _vector(gb, _lift(gb, prod), index)
        cols.append(col)
    return flint.fmpq_mat(d, d, [cols[j][i] for i in range(d) for j in range(d)])


def _unit(n: int, i: int) -> Monomial:
    return tuple(int(j == i) for j in range(n))


def _square_free(p: flint.fmpq_poly) -> bool:
    return p.gcd(p.derivative()).degree() == 0


def _square_free_part(p: flint.fmpq_poly) -> flint.fmpq_poly:
    q = flint.fmpq_poly([1])
    for f, _ in p.factor_squarefree()[1]:
        q = q * f
    return q


def _radical(system: System, gb: GroebnerBasis, std: list[Monomial], n: int) -> GroebnerBasis:
    """sqrt J = J + <sqfree(minpoly(M_xi))(x_i)> (Seidenberg's lemma; Kreuzer and Robbiano 3.7.15)."""
    extra = []
    nv = len(gb.variables)
    for i in range(nv):
        mp = multiplication_matrix(gb, std, {_unit(nv, i): 1}).minpoly()
        q = _square_free_part(mp)
        if q.degree() < mp.degree():
            coeffs = q.coeffs()
            from fractions import Fraction

            extra.append(
                Polynomial.from_terms(
                    {
                        tuple(k if j == i else 0 for j in range(nv)): Fraction(int(c.p), int(c.q))
                        for k, c in enumerate(coeffs)
                    }
                )
            )
    return groebner_basis(system.add(*extra)) if extra else gb


def _horner(coeffs: list[flint.fmpq], theta: flint.acb) -> flint.acb:
    acc = flint.acb(0)
    for c in reversed(coeffs):
        acc = acc * theta + flint.acb(c)
    return acc


def _integer_poly(p: flint.fmpq_poly) -> flint.fmpz_poly:
    return p.numer()


def _relative_width(values: list[flint.acb]) -> float:
    worst = 0.0
    for v in values:
        rad = float(v.real.rad()) + float(v.imag.rad())
        mag = abs(complex(v.real.mid(), v.imag.mid()))
        worst = max(worst, rad / (1.0 + mag))
    return worst


@dataclass(frozen=True)
class Representation:
    """A rational univariate representation of a zero-dimensional ideal J (steps 1-3 of the module docstring)."""

    degree: int
    chi: flint.fmpz_poly
    """The square-free characteristic polynomial of the separating form on sqrt J, with integer coefficients."""
    rur: tuple[tuple[flint.fmpq, ...], ...]
    """x_k = rur[k](theta) for the first nvars coordinates."""
    factors: tuple[tuple[flint.fmpq_poly, int], ...]
    """The square-free factorisation of chi_J: the multiplicity of each root in J."""
    vanishing: tuple[tuple[flint.fmpq_poly, flint.fmpq_poly] | None, ...] = ()
    """Per coordinate, (g, chi / g) with g = gcd(chi, r_k): x_k = 0 exactly at the roots of g (None if g = 1)."""


def solve_zero_dimensional(
    system: System,
    nvars: int | None = None,
    rng: random.Random | None = None,
    bits: int = 128,
    target: float = 1e-30,
    nonzero: bool = False,
) -> ExactSolutions:
    """Every solution of a zero-dimensional system, exactly represented and enclosed in balls of relative radius <= target.

    `nvars` (default all): only the first nvars coordinates are returned (later ones, e.g. a
    Rabinowitsch variable, are functions of them). With `nonzero` (the caller knows no coordinate
    vanishes, e.g. a saturated stratum) the precision is raised until every ball also excludes 0.
    Raises NotZeroDimensional otherwise. The representation is kept (`representation`, a small cache), so
    the same system solved again to a tighter target costs only the root isolation; `rng` is not used (the
    representation's linear forms come from a fixed seed, so that it can be kept).

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> sol = solve_zero_dimensional(System.from_sympy([x**2 - 2, y - x**3], [x, y]))
    >>> sol.degree, [p.real for p in sol.points]
    (2, [True, True])
    >>> sorted(round(float(p.values[1].real), 12) for p in sol.points)  # y = x^3 = +-2 sqrt(2)
    [-2.828427124746, 2.828427124746]
    >>> all(float(v.real.rad()) < 1e-30 for p in sol.points for v in p.values)
    True
    """
    rep = representation(system, nvars)
    if rep is None:
        return ExactSolutions((), 0)
    return isolate(rep, bits, target, nonzero)


@lru_cache(maxsize=128)
def representation(system: System, nvars: int | None = None) -> Representation | None:
    """The rational univariate representation of the system's ideal; None when it has no solution."""
    rng = random.Random(20261214)
    gb = groebner_basis(system)
    if gb.is_unit:
        return None
    dim = gb.dimension()
    if dim != 0:
        raise NotZeroDimensional("the ideal is not zero-dimensional", dim)
    std = gb.standard_monomials()
    degree = len(std)
    nv = len(gb.variables)
    nvars = nv if nvars is None else nvars

    def linear_form() -> dict[Monomial, int]:
        return {_unit(nv, i): rng.randint(1, 1 << 12) for i in range(nvars)}

    chi_J = None
    ell: dict[Monomial, int] = {}
    for _ in range(3):
        ell = linear_form()
        chi_J = multiplication_matrix(gb, std, ell).charpoly()
        if _square_free(chi_J):
            break
    assert chi_J is not None
    radical, rstd = gb, std
    if not _square_free(chi_J):
        radical = _radical(system, gb, std, nvars)
        rstd = radical.standard_monomials()
        for _ in range(8):
            M = multiplication_matrix(radical, rstd, ell)
            chi = M.charpoly()
            if _square_free(chi):
                break
            ell = linear_form()
        else:
            raise ArithmeticError("no separating linear form found on the radical")
        chi_J = multiplication_matrix(gb, std, ell).charpoly()
    else:
        M = multiplication_matrix(gb, std, ell)
        chi = chi_J
    d = len(rstd)
    index = {m: i for i, m in enumerate(rstd)}
    one = index[(0,) * nv]
    # basis 1, l, ..., l^(d-1) of the radical quotient, as columns on the standard monomials
    col = flint.fmpq_mat(d, 1, [int(j == one) for j in range(d)])
    powers = [col]
    for _ in range(d - 1):
        col = M * col
        powers.append(col)
    P = flint.fmpq_mat(d, d, [powers[j][i, 0] for i in range(d) for j in range(d)])
    targets = [_vector(radical, _lift(radical, {_unit(nv, i): 1}), index) for i in range(nvars)]
    R = P.solve(flint.fmpq_mat(d, nvars, [targets[k][i] for i in range(d) for k in range(nvars)]))
    rur = tuple(tuple(R[j, k] for j in range(d)) for k in range(nvars))
    factors = tuple((f, int(m)) for f, m in chi_J.factor_squarefree()[1])
    vanishing = []
    for r in rur:
        g = chi.gcd(flint.fmpq_poly(list(r)))
        vanishing.append((g, chi / g) if g.degree() > 0 and any(r) else None)
    return Representation(degree, _integer_poly(chi), rur, factors, tuple(vanishing))


def isolate(
    rep: Representation, bits: int = 128, target: float = 1e-30, nonzero: bool = False
) -> ExactSolutions:
    """The solutions of a representation in balls of relative radius <= target (step 4 of the module docstring)."""
    rur = [list(r) for r in rep.rur]
    factors = list(rep.factors)
    while True:
        with precision(bits):
            roots: list[tuple[flint.acb, int]] = rep.chi.complex_roots()  # type: ignore[assignment]
            points = []
            ok = True
            for theta, _ in roots:
                real = theta.imag == 0
                if not real and theta.imag.contains(0):
                    ok = False
                    break
                vals = [_horner(r, theta) for r in rur]
                if real:
                    vals = [flint.acb(v.real) for v in vals]
                for k, v in enumerate(vals):
                    pair = rep.vanishing[k] if rep.vanishing else None
                    if pair is not None and v.contains(0):
                        _, rest = pair
                        if not _horner(list(rest.coeffs()), theta).contains(0):
                            vals[k] = flint.acb(0)  # theta is a root of g: x_k = 0 exactly
                if _relative_width(vals) > target or (nonzero and any(v.contains(0) for v in vals)):
                    ok = False
                    break
                try:
                    mult = _multiplicity(factors, theta)
                except ArithmeticError:
                    ok = False
                    break
                points.append(ExactPoint(tuple(vals), mult, bool(real)))
        if ok:
            break
        bits *= 2
        if bits > 1 << 16:
            raise ArithmeticError("precision needed exceeds 65536 bits")
    return ExactSolutions(tuple(points), rep.degree, bits)


def _multiplicity(factors: list[tuple[flint.fmpq_poly, int]], theta: flint.acb) -> int:
    """The exponent of the square-free factor of chi_J that vanishes at theta (exactly one does)."""
    if len(factors) == 1:
        return int(factors[0][1])
    hits = [m for f, m in factors if _horner(list(flint.fmpq_poly(f).coeffs()), theta).contains(0)]
    if len(hits) != 1:
        raise ArithmeticError("multiplicity of a root not separated at this precision")
    return int(hits[0])
