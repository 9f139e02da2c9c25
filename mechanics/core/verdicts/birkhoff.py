"""Beyond linear: the fourth-order Birkhoff normal form at a linearly stable equilibrium of hinged bodies, certified.

1. The Hamiltonian.  With R_i = R_i0 exp(theta_i^) and the body-frame relative rates Omega_i = Jr(theta_i) theta_i'
   (Jr the right Jacobian of exp, read off E^T dE), the Lagrangian of mechanics.core.derivation.linearization is
   L = 1/2 (Omega + e)^T MM (Omega + e) + U, e_i = R_i^T e_Y, MM = diag(A_i, B_i + L_i, C_i + L_i) plus the pair
   blocks N_ij P_i^T P_j (P_i = -R_i e1^, so that R_i (w_i x e1) = P_i w_i).  The momenta p_i conjugate to theta_i
   are p_i = Jr^T pi_i with pi = MM (Omega + e), and the Legendre transform gives

       H(theta, p) = 1/2 pi^T MM^-1 pi - pi . e - U,    pi_i = Jr(theta_i)^-T p_i,                      (H)

   i.e. 1/2 Omega^T MM Omega + V (the Jacobi integral, V of mechanics.core.derivation.potential).  At the equilibrium
   p0 = MM(0) e(0) != 0, so p = p0 + P (a canonical translation) and every factor of (H) is expanded to the full
   degree 4 in x = (theta, P) with ball coefficients (mechanics.core.numbers.series).  Its quadratic part reproduces the
   pencil lambda^2 M + lambda G + K, and the polynomial differs from the Legendre transform of the sympy
   Lagrangian by O(|x|^5) (tests/models/core/test_birkhoff.py).
2. The linear normal form.  For each eigenvalue i omega_j (omega_j > 0) of J S (H2 = x^T S x / 2, J = [[0, I],
   [-I, 0]]) with eigenvector u = a + i b, sigma = a^T J b is real and nonzero; s_j = sign(sigma) is the Krein
   signature (the sign of the mode's energy) and the real columns a/sqrt|sigma|, s_j b/sqrt|sigma| give a real
   symplectic change x = T (q, p) with H2 = sum_j s_j omega_j (q_j^2 + p_j^2)/2.  In the complex coordinates
   xi = (q + i p)/sqrt 2, eta = (q - i p)/sqrt 2 ({xi, eta} = -i): H2 = sum s_j omega_j xi_j eta_j, I_j = xi_j eta_j.
3. The cubic terms.  With k = alpha - beta for a monomial xi^alpha eta^beta, {H2, m} = i <k, s omega> m, so the
   Lie generator W3 = i h_m / <k, s omega> (no resonance of order 1 or 3) gives, for H o phi_W (time-1 flow),
   K3 = H3 + {H2, W3} = 0 and K4 = H4 + 1/2 {H3, W3}.  Without resonance of order 2 or 4 the normal form's quartic
   part is the I-part of K4: H4 = sum_{i <= j} c_ij I_i I_j (the coefficients of xi_i eta_i xi_j eta_j).

Every number is an arb / acb ball: the input equilibrium (exact or its certified boxes), the eigenvector enclosures
of acb_mat.eig (each holds an eigenvector of every matrix in the input balls) and the frequencies; each c_ij is
invariant under the choices left (eigenvector phase), so its ball holds the true coefficient.  The criterion is in
`criterion`; it is a statement about the Taylor polynomial to order 4, never a proof of Lyapunov stability.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from flint import acb, acb_mat, arb, arb_mat

from groebner.exact import precision
from mechanics.core.derivation.linearization import HingedChain, coordinate_names, frozen_coordinates
from mechanics.core.numbers import series
from mechanics.core.numbers.intervals import Interval, outward, to_arb
from mechanics.core.numbers.series import Poly

PREC = 128
"""Working precision (bits); the input boxes' radii dominate the answer's."""

ORDER = 4

CRITERION = (
    "formal stability to order 4 (Markeev 1978, ch. on stability of Hamiltonian systems; Bruno 1989, "
    "'Local methods in nonlinear differential equations'): no resonance k . omega = 0 with 0 < |k|_1 <= 4, and the "
    "quartic normal form H4(I) = sum_{i<=j} c_ij I_i I_j sign-definite on the cone {I >= 0, I != 0, "
    "sum_j s_j omega_j I_j = 0} (s_j the Krein signs).  The cone is spanned by the rays r_ij = omega_j e_i + "
    "omega_i e_j (s_i = +1, s_j = -1): one ray (2 degrees of freedom) is Arnold's D = H4(omega_2, omega_1) != 0; "
    "more rays: the extremum of s H4 on {I in the cone, sum I = 1} is a Lagrange critical point inside some face "
    "of the orthant, and every face is solved in ball arithmetic (positive_on_cone).  "
    "Equal signs (H2 definite): the cone is empty and the criterion holds trivially"
)

MEANING = (
    "a statement about the Taylor polynomial of H to order 4 in canonical coordinates (its normal form H2 + H4 "
    "meets the criterion); terms of order >= 5 are not controlled, so this is not Lyapunov stability (for 2 "
    "degrees of freedom Arnold-Moser would conclude that; our models have 3 or 6, where conditions of this kind "
    "lead at most to long-time stability estimates, which are not computed here)"
)


class NormalFormError(ArithmeticError):
    """The normal form cannot be computed or certified (the message says why)."""


# ---------------------------------------------------------------------------------------------------------------
# 1. The Hamiltonian (H) of a hinged chain to degree 4


def _ball_rows(R: Any) -> list[list[arb]]:
    return [
        [to_arb(R[m][n] if isinstance(R, (list, tuple)) else R[m, n]) for n in range(3)] for m in range(3)
    ]


def chain_hamiltonian(chain: HingedChain, Rs: Sequence[Any], deg: int = ORDER) -> Poly:
    """Taylor polynomial of (H) to degree `deg` in x = (theta_1, ..., theta_k, P_1, ..., P_k), P = p - p0, balls."""
    k = chain.k
    n = 3 * k
    nv = 2 * n
    one = arb(1)
    theta = [[series.var(3 * i + a, nv, one) for a in range(3)] for i in range(k)]
    mom = [[series.var(n + 3 * i + a, nv, one) for a in range(3)] for i in range(k)]
    R, e, Jinvs = [], [], []
    for i in range(k):
        E = series.exp_hat(theta[i], deg + 1, one)  # one degree more: Jr = vee(E^T dE) to degree deg
        Ri = series.mat_mul(series.constant_matrix(_ball_rows(Rs[i]), nv), E, deg)
        dE = [[[series.diff(x, 3 * i + a) for x in row] for row in E] for a in range(3)]
        ET = series.transpose(E)
        Wa = [series.mat_mul(ET, dE[a], deg) for a in range(3)]
        Jr = [[Wa[a][2][1], Wa[a][0][2], Wa[a][1][0]] for a in range(3)]  # Jr[a] = column a
        X = [
            [series.sub(Jr[c][r], series.const(one, nv)) if r == c else Jr[c][r] for c in range(3)]
            for r in range(3)
        ]
        Jinvs.append(series.series_inverse(X, deg, one))
        e.append([Ri[1][a] for a in range(3)])
        R.append(Ri)
    Minv, M0 = _inverse_mass(chain, R, nv, deg)
    zero = (0,) * nv
    e0 = [x.get(zero, arb(0)) for v in e for x in v]
    p0 = [sum((M0[a][b] * e0[b] for b in range(n)), arb(0)) for a in range(n)]  # p at the equilibrium: MM e
    mom = [[series.add(series.const(p0[3 * i + a], nv), mom[i][a]) for a in range(3)] for i in range(k)]
    pi = [
        [series.add(*(series.mul(Jinvs[i][b][a], mom[i][b], deg) for b in range(3))) for a in range(3)]
        for i in range(k)
    ]
    P = [x for v in pi for x in v]
    MP = [series.add(*(series.mul(Minv[a][b], P[b], deg) for b in range(n))) for a in range(n)]
    T = series.scale(series.add(*(series.mul(P[a], MP[a], deg) for a in range(n))), one / 2)
    pe = series.add(*(series.mul(P[3 * i + a], e[i][a], deg) for i in range(k) for a in range(3)))
    U = _force_function(chain, R, nv, deg)
    H = series.sub(series.sub(T, pe), U)
    H.pop((0,) * nv, None)
    return {m: c for m, c in H.items() if c != 0}


def _inverse_mass(chain: HingedChain, R: list, nv: int, deg: int) -> tuple[series.Matrix, list[list[arb]]]:
    """MM(theta)^-1 to degree deg (diag(1/A_i, ...) when no pair couples, else the Neumann series about MM(0))
    and MM(0)."""
    k = chain.k
    n = 3 * k
    diag = []
    for i in range(k):
        diag += [
            to_arb(chain.A[i]),
            to_arb(chain.B[i]) + to_arb(chain.L[i]),
            to_arb(chain.C[i]) + to_arb(chain.L[i]),
        ]
    pairs = [(i, j, to_arb(v)) for (i, j), v in chain.N if v != 0]
    if not pairs:
        inv = [[series.const(1 / diag[a], nv) if a == b else {} for b in range(n)] for a in range(n)]
        return inv, [[diag[a] if a == b else arb(0) for b in range(n)] for a in range(n)]
    MM = [[series.const(diag[a], nv) if a == b else {} for b in range(n)] for a in range(n)]
    Ps = []
    for Ri in R:
        col = lambda c, Ri=Ri: [Ri[m][c] for m in range(3)]  # noqa: E731
        c1, c2 = col(1), col(2)
        Ps.append([[{}, series.scale(c2[m], -1), c1[m]] for m in range(3)])
    for i, j, nij in pairs:
        B = series.mat_scale(series.mat_mul(series.transpose(Ps[i]), Ps[j], deg), nij)
        for a in range(3):
            for b in range(3):
                MM[3 * i + a][3 * j + b] = series.add(MM[3 * i + a][3 * j + b], B[a][b])
                MM[3 * j + b][3 * i + a] = series.add(MM[3 * j + b][3 * i + a], B[a][b])
    zero = (0,) * nv
    M0 = arb_mat([[MM[a][b].get(zero, arb(0)) for b in range(n)] for a in range(n)])
    M0inv = M0.inv()
    C0 = series.constant_matrix([[M0inv[a, b] for b in range(n)] for a in range(n)], nv)
    D = [[{m: c for m, c in x.items() if m != zero} for x in row] for row in MM]
    CD = series.mat_mul(C0, D, deg)
    out = C0
    term = C0
    for _ in range(deg):
        term = series.mat_scale(series.mat_mul(CD, term, deg), -1)
        out = series.mat_add(out, term)
    return out, [[M0[a, b] for b in range(n)] for a in range(n)]


def _force_function(chain: HingedChain, R: list, nv: int, deg: int) -> Poly:
    """U of seed 000 (mechanics.core.derivation.lagrangian.force_function) to degree deg."""
    terms = []
    for i, Ri in enumerate(R):
        a, b, c = (to_arb(x) for x in (chain.A[i] - chain.L[i], chain.B[i], chain.C[i]))
        sq = lambda p: series.mul(p, p, deg)  # noqa: E731
        terms.append(
            series.scale(
                series.add(
                    series.scale(sq(Ri[2][0]), a),
                    series.scale(sq(Ri[2][1]), b),
                    series.scale(sq(Ri[2][2]), c),
                ),
                arb(-3) / 2,
            )
        )
    for (i, j), nij in chain.N:
        if nij == 0:
            continue
        dot = series.add(*(series.mul(R[i][m][0], R[j][m][0], deg) for m in range(3)))
        zz = series.mul(R[i][2][0], R[j][2][0], deg)
        terms.append(series.scale(series.sub(dot, series.scale(zz, 3)), -to_arb(nij)))
    return series.add(*terms)


def quadratic_matrix(H: Poly, nv: int) -> list[list[Any]]:
    """S with H2 = x^T S x / 2."""
    S = [[arb(0)] * nv for _ in range(nv)]
    for m, c in series.homogeneous(H, 2).items():
        idx = [i for i, x in enumerate(m) for _ in range(x)]
        if idx[0] == idx[1]:
            S[idx[0]][idx[0]] = 2 * c
        else:
            S[idx[0]][idx[1]] = S[idx[1]][idx[0]] = c
    return S


# ---------------------------------------------------------------------------------------------------------------
# 2. Linear normal form: frequencies, Krein signs, the complex symplectic basis


@dataclass(frozen=True)
class Modes:
    """omega_j (balls, ascending), Krein signs s_j, and T (x = T z, z = (xi_1..xi_n, eta_1..eta_n)), acb."""

    omega: tuple[arb, ...]
    signs: tuple[int, ...]
    T: acb_mat
    amplitude: tuple[tuple[float, ...], ...]
    """|u_j| on the position coordinates (for labels)"""


def _J(n: int) -> list[list[int]]:
    return [[(1 if j == i + n else -1 if i == j + n else 0) for j in range(2 * n)] for i in range(2 * n)]


def linear_modes(S: Sequence[Sequence[Any]], n: int) -> Modes:
    """Eigenvectors of J S at i omega_j, normalised to a real symplectic basis (module docstring, step 2)."""
    J = _J(n)
    A = arb_mat(J) * arb_mat([[to_arb(x) for x in row] for row in S])
    try:
        E, V = acb_mat(A).eig(right=True)
    except ValueError as err:
        raise NormalFormError(f"the eigenvalues of J S are not isolated at {PREC} bits: {err}") from err
    if not all(z.real.contains(0) for z in E):
        raise NormalFormError(
            "an eigenvalue of J S is proven off the imaginary axis: not an elliptic equilibrium"
        )
    up = [j for j, z in enumerate(E) if z.imag > 0]
    down = [j for j, z in enumerate(E) if z.imag < 0]
    if len(up) != n or len(down) != n:
        raise NormalFormError("not every eigenvalue of J S is proven off the real axis")
    up.sort(key=lambda j: float(E[j].imag.mid()))
    omega, signs, cols_xi, cols_eta, amp = [], [], [], [], []
    two = arb(2).sqrt()
    for j in up:
        u = [V[r, j] for r in range(2 * n)]
        a = [z.real for z in u]
        b = [z.imag for z in u]
        sigma = sum(
            (a[r] * sum((J[r][c] * b[c] for c in range(2 * n) if J[r][c]), arb(0)) for r in range(2 * n)),
            arb(0),
        )
        if sigma.contains(0):
            raise NormalFormError("the symplectic norm a^T J b of a mode is not proven nonzero")
        s = 1 if sigma > 0 else -1
        f = 1 / abs(sigma).sqrt()
        a2 = [x * f for x in a]
        b2 = [x * (s * f) for x in b]
        cols_xi.append([acb(x, -y) / two for x, y in zip(a2, b2)])
        cols_eta.append([acb(x, y) / two for x, y in zip(a2, b2)])
        omega.append(E[j].imag)
        signs.append(s)
        amp.append(tuple(math.hypot(float(x.mid()), float(y.mid())) for x, y in zip(a2[:n], b2[:n])))
    cols = cols_xi + cols_eta
    T = acb_mat([[cols[c][r] for c in range(2 * n)] for r in range(2 * n)])
    _check_diagonal(S, T, omega, signs, n)
    return Modes(tuple(omega), tuple(signs), T, tuple(amp))


def _check_diagonal(S: Sequence[Sequence[Any]], T: acb_mat, omega: list, signs: list, n: int) -> None:
    """T^T S T must enclose the matrix of H2 = sum s_j omega_j xi_j eta_j (a guard against a wrong basis)."""
    D = T.transpose() * acb_mat([[acb(to_arb(x)) for x in row] for row in S]) * T
    for i in range(2 * n):
        for j in range(2 * n):
            want = (
                acb(signs[i] * omega[i]) if j == i + n else acb(signs[j] * omega[j]) if i == j + n else acb(0)
            )
            if not (D[i, j] - want).contains(0):
                raise NormalFormError("internal: the symplectic basis does not diagonalise H2")


# ---------------------------------------------------------------------------------------------------------------
# Resonances


def integer_vectors(n: int, order: int) -> Iterator[tuple[int, ...]]:
    """k in Z^n with 1 <= |k|_1 <= order and first nonzero entry > 0 (one of each pair +-k)."""

    def rec(i: int, left: int) -> Iterator[tuple[int, ...]]:
        if i == n:
            yield ()
            return
        for v in range(-left, left + 1):
            for rest in rec(i + 1, left - abs(v)):
                yield (v, *rest)

    for k in rec(0, order):
        if any(k) and next(x for x in k if x) > 0:
            yield k


def resonances(omega: Sequence[arb], order: int = ORDER) -> list[tuple[int, ...]]:
    """The k of `integer_vectors` whose ball k . omega contains 0: resonances that cannot be excluded."""
    out = []
    for k in integer_vectors(len(omega), order):
        if sum((x * w for x, w in zip(k, omega) if x), arb(0)).contains(0):
            out.append(k)
    return out


def smallest_detuning(omega: Sequence[arb], order: int = ORDER) -> arb:
    """min |k . omega| over `integer_vectors`: how far the frequencies are from a resonance of that order."""
    best = None
    for k in integer_vectors(len(omega), order):
        v = abs(sum((x * w for x, w in zip(k, omega) if x), arb(0)))
        if best is None or v.upper() < best.upper():
            best = v
    assert best is not None
    return best


# ---------------------------------------------------------------------------------------------------------------
# 3. Cubic removal and the quartic normal form


def _tensor(h: Poly, d: int, N: int) -> list[acb]:
    """The symmetric d-tensor t (flattened, row-major) with h(x) = sum t_{a..} x_a ... x_d."""
    t = [acb(0)] * (N**d)
    for m, c in h.items():
        idx = [i for i, x in enumerate(m) for _ in range(x)]
        perms = set(itertools.permutations(idx))
        share = acb(c) / len(perms)
        for p in perms:
            t[sum(v * N ** (d - 1 - r) for r, v in enumerate(p))] = share
    return t


def _transform(t: list[acb], d: int, N: int, T: acb_mat) -> list[acb]:
    """t'_{b..} = sum t_{a..} T_{a1 b1} ... T_{ad bd}: one index at a time (contract the last, rotate it first)."""
    for _ in range(d):
        X = acb_mat(N ** (d - 1), N, t) * T
        t = X.transpose().entries()
    return t


def _monomials(t: list[acb], d: int, N: int) -> Poly:
    """The polynomial of a symmetric tensor, one coefficient per multiset of indices."""
    out: Poly = {}
    for idx in itertools.combinations_with_replacement(range(N), d):
        c = t[sum(v * N ** (d - 1 - r) for r, v in enumerate(idx))]
        if c == 0:
            continue
        m = [0] * N
        for v in idx:
            m[v] += 1
        out[tuple(m)] = c * len(set(itertools.permutations(idx)))
    return out


def _action_monomial(i: int, j: int, n: int) -> tuple[int, ...]:
    m = [0] * (2 * n)
    for v in (i, j):
        m[v] += 1
        m[v + n] += 1
    return tuple(m)


def _pack(e: Sequence[int]) -> int:
    """An exponent vector (entries < 8) as one integer, so that adding exponents is adding integers."""
    return sum(x << (3 * v) for v, x in enumerate(e))


def _bracket_targets(f: Poly, g: Poly, n: int, targets: set[tuple[int, ...]]) -> dict[tuple[int, ...], acb]:
    """The coefficients at `targets` of {f, g} = -i sum_k (f_xi g_eta - f_eta g_xi)."""
    packed = {_pack(t): t for t in targets}
    out: dict[tuple[int, ...], acb] = {}
    minus_i = acb(0, -1)
    for k in range(n):
        for df, dg, sgn in (
            (series.diff(f, k), series.diff(g, k + n), minus_i),
            (series.diff(f, k + n), series.diff(g, k), -minus_i),
        ):
            gb = {_pack(e): c for e, c in dg.items()}
            for ea, ca in df.items():
                pa = _pack(ea)
                for pt, t in packed.items():
                    cb = gb.get(pt - pa)
                    if cb is not None and all(x <= y for x, y in zip(ea, t)):
                        v = ca * cb * sgn
                        out[t] = out[t] + v if t in out else v
    return out


def quartic_normal_form(H: Poly, modes: Modes, n: int) -> list[list[arb]]:
    """c_ij (i <= j; below the diagonal 0) of H4 = sum c_ij I_i I_j after removing the cubic terms (step 3)."""
    N = 2 * n
    h3 = _monomials(_transform(_tensor(series.homogeneous(H, 3), 3, N), 3, N, modes.T), 3, N)
    # the quartic coefficients at xi_i eta_i xi_j eta_j only: t'[i, i+n, j, j+n] = (K^T M4 K)_ij with M4 the
    # 4-tensor as an N^2 x N^2 matrix and K's column i the Kronecker product of the columns i and i + n of T
    M4 = acb_mat(N * N, N * N, _tensor(series.homogeneous(H, 4), 4, N))
    Kr = acb_mat([[modes.T[a // N, i] * modes.T[a % N, i + n] for i in range(n)] for a in range(N * N)])
    Q = Kr.transpose() * M4 * Kr
    sw = [s * w for s, w in zip(modes.signs, modes.omega)]
    w3: Poly = {}
    for m, h in h3.items():
        div = sum(((m[j] - m[j + n]) * sw[j] for j in range(n) if m[j] != m[j + n]), arb(0))
        if div.contains(0):
            raise NormalFormError(f"a small divisor of order 3 is not proven nonzero (monomial {m})")
        w3[m] = acb(0, 1) * h / div
    targets = {_action_monomial(i, j, n) for i in range(n) for j in range(i, n)}
    br = _bracket_targets(h3, w3, n, targets)
    c = [[arb(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            m = _action_monomial(i, j, n)
            idx = sorted(v for v, x in enumerate(m) for _ in range(x))
            coef4 = Q[i, j] * len(set(itertools.permutations(idx)))
            total = coef4 + br.get(m, acb(0)) / 2
            if not total.imag.contains(0):
                raise NormalFormError("internal: a normal form coefficient is not real")
            c[i][j] = total.real
    return c


# ---------------------------------------------------------------------------------------------------------------
# The criterion


@dataclass(frozen=True)
class Criterion:
    """Sign-definiteness of H4 on the cone {I >= 0, sum s_j omega_j I_j = 0}: holds True / False / None (undecided)."""

    holds: bool | None
    rays: tuple[tuple[int, int], ...]
    on_rays: tuple[arb, ...]
    """H4 at the rays r_ij = omega_j e_i + omega_i e_j (s_i = +1, s_j = -1) that span the cone"""
    reason: str


def _symmetric(c: Sequence[Sequence[arb]]) -> list[list[arb]]:
    n = len(c)
    return [[c[i][i] if i == j else c[min(i, j)][max(i, j)] / 2 for j in range(n)] for i in range(n)]


def _quadratic(C: Sequence[Sequence[arb]], v: Sequence[arb]) -> arb:
    n = len(v)
    return sum((v[p] * C[p][q] * v[q] for p in range(n) for q in range(n)), arb(0))


def criterion(omega: Sequence[arb], signs: Sequence[int], c: Sequence[Sequence[arb]]) -> Criterion:
    """The cone test of CRITERION, certified in ball arithmetic (undecided when a ball straddles a sign)."""
    n = len(omega)
    rays = tuple((i, j) for i in range(n) for j in range(n) if signs[i] > 0 > signs[j])
    if not rays:
        return Criterion(True, (), (), "H2 is definite: the cone is empty")
    C = _symmetric(c)
    on_rays = []
    for i, j in rays:
        r = [arb(0)] * n
        r[i], r[j] = omega[j], omega[i]
        on_rays.append(_quadratic(C, r))
    on = tuple(on_rays)
    if any(d > 0 for d in on) and any(d < 0 for d in on):
        return Criterion(False, rays, on, "H4 takes both signs on rays of the cone")
    if any(d.contains(0) for d in on):
        return Criterion(None, rays, on, "H4 on a ray of the cone is not proven nonzero")
    if len(rays) == 1:
        return Criterion(True, rays, on, "Arnold's D = H4 on the only ray is nonzero")
    s = 1 if on[0] > 0 else -1
    held = positive_on_cone([[s * x for x in row] for row in C], [sg * w for sg, w in zip(signs, omega)])
    if held is True:
        return Criterion(
            True, rays, on, f"H4 keeps one sign on the cone (every face solved, {len(rays)} rays)"
        )
    if held is False:
        return Criterion(False, rays, on, "H4 changes sign on the cone (a critical point inside a face)")
    return Criterion(None, rays, on, "a face of the cone is not decided by the balls")


def positive_on_cone(C: Sequence[Sequence[arb]], a: Sequence[arb]) -> bool | None:
    """I^T C I > 0 on K = {I >= 0, a . I = 0, sum I = 1}?  Certified; None when the balls do not decide.

    The minimum over the polytope K lies in the relative interior of K on some face {I_i > 0 exactly for i in Z}
    of the orthant, where (the two constraints' gradients being independent when a_Z has both signs) Lagrange
    gives C_Z I = lambda 1 + mu a_Z, sum I = 1, a_Z . I = 0, and the value there is I^T C I = lambda.  Every such Z
    is solved in ball arithmetic: a solution with I > 0 and lambda < 0 disproves, I > 0 and lambda > 0 is a
    positive critical value, a certified negative I_i no critical point of that face."""
    n = len(a)
    undecided = False
    for size in range(2, n + 1):
        for Z in itertools.combinations(range(n), size):
            if not (any(a[i] > 0 for i in Z) and any(a[i] < 0 for i in Z)):
                continue
            m = size + 2
            B = [[arb(0)] * m for _ in range(m)]
            for r, i in enumerate(Z):
                for q, j in enumerate(Z):
                    B[r][q] = C[i][j]
                B[r][size], B[r][size + 1] = arb(-1), -a[i]
                B[size][r], B[size + 1][r] = arb(1), a[i]
            rhs = arb_mat([[0]] * size + [[1], [0]])
            try:
                x = arb_mat(B).solve(rhs)
            except ZeroDivisionError:
                undecided = True
                continue
            I = [x[r, 0] for r in range(size)]
            lam = x[size, 0]
            if any(v < 0 for v in I):
                continue
            if any(v.contains(0) for v in I) or lam.contains(0):
                undecided = True
            elif lam < 0:
                return False
    return None if undecided else True


# ---------------------------------------------------------------------------------------------------------------
# The whole computation and its evidence


@dataclass(frozen=True)
class NormalForm:
    """The fourth-order Birkhoff normal form at an elliptic equilibrium, with the resonances and the criterion."""

    omega: tuple[arb, ...]
    signs: tuple[int, ...]
    resonances: tuple[tuple[int, ...], ...]
    detuning: arb
    c: tuple[tuple[arb, ...], ...] | None
    criterion: Criterion | None
    modes: Modes

    @property
    def verdict(self) -> str:
        """formally_stable_to_order_4 / criterion_fails / resonance / undetermined."""
        if self.resonances:
            return "resonance"
        assert self.criterion is not None
        return {True: "formally_stable_to_order_4", False: "criterion_fails", None: "undetermined"}[
            self.criterion.holds
        ]


def normal_form(H: Poly, n: int) -> NormalForm:
    """Steps 2 and 3 of the module docstring for a Hamiltonian polynomial in (q_1..q_n, p_1..p_n), degree <= 4."""
    with precision(PREC):
        for c in series.homogeneous(H, 1).values():
            if not c.contains(0):
                raise NormalFormError("the origin is not an equilibrium: a linear term is not 0")
        modes = linear_modes(quadratic_matrix(H, 2 * n), n)
        res = tuple(resonances(modes.omega))
        det = smallest_detuning(modes.omega)
        if any(sum(abs(x) for x in k) <= 3 for k in res):
            return NormalForm(modes.omega, modes.signs, res, det, None, None, modes)
        c = quartic_normal_form(H, modes, n)
        crit = criterion(modes.omega, modes.signs, c) if not res else None
        return NormalForm(modes.omega, modes.signs, res, det, tuple(tuple(r) for r in c), crit, modes)


def _iv(x: arb) -> list[float]:
    return outward(x).to_list()


def _labels(amp: Sequence[float], names: Sequence[str]) -> dict[str, float]:
    total = math.sqrt(sum(a * a for a in amp)) or 1.0
    order = sorted(range(len(amp)), key=lambda i: -amp[i])
    return {names[i]: round(amp[i] / total, 6) for i in order if amp[i] / total > 1e-6}


STATEMENTS = {
    "formally_stable_to_order_4": "formally stable to order 4: " + MEANING,
    "criterion_fails": "the order-4 criterion fails (H4 changes sign on the cone): nothing follows, neither "
    "stability nor instability",
    "resonance": "a resonance of order <= 4 cannot be excluded: the nonresonant normal form does not apply",
    "undetermined": "the balls of the normal form coefficients do not decide the criterion",
}


def evidence(nf: NormalForm, names: Sequence[str]) -> dict:
    """JSON-ready `normal_form` evidence."""
    n = len(nf.omega)
    out: dict = {
        "order": ORDER,
        "computed": True,
        "verdict": nf.verdict,
        "statement": STATEMENTS[nf.verdict],
        "modes": [
            {"omega": _iv(w), "krein": "+" if s > 0 else "-", "direction": _labels(a, names)}
            for w, s, a in zip(nf.omega, nf.signs, nf.modes.amplitude)
        ],
        "resonances": [{"k": list(k), "order": sum(abs(x) for x in k)} for k in nf.resonances],
        "smallest_detuning": _iv(nf.detuning),
        "c": None
        if nf.c is None
        else [[_iv(nf.c[i][j]) if j >= i else None for j in range(n)] for i in range(n)],
        "criterion": CRITERION,
        "method": "Taylor expansion of the Hamiltonian to degree 4 in (theta, p), eigenvectors of J S, Lie series "
        f"for the cubic terms, all in arb/acb balls at {PREC} bits (certified enclosures)",
    }
    if nf.criterion is not None:
        out["cone"] = {
            "rays": [[i + 1, j + 1] for i, j in nf.criterion.rays],
            "h4_on_rays": [_iv(x) for x in nf.criterion.on_rays],
            "holds": nf.criterion.holds,
            "reason": nf.criterion.reason,
        }
    return out


MAX_BODIES = 2
"""One body (3 degrees of freedom) and two bodies (6); longer chains are left out (cost)."""


def chain_normal_form(chain: HingedChain, Rs: Sequence[Any]) -> dict | None:
    """The `normal_form` evidence of a linearly stable equilibrium of a chain, or None for chains of > 2 bodies.

    Never raises: what cannot be computed is reported with its reason."""
    if chain.k > MAX_BODIES:
        return None
    names = coordinate_names(chain.k)
    if frozen_coordinates(chain):
        return {
            "order": ORDER,
            "computed": False,
            "reason": "a rod's spin is not a degree of freedom: not done",
        }
    try:
        with precision(PREC):
            H = chain_hamiltonian(chain, Rs)
        nf = normal_form(H, 3 * chain.k)
    except (NormalFormError, ZeroDivisionError, ValueError) as err:
        return {"order": ORDER, "computed": False, "reason": str(err)}
    return evidence(nf, names)


__all__ = [
    "Criterion",
    "Interval",
    "NormalForm",
    "NormalFormError",
    "chain_hamiltonian",
    "chain_normal_form",
    "criterion",
    "normal_form",
    "resonances",
]
