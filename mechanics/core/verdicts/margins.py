"""How far a verdict is from changing: the margin that goes with each verdict (stability.margin).

* stable: the smallest Hessian eigenvalue (certified enclosure) and its mode; it reaches 0 where the energy test fails.
* linearly_stable: the frequencies omega_j (lambda = +-i omega_j) with their Krein signatures, and the smallest gap
  between frequencies of opposite signature: gyroscopic stability is lost (Krein collision) where such a gap closes.
* unstable: the largest growth rate max Re lambda (certified enclosure).

Krein signature, certified.  For lambda = i omega with P(i omega) u = 0, the mode's energy is
E = omega^2 u*Mu + u*Ku, and the Hermitian matrix H(s) = K - s^2 M + i s G has the eigenvalue u*H(s)u crossing zero
at s = omega with slope -E / omega.  So the number nu(s) of negative eigenvalues of H(s) rises by one at each
frequency of positive energy and falls by one at each of negative energy.  nu is counted (exactly for rational
input, by certified enclosures for balls) at points s between the certified frequency enclosures, where H(s) is
regular, through the real symmetric embedding [[X, -Y], [Y, X]] of X + iY (each eigenvalue twice).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from flint import arb

from mechanics.core.numbers.intervals import Interval, fraction_of_arb, mid, to_arb
from mechanics.core.verdicts.inertia import HessianEvidence, eigenvalue_enclosures, exact_inertia
from mechanics.core.verdicts.pencil import Eigenvalue, Spectrum, blocks, certified_spectrum, sub


@dataclass(frozen=True)
class Frequency:
    """A certified frequency omega > 0 of the linearisation, its multiplicity and Krein signature (+1, -1, 0 mixed)."""

    omega: Interval
    multiplicity: int
    positive: int | None
    negative: int | None

    @property
    def signature(self) -> str | None:
        """'+' (positive energy), '-' (negative), 'mixed' (a semisimple collision), None (not decided)."""
        if self.positive is None:
            return None
        if self.negative == 0:
            return "+"
        if self.positive == 0:
            return "-"
        return "mixed"

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {"omega": self.omega.to_list(), "multiplicity": self.multiplicity, "krein": self.signature}


def labelled(v: np.ndarray, names: Sequence[str], tol: float = 1e-9) -> dict[str, float]:
    """A unit vector in tangent coordinates as {coordinate name: component}, largest first, tiny ones left out."""
    v = v / np.linalg.norm(v)
    if v[np.argmax(np.abs(v))] < 0:
        v = -v
    order = np.argsort(-np.abs(v))
    return {names[i]: float(v[i]) for i in order if abs(v[i]) > tol}


def energy_margin(H: Sequence[Sequence[Any]], ev: HessianEvidence, names: Sequence[str]) -> dict:
    """Smallest certified Hessian eigenvalue and its mode (an approximate unit eigenvector, labelled)."""
    Hf = np.array([[mid(x) for x in row] for row in H])
    w, Q = np.linalg.eigh((Hf + Hf.T) / 2)
    return {
        "kind": "energy",
        "smallest_hessian_eigenvalue": ev.eigenvalues[0].to_list(),
        "mode": labelled(Q[:, 0], names),
        "meaning": "the energy test holds while this eigenvalue is positive; the mode is an approximate eigenvector",
    }


def growth_margin(spectrum: Spectrum | None) -> dict:
    """The largest growth rate max Re(lambda), certified: [max of lower ends, max of upper ends] over all enclosures."""
    if spectrum is None or not spectrum.eigenvalues:
        return {
            "kind": "growth",
            "growth_rate": None,
            "meaning": "no certified pencil spectrum (kinetic energy unknown)",
        }
    lo = max(e.re.lo for e in spectrum.eigenvalues)
    hi = max(e.re.hi for e in spectrum.eigenvalues)
    if not spectrum.complete:  # some eigenvalues not enclosed: the rate is only bounded below
        return {
            "kind": "growth",
            "growth_rate": None,
            "at_least": max(lo, 0.0),
            "meaning": "perturbations grow at least like exp(at_least * tau), tau = omega0 t (not every eigenvalue "
            "is enclosed, so the largest rate is not bounded above)",
        }
    return {
        "kind": "growth",
        "growth_rate": [max(lo, 0.0), hi],
        "meaning": "perturbations grow like exp(rate * tau), tau = omega0 t",
    }


def _hermitian_negatives(M: Any, G: Any, K: Any, s: Any, exact: bool) -> int | None:
    """nu(s): negative eigenvalues of H(s) = K - s^2 M + i s G, via the real symmetric embedding (None: unresolved)."""
    n = len(M)
    X = [[K[i][j] - s * s * M[i][j] for j in range(n)] for i in range(n)]
    Y = [[s * G[i][j] for j in range(n)] for i in range(n)]
    E = [X[i] + [-y for y in Y[i]] for i in range(n)] + [Y[i] + X[i] for i in range(n)]
    if exact:
        neg, zero, _ = exact_inertia(E)
        return None if zero else neg // 2
    enc = eigenvalue_enclosures(E)
    if any(e.contains_zero() for e in enc):
        return None
    return sum(1 for e in enc if e.hi < 0) // 2


def _sample(x: float, exact: bool) -> Any:
    return Fraction(x) if exact else to_arb(x)


def krein_frequencies(M: Any, G: Any, K: Any, spectrum: Spectrum) -> list[Frequency]:
    """Each frequency of an on-axis spectrum with its certified Krein signature, block by block (pencil.blocks)."""
    parts = blocks(M, G, K)
    if len(parts) == 1:
        return _block_frequencies(M, G, K, spectrum)
    out = []
    for idx in parts:
        m, g, k = (sub(X, idx) for X in (M, G, K))
        out += _block_frequencies(m, g, k, certified_spectrum(m, g, k))
    return sorted(out, key=lambda f: f.omega.lo)


def _block_frequencies(M: Any, G: Any, K: Any, spectrum: Spectrum) -> list[Frequency]:
    freqs: list[Eigenvalue] = spectrum.frequencies()
    if not freqs:
        return []
    if spectrum.method.startswith(
        "symmetric"
    ):  # G = 0, K > 0 on the axis: every mode has energy 2 omega^2 u*Mu > 0
        return [Frequency(e.im, e.multiplicity, e.multiplicity, 0) for e in freqs]
    exact = spectrum.exact
    if exact:
        M, G, K = ([[Fraction(x) for x in row] for row in X] for X in (M, G, K))
    else:
        M, G, K = ([[to_arb(x) for x in row] for row in X] for X in (M, G, K))
    box = [e.imag_ball if e.imag_ball is not None else arb(e.im.lo).union(arb(e.im.hi)) for e in freqs]
    separated = all(a.upper() < b.lower() for a, b in zip(box, box[1:]))
    if not separated:
        return [Frequency(e.im, e.multiplicity, None, None) for e in freqs]
    points = [arb(box[0].lower()) / 2]
    points += [(arb(a.upper()) + arb(b.lower())) / 2 for a, b in zip(box, box[1:])]
    points.append(2 * arb(box[-1].upper()) + 1)
    nu = [_hermitian_negatives(M, G, K, fraction_of_arb(s) if exact else s, exact) for s in points]
    out = []
    for j, e in enumerate(freqs):
        below, above = nu[j], nu[j + 1]
        if below is None or above is None:
            out.append(Frequency(e.im, e.multiplicity, None, None))
            continue
        d, m = above - below, e.multiplicity
        if abs(d) > m or (m - d) % 2:
            raise ArithmeticError(f"Krein count {d} inconsistent with multiplicity {m}")
        out.append(Frequency(e.im, m, (m + d) // 2, (m - d) // 2))
    return out


def _distance(a: Interval, b: Interval) -> Interval:
    lo = max(0.0, b.lo - a.hi, a.lo - b.hi)
    hi = max(b.hi - a.lo, a.hi - b.lo)
    return Interval(math.nextafter(lo, -math.inf) if lo > 0 else 0.0, math.nextafter(hi, math.inf))


def opposite_signature_gap(freqs: Sequence[Frequency]) -> Interval | None:
    """min |omega_j - omega_k| over frequencies carrying opposite Krein signatures (0 at a mixed one); None if none."""
    gaps = []
    for j, a in enumerate(freqs):
        if a.positive is None:
            return None
        if a.positive and a.negative:
            gaps.append(Interval(0.0, 0.0))
        for b in freqs[j + 1 :]:
            if b.positive is None:
                return None
            if (a.positive and b.negative) or (a.negative and b.positive):
                gaps.append(_distance(a.omega, b.omega))
    if not gaps:
        return None
    return Interval(min(g.lo for g in gaps), min(g.hi for g in gaps))


def resonances(freqs: Sequence[Frequency], order: int = 4) -> list[list[int]]:
    """Integer vectors k (1 <= |k|_1 <= order, first nonzero entry > 0) with k . omega = 0 not excluded by the
    certified enclosures: the resonances a Birkhoff normal form to that order must handle (empty: none possible)."""
    import itertools

    w = [arb(f.omega.lo).union(arb(f.omega.hi)) for f in freqs]
    out = []
    for k in itertools.product(range(-order, order + 1), repeat=len(w)):
        size = sum(abs(x) for x in k)
        if not 1 <= size <= order or next(x for x in k if x) < 0:
            continue
        if sum((x * wi for x, wi in zip(k, w)), arb(0)).contains(0):
            out.append(list(k))
    return out


def krein_margin(M: Any, G: Any, K: Any, spectrum: Spectrum) -> dict:
    """Frequencies, their Krein signatures, the smallest gap between opposite signatures, possible resonances."""
    freqs = krein_frequencies(M, G, K, spectrum)
    gap = opposite_signature_gap(freqs)
    return {
        "kind": "krein",
        "frequencies": [f.to_dict() for f in freqs],
        "opposite_signature_gap": gap.to_list() if gap is not None else None,
        "resonances_to_order_4": resonances(freqs) if len(freqs) <= 4 else None,
        "meaning": "lambda = +-i omega; krein '+' or '-' is the sign of the mode's energy omega^2 u*Mu + u*Ku; "
        "frequencies of opposite signature that meet can leave the imaginary axis (Krein collision); "
        "gap null: all signatures equal (or undecided); resonances_to_order_4: integer k with "
        "k . omega = 0 not excluded by the enclosures (empty: none up to order 4)",
    }
