"""ThreeBodyChain of three hinged bodies in the orbital plane (seed 000): L_i, N_i (5) -> system (10) -> groups (11)-(18).

Conventions (seed 000, "Плоская задача"): body i is turned by the pitch angle alpha_i about the orbit normal Y,
beta_i = gamma_i = 0, so its direction-cosine matrix is (1.1) of seed 001 with beta = gamma = 0:

    A_i = [[cos a, 0, sin a], [0, 1, 0], [-sin a, 0, cos a]]   (rows X, Y, Z orbital; columns x, y, z body).

Unknowns: s_i = sin alpha_i, c_i = cos alpha_i with s_i^2 + c_i^2 = 1. Writing P_i = A_i - C_i - L_i and

    K = [[P1, -N3, -N2], [-N3, P2, -N1], [-N2, -N1, P3]],

system (10) is c_i (K s)_i = 0, i = 1, 2, 3. Equation i holds when c_i = 0 or its bracket (K s)_i = 0, so every
solution has a set Z = {i : c_i = 0}, and Z names its group: (11) Z = {1,2,3}, (12) {1,2}, (13) {2,3}, (14) {1,3},
(15) {1}, (16) {2}, (17) {3}, (18) {} (the paper's (11)-(18)). Labelling by Z makes the groups pairwise disjoint;
the group's subsystem is c_i = 0 (i in Z), (K s)_j = 0 and u_j c_j = 1 (j not in Z; the u_j exclude c_j = 0, so a
point is found only in its own group), and the three circles: square, with simple roots when the group's block M_Z
of K (rows and columns not in Z) is nonsingular. When det M_Z = 0 the group has no isolated solution: for each
sign choice of the sines fixed to +-1 it is empty or an affine set of sines (a family), which is described here
exactly; isolated points of other groups that lie on the closure of a family are not isolated and are dropped.

Paper notes (checked with sympy in the tests):
- the paper's "Delta_2 != 0, Delta_3 != 0" in the analysis of (15) is not needed: Delta_2 = 0 gives sin alpha_2 = 0,
  still 8 solutions; only Delta != 0 and |Delta_2| < |Delta|, |Delta_3| < |Delta| matter;
- formulas (21), (23) and the one for (15) can leave [-pi, pi] (pi - arcsin x > pi for x < 0); the angles here are
  atan2(s, c) in [-pi, pi], equal to the paper's modulo 2 pi;
- the inequalities (20), (22) are strict: at equality sin alpha_3 = +-1, and the point belongs to group (11).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from fractions import Fraction
from itertools import product

import sympy as sp

from groebner import Component, System, solve
from mechanics.core.geometry.orientation import pitch_matrix
from mechanics.core.geometry.parameters import HingedBody, Inertia
from mechanics.core.numbers.rationals import to_fraction, to_sympy

GROUPS: dict[str, frozenset[int]] = {
    "11": frozenset({0, 1, 2}),
    "12": frozenset({0, 1}),
    "13": frozenset({1, 2}),
    "14": frozenset({0, 2}),
    "15": frozenset({0}),
    "16": frozenset({1}),
    "17": frozenset({2}),
    "18": frozenset(),
}
"""Group label (the paper's equation number) -> the bodies i with cos alpha_i = 0 (0-based), (11)-(18)."""

S = sp.symbols("s1 s2 s3")
C = sp.symbols("c1 c2 c3")
U = sp.symbols("u1 u2 u3")
VARIABLES = (S[0], C[0], S[1], C[1], S[2], C[2])


EndBody = HingedBody
"""An end body of the chain: mass m_i, moments A_i, B_i, C_i, hinge P_i at a_i e1 (seed 000, Fig. 1)."""


@dataclass(frozen=True)
class MiddleBody:
    """The middle body 3: mass m_3, moments, hinges P1, P2 at s1 e1, s2 e1 of its own frame (seed 000, Fig. 1)."""

    mass: Fraction
    inertia: Inertia
    hinges: tuple[Fraction, Fraction]


@dataclass(frozen=True)
class ThreeBodyChain:
    """Bodies 1 and 2 hang on body 3 (seed 000)."""

    body1: EndBody
    body2: EndBody
    body3: MiddleBody

    @property
    def bodies(self) -> tuple:
        return (self.body1, self.body2, self.body3)


@dataclass(frozen=True)
class ChainCoefficients:
    """L_i, N_i of (5) and P_i = A_i - C_i - L_i, the diagonal of system (10)."""

    L: tuple[Fraction, ...]
    N: tuple[Fraction, ...]
    P: tuple[Fraction, ...]


def n_matrix(chain: ThreeBodyChain) -> tuple[tuple[Fraction, ...], ...]:
    """||n_iv||: r_i = r_0 + sum_v n_iv e1^(v) (seed 000, before (1))."""
    m1, m2, m3 = (b.mass for b in chain.bodies)
    a1, a2 = chain.body1.hinge, chain.body2.hinge
    s1, s2 = chain.body3.hinges
    m = m1 + m2 + m3
    g = (m1 * s1 + m2 * s2) / m
    return (
        ((m1 / m - 1) * a1, m2 / m * a2, s1 - g),
        (m1 / m * a1, (m2 / m - 1) * a2, s2 - g),
        (m1 / m * a1, m2 / m * a2, -g),
    )


def chain_coefficients(chain: ThreeBodyChain) -> ChainCoefficients:
    """L_v = sum_i m_i n_iv^2, N_1 = sum m_i n_i2 n_i3, N_2 = sum m_i n_i3 n_i1, N_3 = sum m_i n_i1 n_i2 (5)."""
    n = n_matrix(chain)
    ms = [b.mass for b in chain.bodies]

    def moment(v: int, w: int) -> Fraction:
        return sum((mi * row[v] * row[w] for mi, row in zip(ms, n)), Fraction(0))

    L = tuple(moment(v, v) for v in range(3))
    N = (moment(1, 2), moment(2, 0), moment(0, 1))
    P = tuple(b.inertia.A - b.inertia.C - Li for b, Li in zip(chain.bodies, L))
    return ChainCoefficients(L=L, N=N, P=P)


def stiffness(c: ChainCoefficients) -> tuple[tuple[Fraction, ...], ...]:
    """K with (K s)_i the bracket of the i-th equation of (10)."""
    P1, P2, P3 = c.P
    N1, N2, N3 = c.N
    return ((P1, -N3, -N2), (-N3, P2, -N1), (-N2, -N1, P3))


def brackets(c: ChainCoefficients, s: Sequence) -> tuple:
    """The three brackets of (10): (K s)_i."""
    K = stiffness(c)
    return tuple(sum(K[i][j] * s[j] for j in range(3)) for i in range(3))


def planar_system(c: ChainCoefficients) -> list[sp.Expr]:
    """System (10) in sines and cosines, with s_i^2 + c_i^2 = 1."""
    K = stiffness(c)
    eqs = [sp.expand(C[i] * sum(to_sympy(K[i][j]) * S[j] for j in range(3))) for i in range(3)]
    return eqs + [S[i] ** 2 + C[i] ** 2 - 1 for i in range(3)]


def group_system(c: ChainCoefficients, label: str) -> tuple[list[sp.Expr], tuple[sp.Symbol, ...]]:
    """The square subsystem of group `label` ((11)-(18)): c_i = 0 (i in Z); bracket_j = 0, u_j c_j = 1 (j not in Z)."""
    Z = GROUPS[label]
    K = stiffness(c)
    eqs: list[sp.Expr] = []
    variables = list(VARIABLES)
    for i in range(3):
        if i in Z:
            eqs.append(C[i])
        else:
            scale = max((abs(x) for x in K[i]), default=Fraction(1)) or Fraction(
                1
            )  # exact; helps the certifier
            eqs.append(sum(to_sympy(K[i][j] / scale) * S[j] for j in range(3)))
            eqs.append(U[i] * C[i] - 1)
            variables.append(U[i])
    eqs += [S[i] ** 2 + C[i] ** 2 - 1 for i in range(3)]
    return eqs, tuple(variables)


def group_symmetries(label: str) -> list[tuple[int, ...]]:
    """Sign symmetries of a group's subsystem: all sines together; c_j with u_j; a zero c_i alone."""
    Z = GROUPS[label]
    n = 6 + 3 - len(Z)
    u_index = {j: 6 + k for k, j in enumerate(j for j in range(3) if j not in Z)}
    gens = [tuple(-1 if v in (0, 2, 4) else 1 for v in range(n))]
    for i in range(3):
        flip = {2 * i + 1} | ({u_index[i]} if i in u_index else set())
        gens.append(tuple(-1 if v in flip else 1 for v in range(n)))
    return gens


# ---------------------------------------------------------------- exact linear algebra on the blocks of K


def _block(c: ChainCoefficients, Z: frozenset[int]) -> tuple[list[int], sp.Matrix]:
    """Indices not in Z and the block M_Z of K on them (rows and columns not in Z)."""
    free = [j for j in range(3) if j not in Z]
    K = stiffness(c)
    return free, sp.Matrix(len(free), len(free), lambda a, b: to_sympy(K[free[a]][free[b]]))


def _rhs(c: ChainCoefficients, Z: frozenset[int], free: list[int], sigma: dict[int, int]) -> sp.Matrix:
    """Right-hand side -sum_{i in Z} K_ji sigma_i of the group's linear equations for the free sines."""
    K = stiffness(c)
    return sp.Matrix([-sum((to_sympy(K[j][i]) * sigma[i] for i in Z), sp.Integer(0)) for j in free])


def determinant(c: ChainCoefficients, label: str) -> Fraction:
    """det M_Z: Delta of the paper for (15)-(17), the 3x3 determinant for (18), P_j for (12)-(14); 1 for (11)."""
    free, M = _block(c, GROUPS[label])
    d = M.det() if free else sp.Integer(1)
    return to_fraction(d)


# ---------------------------------------------------------------- results


@dataclass(frozen=True)
class PlanarEquilibrium:
    """An isolated planar equilibrium: exact sines (rational), signs of the cosines, its group and certified box."""

    group: str
    sin: tuple[Fraction, ...]
    cos_sign: tuple[int, ...]
    radius: float

    @property
    def cos2(self) -> tuple[Fraction, ...]:
        """cos^2 alpha_i = 1 - sin^2 alpha_i, exact."""
        return tuple(1 - s * s for s in self.sin)

    @property
    def cos(self) -> tuple[float, ...]:
        return tuple(sg * math.sqrt(float(q)) for sg, q in zip(self.cos_sign, self.cos2))

    @property
    def alpha(self) -> tuple[float, ...]:
        """Pitch angles alpha_1..3 = atan2(sin, cos) in [-pi, pi]."""
        return tuple(math.atan2(float(s), c) for s, c in zip(self.sin, self.cos))

    def exact_cos(self) -> tuple[sp.Expr, ...]:
        """cos alpha_i as exact sympy numbers (+- sqrt of a rational)."""
        return tuple(sg * sp.sqrt(to_sympy(q)) for sg, q in zip(self.cos_sign, self.cos2))


@dataclass(frozen=True)
class Family(Component):
    """A family of equilibria of one group: a `groebner.Component` of (10), with its exact parametrisation
    sin alpha = base + sum_k t_k directions[k], cos^2 = 1 - sin^2.

    As a Component: `dimension` (the number of directions), `equations` (sin alpha_i = sigma_i for the group's
    bodies, then the group's brackets of (10)), `zero_variables` (the cosines c_i of the group's bodies) and
    `real_sample` (s1, c1, s2, c2, s3, c3 of `sample()`'s member). A Component alone keeps no parametrisation, which
    the answer lists (`parametrisation`, `cos_sign`, the sample member), hence the fields below; build one with
    `family`. Bodies whose sine is constant on the family keep the cosine sign `cos_sign[i]` (0 when the sine varies,
    the cosine then takes both signs along the family); `t_range` is the real parameter interval for dimension 1.
    """

    group: str = ""
    base: tuple[Fraction, ...] = ()
    directions: tuple[tuple[Fraction, ...], ...] = ()
    cos_sign: tuple[int, ...] = ()
    t_range: tuple[Fraction, Fraction] | None = None

    @property
    def varying(self) -> tuple[int, ...]:
        return tuple(j for j in range(3) if any(d[j] != 0 for d in self.directions))

    def sines(self, t: Sequence) -> tuple:
        """The sines at parameter t (one value per direction)."""
        return tuple(self.base[j] + sum(tk * d[j] for tk, d in zip(t, self.directions)) for j in range(3))

    def sample(self, t: Sequence | None = None) -> tuple[float, ...]:
        """Pitch angles of one member (the middle of the real range by default; positive cosines where they vary)."""
        return tuple(math.atan2(x, c) for x, c in _sines_cosines(self, t))

    def parametrisation(self) -> dict:
        """Human-readable parametrisation: sin alpha_i as affine functions of t (t1, t2, ... for dimension > 1)."""
        names = ["t"] if self.dimension == 1 else [f"t{k + 1}" for k in range(self.dimension)]
        ts = sp.symbols(names)
        sines = [
            str(to_sympy(self.base[j]) + sum(to_sympy(d[j]) * tk for tk, d in zip(ts, self.directions)))
            for j in range(3)
        ]
        cos = [
            ("+" if self.cos_sign[j] > 0 else "-") + f"sqrt(1 - sin(alpha_{j + 1})**2)"
            if self.cos_sign[j]
            else f"+-sqrt(1 - sin(alpha_{j + 1})**2)"
            for j in range(3)
        ]
        out = {"parameters": names, "sin_alpha": sines, "cos_alpha": cos}
        if self.t_range is not None:
            out["t_range"] = [str(self.t_range[0]), str(self.t_range[1])]
        return out


def _sines_cosines(f: Family, t: Sequence | None = None) -> list[tuple[float, float]]:
    """(sin alpha_j, cos alpha_j) of one member as floats (the middle of the real range by default)."""
    if t is None:
        t = [(f.t_range[0] + f.t_range[1]) / 2] if f.t_range else [0] * f.dimension
    s = [max(-1.0, min(1.0, float(x))) for x in f.sines(t)]
    return [(x, (f.cos_sign[j] or 1) * math.sqrt(max(0.0, 1 - x * x))) for j, x in enumerate(s)]


def family(
    group: str,
    base: tuple[Fraction, ...],
    directions: tuple[tuple[Fraction, ...], ...],
    cos_sign: tuple[int, ...],
    t_range: tuple[Fraction, Fraction] | None,
    equations: tuple[str, ...],
) -> Family:
    """The family of `group` through `base` along `directions`, with its Component data filled in."""
    shape = Family(
        dimension=len(directions),
        equations=equations,
        group=group,
        base=base,
        directions=directions,
        cos_sign=cos_sign,
        t_range=t_range,
    )
    return replace(
        shape,
        zero_variables=tuple(str(C[i]) for i in sorted(GROUPS[group])),
        real_sample=tuple(v for pair in _sines_cosines(shape) for v in pair),
    )


@dataclass(frozen=True)
class GroupReport:
    """How one group was solved: degree of its subsystem, completeness, det of its block, the count it gave."""

    group: str
    determinant: Fraction
    degree: int | None
    complete: bool
    engine_dimension: int
    isolated: int
    families: int
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class PlanarSolution:
    """All planar equilibria of the chain: isolated ones by group, families, and the completeness evidence."""

    coefficients: ChainCoefficients
    equilibria: tuple[PlanarEquilibrium, ...]
    families: tuple[Family, ...]
    groups: tuple[GroupReport, ...]
    whole_degree: int | None
    complete: bool
    notes: tuple[str, ...] = ()

    @property
    def count(self) -> int:
        return len(self.equilibria)

    def by_group(self) -> dict[str, int]:
        out = {g: 0 for g in GROUPS}
        for e in self.equilibria:
            out[e.group] += 1
        return out

    @property
    def group_degree_sum(self) -> int | None:
        degrees = [g.degree for g in self.groups]
        return None if any(d is None for d in degrees) else sum(d for d in degrees if d is not None)


# ---------------------------------------------------------------- solving


def _isolated(c: ChainCoefficients, label: str, points) -> list[PlanarEquilibrium]:
    """Exact sines of the certified real points of a nonsingular group: +-1 on Z, M_Z^-1 rhs on the rest."""
    Z = GROUPS[label]
    free, M = _block(c, Z)
    Minv = M.inv() if free else None
    out = []
    for p in points:
        x = [v.real for v in p.midpoint]
        sigma = {i: (1 if x[2 * i] > 0 else -1) for i in Z}
        s = [Fraction(0)] * 3
        for i in Z:
            s[i] = Fraction(sigma[i])
        if free:
            sol = Minv * _rhs(c, Z, free, sigma)
            for k, j in enumerate(free):
                s[j] = to_fraction(sol[k])
        radius = max(p.radius[:6])
        for j in range(3):
            if abs(float(s[j]) - x[2 * j]) > 1e-6 + 10 * radius:
                raise ArithmeticError(f"certified point {x} does not match the exact sines {s}")
        sign = tuple(0 if j in Z else (1 if x[2 * j + 1] > 0 else -1) for j in range(3))
        out.append(PlanarEquilibrium(label, tuple(s), sign, radius))
    return out


def _exact_group(c: ChainCoefficients, label: str) -> list[PlanarEquilibrium]:
    """The real solutions of a nonsingular group by exact linear algebra: sines M_Z^-1 rhs, cosines of both signs."""
    Z = GROUPS[label]
    free, M = _block(c, Z)
    Minv = M.inv() if free else None
    out = []
    for signs in product((1, -1), repeat=len(Z)):
        sigma = dict(zip(sorted(Z), signs))
        s = [Fraction(sigma.get(j, 0)) for j in range(3)]
        if free:
            sol = Minv * _rhs(c, Z, free, sigma)
            for k, j in enumerate(free):
                s[j] = to_fraction(sol[k])
        if any(abs(s[j]) >= 1 for j in free):
            continue
        for cs in product((1, -1), repeat=len(free)):
            sign = [0, 0, 0]
            for j, sg in zip(free, cs):
                sign[j] = sg
            out.append(PlanarEquilibrium(label, tuple(s), tuple(sign), 0.0))
    return out


def _real_interval(family_base, direction, free_varying) -> tuple[Fraction, Fraction] | None:
    """Interval of t with |base_j + t d_j| <= 1 for the varying j, or None if it has empty interior."""
    lo, hi = None, None
    for j in free_varying:
        b, d = family_base[j], direction[j]
        a1, a2 = sorted(((-1 - b) / d, (1 - b) / d))
        lo = a1 if lo is None else max(lo, a1)
        hi = a2 if hi is None else min(hi, a2)
    if lo is None or hi is None or lo >= hi:
        return None
    return (lo, hi)


def _has_interior(base, directions, varying) -> bool:
    """Does the affine set base + span(directions) meet the open cube |s_j| < 1 (j varying)? (LP, dimension >= 2)."""
    from scipy.optimize import linprog

    k = len(directions)
    # variables t_1..t_k, eps; maximise eps subject to +-(b_j + sum t d_j) + eps <= 1
    A, b = [], []
    for j in varying:
        row = [float(d[j]) for d in directions]
        A.append(row + [1.0])
        b.append(1.0 - float(base[j]))
        A.append([-v for v in row] + [1.0])
        b.append(1.0 + float(base[j]))
    res = linprog([0.0] * k + [-1.0], A_ub=A, b_ub=b, bounds=[(None, None)] * k + [(None, 2.0)])
    return bool(res.success and -res.fun > 1e-12)


def _families(c: ChainCoefficients, label: str) -> tuple[list[Family], int]:
    """Real families of a singular group, and the number of sign choices with a complex family (for the engine check)."""
    Z = GROUPS[label]
    free, M = _block(c, Z)
    out: list[Family] = []
    complex_count = 0
    rank = M.rank()
    null = M.nullspace()
    for signs in product((1, -1), repeat=len(Z)):
        sigma = dict(zip(sorted(Z), signs))
        rhs = _rhs(c, Z, free, sigma)
        if M.row_join(rhs).rank() != rank:
            continue
        sol, params = M.gauss_jordan_solve(rhs)
        part = sol.subs({p: 0 for p in params})
        base = [Fraction(0)] * 3
        for i in Z:
            base[i] = Fraction(sigma[i])
        for k, j in enumerate(free):
            base[j] = to_fraction(part[k])
        directions = []
        for v in null:
            d = [Fraction(0)] * 3
            for k, j in enumerate(free):
                d[j] = to_fraction(v[k])
            directions.append(tuple(d))
        varying = [j for j in free if any(d[j] != 0 for d in directions)]
        fixed = [j for j in free if j not in varying]
        if any(abs(base[j]) == 1 for j in fixed):
            continue  # all of it has cos alpha_j = 0: it belongs to a group with more zeros
        complex_count += 1
        if any(abs(base[j]) > 1 for j in fixed):
            continue  # no real member
        if len(directions) == 1:
            t_range = _real_interval(base, directions[0], varying)
            if t_range is None:
                continue
        else:
            t_range = None
            if not _has_interior(base, directions, varying):
                continue
        eqs = _family_equations(c, Z, sigma)
        for cs in product((1, -1), repeat=len(fixed)):
            cos_sign = [0, 0, 0]
            for j, sg in zip(fixed, cs):
                cos_sign[j] = sg
            out.append(family(label, tuple(base), tuple(directions), tuple(cos_sign), t_range, eqs))
    return out, complex_count


def _family_equations(c: ChainCoefficients, Z: frozenset[int], sigma: dict[int, int]) -> tuple[str, ...]:
    """Defining equations of a family in the angles: sin alpha_i = sigma_i (i in Z), the free brackets of (10)."""
    K = stiffness(c)
    names = [sp.Symbol(f"sin(alpha_{i + 1})") for i in range(3)]
    eqs = [f"sin(alpha_{i + 1}) = {sigma[i]}" for i in sorted(Z)]
    for j in range(3):
        if j not in Z:
            expr = sum(to_sympy(K[j][k]) * names[k] for k in range(3))
            eqs.append(f"{expr} = 0")
    return tuple(eqs)


def on_family(e: PlanarEquilibrium, f: Family, c: ChainCoefficients) -> bool:
    """Is the isolated point e on the closure of the real family f (same fixed sines and signs, brackets zero)?"""
    Z = GROUPS[f.group]
    if any(e.sin[i] != f.base[i] for i in Z):
        return False
    b = brackets(c, e.sin)
    if any(b[j] != 0 for j in range(3) if j not in Z):
        return False
    for j in range(3):
        if j not in Z and j not in f.varying:
            if e.sin[j] != f.base[j] or e.cos_sign[j] != f.cos_sign[j]:
                return False
    return True


def family_in(small: Family, big: Family, c: ChainCoefficients) -> bool:
    """Is the family `small` contained in the closure of `big` (checked exactly on its base and base + directions)?"""
    if small.dimension >= big.dimension:
        return False
    Zb = GROUPS[big.group]
    points = [small.base] + [tuple(b + d for b, d in zip(small.base, dv)) for dv in small.directions]
    for s in points:
        if any(s[i] != big.base[i] for i in Zb):
            return False
        if any(x != 0 for j, x in enumerate(brackets(c, s)) if j not in Zb):
            return False
    for j in range(3):
        if j not in Zb and j not in big.varying:
            if j in small.varying or small.base[j] != big.base[j] or small.cos_sign[j] != big.cos_sign[j]:
                return False
    return True


def _maximal(families: list[Family], c: ChainCoefficients) -> list[Family]:
    """The families not contained in the closure of a family of higher dimension."""
    return [f for f in families if not any(family_in(f, g, c) for g in families if g is not f)]


def planar_equilibria(
    c: ChainCoefficients, progress: Callable[[float], None] | None = None
) -> PlanarSolution:
    """All planar equilibria of (10): each group (11)-(18) solved by the engine, families described exactly."""
    progress = progress or (lambda f: None)
    equilibria: list[PlanarEquilibrium] = []
    families: list[Family] = []
    reports: list[GroupReport] = []
    notes: list[str] = []
    complete = True
    for n, label in enumerate(GROUPS):
        eqs, variables = group_system(c, label)
        result = solve(System.from_sympy(eqs, variables), symmetries=group_symmetries(label))
        det = determinant(c, label)
        engine_dim = max((k.dimension for k in result.components), default=0)
        group_notes: list[str] = list(result.notes)
        if det != 0:
            found = _isolated(c, label, result.real)
            proven = result.complete
            if not proven:
                exact = _exact_group(c, label)
                key = lambda e: (e.sin, e.cos_sign)
                if {key(e) for e in found} <= {key(e) for e in exact}:
                    group_notes.append(
                        f"the engine certified {len(found)} real solutions; the group's solutions were completed by "
                        "exact linear algebra (rational sines, cosines +-sqrt(1 - sin^2)), radius 0"
                    )
                    certified = {key(e) for e in found}
                    found = found + [e for e in exact if key(e) not in certified]
                    proven = True
            equilibria += found
            complete &= proven
            reports.append(
                GroupReport(label, det, result.degree, proven, 0, len(found), 0, tuple(group_notes))
            )
        else:
            fams, complex_families = _families(c, label)
            families += fams
            if (complex_families > 0) != (engine_dim > 0) or not result.complete and not result.components:
                complete = False
                group_notes.append(
                    f"engine and analysis disagree: {complex_families} complex families, engine dimension {engine_dim}"
                )
            reports.append(GroupReport(label, det, None, False, engine_dim, 0, len(fams), tuple(group_notes)))
        progress((n + 1) / (len(GROUPS) + 1))
    kept = [e for e in equilibria if not any(on_family(e, f, c) for f in families)]
    if len(kept) < len(equilibria):
        notes.append(
            f"{len(equilibria) - len(kept)} solutions of group subsystems lie on families (not isolated)"
        )
    families = _maximal(families, c)
    degrees = [r.degree for r in reports]
    degree_sum = None if any(d is None for d in degrees) else sum(d for d in degrees if d is not None)
    whole_degree = None
    if degree_sum is not None:
        whole = solve(System.from_sympy(planar_system(c), VARIABLES))
        whole_degree = whole.degree if not whole.components else None
    else:
        notes.append(
            "families of equilibria: the isolated ones are complete, each family is described exactly"
        )
    if whole_degree is not None and whole_degree != degree_sum:
        notes.append(
            f"degree of (10) is {whole.degree}, the groups' degrees add up to {degree_sum}: "
            "some solutions of (10) are multiple (a cosine and its bracket vanish together)"
        )
    progress(1.0)
    return PlanarSolution(
        coefficients=c,
        equilibria=tuple(sorted(kept, key=lambda e: (e.group, e.alpha))),
        families=tuple(families),
        groups=tuple(reports),
        whole_degree=whole_degree,
        complete=complete,
        notes=tuple(notes),
    )


def direction_cosines(alpha: float, sin: float | None = None, cos: float | None = None) -> list[list[float]]:
    """Pitch-only direction-cosine matrix (seed 001 (1.1) with beta = gamma = 0): rows X, Y, Z; columns x, y, z.

    Exact sine and cosine may be given (then 0 stays 0 instead of cos(pi/2) = 6e-17).
    """
    sa = math.sin(alpha) if sin is None else float(sin)
    ca = math.cos(alpha) if cos is None else float(cos)
    return [[float(x) for x in row] for row in pitch_matrix(sa, ca)]
