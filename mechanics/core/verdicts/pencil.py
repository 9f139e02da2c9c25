"""Certified spectrum of the gyroscopic pencil lambda^2 M + lambda G + K (M, K symmetric, M > 0, G skew).

The pencil's eigenvalues are those of its companion matrix A = [[0, I], [-M^-1 K, -M^-1 G]] (same partial
multiplicities: the first-order form of M q'' + G q' + K q = 0).  For a real gyroscopic pencil
det(lambda^2 M + lambda G + K) is real and even in lambda, so the spectrum is symmetric under lambda -> conj(lambda)
and lambda -> -lambda, hence under the reflection lambda -> -conj(lambda) in the imaginary axis.

Two ways to enclose it, chosen by the input:

* exact (int / Fraction entries): the characteristic and minimal polynomials of A over Q (FLINT).  An irreducible
  factor f of chi has roots on the imaginary axis only if f(-x) = +-f(x), i.e. f = h(x^2) with every root of h real
  and negative (arb certifies real roots with an exactly zero imaginary part); otherwise none of its roots is on the
  axis, and of lambda, -lambda one has Re > 0.  The exponent of f in the minimal polynomial is the size of the largest
  Jordan block at each root of f: the Jordan structure is decided exactly.
* balls (arb entries, e.g. from a certified equilibrium box): 2n disjoint enclosures, each holding exactly one
  eigenvalue, valid for every matrix in the input balls: Gershgorin's discs of V^-1 A V, V the eigenvectors of a
  floating approximation (LAPACK) and V^-1 A V enclosed in ball arithmetic, each disc shrunk by a diagonal scaling
  (`gershgorin_enclosures`); else acb_mat.eig's (van der Hoeven and Mourrain's method, then Rump's, at 53 then 128
  bits).  An enclosure strictly in Re > 0 is a growing mode.  An enclosure D whose reflection-symmetric hull D' (the
  box [-a, a] x Im D, a = max |Re D|) meets no other enclosure holds exactly one eigenvalue and is mapped onto itself
  by lambda -> -conj(lambda): that eigenvalue is its own reflection, purely imaginary.  Repeated eigenvalues cannot be
  isolated: their Jordan structure is not decided from balls, and the spectrum says so.  When no method encloses the
  whole spectrum, the simple eigenvalues off the axis are still proven one by one (Krawczyk's test on the eigenpair,
  `eigenpair_enclosure`): a partial spectrum (`complete` false) that proves a growing mode.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import Any, Literal

import numpy as np
from flint import acb, acb_mat, arb, arb_mat, fmpq, fmpq_mat, fmpq_poly, fmpz_poly

from groebner.exact import precision
from mechanics.core.numbers.intervals import Interval, is_exact, outward, to_arb, to_fmpq
from mechanics.core.verdicts.inertia import eigenvalue_enclosures

Location = Literal["right", "left", "axis", "zero", "unresolved"]

PRECISIONS = (53, 128, 320, 800)


@dataclass(frozen=True)
class Eigenvalue:
    """A certified enclosure of one eigenvalue (or cluster) of the pencil: real and imaginary parts as intervals.

    `location` is proven: right (Re > 0), left (Re < 0), axis (Re = 0, lambda != 0), zero (lambda = 0), or
    unresolved.  `multiplicity` is algebraic; `jordan` the size of the largest Jordan block (None: not decided)."""

    re: Interval
    im: Interval
    multiplicity: int
    location: Location
    jordan: int | None
    imag_ball: Any = field(
        default=None, compare=False, repr=False
    )  # the arb enclosure of Im, when finer than floats

    def to_dict(self) -> dict:
        """JSON-ready: re, im as [lo, hi]."""
        return {
            "re": self.re.to_list(),
            "im": self.im.to_list(),
            "multiplicity": self.multiplicity,
            "location": self.location,
            "jordan_block": self.jordan,
        }

    def midpoint(self) -> complex:
        """A complex number inside the enclosure."""
        return complex((self.re.lo + self.re.hi) / 2, (self.im.lo + self.im.hi) / 2)


@dataclass(frozen=True)
class Spectrum:
    """All 2n eigenvalues of the pencil, certified, with how they were enclosed; when not `complete`, those enclosed
    (possibly none) and the `reason`."""

    eigenvalues: tuple[Eigenvalue, ...]
    method: str
    exact: bool
    reason: str = ""
    complete: bool = True

    def growing(self) -> list[Eigenvalue]:
        """Eigenvalues proven to have Re > 0."""
        return [e for e in self.eigenvalues if e.location == "right"]

    def on_axis(self) -> bool:
        """True when the spectrum is enclosed and every eigenvalue is proven purely imaginary and nonzero."""
        return (
            self.complete and bool(self.eigenvalues) and all(e.location == "axis" for e in self.eigenvalues)
        )

    def jordan_blocks(self) -> list[Eigenvalue]:
        """Eigenvalues on the imaginary axis with a proven Jordan block of size > 1."""
        return [e for e in self.eigenvalues if e.location in ("axis", "zero") and (e.jordan or 1) > 1]

    def undecided_structure(self) -> list[Eigenvalue]:
        """Repeated eigenvalues (clusters) whose Jordan structure is not decided."""
        return [e for e in self.eigenvalues if e.multiplicity > 1 and e.jordan is None]

    def frequencies(self) -> list[Eigenvalue]:
        """The eigenvalues i omega with omega > 0 (one per conjugate pair), ascending."""
        up = [e for e in self.eigenvalues if e.location == "axis" and e.im.lo > 0]
        return sorted(up, key=lambda e: e.im.lo)

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {
            "method": self.method,
            "exact": self.exact,
            "reason": self.reason,
            "complete": self.complete,
            "eigenvalues": [e.to_dict() for e in self.eigenvalues],
        }


# ---------------------------------------------------------------------------------------------------------------


def _rows(X: Any) -> Sequence[Sequence[Any]]:
    """The rows of X, to be read (not written): a list (or tuple) of lists (or tuples) is its own rows."""
    if type(X) in (list, tuple) and all(type(row) in (list, tuple) for row in X):
        return X
    return [[X[i][j] for j in range(len(X[i]))] for i in range(len(X))]


def all_exact(*mats: Any) -> bool:
    """Every entry of every matrix is an int or a Fraction."""
    return all(is_exact(x) for X in mats for row in _rows(X) for x in row)


def _exact_zero(x: Any) -> bool:
    return (
        x.is_zero()
        if type(x) is arb
        else (x == 0 if not isinstance(x, arb) else (x.rad() == 0 and x.mid() == 0))
    )


def blocks(M: Any, G: Any, K: Any) -> list[list[int]]:
    """The coordinates split into classes no entry of M, G or K couples (exact zeros): the pencil is their direct sum.

    E.g. at a planar equilibrium the in-plane (pitch) and out-of-plane (roll, yaw) motions decouple."""
    n = len(M)
    parent = list(range(n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for X in (M, G, K):
        rows = _rows(X)
        for i in range(n):
            row = rows[i]
            zero = [x.is_zero() if type(x) is arb else _exact_zero(x) for x in row[:n]]
            for j in range(n):
                if i != j and not zero[j]:
                    parent[root(i)] = root(j)
    classes: dict[int, list[int]] = {}
    for i in range(n):
        classes.setdefault(root(i), []).append(i)
    return sorted(classes.values())


def sub(X: Any, idx: Sequence[int]) -> list[list[Any]]:
    """The principal submatrix of X on the coordinates idx."""
    rows = _rows(X)
    return [[rows[i][j] for j in idx] for i in idx]


def certified_spectrum(M: Any, G: Any, K: Any) -> Spectrum:
    """The eigenvalues of lambda^2 M + lambda G + K, exactly decided for rational input, enclosed for balls.

    Each decoupled block (blocks()) is enclosed on its own: an eigenvalue shared by two blocks is then no obstacle,
    and the Jordan structure of the direct sum is that of its blocks."""
    parts = []
    for idx in blocks(M, G, K):
        m, g, k = (sub(X, idx) for X in (M, G, K))
        if all_exact(m, g, k):
            parts.append(exact_spectrum(m, g, k))
        elif all(_exact_zero(x) for row in g for x in row):
            parts.append(symmetric_spectrum(m, k))
        else:
            parts.append(ball_spectrum(m, g, k))
    if len(parts) == 1:
        return parts[0]
    reasons = "; ".join(p.reason for p in parts if p.reason)
    return Spectrum(
        tuple(e for p in parts for e in p.eigenvalues),
        f"{len(parts)} decoupled blocks (exact zeros): " + " | ".join(sorted({p.method for p in parts})),
        all(p.exact for p in parts),
        reasons,
        all(p.complete for p in parts),
    )


# ---- no gyroscopic coupling: lambda^2 M + K, a symmetric definite pencil


def symmetric_spectrum(M: Any, K: Any) -> Spectrum:
    """G = 0: lambda^2 = -mu for the eigenvalues mu of K - mu M (M > 0), which is diagonalisable, so no Jordan block
    can occur at lambda != 0 and repeated eigenvalues need no isolation.  mu > 0 gives lambda = +-i sqrt(mu)."""
    out = []
    for mu in eigenvalue_enclosures(K, M):
        if mu.lo > 0:
            w = arb(mu.lo).union(arb(mu.hi)).sqrt()
            out += [Eigenvalue(Interval(0.0, 0.0), outward(s * w), 1, "axis", 1) for s in (1, -1)]
        elif mu.hi < 0:
            w = arb(-mu.hi).union(arb(-mu.lo)).sqrt()
            out += [
                Eigenvalue(outward(s * w), Interval(0.0, 0.0), 1, "right" if s > 0 else "left", 1)
                for s in (1, -1)
            ]
        else:  # mu not separated from 0: |lambda| <= sqrt(max |mu|)
            r = outward(arb(max(abs(mu.lo), abs(mu.hi))).sqrt())
            box = Interval(-r.hi, r.hi)
            out += [Eigenvalue(box, box, 1, "unresolved", None)] * 2
    return Spectrum(
        tuple(out),
        "symmetric: G = 0, lambda^2 = -mu with mu the certified eigenvalues of K - mu M "
        "(Weyl + Ostrowski), semisimple",
        False,
        "",
        all(e.location != "unresolved" for e in out),
    )


# ---- exact input


def companion_exact(M: Any, G: Any, K: Any) -> fmpq_mat:
    """A = [[0, I], [-M^-1 K, -M^-1 G]] over Q (raises ZeroDivisionError if M is singular)."""
    q = lambda X: fmpq_mat([[_fmpq(x) for x in row] for row in _rows(X)])  # noqa: E731
    return _companion_of(q(M), q(G), q(K))


def _companion_of(M: fmpq_mat, G: fmpq_mat, K: fmpq_mat) -> fmpq_mat:
    Mi = M.inv()
    return fmpq_mat(*_companion_entries(-(Mi * K), -(Mi * G)))


def _fmpq(x: Any) -> fmpq:
    """`to_fmpq`, without the detour through Fraction for a Fraction or an int."""
    if type(x) is Fraction:
        return fmpq(x.numerator, x.denominator)
    return fmpq(x) if type(x) is int else to_fmpq(x)


def _companion_entries(B: Any, C: Any) -> tuple[int, int, list[Any]]:
    """(2n, 2n, entries row by row) of [[0, I], [B, C]] for n x n FLINT matrices B, C: the first-order form of
    q'' = B q + C q', for the constructor of fmpq_mat or acb_mat."""
    n = B.nrows()
    b, c = B.entries(), C.entries()
    top = [[0] * (2 * n) for _ in range(n)]
    for i in range(n):
        top[i][n + i] = 1
    flat = [x for row in top for x in row]
    for i in range(n):
        flat += b[n * i : n * i + n]
        flat += c[n * i : n * i + n]
    return 2 * n, 2 * n, flat


def _multiplicity(f: fmpq_poly, p: fmpq_poly) -> int:
    e = 0
    while p.degree() >= f.degree():
        qt, r = divmod(p, f)
        if r != 0:
            break
        p, e = qt, e + 1
    return e


def _is_even(f: fmpq_poly) -> bool:
    return all(c == 0 for c in f.coeffs()[1::2])


def _integer(f: fmpq_poly) -> fmpz_poly:
    c = f.coeffs()
    den = 1
    for x in c:
        den = den * int(x.q) // _gcd(den, int(x.q))
    return fmpz_poly([int(x * den) for x in c])


def _gcd(a: int, b: int) -> int:
    import math

    return math.gcd(a, b)


def _factor_eigenvalues(f: fmpq_poly, mult: int, jordan: int) -> list[Eigenvalue] | None:
    """Certified enclosures of the roots of one irreducible factor f of chi (None: precision too low)."""
    if f.degree() == 1 and f.coeffs()[0] == 0:
        origin = Interval(0.0, 0.0)
        return [Eigenvalue(origin, origin, mult, "zero", jordan)]
    out: list[Eigenvalue] = []
    if _is_even(f):
        h = _integer(fmpq_poly(f.coeffs()[0::2]))
        roots: list[Any] = h.complex_roots()  # (acb root, multiplicity) pairs
        for y, _ in roots:
            if y.imag == 0 and y.real < 0:  # lambda^2 = y < 0 exactly: lambda = +-i sqrt(-y)
                w = (-y.real).sqrt()
                for s in (1, -1):
                    out.append(Eigenvalue(Interval(0.0, 0.0), outward(s * w), mult, "axis", jordan, s * w))
                continue
            if y.imag == 0 and y.real > 0:  # lambda = +-sqrt(y) real
                w = y.real.sqrt()
                for s in (1, -1):
                    out.append(
                        Eigenvalue(
                            outward(s * w), Interval(0.0, 0.0), mult, "right" if s > 0 else "left", jordan
                        )
                    )
                continue
            if y.imag == 0:
                return None  # real root of h not separated from 0 (cannot be 0: h irreducible, f != x^2)
            for s in (1, -1):  # lambda = +-sqrt(y), y not real: Re lambda != 0
                z = s * acb(y).sqrt()
                e = _located(z, mult, jordan)
                if e is None:
                    return None
                out.append(e)
        return out
    factor_roots: list[Any] = _integer(f).complex_roots()
    for z, _ in factor_roots:  # f(-x) != +-f(x): no root of f is on the imaginary axis
        e = _located(z, mult, jordan)
        if e is None:
            return None
        out.append(e)
    return out


def _located(z: acb, mult: int, jordan: int | None) -> Eigenvalue | None:
    if z.real > 0:
        loc: Location = "right"
    elif z.real < 0:
        loc = "left"
    else:
        return None
    return Eigenvalue(outward(z.real), outward(z.imag), mult, loc, jordan)


def _overlapping(eigs: Sequence[Eigenvalue]) -> bool:
    """Two enclosures of distinct roots share a point of the float grid (raise the precision)."""

    boxes = [e.imag_ball if e.imag_ball is not None else arb(e.im.lo).union(arb(e.im.hi)) for e in eigs]
    return any(
        a.re.lo <= b.re.hi and b.re.lo <= a.re.hi and boxes[i].overlaps(boxes[j])
        for i, a in enumerate(eigs)
        for j, b in enumerate(eigs[i + 1 :], i + 1)
    )


Exact = tuple[tuple[tuple[int, int], ...], ...]
"""An exact matrix as a key: its rows of (numerator, denominator), lowest terms (ints hash quicker than Fractions)."""


def _exact_key(X: Any) -> Exact:
    return tuple(tuple(((q := _fraction(x)).numerator, q.denominator) for x in row) for row in _rows(X))


def _fraction(x: Any) -> Fraction:
    return x if type(x) is Fraction else Fraction(x)


def _exact_matrix(X: Exact) -> fmpq_mat:
    return fmpq_mat([[fmpq(n, d) for n, d in row] for row in X])


def exact_spectrum(M: Any, G: Any, K: Any) -> Spectrum:
    """Exact decision over Q: factors of the characteristic polynomial, Jordan sizes from the minimal polynomial.

    A function of the exact entries alone (each precision is set here): a block met again (the same block at several
    equilibria of an answer) is decided once (`_exact_spectrum`)."""
    return _exact_spectrum(_exact_key(M), _exact_key(G), _exact_key(K))


def exact_spectrum_cache_clear() -> None:
    """Forget the blocks `exact_spectrum` decided (for measurements that start as a fresh process does)."""
    _exact_spectrum.cache_clear()


@lru_cache(maxsize=1024)
def _exact_spectrum(M: Exact, G: Exact, K: Exact) -> Spectrum:
    A = _companion_of(_exact_matrix(M), _exact_matrix(G), _exact_matrix(K))
    chi = A.charpoly()
    _, factors = chi.factor()
    simple = all(
        e == 1 for _, e in factors
    )  # chi squarefree: chi is the minimal polynomial, every block 1 x 1
    mu = chi if simple else A.minpoly()
    for prec in PRECISIONS:
        with precision(prec):
            eigs: list[Eigenvalue] = []
            for f, e in factors:
                got = _factor_eigenvalues(f, e, 1 if simple else _multiplicity(f, mu))
                if got is None:
                    break
                eigs.extend(got)
            else:
                if _overlapping(eigs) and prec != PRECISIONS[-1]:
                    continue
                return Spectrum(
                    tuple(eigs),
                    "exact: factors of the characteristic polynomial of the companion "
                    "matrix over Q, Jordan block sizes from its minimal polynomial (FLINT)",
                    True,
                )
    raise ArithmeticError("roots not separated from the imaginary axis at 800 bits")  # pragma: no cover


# ---- ball input


def companion_ball(M: Any, G: Any, K: Any) -> acb_mat:
    """A = [[0, I], [-M^-1 K, -M^-1 G]] in ball arithmetic (valid for every M, G, K in the balls)."""
    b = lambda X: arb_mat([[to_arb(x) for x in row] for row in _rows(X)])  # noqa: E731
    Mb = b(M)
    return acb_mat(*_companion_entries(-Mb.solve(b(K)), -Mb.solve(b(G))))


def _symmetric_hull(z: acb) -> acb:
    """The box [-a, a] x Im z, a = max |Re z|: contains z and is mapped onto itself by lambda -> -conj(lambda)."""
    a = abs(z.real).upper()
    return acb(arb(0, a), z.imag)


def _classify_simple(E: Sequence[acb]) -> list[Eigenvalue]:
    out = []
    for j, z in enumerate(E):
        if z.real > 0:
            loc: Location = "right"
        elif z.real < 0:
            loc = "left"
        else:
            hull = _symmetric_hull(z)
            isolated = not any(hull.overlaps(w) for k, w in enumerate(E) if k != j)
            loc = "axis" if isolated and not (z.imag.contains(0)) else "unresolved"
        out.append(Eigenvalue(outward(z.real), outward(z.imag), 1, loc, 1 if loc != "unresolved" else None))
    return out


def _clusters(E: Sequence[acb]) -> list[Eigenvalue]:
    """Group the output of eig(multiple=True): overlapping enclosures are one cluster of that multiplicity."""
    groups: list[list[acb]] = []
    for z in E:
        for g in groups:
            if any(z.overlaps(w) for w in g):
                g.append(z)
                break
        else:
            groups.append([z])
    out = []
    for g in groups:
        u = g[0]
        for w in g[1:]:
            u = acb(u.real.union(w.real), u.imag.union(w.imag))
        m = len(g)
        if u.real > 0:
            loc: Location = "right"
        elif u.real < 0:
            loc = "left"
        elif m == 1:
            loc = (
                "axis"
                if not any(_symmetric_hull(u).overlaps(w) for w in E if w is not g[0])
                and not u.imag.contains(0)
                else "unresolved"
            )
        else:
            loc = "unresolved"
        out.append(
            Eigenvalue(
                outward(u.real), outward(u.imag), m, loc, 1 if (m == 1 and loc != "unresolved") else None
            )
        )
    return out


def _exact_complex(X: np.ndarray) -> acb_mat:
    """A complex float matrix as an exact acb_mat (each double is its binary value)."""
    re, im = X.real.ravel().tolist(), np.imag(X).ravel().tolist()
    return acb_mat(X.shape[0], X.shape[1], [acb(a, b) for a, b in zip(re, im)])


def _mid(x: Any) -> float:
    """The float of the midpoint of `to_arb(x)` (rounded at the working precision when x is not a ball)."""
    return float(x.mid()) if type(x) is arb else float(to_arb(x).mid())


def _float_eigenvectors(M: Any, G: Any, K: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """V, the eigenvectors of the companion at the midpoints (LAPACK), and Y ~ V^-1; None if either fails."""
    n = len(M)
    f = lambda X: np.array([[_mid(x) for x in row] for row in _rows(X)])  # noqa: E731
    try:
        Mf = f(M)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -np.linalg.solve(Mf, f(K))
        A[n:, n:] = -np.linalg.solve(Mf, f(G))
        V = np.linalg.eig(A)[1]
        Y = np.linalg.inv(V)
    except np.linalg.LinAlgError:
        return None
    return (V, Y) if np.isfinite(V).all() and np.isfinite(Y).all() else None


def _scales(a: np.ndarray, r: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Row scales t_k for the discs (floats: a choice, not a proof): t r_k + a_ik / t below d_ki - r_i + a_ik."""
    N = len(r)
    off = ~np.eye(N, dtype=bool)
    room = np.where(off, d - r[None, :] + a.T, np.inf)  # room[k, i] = d_ki - r_i + a_ik
    t = 2 * np.max(np.where(off, a.T / np.where(room > 0, room, 1.0), 0.0), axis=1)
    t = np.where((room > 0).all(axis=1), np.clip(t, 2.0**-60, 1.0), 1.0)
    return t


def _margins(d: arb_mat, r: Sequence[arb], a_t: arb_mat, t: Sequence[float]) -> list[list[arb]]:
    """m_ki = d_ki - t_k r_k - r_i - (1/t_k - 1) a_ik in ball arithmetic: disc k (row k scaled by t_k) meets no disc
    i when m_ki > 0."""
    N = len(r)
    ones = arb_mat(N, 1, [1] * N)
    rows = arb_mat(N, 1, list(r))
    own = arb_mat(N, 1, [arb(x) * y for x, y in zip(t, r)])
    scale = arb_mat(N, N)
    for k, x in enumerate(t):
        scale[k, k] = 1 / arb(x) - 1
    m = (d - own * ones.transpose() - ones * rows.transpose() - scale * a_t).entries()
    return [m[N * k : N * k + N] for k in range(N)]


def gershgorin_enclosures(M: Any, G: Any, K: Any) -> list[acb] | None:
    """Pairwise disjoint boxes, each holding exactly one eigenvalue of the companion A for every matrix in the balls;
    None when they are not found.

    V from LAPACK, Y ~ V^-1 (exact binary matrices). With S = Y V = I - E and C = Y A V in ball arithmetic,
    V^-1 A V = S^-1 C = C + F C, ||F||_2 <= e / (1 - e) with e = sum |E_ij| >= ||E||_2, so each entry of V^-1 A V is
    within g = e / (1 - e) sum |C_ij| of C's: off the diagonal |B_ij| <= a_ij = |C_ij| + g, r_i = sum_j a_ij, and
    |B_kk - B_ii| >= d_ki = |C_kk - C_ii| - 2 g.  Scaling row k by t and column k by 1/t (a similarity), disc k has
    radius t r_k and disc i at most r_i + a_ik (1/t - 1); if d_ki exceeds their sum for every i, disc k meets no other
    and holds exactly one eigenvalue (Gershgorin), inside the box C_kk + (t r_k + g) [-1, 1] (1 + i)."""
    vy = _float_eigenvectors(M, G, K)
    return None if vy is None else isolating_boxes(companion_ball(M, G, K), *vy)


def isolating_boxes(A: acb_mat, V: np.ndarray, Y: np.ndarray) -> list[acb] | None:
    """`gershgorin_enclosures` for the ball matrix A from any invertible V and Y ~ V^-1 (complex floats): how good V
    is changes only how tight the boxes are, and whether they are found."""
    Vb, Yb = _exact_complex(V), _exact_complex(Y)
    N = Vb.nrows()
    eye = acb_mat(N, N, [int(i == j) for i in range(N) for j in range(N)])
    with np.errstate(all="ignore"):  # a guess at |E_ij| (proven below); overflow: V too ill-conditioned
        guess = float(np.abs(np.eye(N) - Y @ V).max() + N * 2.0**-52 * (np.abs(Y) @ np.abs(V)).max())
    if not np.isfinite(guess):
        return None
    eps = arb(4 * guess + 2.0**-1000)
    if not acb_mat(N, N, [acb(arb(0, eps), arb(0, eps))] * (N * N)).contains(eye - Yb * Vb):
        return None
    e = (2 * N * N * eps).upper()  # |E_ij| <= |Re| + |Im| <= 2 eps
    if not e < 1:
        return None
    C = Yb * (A * Vb)
    size = [abs(z).upper() for z in C.entries()]
    g = (e / (1 - e) * sum(size, arb(0))).upper()
    a = [[(size[N * i + j] + g).upper() if i != j else arb(0) for j in range(N)] for i in range(N)]
    r = [sum(row, arb(0)).upper() for row in a]
    c = [C[k, k] for k in range(N)]
    d = [[arb(0)] * N for _ in range(N)]
    g2 = 2 * g
    for i in range(N):
        for j in range(i + 1, N):
            d[i][j] = d[j][i] = (abs(c[i] - c[j]) - g2).lower()
    floats = lambda X: np.array([[float(x) for x in row] for row in X])  # noqa: E731
    t = _scales(floats(a), np.array([float(x) for x in r]), floats(d)).tolist()
    D, a_t = arb_mat(d), arb_mat(a).transpose()
    scaled = _margins(D, r, a_t, t)
    plain: list[list[arb]] = []
    boxes = []
    for k in range(N):
        tk = t[k]
        if not all(m > 0 for i, m in enumerate(scaled[k]) if i != k):
            plain = plain or _margins(D, r, a_t, [1.0] * N)
            if not all(m > 0 for i, m in enumerate(plain[k]) if i != k):
                return None
            tk = 1.0
        h = (arb(tk) * r[k] + g).upper()
        boxes.append(c[k] + acb(arb(0, h), arb(0, h)))
    if any(x.overlaps(y) for i, x in enumerate(boxes) for y in boxes[i + 1 :]):
        return None
    return boxes


OFF_AXIS = 1e-6
"""An eigenvalue of the midpoints' companion whose real part is at least this (relative to 1 + |lambda|) is tried by
`eigenpair_enclosure`: nearer the axis a certified box would not exclude it."""


def _midpoints(A: acb_mat) -> np.ndarray:
    N = A.nrows()
    return np.array(
        [[complex(float(A[i, j].real.mid()), float(A[i, j].imag.mid())) for j in range(N)] for i in range(N)]
    )


def off_axis_eigenvalues(A: acb_mat) -> list[Eigenvalue]:
    """Eigenvalues of every matrix in the ball A proven off the imaginary axis, each by `eigenpair_enclosure` from
    LAPACK's eigenpairs at the midpoints, pairwise disjoint: a partial spectrum where the whole is not isolated (a
    repeated eigenvalue on the axis beside a growing mode), enough to prove a growing mode (SPEC.md's linearisation
    rule)."""
    try:
        lam, V = np.linalg.eig(_midpoints(A))
    except np.linalg.LinAlgError:
        return []
    boxes: list[acb] = []
    for j in np.argsort(-np.abs(lam.real)):
        if abs(lam[j].real) < OFF_AXIS * (1 + abs(lam[j])):
            break
        box = eigenpair_enclosure(A, complex(lam[j]), V[:, j])
        if box is not None and (box.real > 0 or box.real < 0) and not any(box.overlaps(b) for b in boxes):
            boxes.append(box)
    return [
        Eigenvalue(outward(z.real), outward(z.imag), 1, "right" if z.real > 0 else "left", 1) for z in boxes
    ]


def eigenpair_enclosure(A: acb_mat, lam: complex, v: np.ndarray, tries: int = 4) -> acb | None:
    """A box holding an eigenvalue of every matrix in the ball A near the approximate eigenpair (lam, v), or None.

    Krawczyk's test on F(v, lambda) = ((A - lambda I) v, v_k - 1), k the largest entry of v (Rump, "Computational
    error bounds for multiple or nearly multiple eigenvalues", Linear Algebra Appl. 324 (2001), its simple case):
    with Y ~ J(x0)^-1 and J(X) = [[A - Lambda I, -V], [e_k^T, 0]] over the box X = x0 + [-r, r](1 + i), if
    x0 - Y F(x0) + (I - Y J(X))(X - x0) lies inside X then F has exactly one zero in X, for every matrix in A: an
    eigenvector with v_k = 1, its eigenvalue in X's last entry. r starts at twice |Y F(x0)| and is inflated."""
    N = A.nrows()
    k = int(np.argmax(np.abs(v)))
    v = v / v[k]
    J0 = np.zeros((N + 1, N + 1), dtype=complex)
    J0[:N, :N] = _midpoints(A) - lam * np.eye(N)
    J0[:N, N], J0[N, k] = -v, 1
    try:
        Yf = np.linalg.inv(J0)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(Yf)):
        return None
    Y = _exact_complex(Yf)
    x0 = [acb(float(z.real), float(z.imag)) for z in v] + [acb(lam.real, lam.imag)]
    x0[k] = acb(1)
    F0 = acb_mat(
        N + 1, 1, [sum((A[i, j] * x0[j] for j in range(N)), acb(0)) - x0[N] * x0[i] for i in range(N)] + [0]
    )
    step = Y * F0
    eye = acb_mat(N + 1, N + 1, [int(i == j) for i in range(N + 1) for j in range(N + 1)])
    r = 2 * max(float(abs(step[i, 0]).upper()) for i in range(N + 1)) + 1e-15 * (1 + abs(lam))
    for _ in range(tries):
        X = [z + acb(arb(0, r), arb(0, r)) for z in x0]
        JX = acb_mat(N + 1, N + 1)
        for i in range(N):
            for j in range(N):
                JX[i, j] = A[i, j] - X[N] if i == j else A[i, j]
            JX[i, N] = -X[i]
        JX[N, k] = acb(1)
        Kx = (eye - Y * JX) * acb_mat(N + 1, 1, [X[i] - x0[i] for i in range(N + 1)])
        image = [x0[i] - step[i, 0] + Kx[i, 0] for i in range(N + 1)]
        offsets = [(z.real - c.real, z.imag - c.imag) for z, c in zip(image, x0)]
        if all(abs(a) < r and abs(b) < r for a, b in offsets):
            return image[N]
        reach = max(max(float(abs(a).upper()), float(abs(b).upper())) for a, b in offsets)
        if not np.isfinite(reach):
            return None
        r = 2 * max(r, reach)
    return None


EIG_ALGORITHMS: tuple[Literal["vdhoeven_mourrain", "rump"], ...] = ("vdhoeven_mourrain", "rump")
"""acb_mat.eig's isolating methods, cheaper first: Rump's (about twice the cost) often isolates what van der Hoeven
and Mourrain's leaves unisolated at the same precision, and does so before any higher precision is tried."""


def ball_spectrum(M: Any, G: Any, K: Any) -> Spectrum:
    """Isolating enclosures: Gershgorin's (`gershgorin_enclosures`) when they isolate and locate every eigenvalue,
    else acb_mat.eig's (each method of EIG_ALGORITHMS at each precision); clusters (multiple eigenvalues) when
    isolation fails."""
    exact_points = all(
        not isinstance(x, arb) or x.rad() == 0 for X in (M, G, K) for row in _rows(X) for x in row
    )
    with precision(PRECISIONS[0]):
        boxes = gershgorin_enclosures(M, G, K)
        eigs = _classify_simple(boxes) if boxes is not None else []
        if eigs and all(e.location != "unresolved" for e in eigs):
            return Spectrum(
                tuple(eigs),
                f"ball arithmetic: scaled Gershgorin discs of V^-1 A V (V from LAPACK) isolated 2n simple "
                f"eigenvalues ({PRECISIONS[0]} bits); imaginary by the reflection lambda -> -conj(lambda) of an "
                "isolating disc",
                False,
            )
    for prec in PRECISIONS if exact_points else PRECISIONS[:2]:
        with precision(prec):
            A = companion_ball(M, G, K)
            for algorithm in EIG_ALGORITHMS:
                try:
                    E = A.eig(algorithm=algorithm)
                except ValueError:
                    continue
                eigs = _classify_simple(E)
                if exact_points and any(e.location == "unresolved" for e in eigs) and prec != PRECISIONS[-1]:
                    continue
                return Spectrum(
                    tuple(eigs),
                    f"ball arithmetic: acb_mat.eig ({algorithm}) isolated 2n simple eigenvalues ({prec} bits); "
                    "imaginary by the reflection lambda -> -conj(lambda) of an isolating disc",
                    False,
                )
    with precision(PRECISIONS[0]):
        A = companion_ball(M, G, K)
        E = A.eig(multiple=True, nonstop=True)
        if any(not z.is_finite() for z in E):
            growing = off_axis_eigenvalues(A)
            return Spectrum(
                tuple(growing),
                "ball arithmetic: acb_mat.eig"
                + (", and Krawczyk's test on single eigenpairs off the imaginary axis" if growing else ""),
                False,
                "eigenvalues not enclosed at this precision (repeated or too close for the input balls)"
                + (f"; {len(growing)} proven off the imaginary axis one by one" if growing else ""),
                False,
            )
        return Spectrum(
            tuple(_clusters(E)),
            "ball arithmetic: acb_mat.eig(multiple=True) clusters",
            False,
            "eigenvalues not isolated (repeated or too close): the Jordan structure of a cluster is not "
            "decided by ball arithmetic",
        )
