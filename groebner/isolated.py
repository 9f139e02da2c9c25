"""The isolated points of a positive-dimensional system, separated exactly from its families.

V(I) is split into closed pieces by factoring: if an element g = f_1^e_1 ... f_k^e_k of the reduced
basis factors, V(I) = V(I + f_1) u ... u V(I + f_k), and each piece is split again (Becker and
Weispfenning, Groebner Bases, sec. 8.7, "factorizing Groebner bases"). A piece is finite (its points
are candidates) or positive-dimensional (a family piece P). A candidate p of a finite piece J0 lies on
V(P) or not, decided by `located`: one generator of P excludes 0 on p's balls (not on it), or the exact
count of V(J0 + P) equals the number of candidates left (all on it). A candidate on no family piece is
an isolated point of V(I).

A candidate p on a family piece P is a family member when p lies on V(P : g^oo) for some g in J0: that
variety is the closure of V(P) minus V(g), and g(p) = 0, so p is a limit of other points of V(P) (CLO 4.4,
Theorem 10). Saturations are computed by Bayer's method: for a homogeneous ideal and degrevlex with w
the smallest variable, dividing each element of the reduced basis by the largest power of w dividing it
gives a basis of the saturation by w (CLO 8.4; Bayer's thesis, 1982); saturation by a polynomial g goes
through a new variable w = g, and inhomogeneous ideals through a homogenizing variable (saturation
commutes with dehomogenization). `closure` uses the same step to saturate a stratum by its nonzero
coordinates, which is the Zariski closure of the stratum.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint

from groebner.basis import GroebnerBasis, groebner_basis
from groebner.evaluate import ball_value
from groebner.exact import ExactPoint, NotZeroDimensional, solve_zero_dimensional
from groebner.system import Monomial, Polynomial, System, flint_context, integer_primitive, restricted

MAX_PIECES = 64
"""Factor splitting stops (and the stratum stays undecided) beyond this many pieces."""

IntTerms = dict[Monomial, int]


class TooManyPieces(ArithmeticError):
    """Factor splitting produced more pieces than MAX_PIECES."""


@dataclass(frozen=True)
class Piece:
    """A closed piece V(system) of the split; `basis` its reduced basis, `dimension` its Krull dimension."""

    system: System
    basis: GroebnerBasis
    dimension: int


@dataclass(frozen=True)
class Separation:
    """The candidates of a split system: points of its finite pieces that are not proven family members.

    `undecided[i]` is True when candidate i lies on a family piece but is not proven to be a member, or when
    `located` could not decide; False when it is proven to lie on no family piece (then it is isolated).
    `members` counts the distinct points of finite pieces proven to be family members (not candidates).
    """

    points: tuple[ExactPoint, ...]
    undecided: tuple[bool, ...]
    families: tuple[Piece, ...]
    members: int


def _polynomial(p: flint.fmpz_mpoly, n: int) -> Polynomial:
    return Polynomial.from_terms({tuple(m[:n]): Fraction(int(c)) for m, c in zip(p.monoms(), p.coeffs())})


def pieces(system: System) -> list[Piece]:
    """Closed pieces whose union is V(system), each finite or with no basis element that factors."""
    out: list[Piece] = []
    todo = [system]
    while todo:
        s = todo.pop()
        gb = groebner_basis(s)
        if gb.is_unit:
            continue
        dim = gb.dimension()
        factors = None
        if dim > 0:
            for g in gb.polys:
                _, fac = g.factor()
                if len(fac) > 1 or fac[0][1] > 1:
                    factors = [f for f, _ in fac]
                    break
        if factors is None:
            out.append(Piece(s, gb, dim))
        else:
            todo += [s.add(_polynomial(f, s.nvars)) for f in factors]
        if len(out) + len(todo) > MAX_PIECES:
            raise TooManyPieces(f"factor splitting gave more than {MAX_PIECES} pieces")
    return out


def saturate_by_variable(
    polys: Sequence[IntTerms], n: int, i: int, homogenizer_first: bool = False
) -> list[IntTerms]:
    """Generators of <polys> : x_i^oo in n variables, by Bayer's method (module docstring).

    Only x_i smallest in degrevlex matters to the method. The order is x_0 .. x_(n-1), the homogenizer, x_i; with
    `homogenizer_first`, the homogenizer, x_(n-1) .. x_0, x_i, which halves the time of a closure's step (on the
    family strata of (2, 1/2, -1/2, -2) saturated by one coordinate: 0.04-0.08 s against 0.09-0.19 s) and makes
    that of members (the new variable w = g) ten times longer on one stratum there.
    """
    hom = []
    for d in polys:
        deg = max(sum(m) for m in d)
        hom.append({m + (deg - sum(m),): c for m, c in d.items()})
    others = [j for j in range(n + 1) if j != i]  # the homogenizer is n
    order = ([n] + others[-2::-1] if homogenizer_first else others) + [i]
    ctx = flint_context(tuple(f"_v{j}" for j in order))
    gens = [ctx.from_dict({tuple(m[j] for j in order): c for m, c in d.items()}) for d in hom]
    out = []
    for g in flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive().autoreduction():
        if g.is_zero():
            continue
        monoms = g.monoms()
        low = min(m[-1] for m in monoms)
        terms: IntTerms = {}
        for m, c in zip(monoms, g.coeffs()):
            full = [0] * (n + 1)
            for pos, j in enumerate(order):
                full[j] = m[pos]
            full[i] -= low
            key = tuple(full[:n])  # the homogenizer set to 1
            terms[key] = terms.get(key, 0) + int(c)
        terms = {m: c for m, c in terms.items() if c}
        if terms:
            out.append(terms)
    return out


def saturation(
    polys: Sequence[IntTerms], n: int, variables: Sequence[int], homogenizer_first: bool = False
) -> list[IntTerms]:
    """<polys> : (prod of the given variables)^oo, one variable at a time (saturate_by_variable)."""
    out = list(polys)
    for i in variables:
        out = saturate_by_variable(out, n, i, homogenizer_first)
    return out


def _int_terms(f: Polynomial) -> IntTerms:
    return dict(integer_primitive(f))


def _from_int(d: IntTerms) -> Polynomial:
    return Polynomial.from_terms({m: Fraction(c) for m, c in d.items()})


def excluded(values: Sequence[flint.acb], equations: Sequence[Polynomial]) -> bool:
    """True when some equation's value on the balls excludes 0: the point is proven off their zero set."""
    return any(not ball_value(f, values, flint.acb(0)).contains(0) for f in equations)


def located(
    base: System, points: Sequence[ExactPoint], other: System, rng: random.Random
) -> list[bool | None]:
    """For every point of V(base) (all of its distinct points, in `points`), whether it lies on V(other).

    False when one of other's equations excludes 0 on the point's balls; for the rest, V(base + other) is a
    subset of V(base) solved exactly: if it has as many distinct points as are left, all lie on V(other)
    (none if it has none); otherwise the rest stay None.
    """
    out: list[bool | None] = [False if excluded(p.values, other.equations) else None for p in points]
    left = [i for i, v in enumerate(out) if v is None]
    if not left:
        return out
    both = System(base.variables, base.equations + other.equations)
    common = len(solve_zero_dimensional(both, rng=rng).points)
    if common == len(left) or common == 0:
        for i in left:
            out[i] = common > 0
    return out


def members(J0: System, points: Sequence[ExactPoint], P: System, rng: random.Random) -> list[bool]:
    """Which points of V(J0) (all of them) are proven to lie on V(P : g^oo) for g in J0: family members of P."""
    n = J0.nvars
    gb = groebner_basis(J0)
    combo: IntTerms = {}
    for p in gb.polys:
        lam = rng.randint(1, 1 << 10)
        for m, c in zip(p.monoms(), p.coeffs()):
            combo[tuple(m[:n])] = combo.get(tuple(m[:n]), 0) + lam * int(c)
    g = {m: c for m, c in combo.items() if c}
    if not g:
        return [False] * len(points)
    w_minus_g = {**{m + (0,): -c for m, c in g.items()}, (0,) * n + (1,): 1}
    lifted = [{m + (0,): c for m, c in _int_terms(f).items()} for f in P.equations] + [w_minus_g]
    K = saturate_by_variable(lifted, n + 1, n)
    names = J0.variables + ("_w",)
    base = System(names, tuple(Polynomial(tuple((m + (0,), c) for m, c in f.terms)) for f in J0.equations))
    base = base.add(_from_int(w_minus_g))
    g_poly = _from_int(g)
    extended = [
        ExactPoint(p.values + (ball_value(g_poly, p.values, flint.acb(0)),), p.multiplicity, p.real)
        for p in points
    ]
    on = located(base, extended, System(names, tuple(_from_int(k) for k in K)), rng)
    return [v is True for v in on]


def separate(system: System, rng: random.Random, nonzero: bool = False) -> Separation:
    """The candidates of V(system) (all coordinates) and its family pieces; see the module docstring.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> sep = separate(System.from_sympy([x * y, y * (y - x - 1)], [x, y]), random.Random(1))
    >>> [[str(v) for v in p.values] for p in sep.points], sep.members  # (0, 0) lies on the line y = 0
    ([['0', '[1.00000000000000 +/- 3e-20]']], 1)


    `nonzero`: the caller knows no coordinate vanishes on V(system) (a saturated stratum); the candidates'
    balls are then refined until they exclude 0.
    """
    split = pieces(system)
    families = tuple(p for p in split if p.dimension > 0)
    points: list[ExactPoint] = []
    undecided: list[bool] = []
    earlier: list[System] = []
    n_members = 0
    for piece in (p for p in split if p.dimension == 0):
        found = list(solve_zero_dimensional(piece.system, rng=rng, nonzero=nonzero).points)
        fresh = [True] * len(found)
        for before in earlier:  # drop points already found on an earlier piece
            same = located(piece.system, found, before, rng)
            if any(v is None for v in same):
                raise NotZeroDimensional("coinciding points of two pieces not decided", 0)
            fresh = [f and not s for f, s in zip(fresh, same)]
        earlier.append(piece.system)
        doubt = [False] * len(found)
        member = [False] * len(found)
        for P in families:
            on = located(piece.system, found, P.system, rng)  # all of V(piece): the exact count is sound
            if not any(v is not False for v, f in zip(on, fresh) if f):
                continue
            proven = members(piece.system, found, P.system, rng)
            for i, v in enumerate(on):
                if v is True and proven[i]:
                    member[i] = True
                elif v is not False:
                    doubt[i] = True
        for p, f, d, m in zip(found, fresh, doubt, member):
            if not f:
                continue
            if m:
                n_members += 1
            else:
                points.append(p)
                undecided.append(d)
    return Separation(tuple(points), tuple(undecided), families, n_members)


def closure(
    system: System, zero: tuple[int, ...], near: tuple[int, ...] | None = None
) -> tuple[Polynomial, ...]:
    """Equations of the Zariski closure of the stratum `zero` of V(system), in all of its variables; with `near`,
    of the closure of V(system, x_S = 0) minus the hyperplanes x_j = 0 for j in `near` only (which holds it).

    The stratum is V(system, x_S = 0) minus the hyperplanes x_j = 0 (j not in S): its closure is cut out by
    x_S and the stratum's equations saturated by every nonzero coordinate (CLO 4.4, Theorem 10); with `near`,
    saturated by those coordinates only (groebner.families tests points with x_near = 0 on it).
    """
    n = system.nvars
    zs = set(zero)
    keep = [i for i in range(n) if i not in zs]
    by = range(len(keep)) if near is None else [keep.index(i) for i in near]
    polys = [_int_terms(g) for g in (restricted(f, zero, keep) for f in system.equations) if not g.is_zero]
    out = []
    for d in saturation(polys, len(keep), by, homogenizer_first=True):
        terms = {}
        for m, c in d.items():
            full = [0] * n
            for i, e in zip(keep, m):
                full[i] = e
            terms[tuple(full)] = Fraction(c)
        out.append(Polynomial.from_terms(terms))
    unit = [tuple(int(j == i) for j in range(n)) for i in sorted(zs)]
    return tuple(out) + tuple(Polynomial.from_terms({m: Fraction(1)}) for m in unit)
