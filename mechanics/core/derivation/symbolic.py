"""V, the skew matrix and exp(theta^) as sympy expressions: the symbolic side of mechanics.core.derivation.potential.

Only derivations import this module (sympy is heavy to import): the numeric code runs the polynomial code printed
here and kept on disk by mechanics.core.derivation.generated.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

LETTERS = "abcdefgh"  # a_mn for body 1, b_mn for body 2, c_mn for body 3 (seed 001 naming, extended)


def rotation_symbols(k: int) -> list[sp.Matrix]:
    """Symbolic direction-cosine matrices a_mn, b_mn, ... (row = orbital axis, column = body axis)."""
    return [sp.Matrix(3, 3, lambda m, n, L=LETTERS[i]: sp.Symbol(f"{L}{m + 1}{n + 1}")) for i in range(k)]


def coefficient_symbols(k: int) -> tuple[list[sp.Symbol], list[sp.Symbol], list[sp.Symbol]]:
    """Symbols D1_i, D3_i (i = 1..k) and N_ij (i < j, 1-based names, pairs in the order of combinations)."""
    D1 = [sp.Symbol(f"D1_{i + 1}") for i in range(k)]
    D3 = [sp.Symbol(f"D3_{i + 1}") for i in range(k)]
    N = [sp.Symbol(f"N_{i + 1}{j + 1}") for i, j in combinations(range(k), 2)]
    return D1, D3, N


def potential_expr(Rs: Sequence[sp.Matrix], D1: Sequence, D3: Sequence, N: Sequence) -> sp.Expr:
    """V of the energy integral (SPEC.md; seed 000 -(T0 + U)/omega0^2 up to constants) as a sympy expression."""
    V = sp.Integer(0)
    for R, d1, d3 in zip(Rs, D1, D3):
        V += (
            -d1 / 2 * R[1, 0] ** 2
            + d3 / 2 * R[1, 1] ** 2
            + 3 * d1 / 2 * R[2, 0] ** 2
            - 3 * d3 / 2 * R[2, 1] ** 2
        )
    for (i, j), n in zip(combinations(range(len(Rs)), 2), N):
        V += n * (Rs[i][1, 0] * Rs[j][1, 0] - 3 * Rs[i][2, 0] * Rs[j][2, 0])
    return V


def hat(w: Sequence) -> sp.Matrix:
    """The skew matrix w^ with w^ v = w x v."""
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def exp_second_order(theta: Sequence) -> sp.Matrix:
    """exp(theta^) to second order: I + theta^ + theta^2 / 2."""
    W = hat(theta)
    return sp.eye(3) + W + W * W / 2


class _ProductPrinter(PythonCodePrinter):
    """Prints x**n as x*x*...*x: ball arithmetic squares a ball around 0 correctly only as a product."""

    def _print_Pow(self, expr, rational=False):
        if expr.exp.is_Integer and 1 < expr.exp <= 8:
            base = self.parenthesize(expr.base, 100)
            return "(" + "*".join([base] * int(expr.exp)) + ")"
        return super()._print_Pow(expr, rational=rational)


def polynomial_code(name: str, args, expr) -> str:
    """Python source of def name(*args): return expr (nested lists kept), powers written as products."""
    printer = _ProductPrinter({"fully_qualified_modules": False})

    def show(e):
        if isinstance(e, list):
            return "[" + ", ".join(show(x) for x in e) + "]"
        return printer.doprint(e)

    return f"def {name}({', '.join(str(a) for a in args)}):\n    return {show(expr)}\n"


def potential_code(k: int) -> str:
    """Derive 2V, grad(2V) and 4 Hess(V) with sympy (tangent coordinates theta, second order) and print them as code."""
    Rs = rotation_symbols(k)
    D1, D3, N = coefficient_symbols(k)
    theta = [sp.symbols(f"theta{i + 1}_1:4") for i in range(k)]
    flat_theta = [t for th in theta for t in th]
    moved = [R * exp_second_order(th) for R, th in zip(Rs, theta)]
    V = sp.expand(potential_expr(moved, D1, D3, N))
    zero = {t: 0 for t in flat_theta}
    grad2 = [sp.expand(2 * sp.diff(V, t).subs(zero)) for t in flat_theta]
    hess4 = [[sp.expand(4 * sp.diff(V, s, t).subs(zero)) for t in flat_theta] for s in flat_theta]
    V2 = sp.expand(2 * potential_expr(Rs, D1, D3, N))
    for e in [V2, *grad2, *(h for row in hess4 for h in row)]:
        assert all(c.is_integer for c in sp.Poly(e, *e.free_symbols).coeffs()) if e != 0 else True
    args = [x for R in Rs for x in R] + D1 + D3 + N
    return (
        polynomial_code("gradient", args, grad2)
        + polynomial_code("hessian", args, hess4)
        + polynomial_code("value", args, V2)
    )
