"""Stability verdicts with evidence (SPEC.md, "What a stability verdict means").

Two tests, in this order:

* the energy test: the Hessian of V on the tangent space of SO(3)^k (mechanics.potential); positive definite means
  Lyapunov stability by the Jacobi integral (seed 000, conditions (24); seed 001 section 3).  The eigenvalues are
  enclosed rigorously (Weyl + Ostrowski bounds in ball arithmetic around a floating eigendecomposition) and, for
  exact input, the inertia is counted exactly (Descartes' rule on the characteristic polynomial, exact for the
  real-rooted characteristic polynomial of a symmetric matrix; Sylvester's law of inertia).
* the linearisation M q'' + G q' + K q = 0 (mechanics.linearization), with K = the same Hessian: an eigenvalue of
  the pencil lambda^2 M + lambda G + K with positive real part means instability; all on the imaginary axis means
  stable in the first approximation (linearly_stable).

An odd number of negative Hessian eigenvalues proves instability without kinetic data: det K < 0 while
det(lambda^2 M + lambda G + K) -> +inf as lambda -> +inf (M positive definite), so a real positive root exists.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from typing import Any, Literal, Sequence

import numpy as np
from flint import arb, arb_mat, fmpq, fmpq_mat

from mechanics.potential import PotentialCoefficients, hessian

VerdictName = Literal["stable", "unstable", "linearly_stable", "undetermined"]

RULE_ENERGY = "energy: Hessian of V positive definite (Lyapunov function from the Jacobi integral)"
RULE_ODD = "odd number of negative Hessian eigenvalues: det K < 0, so the pencil has a real positive eigenvalue"
RULE_PENCIL_UNSTABLE = "linearisation: a pencil eigenvalue has positive real part"
RULE_PENCIL_CENTRE = (
    "linearisation: even nonzero number of negative Hessian eigenvalues, all pencil eigenvalues on the imaginary axis"
)
RULE_ZERO = "zero Hessian eigenvalue: the quadratic tests do not decide"
RULE_UNRESOLVED = "a Hessian eigenvalue enclosure contains 0 at this precision: the energy test does not decide"
RULE_NO_KINETIC = "even nonzero number of negative Hessian eigenvalues and no kinetic energy: linearisation out of reach"

OUT_OF_REACH_DIMENSIONLESS = (
    "linearly_stable and unstable-by-linearisation are out of reach: dimensionless input (m1, m2, n1, n2) fixes V "
    "but not the kinetic energy T, so the gyroscopic linearisation M q'' + G q' + K q = 0 cannot be formed"
)


@dataclass(frozen=True)
class Interval:
    """A closed real interval [lo, hi] (outward-rounded floats) certified to contain a value."""

    lo: float
    hi: float

    def contains_zero(self) -> bool:
        """True when 0 lies in [lo, hi]."""
        return self.lo <= 0.0 <= self.hi


@dataclass(frozen=True)
class HessianEvidence:
    """Certified facts about the tangent-space Hessian of V: eigenvalue enclosures and inertia (negative, zero, positive)."""

    eigenvalues: tuple[Interval, ...]
    negative: int | None
    zero: int | None
    positive: int | None
    method: str


@dataclass(frozen=True)
class Pencil:
    """The linearisation M q'' + G q' + K q = 0 in small body-frame rotations (G skew, M and K symmetric)."""

    M: np.ndarray
    G: np.ndarray
    K: np.ndarray


@dataclass(frozen=True)
class StabilityVerdict:
    """One verdict of SPEC.md with its evidence: Hessian enclosures, negative count, pencil eigenvalues, deciding rule."""

    verdict: VerdictName
    rule: str
    hessian: HessianEvidence
    pencil_eigenvalues: tuple[complex, ...] | None = None
    out_of_reach: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict:
        """JSON-ready form (complex numbers as [re, im])."""
        d = asdict(self)
        d["hessian"]["eigenvalues"] = [[e.lo, e.hi] for e in self.hessian.eigenvalues]
        if self.pencil_eigenvalues is not None:
            d["pencil_eigenvalues"] = [[z.real, z.imag] for z in self.pencil_eigenvalues]
        d["out_of_reach"] = list(self.out_of_reach)
        d["negative_count"] = self.hessian.negative
        return d


# ---------------------------------------------------------------------------------------------------------------
# Hessian: certified eigenvalue enclosures and inertia


def _is_exact(x: Any) -> bool:
    return isinstance(x, (int, Fraction)) and not isinstance(x, bool)


def _to_arb(x: Any) -> arb:
    if isinstance(x, arb):
        return x
    if isinstance(x, Fraction):
        return arb(fmpq(x.numerator, x.denominator))
    if isinstance(x, int):
        return arb(x)
    return arb(float(x))  # a float is taken at its exact binary value


def _mid(x: Any) -> float:
    return float(x.mid()) if isinstance(x, arb) else float(x)


def _outward(x: arb) -> Interval:
    lo, hi = float(x.lower()), float(x.upper())
    return Interval(math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf))


def eigenvalue_enclosures(H: Sequence[Sequence[Any]]) -> tuple[Interval, ...]:
    """Certified enclosures of the eigenvalues of symmetric H (ascending), by Weyl's and Ostrowski's theorems.

    With Q a floating approximation of the eigenvectors and Lam the floating eigenvalues, in ball arithmetic:
    E = Q^T H Q - diag(Lam) and F = Q^T Q - I.  Weyl: the k-th eigenvalue of Q^T H Q lies in Lam_k +- ||E||_F;
    Ostrowski: lambda_k(Q^T H Q) = t_k lambda_k(H) with t_k in [1 - ||F||_F, 1 + ||F||_F].
    """
    n = len(H)
    Hf = np.array([[_mid(x) for x in row] for row in H])
    Hf = (Hf + Hf.T) / 2
    lam, Q = np.linalg.eigh(Hf)
    Ha = arb_mat([[_to_arb(x) for x in row] for row in H])
    Qa = arb_mat([[float(Q[i, j]) for j in range(n)] for i in range(n)])
    Hp = Qa.transpose() * Ha * Qa
    Fp = Qa.transpose() * Qa
    e2 = arb(0)
    f2 = arb(0)
    for i in range(n):
        for j in range(n):
            d = Hp[i, j] - (arb(float(lam[i])) if i == j else 0)
            e2 += d * d
            g = Fp[i, j] - (1 if i == j else 0)
            f2 += g * g
    e, f = e2.upper().sqrt(), f2.upper().sqrt()  # sums of squares: sqrt of their upper bounds
    if not f < 1:
        raise ArithmeticError("eigenvector approximation not orthogonal enough")
    t = 1 + f.union(-f)  # [1 - f, 1 + f]
    return tuple(_outward((arb(float(lam[k])) + e.union(-e)) / t) for k in range(n))


def exact_inertia(H: Sequence[Sequence[Any]]) -> tuple[int, int, int]:
    """(negative, zero, positive) eigenvalue counts of a symmetric rational matrix, exactly.

    The characteristic polynomial p(x) = det(x I - H) of a symmetric matrix has only real roots, so Descartes' rule
    of signs counts its positive roots exactly; zero roots are the lowest vanishing coefficients.
    """
    n = len(H)
    m = fmpq_mat([[fmpq(Fraction(x).numerator, Fraction(x).denominator) for x in row] for row in H])
    c = [Fraction(int(q.p), int(q.q)) for q in m.charpoly().coeffs()]  # c[0] + c[1] x + ... + x^n
    zero = next(i for i, v in enumerate(c) if v != 0)
    signs = [v > 0 for v in c[zero:] if v != 0]
    positive = sum(1 for a, b in zip(signs, signs[1:]) if a != b)
    return n - positive - zero, zero, positive


def hessian_evidence(H: Sequence[Sequence[Any]]) -> HessianEvidence:
    """Eigenvalue enclosures and inertia of H; exact counts for int/Fraction entries, certified by enclosures otherwise."""
    encl = eigenvalue_enclosures(H)
    if all(_is_exact(x) for row in H for x in row):
        neg, zero, pos = exact_inertia(H)
        return HessianEvidence(encl, neg, zero, pos, "exact: Descartes' rule on the characteristic polynomial")
    if any(e.contains_zero() or not (e.lo <= e.hi) for e in encl):
        neg = sum(1 for e in encl if e.hi < 0)
        pos = sum(1 for e in encl if e.lo > 0)
        return HessianEvidence(encl, None, None, None, f"ball arithmetic: {neg} < 0, {pos} > 0, rest unresolved")
    neg = sum(1 for e in encl if e.hi < 0)
    return HessianEvidence(encl, neg, 0, len(encl) - neg, "ball arithmetic: Weyl and Ostrowski enclosures")


# ---------------------------------------------------------------------------------------------------------------
# Pencil


def pencil_eigenvalues(p: Pencil) -> tuple[complex, ...]:
    """Finite eigenvalues of lambda^2 M + lambda G + K via the 2n x 2n companion pencil (scipy.linalg.eig)."""
    from scipy.linalg import eig

    n = p.M.shape[0]
    I, Z = np.eye(n), np.zeros((n, n))
    A = np.block([[Z, I], [-p.K, -p.G]])
    B = np.block([[I, Z], [Z, p.M]])
    w = eig(A, B, right=False)
    return tuple(complex(z) for z in w if np.isfinite(z))


def _scale(p: Pencil) -> float:
    return max(1.0, float(np.abs(p.K).max()), float(np.abs(p.G).max())) / max(1e-300, float(np.abs(p.M).max()))


def judge(
    H: Sequence[Sequence[Any]], pencil: Pencil | None = None, out_of_reach: tuple[str, ...] = ()
) -> StabilityVerdict:
    """The verdict rules of SPEC.md applied to the Hessian H of V and, if the kinetic energy is known, the pencil."""
    ev = hessian_evidence(H)
    lam = pencil_eigenvalues(pencil) if pencil is not None else None
    tol = 1e-8 * math.sqrt(_scale(pencil)) if pencil is not None else 0.0
    growing = lam is not None and any(z.real > tol for z in lam)

    def verdict(v: VerdictName, rule: str, reach: tuple[str, ...] = ()) -> StabilityVerdict:
        return StabilityVerdict(v, rule, ev, lam, reach)

    if ev.negative == 0 and ev.zero == 0:
        return verdict("stable", RULE_ENERGY)
    if ev.negative is not None and ev.negative % 2 == 1 and ev.zero == 0:
        return verdict("unstable", RULE_ODD)
    if growing:
        return verdict("unstable", RULE_PENCIL_UNSTABLE)
    if ev.zero is None:
        return verdict("undetermined", RULE_UNRESOLVED, out_of_reach)
    if ev.zero > 0:
        return verdict("undetermined", RULE_ZERO, out_of_reach)
    if lam is None:
        return verdict("undetermined", RULE_NO_KINETIC, out_of_reach)
    return verdict("linearly_stable", RULE_PENCIL_CENTRE)


# ---------------------------------------------------------------------------------------------------------------
# Model helpers


def _exactify(R: Any) -> list[list[Any]]:
    """Rows of R; ints, Fractions and arb balls kept, floats kept (treated as exact binary values)."""
    return [[R[m][n] for n in range(3)] for m in range(3)]


def potential_verdict(
    coeffs: PotentialCoefficients, Rs: Sequence[Any], pencil: Pencil | None = None, dimensionless: bool = False
) -> StabilityVerdict:
    """Verdict at R_1..R_k from the coefficients of V and, when known, the linearisation pencil."""
    H = hessian(coeffs, [_exactify(R) for R in Rs])
    return judge(H, pencil, (OUT_OF_REACH_DIMENSIONLESS,) if dimensionless else ())


def rigid_body_verdict(inertia: Any, R: Any) -> StabilityVerdict:
    """Verdict for one rigid body (moments A, B, C; mechanics.parameters.Inertia) at equilibrium R (SPEC.md)."""
    from mechanics.linearization import linearize, potential_coefficients, rigid_body_chain

    chain = rigid_body_chain(inertia)
    return potential_verdict(potential_coefficients(chain), [R], linearize(chain, [R]))


def two_body_verdict(source: Any, R1: Any, R2: Any) -> StabilityVerdict:
    """Verdict for the two-body model of seed 001 at (R1, R2).

    `source` is either a pair (body1, body2) of mechanics.parameters.HingedBody (physical input: energy test and
    linearisation) or a mechanics.parameters.TwoBodyCoefficients (dimensionless input, e.g. from
    dimensionless_coefficients(m1, m2, n1, n2, coupling_sign): energy test only, the rest is reported out of reach).
    """
    from mechanics.linearization import linearize, potential_coefficients, two_body_chain
    from mechanics.potential import two_body_potential_coefficients

    if isinstance(source, tuple):
        chain = two_body_chain(*source)
        return potential_verdict(potential_coefficients(chain), [R1, R2], linearize(chain, [R1, R2]))
    return potential_verdict(two_body_potential_coefficients(source), [R1, R2], None, dimensionless=True)


def chain_verdict(chain: Any, Rs: Sequence[Any]) -> StabilityVerdict:
    """Verdict for any chain of hinged bodies (mechanics.linearization.Chain), e.g. the three-body chain of seed 000."""
    from mechanics.linearization import linearize, potential_coefficients

    return potential_verdict(potential_coefficients(chain), list(Rs), linearize(chain, list(Rs)))
