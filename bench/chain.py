"""Generic equilibrium counts of chains of hinged bodies (issue 17's new results), with the engine that reached them.

    python bench/chain.py --case planar --bodies 4 --seeds 1,2 --engine ours     # our exact, certified pipeline
    python bench/chain.py --case planar --bodies 5 --seeds 1,2 --engine msolve   # msolve over Q: real roots, degree
    python bench/chain.py --case spatial --bodies 3 --seeds 1 --engine modp      # degree of the ideal modulo a prime
    python bench/chain.py --case spatial --bodies 2 --seeds 1 --engine modp --primes 1000000007,998244353
    python bench/chain.py --case spatial --bodies 2 --seeds 1,2 --engine both    # ours (median of --runs) vs msolve
    python bench/chain.py --case spatial --bodies 2 --seeds 1-10 --fill-up off   # ours without the loops at the target
    python bench/chain.py --case spatial-free --bodies 2 --seeds 1-6 --engine both  # a boom on a bus, vs msolve
    python bench/chain.py --case spatial-tilted --bodies 2 --seeds 1-3 --engine both  # a sphere off its axes, vs msolve
    python bench/chain.py --case spatial-free --bodies 3 --seeds 1-3 --engine ours   # a boom on a chain of three
    python bench/chain.py --case spatial-centred --bodies 2 --seeds 1,2 --engine both  # a body hinged at its centre
    python bench/chain.py --case spatial-all-free --bodies 3 --seeds 1-3 --engine both  # every body free, vs msolve
    python bench/chain.py --case spatial-two-free --bodies 3 --seeds 1-4 --engine ours   # two of three free, any axes

Cases: `planar` (hinge points and products of inertia in general position, y axes on the orbit normal),
`planar-axes` (seed 000's geometry: principal axes, hinges on the x axes), `spatial` (general position),
`spatial-axes` (seed 001's geometry), `spatial-free` (general position but for one body, symmetric about a frame axis
with its hinge points on it: it turns freely, and every system here is the chain's gauge slice, every real solution
the member of a family), `spatial-tilted` (the same with the body symmetric about a tilted axis: a sphere hinged
off its axes, or a boom in a frame turned by a random rational rotation); with three bodies the free one is first,
between the others or last (kept starts for each); `spatial-centred` (general position but for one body, every
hinge point of which is at its centre of mass: mechanics.chain.centred splits it off), `spatial-all-free` (every body
a cube hinged off its centre or symmetric about a random rational axis with its hinge points on it: each turns
freely, mechanics.chain.directions; msolve gets the critical points' system of the axes' directions, 4n unknowns,
the smallest exact formulation we know, and the real roots are matched by the axes' directions), `spatial-two-free`
(three bodies, two of them, neighbours or the ends, each symmetric about a random frame axis or a tilted one with its
hinge points on it: a boom and its tip mass on a bus, a bus between two booms; the gauge slice). Descriptions are drawn from a seeded generator, printed with the figures.

Engines: `ours` is the product (solve_chain: the engine the structure calls for, mechanics.chain.engines: the exact
two-body engine, the whole ideal over Q, or certified homotopy continuation; Krawczyk certificates); `both` runs
ours and msolve on the same input in the same run and prints the ratio;
`msolve` is msolve 0.10.1 over Q (tests/msolve_oracle.py), an independent exact solver whose real roots are isolated
exactly, used here only as a measuring instrument where our engine does not reach; `modp` is the dimension of
F_p[x]/I from msolve's leading ideal modulo p = 1073741827: equal to the degree over Q for all but finitely many p,
so it is evidence, NOT a proof.

`--fill-up off` runs ours without the monodromy loops at the target (homotopy.monodromy.fill_up: the loops that look
for what the paths missed), to measure what they add; `ours` prints the certified count of the bound and the loops'
record.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from fractions import Fraction as F
from pathlib import Path

sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parents[1] / "tests")]

import numpy as np  # noqa: E402
from msolve_oracle import PRIME, degree_mod_p  # noqa: E402

from mechanics.chain.directions import axes_of, direction_system  # noqa: E402
from mechanics.chain.model import ChainBody, ChainModel, chain_system, principal  # noqa: E402
from mechanics.chain.solve import solve_chain  # noqa: E402
from mechanics.chain.symmetry import sign_symmetries  # noqa: E402


def _tensor(r: random.Random):
    """A physical tensor: diagonal 20..60, products of inertia up to 3/5 (second moment stays positive)."""
    J = [[F(0)] * 3 for _ in range(3)]
    for a in range(3):
        J[a][a] = F(r.randint(40, 120), 2)
    for a in range(3):
        for b in range(a):
            J[a][b] = J[b][a] = F(r.randint(-3, 3), r.randint(1, 5))
    return tuple(tuple(row) for row in J)


def _vector(r: random.Random):
    return tuple(F(r.randint(-9, 9), r.randint(1, 5)) for _ in range(3))


def _axis(r: random.Random):
    return (F(r.choice([-1, 1]) * r.randint(1, 9), r.randint(1, 5)), F(0), F(0))


def _symmetric(r: random.Random, k: int):
    """A body symmetric about its axis k: moment a about it, b about every axis normal to it (a <= 2 b)."""
    b = r.randint(10, 60)
    a = F(r.randint(1, 2 * b * 4), 4)
    return principal(*(a if i == k else F(b) for i in range(3)))


def _on(r: random.Random, k: int):
    return tuple(
        F(r.choice([-1, 1]) * r.randint(1, 9), r.randint(1, 5)) if i == k else F(0) for i in range(3)
    )


def _cayley(a: tuple[F, F, F]) -> list[list[F]]:
    """The rational rotation (I - S)^-1 (I + S) = ((1 - |a|^2) I + 2 a a^T + 2 S) / (1 + |a|^2), S = [a]x."""
    aa = sum(c * c for c in a)
    S = [[F(0), -a[2], a[1]], [a[2], F(0), -a[0]], [-a[1], a[0], F(0)]]
    return [
        [((1 - aa) * (i == j) + 2 * a[i] * a[j] + 2 * S[i][j]) / (1 + aa) for j in range(3)] for i in range(3)
    ]


def _tilted(r: random.Random, at_start: bool, at_end: bool) -> ChainBody:
    """A body symmetric about a tilted axis with its hinge points on it: a sphere hinged at a point off its axes, or
    a body symmetric about x hinged on it, described in a frame turned by a random rational rotation."""
    mass = F(r.randint(1, 20))
    if r.random() < 0.5:
        J = principal(*[F(r.randint(10, 60))] * 3)
        hinge = tuple(F(r.choice([-1, 1]) * r.randint(1, 9), r.randint(1, 5)) for _ in range(3))
        return ChainBody(mass, J, hinge if at_start else None, hinge if at_end else None)
    R = _cayley(tuple(F(r.randint(-5, 5), r.randint(1, 5)) for _ in range(3)))
    J0, h = _symmetric(r, 0), _on(r, 0)
    J = tuple(
        tuple(sum(R[a][k] * J0[k][m] * R[b][m] for k in range(3) for m in range(3)) for b in range(3))
        for a in range(3)
    )
    v = tuple(sum(R[a][k] * h[k] for k in range(3)) for a in range(3))
    return ChainBody(mass, J, v if at_start else None, tuple(-c for c in v) if at_end else None)


def _free(r: random.Random, first: bool, last: bool) -> ChainBody:
    """A cube hinged off its centre, or a body symmetric about a random rational axis u hinged on it."""
    u = (0, 0, 0)
    while sum(1 for c in u if c) < 2:
        u = tuple(r.randint(-3, 3) for _ in range(3))
    t = [F(r.randint(1, 12), 4) for _ in range(2)]
    prev = None if first else tuple(-t[0] * c for c in u)
    nxt = None if last else tuple(t[1] * c for c in u)
    mass = F(r.randint(1, 1500), r.randint(1, 3))
    if r.random() < 0.5:
        return ChainBody(mass, principal(*[F(r.randint(1, 150), 3)] * 3), prev, nxt)
    lam, mu, uu = F(r.randint(1, 150), 3), F(r.randint(1, 150), 3), sum(c * c for c in u)
    J = tuple(tuple(mu * (a == b) + (lam - mu) * u[a] * u[b] / uu for b in range(3)) for a in range(3))
    return ChainBody(mass, J, prev, nxt)  # type: ignore[arg-type]


def random_chain(case: str, n: int, seed: int) -> ChainModel:
    r = random.Random(seed)
    if case == "spatial-all-free":
        return ChainModel(tuple(_free(r, i == 0, i == n - 1) for i in range(n)))
    on_axes = case.endswith("-axes")
    free = (r.randrange(n), r.randrange(3)) if case in ("spatial-free", "spatial-tilted") else None
    centred = r.randrange(n) if case == "spatial-centred" else None
    two = r.sample(range(n), 2) if case == "spatial-two-free" else []
    bodies = []
    for i in range(n):
        if i in two:  # free about a random frame axis, or about a tilted one
            if r.random() < 0.5:
                bodies.append(_tilted(r, i > 0, i < n - 1))
                continue
            k = r.randrange(3)
            prev, nxt = (_on(r, k) if i else None), (_on(r, k) if i < n - 1 else None)
            bodies.append(ChainBody(F(r.randint(1, 20)), _symmetric(r, k), prev, nxt))
            continue
        if case == "spatial-tilted" and free is not None and i == free[0]:
            bodies.append(_tilted(r, i > 0, i < n - 1))
            continue
        if free is not None and i == free[0]:
            k = free[1]
            J = _symmetric(r, k)
            prev, nxt = (_on(r, k) if i else None), (_on(r, k) if i < n - 1 else None)
        elif on_axes:
            J = principal(*(r.randint(10, 60) for _ in range(3)))
            prev, nxt = (_axis(r) if i else None), (_axis(r) if i < n - 1 else None)
        else:
            J = _tensor(r)
            prev, nxt = (_vector(r) if i else None), (_vector(r) if i < n - 1 else None)
            if i == centred:
                zero = (F(0), F(0), F(0))
                prev, nxt = (zero if i else None), (zero if i < n - 1 else None)
        bodies.append(ChainBody(F(r.randint(1, 20)), J, prev, nxt))
    return ChainModel(tuple(bodies), planar=case.startswith("planar"))


def members(res) -> tuple:
    """The real solutions the answer lists: its isolated equilibria, or, on a gauge slice, its families' members."""
    return res.equilibria or res.family_members


def run(
    case: str,
    n: int,
    seed: int,
    engine: str,
    timeout: float,
    runs: int = 3,
    threads: int = 1,
    primes: tuple[int, ...] = (PRIME,),
) -> dict:
    model = random_chain(case, n, seed)
    if case == "spatial-all-free":
        system = direction_system(model, axes_of(model))
    else:
        system = chain_system(model, gauge=case in ("spatial-free", "spatial-tilted", "spatial-two-free"))
    out = {
        "case": case,
        "bodies": n,
        "seed": seed,
        "engine": engine,
        "unknowns": system.nvars,
        "sign_group": sign_symmetries(system).order,
    }
    if engine == "ours":
        start = time.perf_counter()
        res = solve_chain(model)
        c = res.completeness
        out.update(
            real=len(members(res)),
            complex=res.complex_count,
            degree=res.degree,
            complete=res.complete,
            families=len(res.families),
            seconds=round(time.perf_counter() - start, 2),
            completeness=None if c is None else f"{c.method}: {c.certified} of {c.bound}, proven {c.proven}",
            fill_up=None
            if c is None
            else next((e for e in c.evidence.split("; ") if "at the target" in e), None),
        )
    elif engine == "msolve":
        from msolve_oracle import real_solutions

        boxes, seconds = real_solutions(system, timeout=timeout)
        out.update(real=len(boxes), seconds=round(seconds, 2))
        deg, s2 = degree_mod_p(system, timeout)
        out.update(degree_mod_p=deg, seconds_mod_p=round(s2, 2))
    elif engine == "both":
        out.update(both(model, system, runs, timeout, threads, by_axes=case == "spatial-all-free"))
    else:
        found = [degree_mod_p(system, timeout, p) for p in primes]
        out.update(
            degree_mod_p=[deg for deg, _ in found],
            primes=list(primes),
            seconds=[round(sec, 2) for _, sec in found],
        )
    return out


def both(
    model: ChainModel, system, runs: int, timeout: float, threads: int = 1, by_axes: bool = False
) -> dict:
    """Ours (median wall time of `runs` solves in this process, after one untimed warm-up) and msolve's real
    roots on the same system in the same run, both on `threads` threads: the ratio, and whether every real root
    msolve isolates is one of ours (one to one)."""
    import numba
    from msolve_oracle import real_solutions

    numba.set_num_threads(threads)

    solve_chain(model)  # warm-up: the compiled tracker and the derivations, not the solve being timed
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        res = solve_chain(model)
        times.append(time.perf_counter() - start)
    ours = float(np.median(times))
    boxes, theirs = real_solutions(system, threads=threads, timeout=timeout)
    points, width = np.array([e.point.values for e in members(res)]), system.nvars
    if by_axes:  # every body free: the members matched by their axes' directions e_i
        axes = axes_of(model)
        points, width = np.array([axis_directions(e.matrices, axes) for e in members(res)]), 3 * model.n
    points = points.reshape(-1, width)
    matched = sum(
        int(np.sum(np.max(np.abs(points - [(lo + hi) / 2 for lo, hi in box[:width]]), axis=1) < 1e-6) == 1)
        for box in boxes
    )
    c = res.completeness
    return dict(
        real=len(members(res)),
        msolve_real=len(boxes),
        msolve_roots_matched=matched,
        complex=res.complex_count,
        complete=res.complete,
        completeness=None if c is None else f"{c.method}: {c.certified} of {c.bound}, proven {c.proven}",
        seconds=round(ours, 3),
        seconds_each=[round(t, 3) for t in times],
        msolve_seconds=round(theirs, 2),
        ratio=round(theirs / ours, 1),
        threads=threads,
    )


def axis_directions(matrices, axes) -> np.ndarray:
    """e_i = R_i u_i of every body (mechanics.chain.directions), one row."""
    return np.concatenate([np.asarray(R, float) @ np.array(u, float) for R, u in zip(matrices, axes)])


def without_fill_up() -> None:
    """No monodromy loop at the target in either homotopy route (the caps at zero loops)."""
    import homotopy.solve
    import mechanics.chain.general
    from homotopy.monodromy import Caps

    homotopy.solve.FILL_UP = Caps(loops=0)
    mechanics.chain.general.FILL_UP = {n: Caps(loops=0) for n in range(1, 9)}


def seeds_of(text: str) -> list[int]:
    """'1,2,5' or '1-10' (or both, comma separated)."""
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--case",
        default="planar",
        choices=[
            "planar",
            "planar-axes",
            "spatial",
            "spatial-axes",
            "spatial-free",
            "spatial-tilted",
            "spatial-centred",
            "spatial-all-free",
            "spatial-two-free",
        ],
    )
    ap.add_argument("--bodies", type=int, default=4)
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--engine", default="ours", choices=["ours", "msolve", "modp", "both"])
    ap.add_argument("--timeout", type=float, default=3600)
    ap.add_argument("--runs", type=int, default=3, help="timed solves of ours with --engine both (median)")
    ap.add_argument("--threads", type=int, default=1, help="threads of both engines with --engine both")
    ap.add_argument(
        "--fill-up", default="on", choices=["on", "off"], help="the monodromy loops at the target"
    )
    ap.add_argument(
        "--primes", default=str(PRIME), help="primes below 2^31 for --engine modp, comma-separated"
    )
    a = ap.parse_args()
    if a.fill_up == "off":
        without_fill_up()
    for seed in seeds_of(a.seeds):
        primes = tuple(int(p) for p in a.primes.split(","))
        print(
            json.dumps(run(a.case, a.bodies, seed, a.engine, a.timeout, a.runs, a.threads, primes)),
            flush=True,
        )


if __name__ == "__main__":
    main()
