"""The isolated points of a positive-dimensional system, separated exactly from its families.

V(I) is split into closed pieces by factoring: if an element g = f_1^e_1 ... f_k^e_k of the reduced
basis factors, V(I) = V(I + f_1) u ... u V(I + f_k), and each piece is split again (Becker and
Weispfenning, Groebner Bases, sec. 8.7, "factorizing Groebner bases"). A piece is finite (its points
are candidates) or positive-dimensional (a family piece P). A family piece none of whose basis elements
factors can still hide isolated points (a curve and a point off it): groebner.equidimensional splits off
a rest that holds them all, split again here, or leaves the piece whole past its limits (then the
separation says so: `Separation.hidden`). A candidate p of a finite piece J0 lies on
V(P) or not, decided by `located`: one generator of P excludes 0 on p's balls (not on it), or the exact
count of V(J0 + P) equals the number of candidates left (all on it). A candidate on no family piece is
an isolated point of V(I).

A candidate p on a family piece P is a family member when p lies on V(P : g^oo) for some g in J0: that
variety is the closure of V(P) minus V(g), and g(p) = 0, so p is a limit of other points of V(P) (CLO 4.4,
Theorem 10). Saturations are computed by Bayer's method (groebner.saturation): for a homogeneous ideal and degrevlex with w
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
from groebner.equidimensional import NotPure, Split, pure_part, split_top
from groebner.evaluate import ball_value
from groebner.exact import ExactPoint, NotZeroDimensional, solve_zero_dimensional
from groebner.saturation import IntTerms, saturate_through_new_variable, saturation, with_new_variable
from groebner.system import Polynomial, System, integer_primitive, restricted

MAX_PIECES = 64
"""Factor splitting stops (and the stratum stays undecided) beyond this many pieces."""


class TooManyPieces(ArithmeticError):
    """Factor splitting produced more pieces than MAX_PIECES."""


@dataclass(frozen=True)
class Piece:
    """A closed piece V(system) of the split; `basis` its reduced basis, `dimension` its Krull dimension. A
    positive-dimensional piece has its `split` (groebner.equidimensional): parts of pure dimension, and a rest
    split apart as pieces of its own; when the split is `pure`, each point of V(system) lies on a
    positive-dimensional family. None when the split was not found within its limits: the piece may hide
    isolated points."""

    system: System
    basis: GroebnerBasis
    dimension: int
    split: Split | None = None


@dataclass(frozen=True)
class Separation:
    """The candidates of a split system: points of its finite pieces that are not proven family members.

    `undecided[i]` is True when candidate i lies on a family piece but is not proven to be a member, or when
    `located` could not decide; False when it is proven to lie on no family piece (then it is isolated).
    `members` counts the distinct points of finite pieces proven to be family members (not candidates).
    The candidates are every isolated point of V(system) unless some family piece was left unsplit (`hidden`).
    """

    points: tuple[ExactPoint, ...]
    undecided: tuple[bool, ...]
    families: tuple[Piece, ...]
    members: int

    @property
    def hidden(self) -> bool:
        """True when a family piece was not split within its limits (Piece.split None): it may hide isolated
        points, which are then not among the candidates."""
        return any(p.split is None for p in self.families)


def _polynomial(p: flint.fmpz_mpoly, n: int) -> Polynomial:
    return Polynomial.from_terms({tuple(m[:n]): Fraction(int(c)) for m, c in zip(p.monoms(), p.coeffs())})


def pieces(system: System) -> list[Piece]:
    """Closed pieces whose union is V(system), each finite or with no basis element that factors; every isolated
    point of V(system) lies on a finite piece (a positive-dimensional one gives its rest, groebner.equidimensional)."""
    out: list[Piece] = []
    todo: list[tuple[System, GroebnerBasis | None]] = [(system, None)]
    while todo:
        s, known = todo.pop()
        gb = known or groebner_basis(s)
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
        if factors is None and dim > 0:
            # no factor to split by, yet V(s) may hold isolated points: its pure part kept as the family piece,
            # the rest (which holds every isolated point) split again (groebner.equidimensional)
            try:
                split = split_top(s, gb)
            except NotPure:  # kept whole: isolated points hidden in it are not split off (Separation.hidden)
                out.append(Piece(s, gb, dim))
                continue
            out.append(Piece(s, gb, dim, split))
            todo += split.rest
        elif factors is None:
            out.append(Piece(s, gb, dim))
        else:
            todo += [(s.add(_polynomial(f, s.nvars)), None) for f in factors]
        if len(out) + len(todo) > MAX_PIECES:
            raise TooManyPieces(f"factor splitting gave more than {MAX_PIECES} pieces")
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
    w_minus_g = with_new_variable(g, n)
    K = saturate_through_new_variable([_int_terms(f) for f in P.equations], n, g)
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


def on_pure_parts(
    J0: System,
    points: Sequence[ExactPoint],
    P: System,
    split: Split,
    on: list[bool | None],
    proven: list[bool],
    rng: random.Random,
) -> tuple[list[bool | None], list[bool]]:
    """`on` and `proven` (points of V(J0) on V(P), proven members) with the points of V(P) not yet proven members
    decided by P's parts of pure dimension, V(P : h_U^oo) for each U of the split: a point on one is a member; a
    point on none lies on V(split.rest) (groebner.equidimensional), whose pieces decide it, so it is taken off
    V(P) here. A part whose test is undecided leaves its points on V(P), unproven (in doubt)."""
    on, proven = list(on), list(proven)
    off = [v is not False and not m for v, m in zip(on, proven)]  # off every part tried so far
    for factors in split.leading:
        if not any(o and not m for o, m in zip(off, proven)):
            break
        pure = located(J0, points, pure_part(P, factors), rng)
        proven = [m or (o and u is True) for m, o, u in zip(proven, off, pure)]
        off = [o and u is False for o, u in zip(off, pure)]
    return [False if o and not m else v for v, o, m in zip(on, off, proven)], proven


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
            if P.split is not None and P.split.pure:
                proven = [True] * len(found)  # every point of V(P) lies on a positive-dimensional component
            elif P.split is not None:
                # V(P) is its parts of pure dimension and its rest, which is split as pieces of its own
                none = [False] * len(found)
                on, proven = on_pure_parts(piece.system, found, P.system, P.split, on, none, rng)
                if any(v is not False and not m for v, m in zip(on, proven)):  # a part's test undecided
                    proven = [m or b for m, b in zip(proven, members(piece.system, found, P.system, rng))]
            else:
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
