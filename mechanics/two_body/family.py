"""(2.1)-(2.2) as one family in the coefficients D1, D2, D3 of each body and K, and the strata it proves empty.

The zero patterns of the unknowns whose stratum is empty at a generic point are, for the whole family, empty off
the zero set of their eliminants (groebner.parametric). They are learned once per machine (at the generic
LEARNING_POINTS, then one lex basis per pattern in the 12 unknowns and the 5 coefficients) and kept on disk with
the derived code (mechanics.core.derivation.generated); each solve then evaluates them exactly at its own coefficients.

>>> from fractions import Fraction as F
>>> from mechanics.core.geometry.parameters import dimensionless_coefficients
>>> c = dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10))
>>> two_body_family().at(parameter_values(c)) == two_body_system(c)
True
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache
from pathlib import Path

import flint

from groebner import parametric
from groebner.parametric import Emptiness, ParameterPoint, ParametricSystem, eliminants
from groebner.strata import solve_by_strata, zero_patterns
from groebner.system import System
from mechanics.core.derivation.generated import cached_data
from mechanics.core.geometry.parameters import TwoBodyCoefficients, dimensionless_coefficients
from mechanics.two_body.system import COLUMN_PAIRS, VARIABLES, body_equations, two_body_system

PARAMETERS = ("D1_1", "D1_2", "D2_1", "D2_2", "K")
"""The coefficients of (2.1) as parameters: D1, D2 of body 1 and body 2, then K; D3_i = -(D1_i + D2_i) always
(seed 001, section 2: D1 + D2 + D3 = (A - C - M a^2) + (B - A + M a^2) + (C - B) = 0)."""

LEARNING_POINTS = (
    (Fraction(35, 2), Fraction(-1, 12), Fraction(-27, 5), Fraction(-25, 3)),
    (Fraction(5, 2), Fraction(3, 2), Fraction(12), Fraction(1, 6)),
)
"""Generic (m1, m2, n1, n2): the strata empty at all of them are the candidates (a stratum empty only at one
special point has an eliminant that a lex basis may take very long to find, e.g. a22 = a32 = b21 = 0 at
(3/10, -7/10, 1/2, 17/10)); any choice is sound, since every eliminant is proven for the whole family."""


def parameter_values(c: TwoBodyCoefficients) -> tuple[Fraction, ...]:
    """The point of the family that is the system at c, in the order of PARAMETERS."""
    if any(c.D1[i] + c.D2[i] + c.D3[i] != 0 for i in (0, 1)):
        raise ValueError("D1 + D2 + D3 != 0: not coefficients of two bodies")
    return (c.D1[0], c.D1[1], c.D2[0], c.D2[1], c.K)


def two_body_family() -> ParametricSystem:
    """The 12 quadrics of (2.1)-(2.2), polynomial in the unknowns a21..b33 and the coefficients D1_i, D2_i, K."""
    gens = flint.fmpq_mpoly_ctx.get(VARIABLES + PARAMETERS, "degrevlex").gens()
    x, (D1a, D1b, D2a, D2b, K) = gens[:12], gens[12:]
    a, b = list(x[:6]), list(x[6:])
    D3a, D3b = -(D1a + D2a), -(D1b + D2b)
    eqs = body_equations(a, b[0], b[3], D1a, D2a, D3a, K) + body_equations(b, a[0], a[3], D1b, D2b, D3b, K)
    whole = System.from_flint(eqs, VARIABLES + PARAMETERS)
    return ParametricSystem(VARIABLES, PARAMETERS, whole.equations)


def _learned() -> dict:
    """The eliminants of the strata empty at every LEARNING_POINTS (about 30 s of CPU, once per machine)."""
    empty: list[tuple[int, ...]] | None = None
    for point in LEARNING_POINTS:
        system = two_body_system(dimensionless_coefficients(*point))
        nonempty = {st.zero for st in solve_by_strata(system, pairs=COLUMN_PAIRS)}
        here = [z for z in zero_patterns(system) if z not in nonempty]
        empty = here if empty is None else [z for z in empty if z in here]
    family = two_body_family()
    found = ((z, _eliminants_within(family, z, ELIMINANT_SECONDS)) for z in empty or [])
    return Emptiness(family, tuple((z, g) for z, g in found if g)).to_dict()


ELIMINANT_LIMITS = (2000, 300, 2000)
"""Where a pattern's lex basis stops (basis length, polynomial length, coefficient bits; groebner.parametric): the
eliminants learned are a function of the family alone. Within them 44 of the 51 patterns empty at LEARNING_POINTS
find eliminants (2 of them complete bases, 1.1-1.7 s; the stopped ones 0.5-3.7 s), 27 s of CPU in all. A time
limit of 2 s decided before: (0, 6) takes 1.7-2.1 s, and whether it was learned (36 or 37 strata ruled out at a
point, in the answer's notes) depended on how busy the machine was while it learned."""

ELIMINANT_SECONDS = 60.0
"""A guard only, against a machine far slower than this one: within ELIMINANT_LIMITS every pattern stops in 4 s."""


def _eliminants_within(family: ParametricSystem, zero: tuple[int, ...], seconds: float) -> tuple:
    """`eliminants(family, zero, ELIMINANT_LIMITS)` in a forked child (FLINT cannot be interrupted), () if it takes
    over `seconds`."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=lambda: send.send(eliminants(family, zero, ELIMINANT_LIMITS)), daemon=True)
    child.start()
    try:
        return receive.recv() if receive.poll(seconds) else ()
    except EOFError:
        return ()
    finally:
        child.kill()
        child.join()


@cache
def emptiness() -> Emptiness:
    """The family's eliminants, from the disk cache or learned now (keyed by the text of the modules they follow from)."""
    here = Path(__file__)
    groebner = Path(parametric.__file__).parent
    sources = (
        str(here),
        str(here.with_name("system.py")),
        str(groebner / "parametric.py"),
        str(groebner / "strata.py"),
    )
    return Emptiness.from_dict(cached_data("two_body_eliminants", sources, _learned))


def family_point(c: TwoBodyCoefficients) -> ParameterPoint:
    """The system at c as a point of the family: the solver passes over the strata its eliminants rule out there."""
    return ParameterPoint(emptiness(), parameter_values(c))
