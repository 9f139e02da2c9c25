"""The generic members of the spatial chain family and their solutions, found once and kept in the repository.

`python -m mechanics.chain.starts N` solves a random complex member p0 of mechanics.chain.family's parameter space
for N bodies (a total-degree homotopy in projective space, then monodromy loops until two in a row find nothing
new; homotopy.monodromy) and writes `starts/spatial-N.npz`: p0, the solutions x0, and how many were known after each
stage. `N:AXES` (e.g. `2:-x`) does the same for the family whose bodies marked x, y or z are symmetric about that
axis with their hinge points on it (mechanics.chain.family.Layout), on the gauge slice that makes their
equilibria isolated (mechanics.chain.family.Slice): `starts/spatial-2-free--x.npz`. Kept: `2`, `3`, the six
patterns of two bodies with one free, and `3:--x`, `3:--y`, `3:--z`, `3:-x-`, `3:-y-`, `3:-z-` (three bodies,
the last or the middle one free: 13 568 solutions each, 10-13 minutes each here on an idle machine, 27 beside other
work; the first free is the same family read from the other end, mechanics.chain.family.Reversal), and `3:x-x`,
`3:y-y`, `3:z-z`, `3:x-y`, `3:x-z`, `3:y-z` (the first and the last free: a bus between two booms; 4 736 solutions
for x, x, 5 minutes beside other work; the other orders are these read from the other end). A request's chain is then reached from p0 by one coefficient-parameter homotopy. The count len(x0) is the
evidence of the generic root count N (homotopy.monodromy), not a proof.

`python -m mechanics.chain.starts --trace N[:AXES] ... [--seed=S]` runs the trace test (homotopy.trace) on a kept
start, over a random line of the family through p0 (its randomness from seed S, 0 by default) (mechanics.chain.family.line_through), and writes its outcome into the same
file beside p0 and x0 (`Start.trace`): further evidence that x0 is every solution at p0, stated in the answers.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, replace
from functools import cache
from itertools import product
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from homotopy.trace import TraceTest

if TYPE_CHECKING:
    from mechanics.chain.family import Turn
    from mechanics.chain.model import ChainModel

HERE = Path(__file__).with_name("starts")

RESIDUAL = 1e-8
"""A kept start solution must solve its system to this (relative): else the file does not match the family."""

FREE_MODULAR = (
    "the degree of the gauge slice's ideal at twelve random rational designs with one body symmetric about a frame "
    "axis, its hinge points on it (each of the six such patterns of two bodies among them), modulo each of the "
    "primes 1073741827, 1000000007 and 998244353: 352 every time (msolve's leading ideal: bench/chain.py --case "
    "spatial-free --bodies 2 --seeds 1-12 --engine modp --primes 1073741827,1000000007,998244353)"
)

MODULAR: dict[tuple[int, tuple[int | None, ...]], str] = {
    (
        2,
        (),
    ): "the degree of the ideal at six random rational designs in general position modulo each of the primes "
    "1073741827, 1000000007 and 998244353: 960 every time (msolve's leading ideal: bench/chain.py --case spatial "
    "--bodies 2 --seeds 1-6 --engine modp --primes 1073741827,1000000007,998244353)",
    **{
        (2, free): FREE_MODULAR for free in ((None, 0), (None, 1), (None, 2), (0, None), (1, None), (2, None))
    },
}
"""Further evidence of N where it was measured: degrees modulo primes (equal to the degree over Q for all but finitely
many primes, and to N at a design off a proper subvariety: evidence, not a proof). Three bodies: msolve's F4 modulo a
prime did not finish in 29 minutes."""


FINITE = 1e5
"""Start solutions of a family with free bodies are below this in every coordinate: on the gauge slice every member
has solutions at infinity (the turns' complex circles through isotropic rows), and the paths to them end at
|x| of 1e6 and more. Two bodies with one free, at a random complex member: the genuine ones below 1e3, the others
above 1e6. Not a proof of anything: N is checked against the degree modulo primes at rational designs
(`MODULAR`)."""


@dataclass(frozen=True)
class Start:
    """p0, the solutions x0 at p0 (rows), and the known count after the total-degree run and each loop."""

    n: int
    free: tuple[int | None, ...]
    p0: np.ndarray
    x0: np.ndarray
    history: tuple[int, ...]
    trace: TraceTest | None = None
    """The trace test's outcome at p0 (`--trace`), when it was run."""
    trace_seed: int = 0
    """The seed of that run's randomness (its line, pencil and loops)."""

    @property
    def evidence(self) -> str:
        loops = len(self.history) - 1
        key = (self.n, self.free)
        modular = f"; {MODULAR[key]}" if key in MODULAR else ""
        seed = f" --seed={self.trace_seed}" if self.trace_seed else ""
        trace = (
            f"; {self.trace.evidence} ({TRACE_COMMAND} {arg(self.n, self.free)}{seed})" if self.trace else ""
        )
        return (
            f"N = {len(self.x0)}: a total-degree homotopy at a random complex member of the family{pattern(self.free)} "
            "found "
            f"{self.history[0]}, then {loops} monodromy loops ({', '.join(map(str, self.history[1:]))}) found "
            f"no more{modular}{trace}"
        )


TRACE_COMMAND = "python -m mechanics.chain.starts --trace"


def trace_arrays(t: TraceTest) -> dict[str, np.ndarray]:
    """A trace test's outcome as the arrays a start file keeps."""
    return {
        "trace_counts": np.array([t.solutions, t.witnesses]),
        "trace_values": np.array([t.residual, t.weakest, t.seconds]),
        "trace_history": np.array(t.history),
        "trace_residuals": np.array(t.residuals),
    }


def trace_of(data: Any) -> TraceTest | None:
    """The trace test's outcome a start file keeps (`trace_arrays`), or None."""
    if "trace_counts" not in data:
        return None
    (solutions, witnesses), (residual, weakest, seconds) = data["trace_counts"], data["trace_values"]
    return TraceTest(
        int(solutions),
        int(witnesses),
        float(residual),
        float(weakest),
        tuple(int(k) for k in data["trace_history"]),
        tuple(float(r) for r in data["trace_residuals"]),
        float(seconds),
    )


def pattern(free: tuple[int | None, ...]) -> str:
    """How an answer names the family: '' for chains in general position, else which bodies are symmetric."""
    named = [f"body {j + 1} symmetric about its {'xyz'[k]} axis" for j, k in enumerate(free) if k is not None]
    return f" with {' and '.join(named)} (on the gauge slice)" if named else ""


def tag(free: tuple[int | None, ...]) -> str:
    """'' or '-free-' and one letter per body, x, y, z for its symmetry axis and - for none."""
    return (
        "-free-" + "".join("-" if k is None else "xyz"[k] for k in free)
        if any(k is not None for k in free)
        else ""
    )


def path(n: int, free: tuple[int | None, ...] = ()) -> Path:
    return HERE / f"spatial-{n}{tag(free)}.npz"


def has_start(n: int, free: tuple[int | None, ...] = ()) -> bool:
    return path(n, free).exists()


def kept_turn(model: ChainModel) -> Turn | None:
    """The chain's free bodies as a family with a kept start, read from either end: each body free about its tilted
    axis (mechanics.chain.model.tilted_axes) turned onto the frame axis (x first) that makes the pattern kept, the
    bodies free about frame axes keeping theirs (mechanics.chain.family.Turn); None when no such pattern is kept."""
    from mechanics.chain.family import Turn
    from mechanics.chain.model import free_axes, tilted_axes

    tilted = [(j, u) for j, u in enumerate(tilted_axes(model)) if u is not None]
    frame = free_axes(model)
    for ks in product(range(3), repeat=len(tilted)):
        turn = Turn(model.n, tuple((j, u, k) for (j, u), k in zip(tilted, ks)), frame)
        if has_start(model.n, turn.free) or has_start(model.n, turn.free[::-1]):
            return turn
    return None


@cache
def start_of(n: int, free: tuple[int | None, ...] = ()) -> Start:
    """The kept start of N bodies (with the free bodies of `free`), checked against the family's system at p0."""
    from mechanics.chain.family import Layout, member_at

    with np.load(path(n, free)) as data:
        seed = int(data["trace_seed"]) if "trace_seed" in data else 0
        s = Start(
            n, free, data["p0"], data["x0"], tuple(int(k) for k in data["history"]), trace_of(data), seed
        )
    f = member_at(Layout(n, free), s.p0).value(s.x0)
    scale = (1 + np.max(np.abs(s.x0), axis=1)) ** 2
    if not np.all(np.max(np.abs(f), axis=1) <= RESIDUAL * scale):
        raise ArithmeticError(
            f"{path(n, free).name} does not solve the family's system at its p0: derive it again"
        )
    return s


def derive(n: int, free: tuple[int | None, ...] = (), seed: int = 0) -> Start:
    """Solve a random complex member of the family of N bodies (homotopy.monodromy.generic_solutions)."""
    from homotopy.monodromy import generic_solutions
    from mechanics.chain.family import Layout, member_at, member_segment

    lay = Layout(n, free)
    g = generic_solutions(
        lambda p: member_at(lay, p),
        lambda a, b: member_segment(lay, a, b),
        lay.size,
        seed=seed,
        quiet_loops=2,
        finite=FINITE if lay.free else np.inf,
    )
    return Start(n, free, g.p0, g.x0, g.history)


def tested(n: int, free: tuple[int | None, ...] = (), seed: int = 0) -> TraceTest:
    """The trace test at the kept start of N bodies (homotopy.trace.trace_test over mechanics.chain.family's line
    through p0), each round told on standard error."""
    from homotopy.trace import trace_test
    from mechanics.chain.family import Layout, line_through

    s = start_of(n, free)
    rng = np.random.default_rng(seed)
    began = time.perf_counter()

    def told(witnesses: int, defect: float) -> None:
        print(
            f"  |W1| {witnesses}, defect {defect:.1e}, {time.perf_counter() - began:.0f} s", file=sys.stderr
        )

    return trace_test(line_through(Layout(n, free), s.p0, rng), s.x0, rng, each_round=told)


def write(s: Start) -> None:
    """Keep s in its file (p0, x0, history, and the trace test's outcome when it has one)."""
    HERE.mkdir(exist_ok=True)
    arrays = {"p0": s.p0, "x0": s.x0, "history": np.array(s.history)}
    arrays.update(trace_arrays(s.trace) if s.trace is not None else {})
    arrays.update({"trace_seed": np.array(s.trace_seed)} if s.trace is not None else {})
    np.savez_compressed(path(s.n, s.free), allow_pickle=False, **arrays)


def arg(n: int, free: tuple[int | None, ...]) -> str:
    """The command line's name of a family: '2', '2:-x' (`parse`)."""
    return f"{n}:" + "".join("-" if k is None else "xyz"[k] for k in free) if free else str(n)


def parse(arg: str) -> tuple[int, tuple[int | None, ...]]:
    """'2' -> (2, ()); '2:-x' -> (2, (None, 0))."""
    n, _, axes = arg.partition(":")
    return int(n), tuple(None if a == "-" else "xyz".index(a) for a in axes)


def main(argv: list[str]) -> None:
    trace = argv[:1] == ["--trace"]
    seeds = [int(a.removeprefix("--seed=")) for a in argv if a.startswith("--seed=")]
    names = [a for a in (argv[1:] if trace else argv) if not a.startswith("--seed=")]
    for n, free in map(parse, names):
        began = time.perf_counter()
        if trace:
            seed = seeds[0] if seeds else 0
            t = tested(n, free, seed)
            write(replace(start_of(n, free), trace=t, trace_seed=seed))
            start_of.cache_clear()
            print(
                f"{n} bodies{pattern(free)}: passed {t.passed}; {t.evidence}; |W1| {t.history}, defects "
                f"{', '.join(f'{r:.1e}' for r in t.residuals)}, {t.seconds:.1f} s"
            )
            continue
        s = derive(n, free)
        write(s)
        print(
            f"{n} bodies{pattern(free)}: {len(s.x0)} solutions, history {s.history}, "
            f"{time.perf_counter() - began:.1f} s"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
