"""The Hessian of V: certified eigenvalue enclosures (Weyl + Ostrowski in ball arithmetic) and exact inertia."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from flint import arb, arb_mat, fmpq, fmpq_mat

from mechanics.core.numbers.intervals import Interval
from mechanics.core.numbers.intervals import is_exact as _is_exact
from mechanics.core.numbers.intervals import outward as _outward
from mechanics.core.numbers.intervals import to_arb as _to_arb


@dataclass(frozen=True)
class HessianEvidence:
    """Certified facts about the tangent-space Hessian of V: eigenvalue enclosures and inertia (negative, zero, positive)."""

    eigenvalues: tuple[Interval, ...]
    negative: int | None
    zero: int | None
    positive: int | None
    method: str


def _definite_eigh(H: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Floating eigenpairs of H - mu B, B = L L^T positive definite: eigh of L^-1 H L^-T, vectors L^-T V."""
    Linv = np.linalg.inv(np.linalg.cholesky(B))
    C = Linv @ H @ Linv.T
    lam, V = np.linalg.eigh((C + C.T) / 2)
    return lam, Linv.T @ V


def _float(x: Any) -> float:
    """`mid`, quicker for the balls and Fractions a Hessian holds."""
    if type(x) is arb:
        return float(x.mid())
    return (
        x.numerator / x.denominator if type(x) is Fraction else float(x)
    )  # Fraction.__float__, without the call


def _ball(x: Any) -> arb:
    """`to_arb`, quicker for the balls and Fractions a Hessian holds."""
    if type(x) is arb:
        return x
    return arb(fmpq(x.numerator, x.denominator)) if type(x) is Fraction else _to_arb(x)


def eigenvalue_enclosures(
    H: Sequence[Sequence[Any]], B: Sequence[Sequence[Any]] | None = None
) -> tuple[Interval, ...]:
    """Certified enclosures of the eigenvalues of symmetric H (ascending), by Weyl's and Ostrowski's theorems.

    With Q a floating approximation of the eigenvectors and Lam the floating eigenvalues, in ball arithmetic:
    E = Q^T H Q - diag(Lam) and F = Q^T Q - I.  Weyl: the k-th eigenvalue of Q^T H Q lies in Lam_k +- ||E||_F;
    Ostrowski: lambda_k(Q^T H Q) = t_k lambda_k(H) with t_k in [1 - ||F||_F, 1 + ||F||_F].
    With B (symmetric positive definite) the eigenvalues of the pencil H - mu B: Q approximates its B-orthonormal
    eigenvectors and F = Q^T B Q - I (Ostrowski for B = L L^T: S = L^T Q, S^T S = Q^T B Q).
    """
    n = len(H)
    Hf = np.array([[_float(x) for x in row] for row in H])
    Hf = (Hf + Hf.T) / 2
    if B is None:
        lam, Q = np.linalg.eigh(Hf)
    else:
        Bf = np.array([[_float(x) for x in row] for row in B])
        lam, Q = _definite_eigh(Hf, (Bf + Bf.T) / 2)
    Ha = arb_mat([[_ball(x) for x in row] for row in H])
    Qa = arb_mat(Q.tolist())
    Hp = Qa.transpose() * Ha * Qa
    Fp = Qa.transpose() * (Qa if B is None else arb_mat([[_ball(x) for x in row] for row in B]) * Qa)
    hp, fp, lams = Hp.entries(), Fp.entries(), lam.tolist()
    e2 = arb(0)
    f2 = arb(0)
    for i in range(n):
        for j in range(n):  # off the diagonal x - 0 is x: each entry is rounded at this precision already
            d = hp[n * i + j] - arb(lams[i]) if i == j else hp[n * i + j]
            e2 += d * d
            g = fp[n * i + j] - 1 if i == j else fp[n * i + j]
            f2 += g * g
    e, f = e2.upper().sqrt(), f2.upper().sqrt()  # sums of squares: sqrt of their upper bounds
    if not f < 1:
        raise ArithmeticError("eigenvector approximation not orthogonal enough")
    t = 1 + f.union(-f)  # [1 - f, 1 + f]
    return tuple(_outward((arb(float(lam[k])) + e.union(-e)) / t) for k in range(n))


def _fraction(x: Any) -> Fraction:
    return x if type(x) is Fraction else Fraction(x)


def exact_inertia(H: Sequence[Sequence[Any]]) -> tuple[int, int, int]:
    """(negative, zero, positive) eigenvalue counts of a symmetric rational matrix, exactly.

    The characteristic polynomial p(x) = det(x I - H) of a symmetric matrix has only real roots, so Descartes' rule
    of signs counts its positive roots exactly; zero roots are the lowest vanishing coefficients.
    """
    n = len(H)
    m = fmpq_mat([[fmpq(q.numerator, q.denominator) for q in map(_fraction, row)] for row in H])
    c = m.charpoly().coeffs()  # c[0] + c[1] x + ... + x^n, fmpq
    zero = next(i for i, v in enumerate(c) if v != 0)
    signs = [v > 0 for v in c[zero:] if v != 0]
    positive = sum(1 for a, b in zip(signs, signs[1:]) if a != b)
    return n - positive - zero, zero, positive


def hessian_evidence(H: Sequence[Sequence[Any]]) -> HessianEvidence:
    """Eigenvalue enclosures and inertia of H; exact counts for int/Fraction entries, certified by enclosures otherwise."""
    encl = eigenvalue_enclosures(H)
    if all(_is_exact(x) for row in H for x in row):
        neg, zero, pos = exact_inertia(H)
        return HessianEvidence(
            encl, neg, zero, pos, "exact: Descartes' rule on the characteristic polynomial"
        )
    if any(e.contains_zero() or not (e.lo <= e.hi) for e in encl):
        neg = sum(1 for e in encl if e.hi < 0)
        pos = sum(1 for e in encl if e.lo > 0)
        return HessianEvidence(
            encl, None, None, None, f"ball arithmetic: {neg} < 0, {pos} > 0, rest unresolved"
        )
    neg = sum(1 for e in encl if e.hi < 0)
    return HessianEvidence(encl, neg, 0, len(encl) - neg, "ball arithmetic: Weyl and Ostrowski enclosures")
