"""The potential V of the Jacobi (energy) integral on SO(3)^k, its gradient and tangent-space Hessian.

For k bodies with direction-cosine matrices x^(i) (rows X, Y, Z orbital axes; columns x, y, z body axes),

    V = sum_i [ -D1_i/2 x21^2 + D3_i/2 x22^2 + 3 D1_i/2 x31^2 - 3 D3_i/2 x32^2 ]
        + sum_{i<j} N_ij (x21^(i) x21^(j) - 3 x31^(i) x31^(j))

which is -(T0 + U)/omega0^2 of seed 000 (the expression before "Плоская задача"), with D1_i = A_i - C_i - L_i,
D3_i = C_i - B_i. For the two-body model of seed 001, L_i = M a_i^2 and N_12 = N3 = -M a1 a2 = -K, which gives
the SPEC.md form  ... - K (a21 b21 - 3 a31 b31).

Tangent coordinates: body i is turned as R_i -> R_i exp(theta_i^) (small rotations about the body's own axes).
The Hessian is the matrix of second derivatives of V(R_i exp(theta_i^)) at theta = 0; at a critical point of V it
is the Riemannian Hessian (independent of the choice of coordinates up to congruence).
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from pathlib import Path
from typing import Any

import sympy as sp
from flint import arb, fmpq
from sympy.printing.pycode import PythonCodePrinter

from mechanics.core.parameters import Inertia, TwoBodyCoefficients
from mechanics.core.rationals import quotient

LETTERS = "abcdefgh"  # a_mn for body 1, b_mn for body 2, c_mn for body 3 (seed 001 naming, extended)


@dataclass(frozen=True)
class PotentialCoefficients:
    """Coefficients of V for k bodies: D1_i, D3_i per body and N_ij per pair i < j (seed 000, -(T0+U))."""

    D1: tuple[Any, ...]
    D3: tuple[Any, ...]
    N: tuple[tuple[tuple[int, int], Any], ...] = ()

    @property
    def k(self) -> int:
        """Number of bodies."""
        return len(self.D1)

    def pair(self, i: int, j: int) -> Any:
        """N_ij for 0-based bodies i < j, zero if the pair is not coupled."""
        return dict(self.N).get((i, j), 0)


def rigid_body_coefficients(inertia: Inertia) -> PotentialCoefficients:
    """One rigid body: D1 = A - C, D3 = C - B (SPEC.md, "Model: one rigid body")."""
    return PotentialCoefficients(D1=(inertia.A - inertia.C,), D3=(inertia.C - inertia.B,))


def two_body_potential_coefficients(c: TwoBodyCoefficients) -> PotentialCoefficients:
    """Two bodies of seed 001: N_12 = -K, so that V carries -K (a21 b21 - 3 a31 b31) (SPEC.md)."""
    return PotentialCoefficients(D1=tuple(c.D1), D3=tuple(c.D3), N=(((0, 1), -c.K),))


def body_pairs(k: int) -> list[tuple[int, int]]:
    """The pairs (i, j), i < j, of k bodies (0-based): the index set of the couplings N_ij."""
    return [(i, j) for i in range(k) for j in range(i + 1, k)]


def rotation_symbols(k: int) -> list[sp.Matrix]:
    """Symbolic direction-cosine matrices a_mn, b_mn, ... (row = orbital axis, column = body axis)."""
    return [sp.Matrix(3, 3, lambda m, n, L=LETTERS[i]: sp.Symbol(f"{L}{m + 1}{n + 1}")) for i in range(k)]


def coefficient_symbols(k: int) -> tuple[list[sp.Symbol], list[sp.Symbol], list[sp.Symbol]]:
    """Symbols D1_i, D3_i (i = 1..k) and N_ij (i < j, 1-based names)."""
    D1 = [sp.Symbol(f"D1_{i + 1}") for i in range(k)]
    D3 = [sp.Symbol(f"D3_{i + 1}") for i in range(k)]
    N = [sp.Symbol(f"N_{i + 1}{j + 1}") for i, j in body_pairs(k)]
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
    for (i, j), n in zip(body_pairs(len(Rs)), N):
        V += n * (Rs[i][1, 0] * Rs[j][1, 0] - 3 * Rs[i][2, 0] * Rs[j][2, 0])
    return V


def hat(w: Sequence) -> sp.Matrix:
    """The skew matrix w^ with w^ v = w x v."""
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def exp_second_order(theta: Sequence) -> sp.Matrix:
    """exp(theta^) to second order: I + theta^ + theta^2 / 2."""
    W = hat(theta)
    return sp.eye(3) + W + W * W / 2


@dataclass(frozen=True)
class _Compiled:
    k: int
    gradient: Callable
    hessian: Callable
    value: Callable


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


def _cache_dir() -> Path:
    """Where derived code is kept across restarts: ORBEQ_CACHE, else $XDG_CACHE_HOME/orbeq, else ~/.cache/orbeq."""
    root = os.environ.get("ORBEQ_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "orbeq"
    )
    return Path(root)


def cached_code(tag: str, source: str, derive: Callable[[], str]) -> dict:
    """Exec the generated module `tag`: from the disk cache (keyed by the deriving file's text, this file's and
    sympy's version) or derived anew by `derive()` and written there atomically. A restart derives nothing."""
    stamp = Path(source).read_bytes() + Path(__file__).read_bytes() + sp.__version__.encode()
    path = _cache_dir() / f"{tag}_{hashlib.sha256(stamp).hexdigest()[:16]}.py"
    try:
        text = path.read_text()
    except OSError:
        text = derive()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(text)
            os.replace(tmp, path)  # atomic: a concurrent reader sees the whole file or none
        except OSError:
            pass  # a read-only home: derive again next time, never fail the answer
    namespace: dict = {}
    exec(compile(text, f"<orbeq {tag}>", "exec"), namespace)
    return namespace


@cache
def _compiled(k: int) -> _Compiled:
    """2V, grad(2V) and 4 Hess(V) as integer-coefficient polynomial code, derived once per k and kept on disk."""
    namespace = cached_code(f"potential_k{k}", __file__, lambda: _derive(k))
    return _Compiled(
        k=k, gradient=namespace["gradient"], hessian=namespace["hessian"], value=namespace["value"]
    )


def _derive(k: int) -> str:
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


def _args(coeffs: PotentialCoefficients, Rs: Sequence) -> list:
    flat = [
        R[m][n] if isinstance(R, (list, tuple)) else R[m, n] for R in Rs for m in range(3) for n in range(3)
    ]
    Ns = [coeffs.pair(i, j) for i, j in body_pairs(coeffs.k)]
    args = flat + list(coeffs.D1) + list(coeffs.D3) + Ns
    if any(isinstance(x, arb) for x in args):  # Fraction * arb is not defined: lift exact rationals to balls
        args = [arb(fmpq(x.numerator, x.denominator)) if isinstance(x, Fraction) else x for x in args]
    return args


def _check(coeffs: PotentialCoefficients, Rs: Sequence) -> None:
    if len(Rs) != coeffs.k:
        raise ValueError(f"{coeffs.k} bodies need {coeffs.k} rotation matrices, got {len(Rs)}")


def potential(coeffs: PotentialCoefficients, Rs: Sequence) -> Any:
    """V at R_1..R_k (SPEC.md V), in the number type of the inputs (float, Fraction, flint.arb)."""
    _check(coeffs, Rs)
    return quotient(_compiled(coeffs.k).value(*_args(coeffs, Rs)), 2)


def gradient(coeffs: PotentialCoefficients, Rs: Sequence) -> list:
    """dV/dtheta_i at theta = 0, body i turned about its x, y, z axes: the multiplied-out equations of SPEC.md (2.1)."""
    _check(coeffs, Rs)
    return [quotient(g, 2) for g in _compiled(coeffs.k).gradient(*_args(coeffs, Rs))]


def hessian(coeffs: PotentialCoefficients, Rs: Sequence) -> list[list]:
    """3k x 3k matrix d^2 V(R_i exp(theta_i^)) / dtheta^2 at theta = 0 (tangent-space Hessian), as nested lists."""
    _check(coeffs, Rs)
    return [[quotient(h, 4) for h in row] for row in _compiled(coeffs.k).hessian(*_args(coeffs, Rs))]


def as_fraction_matrix(R) -> list[list[Fraction]]:
    """A 3x3 matrix of ints/Fractions/floats as exact Fractions (floats are taken at their exact binary value)."""
    return [
        [Fraction(R[m][n]) if isinstance(R, (list, tuple)) else Fraction(R[m, n]) for n in range(3)]
        for m in range(3)
    ]
