"""A stratum divided by a sign group: invariant coordinates in which it has |H| times fewer solutions.

Let S be a zero pattern and N its nonzero coordinates. The caller names pairs (p, q) of coordinates
that a symmetry only ever negates together; on the stratum each pair with both members nonzero is
written x_q = r x_p with a ratio r, and x_p is a pivot (a pair with one nonzero member, or an unpaired
coordinate, is a pivot alone). Let H be the group of sign symmetries of the system that negate both
members of every pair, restricted to the pivots. Every equation is semi-invariant, so after the
substitution each of its terms is (pivot monomial) x (polynomial in r), and the quotient of two
terms' pivot monomials lies in the lattice L of H-invariant exponents. With a basis of L, the
monomials y = x^L are coordinates on the torus (C*)^N / H (H acts freely there: Hubert and Labahn,
Math. Comp. 85 (2016), for the general theory of such rational invariants): each equation divided by
one of its terms is a Laurent polynomial in (y, r), and the stratum's solutions are exactly the H-orbits
over the solutions of that system with y, r nonzero. The basis chosen below is read off the reduced
row echelon form over F2 of the invariant exponents modulo 2 (its rows, with -1 in the columns without
a pivot, so that they are ratios x_b / prod x_i, and 2 e_i for those columns), so the lift back to x
takes square roots of the squares x_i^2 only: |H| points per solution.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property, lru_cache
from itertools import product

import flint

from groebner.exact import ExactPoint
from groebner.system import Polynomial, System, saturated

F2Vector = tuple[int, ...]


def f2_rref(rows: Sequence[Sequence[int]], width: int) -> tuple[list[list[int]], list[int]]:
    """Reduced row echelon form over F2 and its pivot columns."""
    rows = [[v & 1 for v in r] for r in rows]
    pivots: list[int] = []
    rank = 0
    for col in range(width):
        hit = next((i for i in range(rank, len(rows)) if rows[i][col]), None)
        if hit is None:
            continue
        rows[rank], rows[hit] = rows[hit], rows[rank]
        for i in range(len(rows)):
            if i != rank and rows[i][col]:
                rows[i] = [a ^ b for a, b in zip(rows[i], rows[rank])]
        pivots.append(col)
        rank += 1
    return [list(r) for r in rows[:rank]], pivots


def f2_kernel(rows: Sequence[Sequence[int]], width: int) -> list[list[int]]:
    """A basis of {v in F2^width : r . v = 0 for every row r}.

    >>> f2_kernel([[1, 1, 0]], 3)
    [[1, 1, 0], [0, 0, 1]]
    """
    R, pivots = f2_rref(rows, width)
    basis = []
    for free in (j for j in range(width) if j not in pivots):
        v = [0] * width
        v[free] = 1
        for i, p in enumerate(pivots):
            if R[i][free]:
                v[p] = 1
        basis.append(v)
    return basis


def sign_symmetries(system: System, pairs: Sequence[tuple[int, int]] = ()) -> list[F2Vector]:
    """Generators (1 = negate) of every x -> s x mapping each equation to +-itself, negating each pair together.

    s is a symmetry iff all terms of each equation have the same parity s . m (mod 2): a linear
    condition over F2, so the group is the kernel of one F2 matrix.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> sign_symmetries(System.from_sympy([x**2 + y**2 - 1, x * y - 1], [x, y]))
    [(1, 1)]
    """
    n = system.nvars
    rows = []
    for f in system.equations:
        first = f.terms[0][0]
        for m, _ in f.terms[1:]:
            rows.append([(a - b) & 1 for a, b in zip(m, first)])
    for p, q in pairs:
        rows.append([int(i in (p, q)) for i in range(n)])
    return [tuple(v) for v in f2_kernel(rows, n)]


@dataclass(frozen=True)
class Quotient:
    """A stratum in invariant coordinates (y, r) plus t, and what is needed to lift its solutions back."""

    base: System
    """The quotient equations alone, in y, z, r."""
    layout: Layout
    nvars: int

    @cached_property
    def system(self) -> System:
        """The quotient equations and the saturation t prod(y, z, r) = 1 (variables y, z, r, then t): built when a
        stratum is solved, not when a kept one is looked up."""
        return saturated(self.base)

    @property
    def squares(self) -> tuple[int, ...]:
        """Indices of the squares z among the quotient's variables."""
        nb = len(self.layout.bound)
        return tuple(range(nb, nb + len(self.layout.free)))

    @property
    def order(self) -> int:
        """|H| on the stratum: the number of solutions over each solution of the quotient system."""
        return 1 << len(self.layout.free)


def quotient(
    system: System, zero: tuple[int, ...], pairs: Sequence[tuple[int, int]], group: Sequence[F2Vector]
) -> Quotient:
    """The stratum `zero` of the system in invariant coordinates of the pair-respecting sign group."""
    supports = tuple(tuple(m for m, _ in f.terms) for f in system.equations)
    plan = _plan(supports, system.nvars, zero, tuple(pairs), tuple(tuple(g) for g in group))
    eqs = []
    for rows in plan.equations:
        terms = []
        for key, sources in rows:
            c = sum((system.equations[e].terms[t][1] for e, t in sources), Fraction(0))
            if c:
                terms.append((key, c))
        if terms:
            eqs.append(Polynomial(tuple(terms)))
    base = System(plan.names, tuple(eqs))
    return Quotient(base=base, layout=plan, nvars=system.nvars)


@dataclass(frozen=True)
class Layout:
    """A stratum's invariant coordinates and where each term of a system with given supports goes in them: the
    coefficients play no part, so it is computed once per supports and stratum (`_plan`)."""

    names: tuple[str, ...]
    equations: tuple[tuple[tuple[tuple[int, ...], tuple[tuple[int, int], ...]], ...], ...]
    """Per quotient equation, its monomials in (y, z, r) in sorted order, each with its (equation, term) sources."""
    nonzero: tuple[int, ...]
    pivots: tuple[int, ...]
    partners: tuple[tuple[int, int, int], ...]
    """(q, index of its ratio among the ratios, pivot p): x_q = r x_p."""
    basis_rows: tuple[tuple[int, ...], ...]
    bound: tuple[int, ...]
    free: tuple[int, ...]


@lru_cache(maxsize=4096)
def _plan(
    supports: tuple[tuple[tuple[int, ...], ...], ...],
    n: int,
    zero: tuple[int, ...],
    pairs: tuple[tuple[int, int], ...],
    group: tuple[F2Vector, ...],
) -> Layout:
    """The quotient's monomial map for these supports (module docstring), computed once per supports and stratum."""
    zs = set(zero)
    nonzero = tuple(i for i in range(n) if i not in zs)
    pivot_of: dict[int, int] = {}
    ratio_of: dict[int, int] = {}
    partners: list[tuple[int, int, int]] = []
    for p, q in pairs:
        if p in zs and q in zs:
            continue
        if p not in zs and q not in zs:
            ratio_of[q] = len(partners)
            pivot_of[q] = p
            partners.append((q, len(partners), p))
    pivots = tuple(i for i in nonzero if i not in pivot_of)
    col = {p: j for j, p in enumerate(pivots)}
    k, nr = len(pivots), len(partners)
    H = [[g[p] for p in pivots] for g in group]
    W01, bound = f2_rref(f2_kernel(H, k), k)
    free = tuple(j for j in range(k) if j not in bound)
    # rows x_b / prod x_i rather than x_b prod x_i: the same classes mod 2, and ratios keep the degrees low
    W = [[-v if j in free else v for j, v in enumerate(row)] for row in W01]
    nb = len(bound)

    # the nonzero entries of each free column of W: a closure's basis has thousands of terms to rewrite
    column = {i: [(j, W[j][i]) for j in range(nb) if W[j][i]] for i in free}

    def coords(d: list[int]) -> list[int]:
        c = [d[b] for b in bound]
        rest = []
        for i in free:
            v = d[i] - sum(c[j] * w for j, w in column[i])
            if v % 2:
                raise ValueError("an equation is not semi-invariant under the sign group")
            rest.append(v // 2)
        return c + rest

    equations = []
    for e, monomials in enumerate(supports):
        terms = [(t, m) for t, m in enumerate(monomials) if not any(m[i] for i in zs)]
        if not terms:
            continue
        split = []
        for t, m in terms:
            ex, g = [0] * k, [0] * nr
            for i in nonzero:
                if m[i]:
                    if i in pivot_of:
                        ex[col[pivot_of[i]]] += m[i]
                        g[ratio_of[i]] += m[i]
                    else:
                        ex[col[i]] += m[i]
            split.append((ex, g, t))
        first = split[0][0]
        rewritten = [(coords([a - b for a, b in zip(ex, first)]) + g, t) for ex, g, t in split]
        low = [min(v[j] for v, _ in rewritten) for j in range(nb + len(free) + nr)]
        sources: dict[tuple[int, ...], list[tuple[int, int]]] = {}
        for v, t in rewritten:
            sources.setdefault(tuple(a - b for a, b in zip(v, low)), []).append((e, t))
        equations.append(tuple(sorted((key, tuple(src)) for key, src in sources.items())))
    names = (
        tuple(f"_y{j}" for j in range(nb))
        + tuple(f"_z{j}" for j in range(len(free)))
        + tuple(f"_r{j}" for j in range(nr))
    )
    return Layout(
        names=names,
        equations=tuple(equations),
        nonzero=nonzero,
        pivots=pivots,
        partners=tuple(partners),
        basis_rows=tuple(tuple(r) for r in W),
        bound=tuple(bound),
        free=free,
    )


def _sqrt(v: flint.acb) -> flint.acb:
    """A square root that stays tight near acb's branch cut (the negative real axis): sqrt(v) = i sqrt(-v) there."""
    if v.imag == 0 and v.real < 0:
        return flint.acb(0, (-v.real).sqrt())
    if v.real < 0:
        return (-v).sqrt() * flint.acb(0, 1)
    return v.sqrt()


def lift(Q: Quotient, point: ExactPoint) -> list[ExactPoint]:
    """The |H| solutions of the stratum over one solution (y, z, r) of the quotient system."""
    L = Q.layout
    nb, nf = len(L.bound), len(L.free)
    y, z, r = point.values[:nb], point.values[nb : nb + nf], point.values[nb + nf : nb + nf + len(L.partners)]
    roots = [_sqrt(v) for v in z]
    real = point.real and all(v.imag == 0 and v.real > 0 for v in z)
    out = []
    for signs in product((1, -1), repeat=nf):
        piv = [flint.acb(0)] * len(L.pivots)
        for i, s, root in zip(L.free, signs, roots):
            piv[i] = s * root
        for j, b in enumerate(L.bound):
            value = y[j]
            for i in L.free:
                e = L.basis_rows[j][i]
                if e:
                    value = value * piv[i] ** (-e)
            piv[b] = value
        x = [flint.acb(0)] * Q.nvars
        for p, v in zip(L.pivots, piv):
            x[p] = v
        for q, ri, p in L.partners:
            x[q] = r[ri] * x[p]
        if real:
            x = [flint.acb(v.real) for v in x]
        out.append(ExactPoint(tuple(x), point.multiplicity, real))
    return out


def invariant_coordinates(Q: Quotient, x: Sequence[flint.acb]) -> tuple[flint.acb, ...]:
    """(y, z, r) of a point x of the stratum, the inverse of `lift` up to H: y_j = x_b prod_i x_i^W_ji over the
    pivots, z = (free pivots)^2, r = x_q / x_p."""
    L = Q.layout
    piv = [x[p] for p in L.pivots]
    y = []
    for j, b in enumerate(L.bound):
        value = piv[b]
        for i in L.free:
            e = L.basis_rows[j][i]
            if e:
                value = value * piv[i] ** e
        y.append(value)
    z = [piv[i] ** 2 for i in L.free]
    r = [x[q] / x[p] for q, _, p in sorted(L.partners, key=lambda qrp: qrp[1])]
    return tuple(y) + tuple(z) + tuple(r)
