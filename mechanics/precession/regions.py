"""The regions I..X of stability in the first approximation (Figure 1 of seed 002) and the formulas of Table 2.

A region is a connected piece of the stable set in the (e, alpha) plane; the resonance curves of Table 1 bound
it.  Inside one, lambda_1 and lambda_2 (continued from omega_1, -omega_2 at e = 0) never meet a second-order
resonance value (2 lambda_k or lambda_1 + lambda_2 an integer), so the integer n_k nearest to lambda_k, the sign
s_k of lambda_k - n_k and which of the two is nearer its integer stay fixed: that is exactly the data of a row of
Table 2, lambda_k = n_k + s_k arccos(z_i) / 2 pi, with z1 >= z2 the cosine of the nearer one.  The row is read
off the lambdas here, not off the z's, so no numerical tolerance decides it.  Throughout, lambda_1 > lambda_2:
their multipliers have the same Krein sign and cannot meet inside a region (a codimension-3 event), and
lambda_1 - lambda_2 = omega_1 + omega_2 stays in (2, 3) for I, II and in (3, 4) for III..X.

Where region X lies (derived here; the figure itself is not in the seed's text).  The text says X has no point on
the alpha axis and touches VII.  A map of the rows over the plane (a 500 x 300 grid, the lambdas continued
from the axis from neighbour to neighbour, never across a second-order resonance value) shows one such piece:
the strip between tongue 9 (2 lambda_1 = 6, above it) and tongue 8 (2 lambda_2 = -1, the wide tongue below
it), from the cusp near (e, alpha) = (0.657, 1.505), where tongue 9 leaves tongue 8, to its
tip near (0.967, 1.43).  Tongue 9 is very thin there (z1 - 1 ~ 1e-5 inside) and closes at one coexistence point,
TOUCH_POINT = (0.889496, 1.479109), where X(2 pi) - I has a two-dimensional kernel: there X touches VII.
X is bounded by the same two curves as VI, and so has the data of VI's row; VI itself is the small triangle on
the axis between alpha_8 = 1.561100 and alpha_9 = 1.561944, closed at e ~ 0.0047 where alpha_8^+ = alpha_9
(the series of Table 1 put it at 0.0048).  For 0.0047 < e < 0.657 tongue 9 lies inside tongue 8 and no stable
point has VI's row, so the row of VI at e > VI_X_SPLIT_E is region X.

Correction to the text around Table 2: it says X has the formulas of VII, lambda_1 = 3 + arccos(z1) / 2 pi.
At the touching point arccos(z1) = 0, so both 3 + arccos(z1) / 2 pi and 3 - arccos(z1) / 2 pi continue VII's
lambda_1 continuously into X, and a1, a2 alone cannot choose.  The Krein sign of the multiplier can: its
Krein-positive multiplier is exp(2 pi i lambda_1), and in X its argument is negative.  lambda_1 is analytic
through the touching point and crosses 3 there; in X, lambda_1 = 3 - arccos(z1) / 2 pi, lambda_2 =
-arccos(z2) / 2 pi (VI's formulas).  This matters for section 3: the resonances n1 lambda_1 + n2 lambda_2 = N
are those of these lambdas.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Table2Row:
    """lambda_1 = n1 + s1 arccos(z_i1) / 2 pi, lambda_2 = n2 + s2 arccos(z_i2) / 2 pi in one region (Table 2)."""

    region: str
    n1: int
    s1: int
    i1: int
    n2: int
    s2: int
    i2: int

    def lambdas(self, z1: float, z2: float) -> tuple[float, float]:
        """The row's formulas at z1, z2."""
        z = {1: z1, 2: z2}
        acos = lambda v: float(np.arccos(np.clip(v, -1.0, 1.0))) / (2 * np.pi)  # noqa: E731
        return self.n1 + self.s1 * acos(z[self.i1]), self.n2 + self.s2 * acos(z[self.i2])

    @property
    def data(self) -> tuple[int, int, int, int, int]:
        """(n1, s1, n2, s2, i1): what the lambdas determine (i2 is the other index)."""
        return self.n1, self.s1, self.n2, self.s2, self.i1


TABLE_2 = (
    Table2Row("I", 1, +1, 2, -1, -1, 1),
    Table2Row("II", 2, -1, 2, -1, -1, 1),
    Table2Row("III", 2, +1, 2, -1, +1, 1),
    Table2Row("IV", 3, -1, 2, -1, +1, 1),
    Table2Row("V", 3, -1, 1, -1, +1, 2),
    Table2Row("VI", 3, -1, 1, 0, -1, 2),
    Table2Row("VII", 3, +1, 1, 0, -1, 2),
    Table2Row("VIII", 3, +1, 2, 0, -1, 1),
    Table2Row("IX", 4, -1, 2, 0, -1, 1),
)
"""Table 2 of seed 002, transcribed; region X has the data of VI (see the module docstring)."""

VI_X_SPLIT_E = 0.3
"""Any e between VI's corner (~0.0047) and X's cusp (~0.657) separates the two pieces with VI's row."""

TOUCH_POINT = (0.889496, 1.479109)
"""(e, alpha) where tongue 9 closes and X touches VII: X(2 pi) has the eigenvalue 1 twice, semisimple."""


def lambda_data(lambda1: float, lambda2: float) -> tuple[int, int, int, int, int]:
    """(n1, s1, n2, s2, i1): nearest integers, signs of lambda_k - n_k, and 1 if lambda_1 is the nearer (z1) else 2."""
    n1, n2 = int(np.rint(lambda1)), int(np.rint(lambda2))
    d1, d2 = lambda1 - n1, lambda2 - n2
    return n1, int(np.sign(d1)), n2, int(np.sign(d2)), 1 if abs(d1) < abs(d2) else 2


def table2_row(lambda1: float, lambda2: float) -> Table2Row | None:
    """The row of Table 2 whose formulas give (lambda1, lambda2), None if none does."""
    data = lambda_data(lambda1, lambda2)
    return next((row for row in TABLE_2 if row.data == data), None)


@dataclass(frozen=True)
class Region:
    """The region of Figure 1 and the row of Table 2 whose formulas hold in it."""

    name: str
    row: Table2Row
    note: str | None


X_NOTE = (
    "region X: the strip between the tongues 2 lambda_1 = 6 and 2 lambda_2 = -1 for e > 0.657, touching VII at "
    "(e, alpha) = (0.889496, 1.479109); the text gives it VII's formulas, but the Krein sign of the multipliers "
    "gives lambda_1 = 3 - arccos(z1)/2pi there (VI's formulas), and the lambdas here follow that"
)


def figure1_region(lambda1: float, lambda2: float, e: float) -> Region | None:
    """The region I..X of Figure 1 holding a stable point with these lambdas at eccentricity e; None if no row fits."""
    row = table2_row(lambda1, lambda2)
    if row is None:
        return None
    if row.region == "VI" and e > VI_X_SPLIT_E:
        return Region("X", row, X_NOTE)
    return Region(row.region, row, None)


def regions_from_fractions(f1: np.ndarray, f2: np.ndarray, alpha: np.ndarray, e: np.ndarray) -> np.ndarray:
    """The region names (object array, None where no row fits) from lambda_k mod 1 in (-1/2, 1/2] alone.

    Table 2's rows differ already in (s1, s2, i1) on each side of alpha = 1, and alpha = 1 is a boundary for every
    e (X(2 pi) = I there, tests/models/precession/test_precession_table1.py): I, II lie below it, III..X above.  So the chart needs no
    integer parts: the signs of the fractions and which is nearer 0 name the row; e > VI_X_SPLIT_E turns VI into X.
    """
    f1, f2, alpha, e = np.broadcast_arrays(*(np.asarray(v, float) for v in (f1, f2, alpha, e)))
    out = np.full(f1.shape, None, dtype=object)
    ok = np.isfinite(f1) & np.isfinite(f2) & (f1 != 0) & (f2 != 0)
    i1 = np.where(np.abs(f1) < np.abs(f2), 1, 2)
    below = alpha < 1.0
    for row in TABLE_2:
        side = below if row.region in ("I", "II") else ~below
        hit = ok & side & (np.sign(f1) == row.s1) & (np.sign(f2) == row.s2) & (i1 == row.i1)
        out[hit] = row.region
    out[(out == "VI") & (e > VI_X_SPLIT_E)] = "X"
    return out
