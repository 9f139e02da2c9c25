"""Solutions split by zero pattern: V(I) is the disjoint union over S of the solutions with exactly x_S = 0.

Every solution has one zero set S, so V(I) = disjoint union of V_S, V_S = V(I + <x_S>) minus
{prod_{j not in S} x_j = 0} (Huber and Sturmfels 1997 split root counts the same way). A pattern
whose substituted system has an equation with a single term (a nonzero monomial in the nonzero
coordinates, or a nonzero constant) is empty at once; every other one is solved exactly as the
zero-dimensional ideal J_S = I|_{x_S = 0} + <t prod x_N - 1> (Rabinowitsch, CLO 4.4), written in
the invariant coordinates of a sign group (groebner.quotient), which divides its number of solutions
by the group's order. The union of exactly solved strata is complete by construction: no genericity
assumption is involved.
"""

from __future__ import annotations

import random
import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import TypeVar

import flint

from groebner.basis import groebner_basis, unit_within
from groebner.certify import CertifiedPoint, from_ball
from groebner.exact import ExactPoint, NotZeroDimensional, precision, representation, solve_zero_dimensional
from groebner.isolated import TooManyPieces, separate
from groebner.linear import (
    AffineBlock,
    Elimination,
    affine_block,
    affine_variables,
    cramer_rows,
    eliminate_rows,
    from_mpoly_in,
    substitute_back,
)
from groebner.quotient import F2Vector, Quotient, lift, quotient, sign_symmetries
from groebner.symmetry import Permutation
from groebner.system import Polynomial, System, restricted, saturated

WORKING_BITS = 256
"""Precision of the ball arithmetic that lifts exact solutions (square roots, the eliminated squares)."""


def zero_patterns(system: System) -> Iterator[tuple[int, ...]]:
    """Every zero set S not excluded by a one-term equation, largest first (each is a candidate stratum).

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> list(zero_patterns(System.from_sympy([x * y, x + y - 1], [x, y])))  # x y excludes (), x + y - 1 (0, 1)
    [(0,), (1,)]
    """
    supports = tuple(
        tuple(sum(1 << i for i, e in enumerate(m) if e) for m, _ in f.terms) for f in system.equations
    )
    yield from _patterns(system.nvars, supports)


@lru_cache(maxsize=64)
def _patterns(n: int, supports: tuple[tuple[int, ...], ...]) -> tuple[tuple[int, ...], ...]:
    """The candidate zero sets of a system with these term supports (bit masks of the variables in each term).

    Variables are decided one at a time (zero or not); a branch is cut as soon as some equation has
    exactly one term that can still survive and all its variables are decided nonzero.
    """
    out = []

    def alive(zero: int, decided: int) -> bool:
        for sup in supports:
            surviving = [s for s in sup if not s & zero]
            if len(surviving) == 1 and surviving[0] & ~decided == 0:
                return False
            if not surviving:
                continue
        return True

    def walk(i: int, zero: int) -> None:
        decided = (1 << i) - 1
        if not alive(zero, decided):
            return
        if i == n:
            out.append(zero)
            return
        walk(i + 1, zero)
        walk(i + 1, zero | (1 << i))

    walk(0, 0)
    out.sort(key=lambda m: (-bin(m).count("1"), m))
    return tuple(tuple(i for i in range(n) if (m >> i) & 1) for m in out)


def stratum_system(system: System, zero: tuple[int, ...]) -> System:
    """J_S in the nonzero coordinates x_N and t: the system at x_S = 0 and t prod x_N = 1."""
    keep = [i for i in range(system.nvars) if i not in zero]
    eqs = [g for g in (restricted(f, zero, keep) for f in system.equations) if not g.is_zero]
    return saturated(System(tuple(system.variables[i] for i in keep), tuple(eqs)))


@dataclass(frozen=True)
class Stratum:
    """The solutions with exactly the coordinates `zero` equal to 0.

    A finite stratum (dimension 0) lists all its points and its degree. A stratum with a family
    (dimension > 0, degree None) lists the candidates for isolated points that `groebner.isolated` separated
    from its family pieces; `undecided[i]` marks a candidate that may lie on one, and `separated` is False
    when the split itself failed (then no candidate is known).
    """

    zero: tuple[int, ...]
    points: tuple[ExactPoint, ...]
    degree: int | None
    dimension: int = 0
    undecided: tuple[bool, ...] = ()
    separated: bool = True
    boxes: tuple[CertifiedPoint, ...] | None = None
    """The points' certified boxes (from_ball), when known: kept with a finite stratum."""
    hidden: bool = False


def quotient_points(
    Q: Quotient, rng: random.Random, target: float = 1e-30
) -> tuple[list[ExactPoint], int] | int:
    """The solutions of the quotient system (in y, z, r) and its degree (its dimension if not finite); squares z
    eliminated where they occur affinely."""
    return _points_by_rows(Q, *_elimination(Q, rng), target)


def _elimination(Q: Quotient, rng: random.Random) -> tuple[AffineBlock | None, tuple[int, ...] | None]:
    """The affine block of the squares and the rows Cramer's rule takes: the only random choice in solving a stratum
    (everything after it is a function of the quotient system, these rows and the target)."""
    block = affine_block(Q.base, affine_variables(Q.base.equations, Q.squares))
    return block, None if block is None else cramer_rows(block, rng)


def _points_by_rows(
    Q: Quotient, block: AffineBlock | None, rows: tuple[int, ...] | None, target: float
) -> tuple[list[ExactPoint], int] | int:
    """quotient_points once the rows are chosen (none: no elimination)."""
    base = Q.base
    if block is None or rows is None:
        return _plain(Q, target)
    E = eliminate_rows(base, block, rows)
    try:
        substituted = _substituted(E, base.nvars, target)
        if substituted is None:
            return _plain(Q, target)
        points, degree = substituted
        earlier: list[Polynomial] = []
        for phi in E.factors:
            f = from_mpoly_in(phi, E.keep, base.nvars)
            if not inconsistent(base.add(f)):
                sol = solve_zero_dimensional(
                    saturated(base, [f], earlier), nvars=base.nvars, nonzero=True, target=target
                )
                points += list(sol.points)
                degree += sol.degree
            earlier.append(f)
    except NotZeroDimensional:
        return _plain(Q, target)
    return points, degree


def _substituted(E: Elimination, n: int, target: float) -> tuple[list[ExactPoint], int] | None:
    """The eliminated system's points with z = A_0(w)^-1 b_0(w) substituted back and proven nonzero, and their degree;
    None when that is not decided (A_0(w) not proven invertible, or a z_i whose ball holds 0) at the precision of
    `target` squared REFINEMENTS times, where only the route without elimination decides (a z_i exactly 0)."""
    for _ in range(REFINEMENTS + 1):
        main = solve_zero_dimensional(E.system, nvars=len(E.keep), nonzero=True, target=target)
        backs = [_back(E, n, p, main.bits) for p in main.points]
        if all(b is not None for b in backs):
            points = [q for b in backs if b is not None for q in b]
            return points, sum(q.multiplicity for q in points)
        target *= target
    return None


REFINEMENTS = 3
"""How often an eliminated system's points are refined (their target squared: 1e-60, 1e-120, 1e-240) when ball
arithmetic loses z or A_0(w)'s invertibility to cancellation: w of 20-digit rationals near a bifurcation gives
|z| ~ 1e19 and radii ~ 1e4 at 1e-30, and the route without elimination took 2.2 s there where refining takes ms.
The representation is kept (groebner.exact), so a refinement costs only the roots' isolation."""


def _back(E: Elimination, n: int, p: ExactPoint, bits: int) -> tuple[ExactPoint, ...] | None:
    """One point of the eliminated system with its z substituted back: (point,) with z proven nonzero, () with a z
    exactly 0 (outside the stratum), None when not decided."""
    with precision(max(WORKING_BITS, 2 * bits)):
        values = substitute_back(E, list(p.values), n)
    if values is None:
        return None
    z = [values[i] for i in E.eliminated if values[i].contains(0)]
    if z:
        return () if all(v.real == 0 and v.imag == 0 for v in z) else None
    if p.real:
        values = [flint.acb(v.real) for v in values]
    return (ExactPoint(tuple(values), p.multiplicity, p.real),)


def inconsistent(system: System) -> bool:
    """True when 1 is in the ideal of the equations: they have no common solution, zero or not.

    A singular case Delta = 0 of an elimination is the quotient system with phi = 0 added and saturated by t prod
    (coordinates) prod (earlier factors); its ideal contains the one of base + phi, so 1 in the smaller ideal proves
    the case empty, and its basis is cheaper (no t, no product of all the coordinates: about 20 % at the atlas'
    points, where every singular case is empty).

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> inconsistent(System.from_sympy([x * y - 1, x], [x, y])), inconsistent(System.from_sympy([x * y - 1], [x, y]))
    (True, False)
    """
    return groebner_basis(system).is_unit


def _plain(Q: Quotient, target: float = 1e-30) -> tuple[list[ExactPoint], int] | int:
    """The quotient system on the torus (`on_torus`), without elimination; its dimension if not finite."""
    try:
        sol = solve_zero_dimensional(on_torus(Q.base), nvars=Q.base.nvars, nonzero=True, target=target)
    except NotZeroDimensional as exc:
        return exc.dimension
    return list(sol.points), sol.degree


NONZERO_TRIAL = (60, 30, 300)
"""Limits of the Buchberger run that proves a coordinate nonzero on V(base) (basis length, polynomial length,
coefficient bits): on the torus stratum of a mirrored point, (2, 1/2, -1/2, -2), they prove 6 of its 12 quotient
coordinates nonzero in 3 ms each, as a complete basis does."""


@lru_cache(maxsize=256)
def on_torus(base: System) -> System:
    """base and t prod x_j = 1 over the coordinates x_j not proven nonzero on V(base): the ideal of saturated(base).

    Where 1 is in base + <x_j>, x_j is a unit modulo base, so base : x_j^oo = base and the coordinate needs no
    saturation (CLO 4.4): Q[x, t] / this ideal is Q[x] / base localised at the same product. The product's degree
    drives the basis: on the torus stratum of (2, 1/2, -1/2, -2), a family of dimension 2, 0.35 s against 2.0 s.
    Each proof is a short Buchberger run (NONZERO_TRIAL): a coordinate it does not prove nonzero is kept, which is
    sound either way.
    """
    n = base.nvars
    unit = [tuple(int(j == i) for j in range(n)) for i in range(n)]
    free = [
        i
        for i in range(n)
        if not unit_within(base.add(Polynomial.from_terms({unit[i]: Fraction(1)})), NONZERO_TRIAL)
    ]
    product = tuple(int(j in free) for j in range(n)) + (1,)
    t_sat = Polynomial.from_terms({product: Fraction(1), (0,) * (n + 1): Fraction(-1)})
    return base.with_variable("_t").add(t_sat)


def _bits_of(p: ExactPoint) -> int:
    """Enough precision to keep a point's balls as tight as they are: twice the bits of its tightest radius."""
    import math

    worst = 0.0
    for v in p.values:
        for part in (v.real, v.imag):
            rad = float(part.rad())
            if rad > 0:
                worst = max(worst, -math.log2(rad))
    return int(2 * worst) + 64


def solve_stratum(
    system: System,
    zero: tuple[int, ...],
    rng: random.Random,
    pairs: Sequence[tuple[int, int]] = (),
    group: Sequence[F2Vector] = (),
    target: float = 1e-30,
) -> Stratum:
    """The points of one stratum, exactly: its quotient system solved, each solution lifted to its orbit."""
    Q = quotient(system, zero, pairs, group)
    stratum = _Key(Q.base, Q.layout, Q.nvars, zero)
    block, rows = _eliminated(stratum, Q, rng)
    key = _Key(stratum, rows, target, flint.ctx.prec)
    found = _kept(key, lambda: _finite(Q, zero, block, rows, target))
    if isinstance(found, int):
        return _family_stratum(Q, zero, found, rng)
    points, degree, boxes = found
    return Stratum(zero, points, degree, boxes=boxes)


class _Key:
    """A key of the kept strata whose hash is computed once: hashing the exact quotient system (its Fractions) is what
    a lookup costs, and each lookup hashes its key more than once."""

    __slots__ = ("parts", "_hash")

    def __init__(self, *parts: object) -> None:
        self.parts = parts
        self._hash = hash(parts)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Key) and self._hash == other._hash and self.parts == other.parts


def _eliminated(
    stratum: _Key, Q: Quotient, rng: random.Random
) -> tuple[AffineBlock | None, tuple[int, ...] | None]:
    """_elimination(Q, rng), or what it gave before for the same quotient system and the same state of rng, which is
    then left as that call left it: the rows and every later random choice are those a fresh elimination gives. The
    states are interned (at a generic point each stratum meets the same state, point after point)."""

    def fresh() -> tuple[AffineBlock | None, tuple[int, ...] | None, tuple]:
        block, rows = _elimination(Q, rng)
        return block, rows, _state(rng)

    block, rows, after = _recalled(_ELIMINATIONS, (stratum, _state(rng)), fresh)
    rng.setstate(after)
    return block, rows


def _state(rng: random.Random) -> tuple:
    """rng's state, the same tuple as for an equal state met before (interning only saves memory)."""
    state = rng.getstate()
    with _KEPT_LOCK:
        if len(_STATES) > 4 * KEPT_STRATA:
            _STATES.clear()
        return _STATES.setdefault(state, state)


def _finite(
    Q: Quotient, zero: tuple[int, ...], block: AffineBlock | None, rows: tuple[int, ...] | None, target: float
) -> Found:
    """A stratum once its elimination's rows are chosen: its points (the quotient's lifted), degree and the points'
    certified boxes (groebner.certify.from_ball); the dimension if it is not finite. Empty when a short Buchberger
    run on the saturated quotient system finds 1 in its ideal (EMPTY_TRIAL), unless that run found none the last time
    this stratum was solved (_TRIAL_FAILED)."""
    kind = (zero, Q.layout, Q.base.variables)
    if not _TRIAL_FAILED.get(kind) and unit_within(Q.system, EMPTY_TRIAL):
        return (), 0, ()
    found = _points_by_rows(Q, block, rows, target)
    if len(_TRIAL_FAILED) > KEPT_STRATA:
        _TRIAL_FAILED.clear()
    _TRIAL_FAILED[kind] = isinstance(found, int) or bool(found[0])  # solutions: no trial next time
    if isinstance(found, int):
        return found
    qpoints, degree = found
    points = _lifted(Q, qpoints)
    boxes = tuple(from_ball(p.values, zero, p.real, p.multiplicity) for p in points)
    return points, degree * Q.order, boxes


EMPTY_TRIAL = (60, 30, 300)
"""Limits of the first, short Buchberger run on a stratum's saturated quotient system (basis length, polynomial
length, coefficient bits): within them the strata that are empty at a generic two-body point without an eliminant
(groebner.parametric) find 1 in their ideal, at 0.3-2.4 ms each instead of 3-8 ms for the elimination route, its
eliminated system and its singular cases; a stratum with solutions stops at the limits after 1-3 ms. On the strata a
sweep in m1, n1 solves afresh that saves 20-30 ms a point (five points). Basis length 40 or 50 lets some empty strata
through; (60, 200, 1000) saves a little less there, and whole points do not tell the two apart (4 interleaved pairs)."""

_TRIAL_FAILED: dict[tuple, bool] = {}
"""Strata (zero pattern, lift layout, variables) whose last EMPTY_TRIAL found no 1 and that then had solutions: the
next one of the same kind goes to the elimination route at once. At a sweep's next point a stratum with solutions
has them again, and its trial costs 0.1-5 ms for nothing (15 ms a two-body point, about 7 %); one found empty on
the elimination route is tried again next time. Only the route depends on it, never the answer: an empty stratum
gives no points and degree 0 on either route."""

KEPT_STRATA = 2048
"""Finite strata kept per process, by their exact quotient system: an atlas meets the same one again wherever the
parameters it depends on repeat (a stratum with a22 = a32 = 0 does not see n1, so a sweep over (m1, n1) solves it once
per value of m1)."""

Found = tuple[tuple[ExactPoint, ...], int, tuple[CertifiedPoint, ...]] | int
"""A finite stratum's points, degree and boxes, or the dimension of one that is not finite."""

_KEPT: OrderedDict[_Key, Found] = OrderedDict()
_KEPT_LOCK = threading.Lock()
_ELIMINATIONS: OrderedDict[tuple[_Key, tuple], tuple[AffineBlock | None, tuple[int, ...] | None, tuple]] = (
    OrderedDict()
)
_STATES: dict[tuple, tuple] = {}
V = TypeVar("V")


def forget() -> None:
    """Drop every kept stratum, elimination, trial outcome and kept representation: the next solve is a fresh one
    (for benchmarks that time a first solve, and tests)."""
    with _KEPT_LOCK:
        _KEPT.clear()
        _ELIMINATIONS.clear()
        _STATES.clear()
        _TRIAL_FAILED.clear()
    representation.cache_clear()
    groebner_basis.cache_clear()
    on_torus.cache_clear()


def _kept(key: _Key, solve: Callable[[], Found]) -> Found:
    """solve(), or what it returned for the same key before (the KEPT_STRATA latest keys, least recently used
    dropped). The key must determine the answer: here the quotient system (exact coefficients and the lift's
    layout), the rows, the target and FLINT's precision, every input of the deterministic rest of a stratum's solve.
    The stratum's points are kept lifted, with their certified boxes: a hit then costs a dictionary lookup (keeping the
    quotient's points alone and lifting them again, as before, cost 12 % of an atlas point; with all 2048 entries held
    a worker process's resident memory is about 250 MB against 130 MB)."""
    return _recalled(_KEPT, key, solve)


def _recalled(kept: OrderedDict, key: Hashable, compute: Callable[[], V]) -> V:
    """compute(), or what it returned for the same key before: `kept` holds the KEPT_STRATA latest keys, the least
    recently used dropped first."""
    with _KEPT_LOCK:
        if key in kept:
            kept.move_to_end(key)
            return kept[key]
    value = compute()
    with _KEPT_LOCK:
        kept[key] = value
        while len(kept) > KEPT_STRATA:
            kept.popitem(last=False)
    return value


def _lifted(Q: Quotient, qpoints: Sequence[ExactPoint]) -> tuple[ExactPoint, ...]:
    """Every solution of the stratum over the given solutions of its quotient system (|H| over each)."""
    with precision(max(WORKING_BITS, *(_bits_of(p) for p in qpoints)) if qpoints else WORKING_BITS):
        return tuple(p for pt in qpoints for p in lift(Q, pt))


def _family_stratum(Q: Quotient, zero: tuple[int, ...], dimension: int, rng: random.Random) -> Stratum:
    """A stratum with a family: its isolated candidates separated from the family pieces (groebner.isolated)."""
    try:
        sep = separate(on_torus(Q.base), rng, nonzero=True)
    except (TooManyPieces, NotZeroDimensional, ArithmeticError):
        return Stratum(zero, (), None, dimension, separated=False)
    n = Q.base.nvars
    qpoints = [ExactPoint(p.values[:n], p.multiplicity, p.real) for p in sep.points]
    undecided = tuple(u for u in sep.undecided for _ in range(Q.order))
    return Stratum(zero, _lifted(Q, qpoints), None, dimension, undecided, hidden=sep.hidden)


def solve_by_strata(
    system: System,
    pairs: Sequence[tuple[int, int]] = (),
    rng: random.Random | None = None,
    progress: Callable[[float], None] | None = None,
    proven_empty: frozenset[tuple[int, ...]] = frozenset(),
    permutations: Sequence[Permutation] = (),
) -> list[Stratum]:
    """Every nonempty stratum of the system, each solved exactly (or marked not finite); the patterns in
    `proven_empty` (proven empty by the caller, e.g. groebner.parametric) are passed over. `permutations` are
    verified symmetries of the system that rename its coordinates (groebner.symmetry.is_permutation_symmetry): a
    stratum that one maps an earlier stratum onto is that stratum renamed (`renamed`), not solved again.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> [(s.zero, len(s.points)) for s in solve_by_strata(System.from_sympy([x * y, x + y - 1], [x, y]))]
    [((0,), 1), ((1,), 1)]
    >>> [(s.zero, len(s.points)) for s in solve_by_strata(System.from_sympy([x * y, x + y - 1], [x, y]), permutations=[(1, 0)])]
    [((0,), 1), ((1,), 1)]
    """
    rng = rng or random.Random(20261214)
    progress = progress or (lambda f: None)
    group = sign_symmetries(system, pairs)
    patterns = list(zero_patterns(system))
    inverses = [tuple(sorted(range(len(perm)), key=lambda j: perm[j])) for perm in permutations]
    met: dict[tuple[int, ...], Stratum | None] = {}  # every pattern so far: its stratum, None when empty
    for k, zero in enumerate(patterns):
        source = next(
            (
                (perm, z)
                for perm, inv in zip(permutations, inverses)
                if (z := renamed_pattern(zero, inv)) in met
            ),
            None,
        )
        if source is not None:
            perm, z = source
            before = met[z]
            met[zero] = None if before is None else renamed(before, perm)
        elif zero in proven_empty:
            met[zero] = None
        else:
            st = solve_stratum(system, zero, rng, pairs, group)
            met[zero] = st if st.dimension > 0 or st.points else None
        progress((k + 1) / len(patterns))
    return [st for st in met.values() if st is not None]


def renamed_pattern(zero: tuple[int, ...], perm: Permutation) -> tuple[int, ...]:
    """The zero pattern of the renamed points (groebner.symmetry.Permutation)."""
    return tuple(sorted(perm[j] for j in zero))


def renamed(st: Stratum, perm: Permutation) -> Stratum:
    """The stratum that a permutation symmetry maps st onto: its points and boxes with their coordinates renamed,
    in the same order (each block of |H| points, one orbit of the sign group, stays one orbit: a permutation
    symmetry maps the sign group's orbits onto orbits)."""

    def moved(values: Sequence) -> tuple:
        out = list(values)
        for j, v in enumerate(values):
            out[perm[j]] = v
        return tuple(out)

    points = tuple(ExactPoint(moved(p.values), p.multiplicity, p.real) for p in st.points)
    zero = renamed_pattern(st.zero, perm)
    boxes = None
    if st.boxes is not None:
        boxes = tuple(
            CertifiedPoint(
                moved(b.midpoint),
                moved(b.radius),
                b.real,
                renamed_pattern(b.zeros, perm),
                b.orbit,
                b.multiplicity,
            )
            for b in st.boxes
        )
    return Stratum(zero, points, st.degree, st.dimension, st.undecided, st.separated, boxes, st.hidden)
