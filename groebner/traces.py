"""Multiplicities from traces: Tr(M_{x_i^2}) sums mu(xi) x_i(xi)^2 over all solutions (Stickelberger).

Solved for the unknown orbit multiplicities in ball arithmetic; an integer is proven when its ball holds no other.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations

import flint

from groebner.certify import CertifiedPoint
from groebner.exact import precision


def trace_multiplicities(gb, std, points, unresolved, members) -> dict[int, int] | None:
    """Multiplicities from traces: Tr(M_{x_i^2}) = sum over all solutions of mu(xi) x_i(xi)^2 (Stickelberger).

    With the simple solutions' share subtracted, sum_O mu_O |O| x_i(xi_O)^2 = T_i is linear in the unknown
    orbit multiplicities mu_O. A square subsystem whose determinant excludes 0 is solved in ball arithmetic;
    if every mu_O's ball holds exactly one positive integer, that integer is proven: the true mu is an
    integer vector inside the balls. None when no such subsystem is found or a ball is too wide.
    """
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
