"""How long a two-body solve of (2.1)-(2.2) takes, told from which case the coefficients are (seed 001, section 2).

Since the exact stratified engine (groebner.strata) every case is solved stratum by stratum;
families are the strata that are not finite, so they no longer cost a split by zero pattern.
Figures: CPU time of one solve (groebner + lifting + invariants; the route adds the verdicts,
about 0.1-0.4 s warm, and a fresh process derives its verdict code once, about 4 s),
measured on the 2-core build machine, which was loaded (load average 5-8: wall times were
5-6 times the CPU times; on a quiet machine wall is close to CPU):

| case | CPU time of the solve |
|---|---|
| generic (SPEC point, a slender boom, random points; 400-480 real) | 0.37-0.43 s |
| generic, 8-digit and 16-digit rationals | 0.67 s, 1.13 s |
| K = 0 (576 equilibria) | 0.41 s |
| D3_i = 0 (axisymmetric, gauge slice) | 0.21 s |
| m1 m2 = 1 (two family strata, 464 isolated real) | 0.41 s |
| m1 m2 = 1 or n1 n2 = 1 with m1 = -n2 (three family strata) | 3.5 x generic (issue 29: was 8 x) |
| m1 m2 = 1, n1 n2 = 1, m1 = -n2 (mirrored bodies, 13-14 family strata) | 6 x generic (issue 29: was 200-800 x) |
| D1_i = 0 (deg I computed for the multiplicities) | 2.1 s |

The figures below are the model's seconds, a margin of about 4x over the CPU times above; the service turns them into
this machine's seconds with a measured factor (`service.cost.SPEED`). The coefficients' bit size scales them: the
Groebner basis over Q grows with it. Measured on the 2-core build machine (one solve, generic point m = (17/10, 1/2),
n = (1/3, 5/7) each shifted by 1/q): small ratios 9-13 s, q of 8 digits (ratios of about 60 bits) 18.7 s, q of 16
digits (about 110 bits) 35 s; with 60-digit (400-bit) rationals a solve ran for over six minutes (issue 14). The
factor 1 + b/120 + (b/250)^2 of the extra bits b over the 14-bit baseline (m = 27/10 and the like) follows these
figures and grows faster beyond them (the growth of a Groebner basis in the coefficient size is not linear).

One model for every caller: a request (`solve_cost`), an atlas point in the dimensionless m, n (`point_seconds`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from mechanics.core.geometry.parameters import TwoBodyCoefficients, dimensionless_coefficients


@dataclass(frozen=True)
class SolveCost:
    """The expected wall time of one solve, and the case of the parameters that decides it."""

    seconds: float
    case: str


GENERIC_SECONDS = 2.0
UNCOUPLED_SECONDS = 2.0
AXISYMMETRIC_SECONDS = 1.5
FAMILY_SECONDS = 8.0
"""A body with D1 = 0 or D2 = 0 (its family survives the gauge slice): about 3-4 x a generic solve."""
FAMILY_CONDITION_SECONDS = 3.0
"""m1 m2 = 1 and the like: two family strata beside the isolated ones, about 1.4 x a generic solve (measured on the
build machine against the generic point, e.g. m = (2, 1/2), n = (1/3, 5/7): 1.29 s against 0.86-0.99 s)."""
MIRRORED_FAMILY_SECONDS = 7.0
"""A family condition with m1 = -n2 or m2 = -n1 (D1_1 = -D2_2 or D2_1 = -D1_2): three family strata, one of them
reaching many strata with singular points (each tested against its closure, groebner.families), about 3.5 x a
generic solve (bench/points.py, classes "m1m2=1, m1=-n2" and "n1n2=1, m1=-n2")."""
MIRROR_DOUBLE_FAMILY_SECONDS = 9.0
"""m1 m2 = 1 and n1 n2 = 1 with the bodies mirrored (m1 = -n2, so m2 = -n1: the symmetry two_body.system.MIRROR):
13 or 14 family strata, one of dimension 2 at (2, 1/2, -1/2, -2); the mirror halves the work (strata and closures
renamed), which still leaves about 6 x a generic solve (bench/points.py, class "both, m1=-n2 (mirror)"); capped
below the default synchronous budget of 10 s, a margin of about 2.5 x over its CPU time where the generic has 4 x."""


def equal_effective_moments(c: TwoBodyCoefficients) -> tuple[int, ...]:
    """Bodies (1, 2) with D1_i = 0 or D2_i = 0 but D3_i != 0: a family the gauge slice does not remove."""
    return tuple(i + 1 for i in (0, 1) if c.D3[i] != 0 and (c.D1[i] == 0 or c.D2[i] == 0))


def axisymmetric(c: TwoBodyCoefficients) -> tuple[int, ...]:
    """Bodies (1, 2) with D3_i = C_i - B_i = 0: free to turn about their x-axes."""
    return tuple(i + 1 for i in (0, 1) if c.D3[i] == 0)


def family_conditions(c: TwoBodyCoefficients) -> tuple[str, ...]:
    """Which of m1 m2 = 1 (D1_1 D1_2 = K^2), n1 n2 = 1 (D2_1 D2_2 = K^2) (seed 001, (3.1)) and the mixed
    n1 m2 = -1, m1 n2 = -1 (D2_1 D1_2 = -K^2, D1_1 D2_2 = -K^2: families found by the general solver, not in the
    paper: one body turned about its z-axis, the other about its y-axis, in the orbital plane) hold, K != 0."""
    if c.K == 0:
        return ()
    found = []
    if c.D1[0] * c.D1[1] == c.K**2:
        found.append("m1 m2 = 1")
    if c.D2[0] * c.D2[1] == c.K**2:
        found.append("n1 n2 = 1")
    if c.D2[0] * c.D1[1] == -(c.K**2):
        found.append("n1 m2 = -1")
    if c.D1[0] * c.D2[1] == -(c.K**2):
        found.append("m1 n2 = -1")
    return tuple(found)


def mirrored(c: TwoBodyCoefficients) -> tuple[str, ...]:
    """Which of m1 = -n2 (D1_1 = -D2_2) and m2 = -n1 (D2_1 = -D1_2) hold: one body's D1 against the other's D2."""
    found = []
    if c.D1[0] == -c.D2[1]:
        found.append("m1 = -n2")
    if c.D2[0] == -c.D1[1]:
        found.append("m2 = -n1")
    return tuple(found)


def two_body_cost(c: TwoBodyCoefficients) -> SolveCost:
    """The expected wall time of solving (2.1)-(2.2) at `c`: the first case that applies decides it.

    A body with D1 = 0 or D2 = 0 keeps a family even on the gauge slice; otherwise an axisymmetric
    body sends the solve to the slice (cheap even at m1 m2 = 1); then the family conditions, dearer with mirrored
    bodies (`mirrored`); then K = 0.
    """
    stiff = equal_effective_moments(c)
    if stiff:
        bodies = " and ".join(f"body {i}" for i in stiff)
        return SolveCost(FAMILY_SECONDS, f"{bodies} with D1 = 0 or D2 = 0 (families of equilibria)")
    free = axisymmetric(c)
    if free:
        bodies = " and ".join(f"body {i}" for i in free)
        return SolveCost(AXISYMMETRIC_SECONDS, f"{bodies} axisymmetric (D3 = 0, solved on a gauge slice)")
    families = family_conditions(c)
    mirror = mirrored(c)
    if families and mirror:
        both = {"m1 m2 = 1", "n1 n2 = 1"} <= set(families) and len(mirror) == 2
        seconds = MIRROR_DOUBLE_FAMILY_SECONDS if both else MIRRORED_FAMILY_SECONDS
        return SolveCost(
            seconds, f"{' and '.join(families + mirror)} (families of equilibria, mirrored bodies)"
        )
    if families:
        return SolveCost(FAMILY_CONDITION_SECONDS, f"{' and '.join(families)} (families of equilibria)")
    if c.K == 0:
        return SolveCost(UNCOUPLED_SECONDS, "K = 0 (uncoupled bodies, 576 equilibria)")
    return SolveCost(GENERIC_SECONDS, "generic parameters")


BASELINE_BITS = 14
"""Bit size (numerator plus denominator) of the rationals the case figures were measured at."""


def ratio_bits(value: Fraction) -> int:
    """Bits of numerator plus denominator of an exact rational."""
    value = Fraction(value)
    return abs(value.numerator).bit_length() + value.denominator.bit_length()


def coefficient_bits(c: TwoBodyCoefficients) -> int:
    """The largest bit size among the coefficients (2.1), scaled by K (or the first nonzero one): the paper's m_i, n_i."""
    entries = [*c.D1, *c.D2, *c.D3, c.K]
    reference = c.K if c.K != 0 else next((x for x in entries if x != 0), Fraction(1))
    return max(ratio_bits(Fraction(x) / reference) for x in entries if x != 0) if any(entries) else 0


def bit_factor(bits: int) -> float:
    """How many times longer than at the baseline a solve with `bits`-bit coefficients takes (fit above)."""
    extra = max(0, bits - BASELINE_BITS)
    return 1.0 + extra / 120.0 + (extra / 250.0) ** 2


def solve_cost(c: TwoBodyCoefficients) -> SolveCost:
    """The model's seconds of a solve at `c`: its case (`two_body_cost`), scaled by the bit size of its coefficients."""
    base = two_body_cost(c)
    bits = coefficient_bits(c)
    factor = bit_factor(bits)
    if factor < 1.05:
        return base
    return SolveCost(base.seconds * factor, f"{base.case}, {bits}-bit coefficients")


EXCLUDED_POINT_SECONDS = 0.0
"""An atlas point where a dimensionless parameter is 0 is excluded, not solved."""


def point_seconds(p: Mapping[str, Fraction]) -> float:
    """The model's seconds of one atlas point (m1, m2, n1, n2, coupling_sign): the same solve as a request."""
    m = [Fraction(p[k]) for k in ("m1", "m2", "n1", "n2")]
    if any(x == 0 for x in m):
        return EXCLUDED_POINT_SECONDS
    m1, m2, n1, n2 = m
    return solve_cost(dimensionless_coefficients(m1, m2, n1, n2, int(p.get("coupling_sign", 1)))).seconds
