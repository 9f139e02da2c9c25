"""What a chain's verdicts cost (issue 27): per judged equilibrium, by phase, and a cold `orbeq call`.

    python bench/verdict_cost.py                                  # the cases below, verdicts only
    python bench/verdict_cost.py --cli                            # and the cold `orbeq call` of the first case
    python bench/verdict_cost.py --case spatial:2:1 --runs 5      # one case of bench/chain.py's random_chain

Cases: `issue-27` (the off-axis two-body chain of tests/service/test_chain_api.py), `spatial:N:SEED` and
`planar-axes:N:SEED` (bench/chain.py's random_chain; planar-axes is seed 000's geometry, judged in space).
Each case is solved once (untimed); then the answer's verdicts (mechanics.chain.stability.verdicts_with_in_plane:
one per orbit, with the in-plane ones beside a planar chain's) are timed `--runs` times and the fastest run
printed, in CPU seconds of this process (the machine is shared: wall time is printed too), with each phase per
judged equilibrium: the Hessian (chain_hessian), the pencil (chain_pencil_certified), its certified spectrum
(mechanics.core.verdicts.pencil.certified_spectrum). `--cli` runs `orbeq call /v1/chain/equilibria` on the first case's JSON
in a fresh process, `--runs` times: its CPU and wall time (the answer's total, solve included).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from collections import Counter
from fractions import Fraction as F
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "bench")]

from chain import random_chain  # noqa: E402

from mechanics.chain.model import ChainBody, ChainModel, principal  # noqa: E402
from mechanics.chain.solve import solve_chain  # noqa: E402
from mechanics.chain.stability import (  # noqa: E402
    chain_hessian,
    chain_pencil_certified,
    judged_in_space,
    orbits_hold_in_space,
    verdicts_with_in_plane,
)
from mechanics.core.geometry.orientation import ball_matrix  # noqa: E402
from mechanics.core.verdicts.orbits import one_per_orbit  # noqa: E402
from mechanics.core.verdicts.pencil import certified_spectrum  # noqa: E402

ISSUE_27 = {
    "bodies": [
        {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "next": [1, "1/2", 0]},
        {"mass": 2, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, "1/3"]},
    ]
}


def _text(q: F) -> str:
    return f"{q.numerator}/{q.denominator}"


def request(model: ChainModel) -> dict:
    """The /v1/chain/equilibria body of a model (exact rationals as strings)."""
    bodies = []
    for b in model.bodies:
        body: dict = {"mass": _text(b.mass), "inertia_tensor": [[_text(x) for x in row] for row in b.inertia]}
        for key, v in (("prev", b.prev), ("next", b.next)):
            if v is not None:
                body[key] = [_text(x) for x in v]
        bodies.append(body)
    return {"bodies": bodies, "planar": model.planar}


def case_model(name: str) -> tuple[ChainModel, dict]:
    """The model and its request body."""
    if name == "issue-27":
        inertia = principal(1, 2, F(5, 2))
        model = ChainModel(
            (
                ChainBody(F(1), inertia, None, (F(1), F(1, 2), F(0))),
                ChainBody(F(2), inertia, (F(-1), F(0), F(1, 3)), None),
            )
        )
        return model, ISSUE_27
    kind, n, seed = name.split(":")
    model = random_chain(kind, int(n), int(seed))
    return model, request(model)


def _clock(f, *args) -> tuple[float, float]:
    """(CPU, wall) seconds of f(*args)."""
    return _timed(f, *args)[1:]


def _timed(f, *args):
    """f(*args), and its CPU and wall seconds."""
    c, w = time.process_time(), time.perf_counter()
    out = f(*args)
    return out, time.process_time() - c, time.perf_counter() - w


def verdict_cost(name: str, runs: int) -> dict:
    model, _ = case_model(name)
    answer = solve_chain(model)
    eqs = answer.equilibria
    spatial = judged_in_space(model)
    if model.planar and spatial and not orbits_hold_in_space(answer):
        judged = list(range(len(eqs)))  # as verdicts_with_in_plane: every equilibrium
    else:
        judged = sorted(set(one_per_orbit([e.orbit for e in eqs], lambda k: k)))
    totals = [_clock(verdicts_with_in_plane, answer) for _ in range(runs)]
    phases: dict[str, float] = {"hessian": 0.0, "pencil": 0.0, "spectrum": 0.0}
    for k in judged:
        balls = [ball_matrix(R, r) for R, r in zip(eqs[k].matrices, eqs[k].radii)]
        H, cpu, _ = _timed(chain_hessian, model, balls, spatial)
        phases["hessian"] += cpu
        p, cpu, _ = _timed(chain_pencil_certified, model, balls, H, spatial)
        phases["pencil"] += cpu
        phases["spectrum"] += _clock(certified_spectrum, p.M, p.G, p.K)[0]
    verdicts, _ = verdicts_with_in_plane(answer)
    cpu, wall = min(totals)
    each = len(judged) or 1
    return {
        "case": name,
        "equilibria": len(eqs),
        "judged": len(judged),
        "verdicts": dict(sorted(Counter(v.verdict for v in verdicts).items())),
        "verdicts_cpu_s": round(cpu, 3),
        "verdicts_wall_s": round(wall, 3),
        "per_judged_ms": round(1000 * cpu / each, 2),
        "phases_per_judged_ms": {k: round(1000 * v / each, 2) for k, v in phases.items()},
    }


def cold_call(name: str, runs: int) -> dict:
    """CPU and wall seconds of `orbeq call /v1/chain/equilibria` (its main, `python -m service.cli`, run from this
    tree) in fresh processes: the fastest of `runs` (the CPU time counts every thread of the child)."""
    _, body = case_model(name)
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "request.json"
        src.write_text(json.dumps(body))
        times, cpus, count = [], [], None
        for _ in range(runs):
            start, before = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
            out = subprocess.run(
                [sys.executable, "-m", "service.cli", "call", "--quiet", "/v1/chain/equilibria", str(src)],
                cwd=ROOT,
                capture_output=True,
                text=True,
            )
            times.append(time.perf_counter() - start)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
            if out.returncode:
                detail = json.loads(out.stdout or "{}").get("message", out.stderr[-500:])
                return {"case": name, "error": detail}
            count = json.loads(out.stdout).get("count")
    return {
        "case": name,
        "cold_call_cpu_s": round(min(cpus), 2),
        "cold_call_wall_s": round(min(times), 2),
        "each": [round(t, 2) for t in times],
        "count": count,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--case", action="append", help="issue-27, spatial:N:SEED or planar-axes:N:SEED (repeatable)"
    )
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cli", action="store_true", help="also time a cold `orbeq call` of the first case")
    a = ap.parse_args()
    cases = a.case or ["issue-27", "spatial:2:1", "planar-axes:3:1"]
    for name in cases:
        print(json.dumps(verdict_cost(name, a.runs)), flush=True)
    if a.cli:
        print(json.dumps(cold_call(cases[0], a.runs)), flush=True)


if __name__ == "__main__":
    main()
