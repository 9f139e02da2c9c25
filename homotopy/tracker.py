"""A batch of paths tracked from t = 0 to t = 1 by the compiled predictor-corrector of `homotopy.kernel`.

Every path x(t) of H(x, t) = 0 solves dx/dt = -H_x^-1 H_t (Davidenko's equation); see `homotopy.kernel` for the
rule. A path that needs a step below `MIN_STEP` fails; one whose |x| passes `LARGE` is diverging (in affine
coordinates: a solution at infinity). Failed paths are not guessed at: the solver tries them again, and
completeness is decided by certified counts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from homotopy.homotopies import Homotopy
from homotopy.kernel import CONTRACTION, DIVERGED, DONE, FAILED, NEWTON, tracker

MIN_STEP = 1e-9
LARGE = 1e8
MAX_STEPS = 20000
CHUNK = 512
"""Paths per call of the compiled loop: progress is told between calls."""

__all__ = [
    "CAREFUL",
    "DEFAULT",
    "DIVERGED",
    "DONE",
    "FAILED",
    "LOOSE",
    "LOOSER",
    "STRICT",
    "STRICT_CAREFUL",
    "Settings",
    "Tracked",
    "track",
]


@dataclass(frozen=True)
class Settings:
    """The corrector's tolerance (relative to 1 + |x|), the longest step in t, and how a step's Newton corrections
    must converge to accept it: at most `newton` of them, each at most `contraction` times the one before."""

    tol: float = 1e-8
    max_step: float = 0.05
    newton: int = NEWTON
    contraction: float = CONTRACTION


DEFAULT = Settings()
CAREFUL = Settings(tol=1e-8, max_step=0.01)
"""The second try of a path: shorter steps (path jumping needs a long step). A tighter tolerance than the
default does not help: doubles do not give Newton corrections much below 1e-10 at moderately ill-conditioned points,
and paths are then lost to rejected steps (measured: 717 of 960 ends at 1e-12 where 1e-8 gives all 960)."""

STRICT = Settings(newton=3, contraction=0.25)
"""The chains' paths (homotopy.solve.solve_total_degree, mechanics.chain.general.solve_spatial): a step whose
predictor lands near another path is accepted by DEFAULT when its corrections merely converge. Accepting only a step
that three corrections, each a quarter of the one before, bring to the tolerance (measured on an idle machine):
- total degree, where all 4^N paths of a planar chain start from the same few values and pass close to one another:
  planar chains of five (8 designs, 512 paths each) lost 0 of 4 096 ends to jumps instead of 321, the whole solve
  0.8-1.3 s instead of 0.4-2.1 s (the monodromy loops that found the jumped ones are not needed), planar chains of
  six 3.4-4.8 s instead of 4.4-24 s;
- the parameter homotopy from the kept generic member: two bodies off the axes (12 designs, interleaved, the best of
  two runs each) median 0.42 s against 0.49, the slowest 0.55 s against 0.88 (designs whose lost paths the loops
  had to find), 960 of 960 either way; three bodies (bench/chain.py seed 1) 157 s against 192 s, all 38 912 either
  way (196 paths tracked again, three loops adding 712).
The monodromy loops keep DEFAULT (not measured)."""
LOOSE = Settings(tol=1e-6, max_step=0.01)
"""The second try of a parameter homotopy's path (mechanics.chain.general.solve_spatial): CAREFUL's steps with a
corrector tolerance of 1e-6. Where a path passes large ill-conditioned points (|x| 1e6-1e7 on the way, as paths to a
0.1 kg appendage on a 5 t bus do), Newton's corrections stop short of 1e-8 there and the step falls below MIN_STEP;
at 1e-6 such paths go through. A looser corrector may let a path jump: its end is then a duplicate, which the
certified merge (homotopy.paths.Found) drops and counts against nothing."""
LOOSER = Settings(tol=1e-5, max_step=0.002)
"""The third try of such a path: a tolerance of 1e-5 with steps of at most 0.002. A 0.5 kg appendage on a 5 t bus
(mass ratio 1e-4): of the 30 paths that failed with STRICT, LOOSE brings 22 to certified ends, LOOSER all 30."""
STRICT_CAREFUL = Settings(max_step=0.01, newton=3, contraction=0.25)
"""The second try of a total-degree path: STRICT with CAREFUL's steps."""


@dataclass(frozen=True)
class Tracked:
    """Ends of a batch of paths: x at t = 1 where DONE, the status and steps of each path."""

    x: np.ndarray
    status: np.ndarray
    steps: np.ndarray


def track(
    h: Homotopy,
    start: np.ndarray,
    settings: Settings = DEFAULT,
    progress: Callable[[float], None] | None = None,
) -> Tracked:
    """Track every row of `start` (solutions of H(x, 0) = 0) from t = 0 to t = 1."""
    eq, a, b, coef = h.terms
    x = np.array(start, complex, order="C").reshape(len(start), -1)
    status = np.zeros(len(x), np.int64)
    steps = np.zeros(len(x), np.int64)
    for lo in range(0, len(x), CHUNK):
        block = np.ascontiguousarray(x[lo : lo + CHUNK])
        s, k = tracker()(
            eq,
            a,
            b,
            coef,
            block,
            settings.tol,
            settings.max_step,
            MIN_STEP,
            MAX_STEPS,
            LARGE,
            settings.newton,
            settings.contraction,
        )
        x[lo : lo + CHUNK], status[lo : lo + CHUNK], steps[lo : lo + CHUNK] = block, s, k
        if progress is not None:
            progress(min(1.0, (lo + CHUNK) / len(x)))
    return Tracked(x, status, steps)
