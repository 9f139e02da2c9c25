"""Stability verdicts with evidence and margins (SPEC.md, "What a stability verdict means").

Before the tests, tangent coordinates that are not degrees of freedom (a rod's spin about its own axis,
mechanics.core.derivation.linearization.frozen_coordinates) are removed.  Then, in this order:

* the energy test: the Hessian of V on the tangent space of SO(3)^k (mechanics.core.derivation.potential); positive definite means
  Lyapunov stability by the Jacobi integral (seed 000, conditions (24); seed 001 section 3).  Eigenvalues enclosed
  rigorously, inertia counted exactly for exact input (mechanics.core.verdicts.inertia).
* an odd number of negative Hessian eigenvalues proves instability without kinetic data: det K < 0 while
  det(lambda^2 M + lambda G + K) -> +inf as lambda -> +inf (M positive definite), so a real positive root exists.
* the linearisation M q'' + G q' + K q = 0 (mechanics.core.derivation.linearization) with K = the same Hessian: its spectrum is
  certified (mechanics.core.verdicts.pencil): an eigenvalue proven off the imaginary axis means instability; all eigenvalues proven
  on it and semisimple means stable in the first approximation (linearly_stable); a Jordan block on the axis, or an
  enclosure not decided, leaves the verdict undetermined with the reason.

Each verdict carries a margin (mechanics.core.verdicts.margins).  An equilibrium given as balls is taken exactly when a simple
rational point in its balls satisfies the equilibrium equations exactly (then it is the box's unique solution, the
boxes of the solver being isolating), so that exact equilibria (signed permutations, ...) get exact verdicts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from numbers import Rational
from typing import Any, Literal

import numpy as np
from flint import arb, fmpq_mat

from mechanics.core.derivation.linearization import (
    HingedChain,
    Pencil,
    coordinate_names,
    frozen_coordinates,
    linearize_certified,
    potential_coefficients,
)
from mechanics.core.derivation.potential import PotentialCoefficients, gradient, hessian
from mechanics.core.numbers.intervals import Interval, fraction_of_arb, is_exact, mid, to_fmpq  # noqa: F401
from mechanics.core.numbers.rationals import to_fraction
from mechanics.core.verdicts.inertia import (  # noqa: F401
    HessianEvidence,
    eigenvalue_enclosures,
    exact_inertia,
    hessian_evidence,
)
from mechanics.core.verdicts.margins import energy_margin, growth_margin, krein_margin, labelled
from mechanics.core.verdicts.pencil import Spectrum, certified_spectrum

VerdictName = Literal["stable", "unstable", "linearly_stable", "undetermined"]

RULE_ENERGY = "energy: Hessian of V positive definite (Lyapunov function from the Jacobi integral)"
RULE_ODD = (
    "odd number of negative Hessian eigenvalues: det K < 0, so the pencil has a real positive eigenvalue"
)
RULE_PENCIL_UNSTABLE = "linearisation: a pencil eigenvalue has positive real part (certified enclosure)"
RULE_PENCIL_CENTRE = (
    "linearisation: even nonzero number of negative Hessian eigenvalues, all pencil eigenvalues proven on the "
    "imaginary axis and semisimple"
)
RULE_JORDAN = (
    "linearisation: all pencil eigenvalues on the imaginary axis, but a repeated one has a Jordan block: the "
    "linearised motion grows like t (not linearly stable), no eigenvalue has Re > 0 (not unstable by linearisation)"
)
RULE_PENCIL_UNRESOLVED = "linearisation: the certified spectrum does not decide (see spectrum.reason)"
RULE_ZERO = "zero Hessian eigenvalue: the quadratic tests do not decide"
RULE_UNRESOLVED = (
    "a Hessian eigenvalue enclosure contains 0 at this precision: the energy test does not decide"
)
RULE_NO_KINETIC = (
    "even nonzero number of negative Hessian eigenvalues and no kinetic energy: linearisation out of reach"
)

OUT_OF_REACH_DIMENSIONLESS = (
    "linearly_stable and unstable-by-linearisation are out of reach: dimensionless input (m1, m2, n1, n2) fixes V "
    "but not the kinetic energy T, so the gyroscopic linearisation M q'' + G q' + K q = 0 cannot be formed"
)


@dataclass(frozen=True)
class StabilityVerdict:
    """One verdict of SPEC.md with its evidence: Hessian enclosures, certified pencil spectrum, margin, deciding rule."""

    verdict: VerdictName
    rule: str
    hessian: HessianEvidence
    pencil_eigenvalues: tuple[complex, ...] | None = None
    out_of_reach: tuple[str, ...] = field(default=())
    spectrum: Spectrum | None = None
    margin: dict | None = None
    zero_modes: tuple[dict, ...] = ()
    removed: tuple[str, ...] = ()
    coordinates: tuple[str, ...] = ()
    exact_equilibrium: bool = False
    normal_form: dict | None = None
    """linearly_stable chains of one or two bodies: the fourth-order Birkhoff normal form (mechanics.core.verdicts.birkhoff)"""

    def to_dict(self) -> dict:
        """JSON-ready form (complex numbers as [re, im], intervals as [lo, hi])."""
        return {
            "verdict": self.verdict,
            "rule": self.rule,
            "hessian": {
                "eigenvalues": [e.to_list() for e in self.hessian.eigenvalues],
                "negative": self.hessian.negative,
                "zero": self.hessian.zero,
                "positive": self.hessian.positive,
                "method": self.hessian.method,
            },
            "negative_count": self.hessian.negative,
            "pencil_eigenvalues": None
            if self.pencil_eigenvalues is None
            else [[z.real, z.imag] for z in self.pencil_eigenvalues],
            "spectrum": self.spectrum.to_dict() if self.spectrum is not None else None,
            "margin": self.margin,
            "zero_modes": list(self.zero_modes),
            "removed_coordinates": list(self.removed),
            "coordinates": list(self.coordinates),
            "exact_equilibrium": self.exact_equilibrium,
            "out_of_reach": list(self.out_of_reach),
            **({"normal_form": self.normal_form} if self.normal_form is not None else {}),
        }


# ---------------------------------------------------------------------------------------------------------------
# Pencil (floating, for plots and comparisons; the verdicts use mechanics.core.verdicts.pencil)


def pencil_eigenvalues(p: Pencil) -> tuple[complex, ...]:
    """Finite eigenvalues of lambda^2 M + lambda G + K via the 2n x 2n companion pencil (scipy.linalg.eig), floats."""
    from scipy.linalg import eig

    M, G, K = (np.array([[mid(x) for x in row] for row in X], dtype=float) for X in (p.M, p.G, p.K))
    n = M.shape[0]
    I, Z = np.eye(n), np.zeros((n, n))
    A = np.block([[Z, I], [-K, -G]])
    B = np.block([[I, Z], [Z, M]])
    w = eig(A, B, right=False)
    return tuple(complex(z) for z in w if np.isfinite(z))


# ---------------------------------------------------------------------------------------------------------------
# Coordinates: removal of non-degrees of freedom, names, zero modes


def _rows(X: Any) -> list[list[Any]]:
    """The rows of X, to be read (not written): a list of lists is its own rows."""
    if type(X) is list and all(type(row) is list for row in X):
        return X
    return [[X[i][j] for j in range(len(X[i]))] for i in range(len(X))]


def _exact_or_float(x: Any) -> Any:
    """Floats (numpy too) as their exact binary value, numpy integers as int; balls unchanged."""
    if isinstance(x, arb) or is_exact(x):
        return x
    if isinstance(x, Rational):
        return to_fraction(x)
    return Fraction(float(x))


def keep_coordinates(X: Any, drop: Sequence[int]) -> list[list[Any]]:
    rows = _rows(X)
    if not drop and all(len(row) == len(rows) for row in rows):
        return [list(row) for row in rows]
    keep = [i for i in range(len(rows)) if i not in set(drop)]
    return [[rows[i][j] for j in keep] for i in keep]


_KEPT = (arb, Fraction, int)
"""The entries `_exact_or_float` returns unchanged (a bool is not among them: it becomes a Fraction)."""


def _exact_rows(X: Any, drop: Sequence[int]) -> list[list[Any]]:
    """keep_coordinates of X with each entry made exact or a ball (`_exact_or_float`)."""
    rows = _rows(X)
    if all(type(x) in _KEPT for row in rows for x in row):
        return keep_coordinates(rows, drop)
    return keep_coordinates([[_exact_or_float(x) for x in row] for row in rows], drop)


def default_names(n: int) -> tuple[str, ...]:
    """'body1 about x', ... for 3k coordinates, else q1..qn."""
    return coordinate_names(n // 3) if n % 3 == 0 else tuple(f"q{i + 1}" for i in range(n))


def zero_modes(H: Sequence[Sequence[Any]], ev: HessianEvidence, names: Sequence[str]) -> tuple[dict, ...]:
    """The Hessian's zero modes, named: an exact kernel basis for rational H, else the eigenvectors whose certified
    eigenvalue enclosure contains 0 (approximate directions)."""
    n = len(H)
    if all(is_exact(x) for row in H for x in row):
        num, _ = fmpq_mat([[to_fmpq(x) for x in row] for row in H]).numer_denom()
        X, nullity = num.nullspace()
        out = []
        for c in range(nullity):
            # exact integers, maybe past the doubles' range: scaled first
            column = [int(X[i, c]) for i in range(n)]
            top = max(abs(x) for x in column) or 1
            v = np.array([x / top for x in column])
            out.append({"exact": True, "direction": labelled(v, names)})
        return tuple(out)
    Hf = np.array([[mid(x) for x in row] for row in H])
    _, Q = np.linalg.eigh((Hf + Hf.T) / 2)
    return tuple(
        {"exact": False, "eigenvalue": e.to_list(), "direction": labelled(Q[:, k], names)}
        for k, e in enumerate(ev.eigenvalues)
        if e.contains_zero()
    )


# ---------------------------------------------------------------------------------------------------------------
# The rules


def _spectrum_of(p: Pencil) -> Spectrum:
    try:
        return certified_spectrum(p.M, p.G, p.K)
    except (ZeroDivisionError, ArithmeticError, ValueError) as e:
        return Spectrum(
            (), "failed", False, f"no certified spectrum: {e or type(e).__name__} (is M singular?)"
        )


def _midpoints(s: Spectrum) -> tuple[complex, ...]:
    return tuple(z for e in s.eigenvalues for z in [e.midpoint()] * e.multiplicity)


def judge(
    H: Sequence[Sequence[Any]],
    pencil: Pencil | None = None,
    out_of_reach: tuple[str, ...] = (),
    names: Sequence[str] | None = None,
    frozen: Sequence[int] = (),
) -> StabilityVerdict:
    """The verdict rules of SPEC.md applied to the Hessian H of V and, if the kinetic energy is known, the pencil.

    `frozen`: indices of coordinates that are not degrees of freedom, removed from H and the pencil first."""
    names = tuple(names) if names is not None else default_names(len(H))
    removed = tuple(names[i] for i in frozen)
    kept = tuple(x for i, x in enumerate(names) if i not in set(frozen))
    H = keep_coordinates(H, frozen)
    if pencil is not None:
        pencil = Pencil(*(_exact_rows(X, frozen) for X in (pencil.M, pencil.G, pencil.K)))
    ev = hessian_evidence(H)
    cache: dict[str, Spectrum] = {}

    def spectrum() -> Spectrum | None:
        if pencil is None:
            return None
        if "s" not in cache:
            cache["s"] = _spectrum_of(pencil)
        return cache["s"]

    def verdict(
        v: VerdictName,
        rule: str,
        reach: tuple[str, ...] = (),
        margin: dict | None = None,
        modes: tuple[dict, ...] = (),
    ) -> StabilityVerdict:
        s = cache.get("s")
        return StabilityVerdict(
            v, rule, ev, _midpoints(s) if s is not None else None, reach, s, margin, modes, removed, kept
        )

    if ev.negative == 0 and ev.zero == 0:
        spectrum()  # evidence only: positive definite K puts it on the imaginary axis
        return verdict("stable", RULE_ENERGY, margin=energy_margin(H, ev, kept))
    if ev.negative is not None and ev.negative % 2 == 1 and ev.zero == 0:
        return verdict("unstable", RULE_ODD, margin=growth_margin(spectrum()))
    s = spectrum()
    if s is not None and any(e.location in ("right", "left") for e in s.eigenvalues):
        return verdict("unstable", RULE_PENCIL_UNSTABLE, margin=growth_margin(s))
    if ev.zero is None:
        return verdict("undetermined", RULE_UNRESOLVED, out_of_reach, modes=zero_modes(H, ev, kept))
    if ev.zero > 0:
        return verdict("undetermined", RULE_ZERO, out_of_reach, modes=zero_modes(H, ev, kept))
    if s is None:
        return verdict("undetermined", RULE_NO_KINETIC, out_of_reach)
    if s.on_axis() and not s.jordan_blocks():
        assert pencil is not None  # s is the spectrum of the pencil
        return verdict(
            "linearly_stable", RULE_PENCIL_CENTRE, margin=krein_margin(pencil.M, pencil.G, pencil.K, s)
        )
    if s.on_axis():
        return verdict("undetermined", RULE_JORDAN)
    return verdict("undetermined", RULE_PENCIL_UNRESOLVED)


# ---------------------------------------------------------------------------------------------------------------
# Model helpers


def _exactify(R: Any) -> list[list[Any]]:
    """Rows of R; ints, Fractions and arb balls kept, floats kept (treated as exact binary values)."""
    return [[R[m][n] for n in range(3)] for m in range(3)]


MAX_DENOMINATOR = 10**6


NEAR = 2.0**-40
"""A midpoint whose double is closer than this to an integer n (|n| < 2^20, so the double is within 2^-33 of the
midpoint) has n as its nearest rational of denominator at most MAX_DENOMINATOR: any other lies 1e-6 - 2^-32 away."""


def _near_integer(x: arb) -> Fraction | None:
    """`limit_denominator(MAX_DENOMINATOR)` of the ball's midpoint when that is an integer close by (the signed
    permutations' entries), found without the continued fraction; else None."""
    m = float(x.mid())
    if not abs(m) < 2.0**20:
        return None
    n = round(m)
    return Fraction(n) if abs(m - n) <= NEAR else None


def _simple_rational(x: Any) -> Fraction | None:
    """The exact value of an int / Fraction / float; for a ball, the simplest nearby rational inside it (or None)."""
    if isinstance(x, arb):
        if x.is_exact() and x.is_integer():
            return fraction_of_arb(x)  # an exact integer ball is its own simplest rational
        q = _near_integer(x)
        if q is None:
            q = fraction_of_arb(x).limit_denominator(MAX_DENOMINATOR)
        return q if x.contains(arb(to_fmpq(q))) else None
    if isinstance(x, Rational):
        return to_fraction(x)
    q = Fraction(float(x))
    return q if q.denominator <= MAX_DENOMINATOR else None  # a float far from a simple rational: not tried


def exact_equilibrium(coeffs: PotentialCoefficients, Rs: Sequence[Any]) -> list[list[list[Fraction]]] | None:
    """Rational rotations R_1..R_k in the given balls that satisfy the equilibrium equations exactly, or None.

    Checked exactly: R R^T = I, det R = 1 and grad V = 0 (the multiplied-out system of SPEC.md).  A solver's
    certified box holds exactly one solution, so a rational solution in it is that solution."""
    out = []
    for R in Rs:
        E: list[list[Fraction]] = []
        for row in _exactify(R):
            qs = []
            for x in row:
                q = _simple_rational(x)
                if q is None:
                    return None
                qs.append(q)
            E.append(qs)
        M = fmpq_mat([[to_fmpq(q) for q in row] for row in E])  # R R^T and det R in FLINT's rationals
        if M * M.transpose() != fmpq_mat(3, 3, [1, 0, 0, 0, 1, 0, 0, 0, 1]) or M.det() != 1:
            return None
        out.append(E)
    exact_coeffs = all(is_exact(x) for x in list(coeffs.D1) + list(coeffs.D3) + [n for _, n in coeffs.N])
    if not exact_coeffs or any(g != 0 for g in gradient(coeffs, out)):
        return None
    return out


def exact_or_given(coeffs: PotentialCoefficients, Rs: Sequence[Any]) -> tuple[list, bool]:
    exact = exact_equilibrium(coeffs, Rs)
    return (exact, True) if exact is not None else ([_exactify(R) for R in Rs], False)


def potential_verdict(
    coeffs: PotentialCoefficients,
    Rs: Sequence[Any],
    pencil: Pencil | None = None,
    dimensionless: bool = False,
    frozen: Sequence[int] = (),
) -> StabilityVerdict:
    """Verdict at R_1..R_k from the coefficients of V and, when known, the linearisation pencil."""
    Rs, exact = exact_or_given(coeffs, Rs)
    v = judge(
        hessian(coeffs, Rs), pencil, (OUT_OF_REACH_DIMENSIONLESS,) if dimensionless else (), frozen=frozen
    )
    return _with_exactness(v, exact)


def _with_exactness(v: StabilityVerdict, exact: bool) -> StabilityVerdict:
    return replace(v, exact_equilibrium=exact)


def hinged_chain_verdict(
    chain: HingedChain, Rs: Sequence[Any], beyond_linear: bool = True
) -> StabilityVerdict:
    """Verdict for any chain of hinged bodies (mechanics.core.derivation.linearization.HingedChain), e.g. the three-body chain of seed 000.

    The pencil is formed in exact or ball arithmetic at the (exact, when possible) equilibrium; a rod's spin about its
    own axis is removed first (mechanics.core.derivation.linearization.frozen_coordinates). With `beyond_linear` a linearly
    stable one also gets its normal form (mechanics.core.verdicts.birkhoff; atlases, which only count verdicts, go without)."""
    coeffs = potential_coefficients(chain)
    Rs, exact = exact_or_given(coeffs, list(Rs))
    pencil = linearize_certified(chain, Rs)
    v = judge(pencil.K, pencil, frozen=frozen_coordinates(chain))
    if beyond_linear and v.verdict == "linearly_stable":
        from mechanics.core.verdicts.birkhoff import chain_normal_form

        v = replace(v, normal_form=chain_normal_form(chain, Rs))
    return _with_exactness(v, exact)


RULE_IN_PLANE_UNSTABLE = (
    "in-plane instability: the orbital plane is invariant (the data are even in y), so the growing mode of the "
    "in-plane verdict (the pitch angles alone) is a growing mode in space"
)


def in_plane_instability(
    v: StabilityVerdict, pencil: Pencil, pitch: Sequence[int], plane: StabilityVerdict | None = None
) -> StabilityVerdict:
    """A planar equilibrium judged in space whose plane is an invariant manifold: an `undetermined` verdict becomes
    `unstable` when the in-plane pencil (the `pitch` coordinates alone; `plane` its verdict when already judged) has
    a growing mode; else it is kept."""
    if v.verdict != "undetermined":
        return v
    if plane is None:
        plane = judge(pencil.K, pencil, frozen=[i for i in range(len(pencil.M)) if i not in set(pitch)])
    if plane.verdict != "unstable":
        return v
    return replace(v, verdict="unstable", rule=RULE_IN_PLANE_UNSTABLE, margin=plane.margin)
