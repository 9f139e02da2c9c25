"""solve: a system in, every solution certified out.

Two independent methods. The first (`pairs` given, the default of the models) is exact throughout:
the solutions are split by zero pattern (groebner.strata), each stratum is written in invariant
coordinates of its sign group (groebner.quotient) and solved by a rational univariate representation
(groebner.exact); every coordinate is then a ball that provably holds it, complete by construction.
A point is proven simple in I when the Jacobian's determinant excludes 0 in ball arithmetic; then
the multiplicities are 1 and deg I is the number of points. Every answer is checked against its own
invariants (groebner.invariants) before it is returned.

The second, kept as a cross-check and for positive-dimensional sets, works on the whole ideal
(Stetter; Cox, Little, O'Shea, Using Algebraic Geometry, ch. 2):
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
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

from groebner.basis import GroebnerBasis, QuotientTooLarge, groebner_basis
from groebner.certify import (
    CertifiedPoint,
    Completeness,
    certify,
    from_ball,
    meeting_pairs,
    pairwise_disjoint,
    refuse_if_too_close,
)
from groebner.decompose import describe, split
from groebner.evaluate import CompiledSystem, newton
from groebner.exact import NotZeroDimensional, precision
from groebner.invariants import InvariantViolated, check
from groebner.parametric import ParameterPoint
from groebner.symmetry import SignGroup, Signs
from groebner.system import Polynomial, System, restricted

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
    method: str = "basis"
    """'strata' (exact, by zero pattern and rational univariate representation) or 'basis' (whole ideal, Krawczyk)."""
    isolated_complete: bool | None = None
    """Every isolated solution is listed (proven); with families, `complete` is False (no deg I) but this may hold."""
    completeness: Completeness | None = None
    """How completeness was settled (the homotopy engine's record; None: by the degree of the ideal)."""

    @property
    def every_isolated_listed(self) -> bool:
        return self.complete if self.isolated_complete is None else self.isolated_complete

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
        shifted = {b[:i] + (b[i] + 1,) + b[i + 1 :]: w for i, w in enumerate(weights) if w}
        if all(m in index for m in shifted):  # l b is already a combination of standard monomials
            for m, w in shifted.items():
                M[index[m], j] = w
            continue
        lb = ctx.from_dict({m + (0,): w for m, w in shifted.items()})
        r = (lb + marker).reduction_primitive_part(vec).to_dict()  # type: ignore[attr-defined]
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


def _stabilizer_zeros(x: np.ndarray, group: SignGroup, tol: float = 1e-9) -> tuple[int, ...]:
    """Coordinates negated by a group element that fixes x (to tol): candidates for exact zeros."""
    scale = 1 + float(np.max(np.abs(x)))
    zeros: set[int] = set()
    for element in group.elements:
        s = np.asarray(element)
        if np.max(np.abs(s * x - x)) <= tol * scale:
            zeros.update(int(i) for i in np.nonzero(s < 0)[0])
    return tuple(sorted(zeros))


def _certify_one(compiled: CompiledSystem, x: np.ndarray, group: SignGroup) -> CertifiedPoint | None:
    """Polish and certify one approximate solution; zeros forced by its stabilizer are proven exactly.

    With the coordinates negated by a stabilizing g set to 0 in the midpoint, the box is g-invariant;
    the unique solution xi in it then satisfies g(xi) = xi, so those coordinates of xi are exactly 0.
    """
    real_like = np.max(np.abs(x.imag)) < 1e-7 * (1 + np.max(np.abs(x)))
    candidates = [x.real, x] if real_like else [x]
    for start in candidates:
        y = newton(compiled, start)
        zeros = _stabilizer_zeros(y, group)
        y = np.array(y)
        y[list(zeros)] = 0
        cp = certify(compiled, y)
        if cp is not None:
            return CertifiedPoint(cp.midpoint, cp.radius, cp.real, zeros)
    return None


def _certify_all(
    compiled: CompiledSystem, approx: np.ndarray, group: SignGroup, progress: Callable[[float], None]
) -> list[CertifiedPoint]:
    """Certify every approximate solution, one orbit of the sign group at a time."""
    pool = list(range(len(approx)))
    done: list[CertifiedPoint] = []
    seen = set()
    total = max(1, len(approx))
    while pool:
        i = pool.pop(0)
        cp = _certify_one(compiled, approx[i], group)
        if cp is None:
            continue
        mid = np.array(cp.midpoint)
        orbit = len({q.orbit for q in done})
        for s in group.elements:
            img = np.asarray(s) * mid
            key = tuple(np.round(np.concatenate([img.real, img.imag]), 9) + 0.0)
            if key in seen:
                continue
            seen.add(key)
            done.append(CertifiedPoint(tuple(complex(v) for v in img), cp.radius, cp.real, cp.zeros, orbit))
            if pool:
                d = np.max(np.abs(approx[pool] - img), axis=1)
                j = int(np.argmin(d))
                if d[j] < 1e-5 * (1 + np.max(np.abs(img))):
                    pool.pop(j)
        progress(min(1.0, len(done) / total))
    return done


def _solve_finite(
    gb: GroebnerBasis, compiled: CompiledSystem | None, group: SignGroup, rng: random.Random, progress
) -> tuple[list[CertifiedPoint], int, bool]:
    """Certified solutions of a zero-dimensional basis (its first variables are the system's); count and proof."""
    std = gb.standard_monomials(limit=MAX_DENSE_DEGREE)
    degree = len(std)
    if degree == 0:
        return [], 0, True
    if compiled is None:
        return [], degree, False
    n = compiled.system.nvars
    points: list[CertifiedPoint] = []
    for _ in range(2):
        approx = _approximate(gb, std, rng)[:, :n]
        points = _certify_all(compiled, approx, group, progress)
        if len(points) == degree and pairwise_disjoint(points):
            return points, degree, True
    return _disjoint(compiled, points), degree, False


def _disjoint(compiled: CompiledSystem, points: list[CertifiedPoint]) -> list[CertifiedPoint]:
    """Certified boxes of which no two meet: of two that meet, one is kept when Krawczyk proves one solution in a
    box holding both (the same solution twice); when it cannot, neither is listed (the answer is then incomplete)."""
    from groebner.certify import krawczyk

    meets: dict[int, set[int]] = {}
    for i, j in meeting_pairs(points):
        meets.setdefault(i, set()).add(j)
        meets.setdefault(j, set()).add(i)
    kept: list[CertifiedPoint] = []
    at: list[int] = []  # the index in `points` of each kept box
    dropped: set[int] = set()
    for i, p in enumerate(points):
        clash = [k for k, j in enumerate(at) if k not in dropped and j in meets.get(i, ())]
        if not clash:
            kept.append(p)
            at.append(i)
            continue
        for k in clash:
            q = kept[k]
            a, b = np.array(p.midpoint), np.array(q.midpoint)
            reach = float(np.max(np.abs(a - b))) + max(max(p.radius), max(q.radius))
            x = b.real if q.real and p.real else b
            if krawczyk(compiled, x, 2 * reach) is None:
                dropped.add(k)
        # p is the solution of a kept box (proven one), or it clashes with a box that was dropped: not listed
    return [q for k, q in enumerate(kept) if k not in dropped]


def solve(
    system: System,
    symmetries: Sequence[Signs] = (),
    progress: Callable[[float], None] | None = None,
    seed: int = 20261213,
    split_budget: int = 2048,
    split_seconds: float = 60.0,
    pairs: Sequence[tuple[int, int]] | None = None,
    family: ParameterPoint | None = None,
) -> Solutions:
    """All solutions of a polynomial system over Q, each certified, with a proof of completeness when it holds.

    With `pairs` (coordinates that the symmetries negate together, see groebner.quotient) the exact
    stratified method is used; where a stratum is not finite, or without pairs, the whole-ideal
    method. Positive-dimensional solution sets are split by zero pattern (groebner.decompose): the
    finite branches are solved and certified, the others are returned as components. With `family` (the
    system as a parametric family at a point, groebner.parametric) the strata its eliminants prove empty
    there are not solved.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> r = solve(System.from_sympy([x**2 + y**2 - 1, x - y], [x, y]))
    >>> r.complete, r.degree, len(r.real)
    (True, 2, 2)
    >>> sorted(round(p.values[0], 6) for p in r.real)
    [-0.707107, 0.707107]
    """
    progress = progress or (lambda f: None)
    group = SignGroup.generated_by(system, list(symmetries))
    square = len(system.equations) == system.nvars
    compiled = CompiledSystem.of(system) if square else None
    rng = random.Random(seed)
    if pairs is not None and compiled is not None:
        empty = family.empty_strata(system) if family is not None else frozenset()
        return solve_exactly(system, compiled, group, pairs, rng, progress, empty)
    gb = groebner_basis(system)
    progress(0.3)
    if gb.is_unit:
        return Solutions(
            system.variables, (), 0, True, notes=("the equations are inconsistent: no solution",)
        )
    dim = gb.dimension()
    if dim == 0:
        try:
            points, degree, proven = _solve_finite(
                gb, compiled, group, rng, lambda f: progress(0.3 + 0.7 * f)
            )
        except QuotientTooLarge:
            return Solutions(
                system.variables, (), None, False, notes=("quotient too large for the dense solver",)
            )
        if (
            not proven
            and compiled is not None
            and degree <= MAX_EXACT_DEGREE
            and _bits(system) <= MAX_EXACT_BITS
        ):
            exact = _solve_whole_exactly(system, compiled, group, degree)  # the missing ones hunted, exactly
            if exact is not None:
                return exact
        notes = (
            ()
            if proven
            else (
                f"{len(points)} of {degree} solutions (counted with multiplicity) certified: "
                "multiple or clustered solutions are not resolved",
            )
        )
        if compiled is None:
            notes = ("the system is not square: solutions are not certified",)
        result = Solutions(system.variables, tuple(_ordered(points)), degree, proven, notes=notes)
        check(result, group, tight=False)
        return result
    return _solve_by_branches(system, compiled, group, rng, progress, split_budget, split_seconds)


MAX_EXACT_DEGREE = 4000
"""Above this deg I the whole ideal's exact representation is not attempted (dense matrices of that size)."""
MAX_EXACT_BITS = 64
"""Nor above this coefficient size (bits of the largest numerator or denominator): 100-bit coefficients took 5 min."""


def _bits(system: System) -> int:
    """The bit size of the system's largest coefficient numerator or denominator."""
    return max(
        (
            max(abs(c.numerator).bit_length(), c.denominator.bit_length())
            for f in system.equations
            for _, c in f.terms
        ),
        default=0,
    )


def _solve_whole_exactly(system, compiled, group, degree) -> Solutions | None:
    """Every solution of the whole ideal by its rational univariate representation (groebner.exact), with its
    multiplicity (a root's multiplicity in chi_J, Stickelberger): complete by construction."""
    from groebner.exact import solve_zero_dimensional

    try:
        sol = solve_zero_dimensional(system)
    except ArithmeticError:
        return None
    points = []
    for p in sol.points:
        zeros = tuple(i for i, v in enumerate(p.values) if v.real == 0 and v.imag == 0)
        points.append(from_ball(p.values, zeros, p.real, p.multiplicity))  # exact: a separating form's chi_J
    try:
        orbit = _orbits(points, group) if points else []
    except InvariantViolated:  # e.g. coordinates beyond double range: the numerical answer stands, incomplete
        return None
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, orbit[i], p.multiplicity)
        for i, p in enumerate(points)
    ]
    total = sum(p.multiplicity or 0 for p in points)
    notes = (
        "the whole ideal solved exactly (rational univariate representation) after the numerical route left "
        f"clustered solutions: {len(points)} distinct, multiplicities adding to deg I = {sol.degree}",
    )
    result = Solutions(
        system.variables, tuple(_ordered(points)), sol.degree, total == sol.degree == degree, notes=notes
    )
    try:
        check(result, group, tight=False)
    except InvariantViolated:  # e.g. coordinates beyond double range: the numerical answer stands, incomplete
        return None
    return result


def _solve_by_branches(system, compiled, group, rng, progress, budget, seconds) -> Solutions:
    """Split by zero pattern; solve the finite branches, report the others."""
    branches, finished = split(system, budget=budget, seconds=seconds)
    points: list[CertifiedPoint] = []
    components = []
    degree = 0
    proven = finished
    for k, br in enumerate(branches):
        if br.dimension == 0:
            pts, d, ok = _solve_finite(
                br.basis, compiled, SignGroup(((1,) * system.nvars,)), rng, lambda f: None
            )
            points += pts
            degree += d
            proven = proven and ok
        else:
            components.append(
                Component(
                    br.dimension,
                    describe(system, br),
                    tuple(system.variables[i] for i in br.zero),
                )
            )
        progress(0.3 + 0.7 * (k + 1) / max(1, len(branches)))
    notes = [
        f"the solution set has positive-dimensional components ({len(components)} branches by zero pattern)"
    ]
    if not finished:
        notes.append("the split by zero pattern ran out of its budget: some branches are not explored")
    isolated_complete = None
    deficit = system.nvars - len(system.equations)
    if deficit > 0:
        # the affine dimension theorem: every component of V(f_1..f_k) in C^n has dimension >= n - k
        points, isolated_complete = [], True
        notes.append(
            f"{len(system.equations)} equations in {system.nvars} unknowns: every solution lies on a component "
            f"of dimension at least {deficit}, so there is no isolated solution (every isolated one is listed: none)"
        )
    elif components:
        notes.append(
            "isolated solutions that share their zero pattern with a component are not separated from it"
        )
    result = Solutions(
        system.variables,
        tuple(_ordered(points)),
        degree,
        False,
        components=tuple(components),
        notes=tuple(notes),
        isolated_complete=isolated_complete,
    )
    check(result, None, tight=False)
    return result


def _ordered(points: list[CertifiedPoint]) -> list[CertifiedPoint]:
    """Real points first, then by the real parts of the coordinates rounded to 12 decimals (-0.0 as 0.0).

    Each distinct value is rounded once: an orbit's points share their coordinates up to sign (and zeros)."""
    rounded: dict[float, float] = {}

    def r12(x: float) -> float:
        v = rounded.get(x)
        if v is None:
            v = rounded[x] = round(x, 12) + 0.0
        return v

    return sorted(points, key=lambda p: (not p.real, tuple([r12(v.real) for v in p.midpoint])))


def _jacobian_simple(compiled: CompiledSystem, values, bits: int = 256) -> bool:
    """True when det J excludes 0 at the ball: the solution is simple (multiplicity 1) in I."""
    with precision(bits):
        J = compiled.jacobian_ball(list(values), flint.acb(0))
        det = flint.acb_mat(J).det()
    return not det.contains(0)


def _orbits(points: list[CertifiedPoint], group: SignGroup) -> list[int]:
    """Orbit number of each point: its images under the group matched to the listed points whose boxes they meet.

    Images are looked up by their midpoints squashed by x / (1 + |x|) and rounded to 1e-8 (odd maps: a sign
    change commutes with both);
    every match is verified box against box, and a miss is searched among all points.
    """
    mids = np.array([p.midpoint for p in points])
    rads = np.array([p.radius for p in points])
    if not (np.all(np.isfinite(mids)) and np.all(np.isfinite(rads))):
        raise InvariantViolated("a certified box is not finite (a ball lost its precision)")
    flat = np.concatenate([mids.real, mids.imag], axis=1)
    keys = np.round(1e8 * flat / (1 + np.abs(flat))).astype(
        np.int64
    )  # odd in each entry, bounded for any size
    index = {row.tobytes(): i for i, row in enumerate(keys)}
    signs = np.array(group.elements, dtype=float)  # |G| x n
    key_signs = np.concatenate([signs, signs], axis=1).astype(np.int64)
    label = np.full(len(points), -1)
    k = 0
    for i in range(len(points)):
        if label[i] >= 0:
            continue
        images = signs * mids[i]  # every image of point i at once
        found = np.array([index.get(row.tobytes(), -1) for row in key_signs * keys[i]])
        meets = (found >= 0) & np.all(np.abs(mids[found] - images) <= rads[found] + rads[i], axis=1)
        for g in np.nonzero(~meets)[0]:  # a key missed or its box does not meet: search all boxes
            hits = np.nonzero(np.all(np.abs(mids - images[g]) <= rads + rads[i], axis=1))[0]
            if len(hits) != 1:
                raise InvariantViolated(
                    f"the image of a solution under a symmetry meets {len(hits)} listed boxes"
                )
            found[g] = hits[0]
        label[found] = k
        k += 1
    return [int(v) for v in label]


TARGET = 1e-30
"""Relative radius of the exact solutions' balls on the first pass."""
TIGHTER = 3
"""Passes that square the target (1e-60, 1e-120, 1e-240) for strata whose simple points the Jacobian left undecided."""


def _collected(strata):
    """The strata's points as certified boxes, their exact balls, whether undecided beside a family, and where."""
    points: list[CertifiedPoint] = []
    exact = []
    doubt: list[bool] = []
    where: list[tuple[int, int]] = []
    for s, st in enumerate(strata):
        for k, p in enumerate(st.points):
            points.append(st.boxes[k] if st.boxes else from_ball(p.values, st.zero, p.real, p.multiplicity))
            exact.append(p)
            doubt.append(bool(st.undecided and st.undecided[k]))
            where.append((s, k))
    return points, exact, doubt, where


def _simple_orbits(compiled, exact, orbit, target: float) -> dict[int, bool]:
    """Per orbit: simple in its stratum and det J excludes 0 on the balls (at a precision that keeps them)."""
    import math

    bits = max(256, int(-2 * math.log2(target)) + 64)
    simple: dict[int, bool] = {}
    for i in range(len(exact)):
        if orbit[i] not in simple:
            simple[orbit[i]] = exact[i].multiplicity == 1 and _jacobian_simple(
                compiled, exact[i].values, bits
            )
    return simple


def solve_exactly(system, compiled, group, pairs, rng, progress, empty=frozenset()) -> Solutions:
    """The exact stratified method; strata that are not finite are families, described by their equations."""
    from groebner.decompose import Branch, describe
    from groebner.strata import solve_by_strata

    strata = solve_by_strata(
        system, pairs=pairs, rng=rng, progress=lambda f: progress(0.9 * f), proven_empty=empty
    )
    families = []
    for st in strata:
        if st.dimension > 0:
            nonzero = tuple(i for i in range(system.nvars) if i not in st.zero)
            families.append(
                Component(
                    st.dimension,
                    describe(system, Branch(st.zero, nonzero, None)),  # type: ignore[arg-type]
                    tuple(system.variables[i] for i in st.zero),
                )
            )
    points, exact, doubt, where = _collected(strata)
    orbit = _orbits(points, group) if points else []
    simple = _simple_orbits(compiled, exact, orbit, TARGET)
    target = TARGET
    sign_group = None
    for _ in range(TIGHTER):  # simple in its stratum, yet the Jacobian undecided: the balls are too wide
        doubtful = {
            where[i][0] for i in range(len(points)) if not simple[orbit[i]] and exact[i].multiplicity == 1
        }
        doubtful = {s for s in doubtful if strata[s].dimension == 0}
        if not doubtful:
            break
        target = target * target
        if sign_group is None:
            from groebner.quotient import sign_symmetries
            from groebner.strata import solve_stratum

            sign_group = sign_symmetries(system, pairs)
        for s in sorted(doubtful):
            strata[s] = solve_stratum(system, strata[s].zero, rng, pairs, sign_group, target=target)
        points, exact, doubt, where = _collected(strata)
        orbit = _orbits(points, group)
        simple = _simple_orbits(compiled, exact, orbit, target)
    refuse_if_too_close(points, [e.values for e in exact])
    notes: list[str] = [
        f"exact: {len(strata)} strata by zero pattern, each solved by a rational univariate representation"
    ]
    if empty:
        notes.append(
            f"{len(empty)} strata proven empty by eliminants of the parametric family, not solved (groebner.parametric)"
        )
    isolated_complete = None
    if families:
        keep, more, isolated_complete = _isolated_beside_families(
            system, strata, points, exact, where, orbit, simple, doubt
        )
        points, orbit = [points[i] for i in keep], [orbit[i] for i in keep]
        notes += more
    unresolved = sorted({o for o in orbit if not simple[o]})
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, orbit[i], 1 if simple[orbit[i]] else None)
        for i, p in enumerate(points)
    ]
    degree: int | None = len(points)
    complete = True
    if families:
        degree, complete = None, False
    elif unresolved:
        in_stratum = {orbit[i]: e.multiplicity for i, e in enumerate(exact)}
        local = _local_multiplicities(compiled, points, exact, unresolved)
        points, degree, complete, more = local or _multiplicities(system, points, unresolved, in_stratum)
        notes += more
    progress(1.0)
    result = Solutions(
        system.variables,
        tuple(_ordered(points)),
        degree,
        complete,
        tuple(families),
        tuple(notes),
        method="strata",
        isolated_complete=isolated_complete,
    )
    check(result, group)
    return result


def _isolated_beside_families(
    system, strata, points, exact, where, orbit, simple, doubt
) -> tuple[list[int], list[str], bool]:
    """Which listed points are proven isolated when the solution set has families, and what the answer says.

    A point whose Jacobian is nonsingular is isolated. Otherwise it must be off its own stratum's family
    pieces (groebner.isolated.separate) and off the closure of every family stratum with fewer zeros than its
    own (only those closures reach its stratum): then it is isolated; on one of them it is a family member
    (a point of a positive-dimensional set), left out; the rest are left out as undecided, and named.
    """
    from groebner.isolated import closure, excluded, located
    from groebner.strata import stratum_system

    names = system.variables
    rng = random.Random(20261215)
    fam = [st for st in strata if st.dimension > 0]
    closures: dict[tuple[int, ...], tuple[Polynomial, ...]] = {}

    def closure_of(zero):
        if zero not in closures:
            closures[zero] = closure(system, zero)
        return closures[zero]

    status: dict[int, str] = {}  # index -> "isolated" | "member" | "undecided"
    for i in range(len(points)):
        if simple[orbit[i]]:
            status[i] = "isolated"
        elif doubt[i]:
            status[i] = "undecided"
    by_stratum: dict[int, list[int]] = {}
    for i in range(len(points)):
        if i not in status:
            by_stratum.setdefault(where[i][0], []).append(i)
    for s, members in by_stratum.items():
        st = strata[s]
        below = [f for f in fam if frozenset(f.zero) < frozenset(st.zero)]
        if not below:
            for i in members:
                status[i] = "isolated"
            continue
        verdict = {i: "isolated" for i in members}
        for f in below:
            C = closure_of(f.zero)
            if st.dimension > 0:  # its points are not all known: only the balls decide
                for i in members:
                    if not excluded(exact[i].values, C) and verdict[i] == "isolated":
                        verdict[i] = "undecided"
                continue
            base, keep = stratum_system(system, st.zero), [j for j in range(system.nvars) if j not in st.zero]
            on = located(base, [_in_stratum(p, keep) for p in st.points], _restricted(C, st.zero, keep), rng)
            for i in members:
                v = on[where[i][1]]
                if v is True:
                    verdict[i] = "member"
                elif v is None and verdict[i] == "isolated":
                    verdict[i] = "undecided"
        status.update(verdict)
    keep_ix = [i for i in range(len(points)) if status[i] == "isolated"]
    left = [i for i in range(len(points)) if status[i] == "undecided"]
    n_members = sum(1 for v in status.values() if v == "member")
    notes = [
        f"the solution set has positive-dimensional components ({len(fam)} strata by zero pattern are families)"
    ]
    if n_members:
        notes.append(
            f"{n_members} solutions of finite strata lie on the closure of a family: members, not listed"
        )
    failed = [st for st in fam if not st.separated]
    if not left and not failed:
        notes.append(
            "every isolated solution is listed: family strata split by factoring and their finite pieces' points "
            "separated exactly from the family pieces; points with a singular Jacobian tested exactly against the "
            "closures of the families (groebner.isolated)"
        )
    if left:
        patterns = sorted({tuple(names[j] for j in points[i].zeros) for i in left})
        notes.append(
            f"{len(left)} solutions with a singular Jacobian are not listed: not decided whether they lie on a "
            "family; their zero patterns: "
            + "; ".join(", ".join(z) + " = 0" if z else "none zero" for z in patterns)
        )
    for st in failed:
        notes.append(
            "the family stratum " + ", ".join(names[j] for j in st.zero) + " = 0 could not be split: "
            "isolated solutions inside it are not separated from its family"
        )
    return keep_ix, notes, not left and not failed


def _in_stratum(p, keep: list[int]):
    """A point of a stratum in stratum_system's coordinates: its nonzero coordinates and t = 1 / their product."""
    from groebner.exact import ExactPoint

    values = [p.values[j] for j in keep]
    prod = flint.acb(1)
    for v in values:
        prod *= v
    return ExactPoint(tuple(values) + (1 / prod,), p.multiplicity, p.real)


def _restricted(C, zero, keep: list[int]) -> System:
    """Equations in all variables restricted to a stratum (x_zero = 0), in stratum_system's variables (x_keep, t)."""
    out = tuple(g for g in (restricted(f, zero, keep) for f in C) if not g.is_zero)
    return System(tuple(f"x{j}" for j in keep), out).with_variable("_t")


SERIES_ORDER = 16
"""Highest multiplicity that _local_multiplicities proves (the order of its power series; corank 2 met 9)."""


def _local_multiplicities(
    compiled, points, exact, unresolved
) -> tuple[list[CertifiedPoint], int, bool, list[str]] | None:
    """Every orbit's multiplicity exactly at one of its points (groebner.multiplicity: the implicit function theorem
    in the point's number field), without the whole ideal's basis; None when one is not found.

    The strata list every solution, so deg I = dim Q[x]/I is the sum of the multiplicities over them.
    """
    from groebner.multiplicity import multiplicity
    from groebner.strata import stratum_system

    system = compiled.system
    members = {o: sum(1 for p in points if p.orbit == o) for o in unresolved}
    mu: dict[int, int] = {}
    for o in unresolved:
        k = next(i for i, p in enumerate(points) if p.orbit == o)
        zero = tuple(sorted(points[k].zeros))
        keep = [c for c in range(system.nvars) if c not in zero]
        try:
            found = multiplicity(stratum_system(system, zero), keep, compiled, exact[k].values, SERIES_ORDER)
        except (NotZeroDimensional, ArithmeticError):
            return None
        if found is None:
            return None
        mu[o] = found
    n_simple = sum(1 for p in points if p.multiplicity == 1)
    degree = n_simple + sum(members[o] * mu[o] for o in unresolved)
    notes = [
        _not_simple(members),
        f"deg I = {degree}: multiplicities "
        + ", ".join(f"{mu[o]} (orbit of {members[o]})" for o in unresolved)
        + ", each exact at a point of its orbit (implicit function theorem in the point's number field)",
    ]
    points = [
        CertifiedPoint(p.midpoint, p.radius, p.real, p.zeros, p.orbit, mu.get(p.orbit, p.multiplicity))
        for p in points
    ]
    return points, degree, True, notes


def _not_simple(members: dict[int, int]) -> str:
    """The note on the orbits (orbit -> number of points) that the Jacobian does not prove simple."""
    return (
        f"{sum(members.values())} solutions in {len(members)} orbit(s) are not proven simple by the Jacobian"
    )


def _multiplicities(
    system, points, unresolved, in_stratum
) -> tuple[list[CertifiedPoint], int | None, bool, list[str]]:
    """deg I from the whole ideal's basis; the orbits not proven simple share what the simple ones leave.

    An orbit's points have one multiplicity (the symmetries are automorphisms); it is at least 2 when
    the Jacobian is singular, and at least the multiplicity in the stratum's ideal (a quotient of the
    local ring of I). One such orbit takes all that is left; several are determined when their lower
    bounds already add up to deg I, or else by traces (_trace_multiplicities).
    """
    gb = groebner_basis(system)
    try:
        std = gb.standard_monomials(limit=MAX_DENSE_DEGREE)
        degree: int | None = len(std)
    except QuotientTooLarge:
        std, degree = [], None
    n_simple = sum(1 for p in points if p.multiplicity == 1)
    members = {o: sum(1 for p in points if p.orbit == o) for o in unresolved}
    notes = [_not_simple(members)]
    lower = {o: max(2, in_stratum[o]) for o in unresolved}
    if degree is not None:
        extra = degree - n_simple
        if sum(members[o] * lower[o] for o in unresolved) < extra:
            lower = _partial_lower_bounds(system, points, unresolved, members, lower, extra)
        share = None
        if degree == len(points):
            share = {o: 1 for o in unresolved}  # as many distinct solutions as deg I: every one is simple
        elif len(unresolved) == 1:
            ((o, size),) = members.items()
            share = {o: extra // size} if extra % size == 0 and extra // size >= 2 else None
        elif sum(members[o] * lower[o] for o in unresolved) == extra:
            share = dict(lower)  # each at least its lower bound, and the bounds already add up to deg I
        else:
            share = _trace_multiplicities(gb, std, points, unresolved, members)
        if share is not None:
            notes.append(
                f"deg I = {degree}: multiplicities "
                + ", ".join(f"{share[o]} (orbit of {members[o]})" for o in unresolved)
            )
            points = [
                CertifiedPoint(
                    p.midpoint, p.radius, p.real, p.zeros, p.orbit, share.get(p.orbit, p.multiplicity)
                )
                for p in points
            ]
            return points, degree, True, notes
    names = system.variables
    patterns = sorted({tuple(names[i] for i in p.zeros) for p in points if p.orbit in members})
    notes.append(
        "every distinct solution is listed (exact), but the multiplicities of these orbits are not determined"
        + (f" (deg I = {degree}, {n_simple} simple)" if degree is not None else "")
        + "; their zero patterns: "
        + "; ".join(", ".join(z) + " = 0" if z else "none zero" for z in patterns)
    )
    return points, degree, False, notes


PARTIAL_FREED = 2
"""Coordinates of a zero pattern freed at most in _partial_lower_bounds (each freed one makes its basis larger)."""
PARTIAL_BASES = 128
"""And at most this many of its (small) bases per answer."""


def _partial_lower_bounds(system, points, unresolved, members, lower, extra: int) -> dict[int, int]:
    """Lower bounds mu_I(O) >= mu_{I_T}(O) from the ideals I_T = I + (x_j : j in T), T inside O's zero pattern S.

    I_T contains I, so its local ring at a point of O is a quotient of that of I: mu_{I_T} <= mu_I. Localized where
    the coordinates off S are nonzero (t prod x_N = 1), I_T's solutions are the points of the strata between T and S
    (T <= S' <= S): all of them known here. When the others are simple (mu_I = 1, so mu_{I_T} = 1) and O is the only
    orbit left, dim Q[x, t]/(I_T, t prod x_N - 1) = #others + |O| mu_{I_T}(O) gives mu_{I_T}(O) exactly.
    """
    from itertools import combinations

    out = dict(lower)
    tried = 0
    n = system.nvars
    patterns = {o: tuple(sorted(next(p for p in points if p.orbit == o).zeros)) for o in unresolved}
    for k in range(1, PARTIAL_FREED + 1):  # one freed coordinate for every orbit first, then two
        for o, S in patterns.items():
            N = tuple(j for j in range(n) if j not in S)
            for freed in combinations(S, k) if k <= len(S) else ():
                T = frozenset(S) - frozenset(freed)
                between = [p for p in points if T <= frozenset(p.zeros) <= frozenset(S)]
                if any(p.orbit != o and p.multiplicity != 1 for p in between):
                    continue
                if tried >= PARTIAL_BASES:
                    return out
                tried += 1
                deg = _localized_degree(system, tuple(sorted(T)), N)
                others = sum(1 for p in between if p.orbit != o)
                if deg is not None and (deg - others) % members[o] == 0:
                    out[o] = max(out[o], (deg - others) // members[o])
        if sum(members[o] * out[o] for o in unresolved) >= extra:
            break
    return out


def _localized_degree(system: System, T: tuple[int, ...], N: tuple[int, ...]) -> int | None:
    """dim Q[x, t]/(I + (x_T), t prod x_N - 1), None when not finite."""
    keep = [j for j in range(system.nvars) if j not in T]
    eqs = [g for g in (restricted(f, T, keep) for f in system.equations) if not g.is_zero]
    sat = tuple(int(j in N) for j in keep) + (1,)
    local = System(tuple(system.variables[j] for j in keep), tuple(eqs)).with_variable("_t")
    local = local.add(Polynomial.from_terms({sat: Fraction(1), (0,) * len(sat): Fraction(-1)}))
    gb = groebner_basis(local)
    if gb.is_unit:
        return 0
    if gb.dimension() != 0:
        return None
    try:
        return len(gb.standard_monomials(limit=MAX_DENSE_DEGREE))
    except QuotientTooLarge:
        return None


def _trace_multiplicities(gb, std, points, unresolved, members) -> dict[int, int] | None:
    """Multiplicities from traces: Tr(M_{x_i^2}) = sum over all solutions of mu(xi) x_i(xi)^2 (Stickelberger).

    With the simple solutions' share subtracted, sum_O mu_O |O| x_i(xi_O)^2 = T_i is linear in the unknown
    orbit multiplicities mu_O. A square subsystem whose determinant excludes 0 is solved in ball arithmetic;
    if every mu_O's ball holds exactly one positive integer, that integer is proven: the true mu is an
    integer vector inside the balls. None when no such subsystem is found or a ball is too wide.
    """
    import flint

    if not std:
        return None
    index = {m: i for i, m in enumerate(std)}
    n = len(gb.variables)
    reps = {o: next(p for p in points if p.orbit == o) for o in unresolved}

    def ball(p: CertifiedPoint, i: int):
        v, r = p.midpoint[i], p.radius[i]
        return flint.acb(flint.arb(v.real, r), flint.arb(v.imag, r))

    rows, rhs = [], []
    with precision(256):
        for i in range(n):
            if all(reps[o].midpoint[i] == 0 for o in unresolved):
                continue
            trace = _trace_of_square(gb, std, index, i)
            known = sum((ball(p, i) ** 2 for p in points if p.multiplicity == 1), flint.acb(0))
            rows.append([members[o] * ball(reps[o], i) ** 2 for o in unresolved])
            rhs.append(flint.acb(flint.fmpq(trace.numerator, trace.denominator)) - known)
            if len(rows) >= len(unresolved):
                mu = _integer_solution(rows, rhs, len(unresolved))
                if mu is not None:
                    return dict(zip(unresolved, mu))
    return None


def _trace_of_square(gb, std, index, i: int) -> Fraction:
    """Tr(M_{x_i^2}) = Tr(M_{x_i}^2) = sum_{b, c} M[b, c] M[c, b], from the columns NF(x_i b) of M_{x_i}: a column
    is a normal form only where x_i b is not itself standard (the border), fewer and lower than the x_i^2 b."""
    columns: list[dict[int, Fraction]] = []
    for b in std:
        m = b[:i] + (b[i] + 1,) + b[i + 1 :]
        if m in index:
            columns.append({index[m]: Fraction(1)})
        else:
            nf, scale = gb.scaled_normal_form(gb.ctx.from_dict({m + (0,): 1}))
            columns.append({index[c]: Fraction(v, scale) for c, v in nf.items()})
    return sum(
        (v * columns[c].get(k, Fraction(0)) for k, col in enumerate(columns) for c, v in col.items()),
        Fraction(0),
    )


def _integer_solution(rows, rhs, k: int) -> list[int] | None:
    """The positive integer vector proven to solve some k x k subsystem, or None."""
    from itertools import combinations

    import flint

    for pick in combinations(range(len(rows)), k):
        A = flint.acb_mat([rows[r] for r in pick])
        if A.det().contains(0):
            continue
        x = A.solve(flint.acb_mat([[rhs[r]] for r in pick]))
        out = []
        for j in range(k):
            v = x[j, 0]
            near = round(float(v.real.mid()))
            if (
                v.imag.contains(0)
                and v.real.contains(near)
                and float(v.real.rad()) < 0.25
                and float(v.imag.rad()) < 0.25
                and near >= 1
            ):
                out.append(near)
            else:
                break
        if len(out) == k:
            return out
    return None
