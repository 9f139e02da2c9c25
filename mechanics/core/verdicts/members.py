"""Exact rational members of a family of equilibria, found among rational rotations and checked exactly.

A family that a body's spin about a principal axis generates passes through signed permutation matrices; turned about
body axes by the angle with (cos, sin) = (3/5, 4/5), up to three times, they meet the strata (zero patterns) the
families are listed on.  A candidate is a member when it satisfies every equation of the family's Component exactly
('p', 'p = 0' vanish, 'p != 0' does not) and grad V = 0 exactly.  Families through irrational points only (e.g. the
other body at sqrt(41)/21) have no such member: None.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable, Sequence
from fractions import Fraction
from functools import cache

import sympy

from groebner import Component
from mechanics.core.geometry.parameters import determinant

Matrix = list[list[Fraction]]

C, S = Fraction(3, 5), Fraction(4, 5)


def _product(X: Matrix, Y: Matrix) -> Matrix:
    return [[sum((X[i][m] * Y[m][j] for m in range(3)), Fraction(0)) for j in range(3)] for i in range(3)]


def turn(axis: int) -> Matrix:
    """The exact rotation about body axis `axis` (0, 1, 2: x, y, z) with cos = 3/5, sin = 4/5."""
    a, b = (axis + 1) % 3, (axis + 2) % 3
    E = [[Fraction(int(i == j)) for j in range(3)] for i in range(3)]
    E[a][a], E[a][b], E[b][a], E[b][b] = C, -S, S, C
    return E


@cache
def candidates() -> tuple[tuple[tuple[Fraction, ...], ...], ...]:
    """Rational rotations tried as members: the 24 signed permutation matrices of det 1, each alone and turned about
    up to three body axes in turn (the turns make chosen entries nonzero, as a family's stratum may require)."""
    perms = []
    for p in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            P = [[Fraction(signs[i] if j == p[i] else 0) for j in range(3)] for i in range(3)]
            if determinant(P) == 1:
                perms.append(P)
    turns = [seq for n in range(4) for seq in itertools.product(range(3), repeat=n)]
    out = []
    for P in perms:
        for seq in turns:
            R = P
            for a in seq:
                R = _product(R, turn(a))
            out.append(tuple(tuple(row) for row in R))
    return tuple(dict.fromkeys(out))  # each rotation once, in order


def _nonzero(c: Component) -> list[str]:
    """The variables c requires nonzero ('v != 0'), read without parsing (a quick first filter)."""
    return [
        t.split("!=")[0].strip()
        for t in c.equations
        if t.endswith("!= 0") and t.split("!=")[0].strip().isidentifier()
    ]


@cache
def _condition(text: str) -> tuple[tuple[str, ...], tuple[tuple[Fraction, tuple[int, ...]], ...], bool]:
    """One of a Component's equations as (variables, terms of its polynomial, must_vanish): 'p' and 'p = 0' vanish,
    'p != 0' does not. Terms are (rational coefficient, exponents), evaluated exactly in Fractions."""
    if "!=" in text:
        lhs, rhs, zero = *text.split("!="), False
    elif "=" in text:
        lhs, rhs, zero = *text.split("="), True
    else:
        lhs, rhs, zero = text, "0", True
    names = tuple(dict.fromkeys(re.findall(r"[A-Za-z_]\w*", text)))
    symbols = {v: sympy.Symbol(v) for v in names}
    expr = sympy.sympify(lhs.replace("^", "**"), locals=symbols) - sympy.sympify(
        rhs.replace("^", "**"), locals=symbols
    )
    if not names:
        return (), ((Fraction(str(expr)), ()),), zero
    poly = sympy.Poly(expr, *(symbols[v] for v in names))
    terms = tuple((Fraction(int(c.p), int(c.q)), tuple(m)) for m, c in poly.terms())
    return names, terms, zero


def _value(terms, values: Sequence[Fraction]) -> Fraction:
    total = Fraction(0)
    for coeff, exps in terms:
        t = coeff
        for v, e in zip(values, exps):
            if e:
                t *= v**e
        total += t
    return total


def values_of(variables: Sequence[str], Rs: Sequence[Matrix]) -> dict[str, Fraction]:
    """Rows 2, 3 of each body's matrix as the Component's variables (6 per body, in order)."""
    flat = [R[m][n] for R in Rs for m in (1, 2) for n in range(3)]
    return dict(zip(variables, flat))


def satisfies(c: Component, values: dict[str, Fraction], only: set[str] | None = None) -> bool:
    """Do these exact values satisfy the equations of c (with `only`: those whose variables all lie in `only`)?"""
    if any(values.get(v, 0) != 0 for v in c.zero_variables if only is None or v in only):
        return False
    for v in _nonzero(c):
        if (only is None or v in only) and values[v] == 0:
            return False
    for text in c.equations:
        names, terms, zero = _condition(text)
        if only is not None and not set(names) <= only:
            continue
        if (_value(terms, [values[k] for k in names]) == 0) != zero:
            return False
    return True


MAX_PAIRS = 4096
"""Combinations of per-body candidates tried at most (each candidate already fits its own body's equations)."""


def rational_member(
    c: Component, variables: Sequence[str], equilibrium: Callable[[list[Matrix]], bool]
) -> list[Matrix] | None:
    """Exact rational rotations, one per body (6 variables each), on the family c and an equilibrium, or None."""
    k = len(variables) // 6
    per_body = []
    for i in range(k):
        own = set(variables[6 * i : 6 * i + 6])
        fits = []
        for cand in candidates():
            R = [list(row) for row in cand]
            if satisfies(c, values_of(variables[6 * i : 6 * i + 6], [R]), own):
                fits.append(R)
        if not fits:
            return None
        per_body.append(fits)
    for pick in itertools.islice(itertools.product(*per_body), MAX_PAIRS):
        Rs = list(pick)
        if satisfies(c, values_of(variables, Rs)) and equilibrium(Rs):
            return Rs
    return None


def spin_generated(
    c: Component, variables: Sequence[str], Rs: Sequence[Matrix], spins: Sequence[tuple[int, int]]
) -> bool:
    """Is the family c, through the exact member Rs, generated by the spins (body, axis)? Each spin (a turn of that
    body about that body axis) keeps the member on c, checked exactly, and c has no more dimensions than spins."""
    if not spins or c.dimension > len(spins):
        return False
    for body, axis in spins:
        turned = [R if j != body else _product(R, turn(axis)) for j, R in enumerate(Rs)]
        if not satisfies(c, values_of(variables, turned)):
            return False
    return True
