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

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from itertools import combinations
from typing import Any

from flint import arb, fmpq

from mechanics.core.derivation.generated import cached_code
from mechanics.core.geometry.parameters import Inertia, TwoBodyCoefficients
from mechanics.core.numbers.intervals import to_arb, to_fmpq
from mechanics.core.numbers.rationals import quotient, to_fraction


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
    """The pairs (i, j), i < j, of k bodies (0-based): the index set of the couplings N_ij, in the order of
    combinations (that of the N_ij arguments of the derived code, mechanics.core.derivation.symbolic)."""
    return list(combinations(range(k), 2))


@dataclass(frozen=True)
class _Compiled:
    k: int
    gradient: Callable
    hessian: Callable
    value: Callable


@cache
def compiled_potential(k: int) -> _Compiled:
    """2V, grad(2V) and 4 Hess(V) as integer-coefficient polynomial code, derived once per k and kept on disk."""
    namespace = cached_code(f"potential_k{k}", __file__, lambda: _derive(k))
    return _Compiled(
        k=k, gradient=namespace["gradient"], hessian=namespace["hessian"], value=namespace["value"]
    )


def _derive(k: int) -> str:
    """The code of 2V, grad(2V) and 4 Hess(V) for k bodies (sympy imported only here, when the cache misses)."""
    from mechanics.core.derivation.symbolic import potential_code

    return potential_code(k)


def _args(coeffs: PotentialCoefficients, Rs: Sequence) -> list:
    flat = [
        R[m][n] if isinstance(R, (list, tuple)) else R[m, n] for R in Rs for m in range(3) for n in range(3)
    ]
    Ns = [coeffs.pair(i, j) for i, j in body_pairs(coeffs.k)]
    args = flat + list(coeffs.D1) + list(coeffs.D3) + Ns
    if any(isinstance(x, arb) for x in args):  # Fraction * arb is not defined: lift exact rationals to balls
        args = [to_arb(x) if isinstance(x, Fraction) else x for x in args]
    elif all(isinstance(x, (int, Fraction, fmpq)) for x in args):  # exact: FLINT's rationals, 5-10x Python's
        args = [x if isinstance(x, fmpq) else to_fmpq(x) for x in args]
    return args


def _exact(x: Any) -> Any:
    """A FLINT rational back as a Fraction (exact answers are Fractions); anything else as it is."""
    return to_fraction(x) if isinstance(x, fmpq) else x


def _halves(x: Any, d: int) -> Any:
    """x / d exact (a Fraction) for FLINT's rationals and Fractions, divided in FLINT first; else in x's type."""
    return to_fraction(x / d) if isinstance(x, fmpq) else quotient(x, d)


def _check(coeffs: PotentialCoefficients, Rs: Sequence) -> None:
    if len(Rs) != coeffs.k:
        raise ValueError(f"{coeffs.k} bodies need {coeffs.k} rotation matrices, got {len(Rs)}")


def potential(coeffs: PotentialCoefficients, Rs: Sequence) -> Any:
    """V at R_1..R_k (SPEC.md V), in the number type of the inputs (float, Fraction, flint.arb)."""
    _check(coeffs, Rs)
    return quotient(_exact(compiled_potential(coeffs.k).value(*_args(coeffs, Rs))), 2)


def gradient(coeffs: PotentialCoefficients, Rs: Sequence) -> list:
    """dV/dtheta_i at theta = 0, body i turned about its x, y, z axes: the multiplied-out equations of SPEC.md (2.1)."""
    _check(coeffs, Rs)
    return [_halves(g, 2) for g in compiled_potential(coeffs.k).gradient(*_args(coeffs, Rs))]


def hessian(coeffs: PotentialCoefficients, Rs: Sequence) -> list[list]:
    """3k x 3k matrix d^2 V(R_i exp(theta_i^)) / dtheta^2 at theta = 0 (tangent-space Hessian), as nested lists."""
    _check(coeffs, Rs)
    H = compiled_potential(coeffs.k).hessian(*_args(coeffs, Rs))
    return [[_halves(h, 4) for h in row] for row in H]


def as_fraction_matrix(R) -> list[list[Fraction]]:
    """A 3x3 matrix of ints/Fractions/floats as exact Fractions (floats are taken at their exact binary value)."""
    return [
        [Fraction(R[m][n]) if isinstance(R, (list, tuple)) else Fraction(R[m, n]) for n in range(3)]
        for m in range(3)
    ]
