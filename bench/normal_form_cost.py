"""CPU time of the fourth-order Birkhoff normal form (mechanics.core.verdicts.birkhoff) per linearly stable equilibrium.

    python bench/normal_form_cost.py [--points N] [--seed S]

One body: random DeBra-Delp gyroscopic points (k1, k3 < 0) at the identity, and the verdicts of a whole
/v1/rigid-body/equilibria answer with and without the normal form.  Two bodies: random pairs of gyroscopic bodies
joined by a short hinge, at the identity pair, kept when the verdict is linearly_stable.  Medians in milliseconds.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from mechanics.core.geometry.parameters import HingedBody, Inertia  # noqa: E402
from mechanics.core.verdicts import birkhoff  # noqa: E402
from mechanics.rigid_body.equilibria import solve_rigid_body  # noqa: E402
from mechanics.rigid_body.verdicts import rigid_body_chain, rigid_body_verdict, rigid_body_verdicts  # noqa: E402
from mechanics.two_body.verdicts import physical_verdict, two_body_chain  # noqa: E402

I3 = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]


def inertia_from_k(k1: float, k3: float) -> Inertia:
    """Moments with B = 1, k1 = (B - C)/A, k3 = (B - A)/C (the identity: pitch about body y)."""
    C = (1 - k1) / (1 - k1 * k3)
    A = 1 - k3 * C
    return Inertia(Fraction(A).limit_denominator(1000), Fraction(1), Fraction(C).limit_denominator(1000))


def gyroscopic(rng: random.Random) -> Inertia:
    while True:
        k1, k3 = -rng.uniform(0.005, 0.3), -rng.uniform(0.05, 0.95)
        body = inertia_from_k(k1, k3)
        if rigid_body_verdict(body, I3).verdict == "linearly_stable":
            return body


def ms(f) -> float:
    t = time.process_time()
    f()
    return 1000 * (time.process_time() - t)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=10)
    ap.add_argument("--seed", type=int, default=3)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    bodies = [gyroscopic(rng) for _ in range(args.points)]
    one = [ms(lambda b=b: birkhoff.chain_normal_form(rigid_body_chain(b), [I3])) for b in bodies]
    print(
        f"one body, normal form per equilibrium: median {statistics.median(one):.1f} ms (max {max(one):.1f})"
    )
    answer = solve_rigid_body(bodies[0])
    with_nf = ms(lambda: rigid_body_verdicts(bodies[0], answer))
    saved = birkhoff.MAX_BODIES
    birkhoff.MAX_BODIES = 0  # chain_normal_form returns None: the verdicts without the normal form
    try:
        without = ms(lambda: rigid_body_verdicts(bodies[0], answer))
    finally:
        birkhoff.MAX_BODIES = saved
    print(f"one body, the 24 verdicts of {bodies[0]}: {with_nf:.0f} ms with, {without:.0f} ms without")
    two = []
    while len(two) < args.points:
        b1 = HingedBody(Fraction(rng.randint(50, 200)), gyroscopic(rng), Fraction(1, 10))
        b2 = HingedBody(Fraction(rng.randint(1, 5)), gyroscopic(rng), Fraction(rng.choice([1, 2, -1]), 10))
        if physical_verdict(b1, b2, I3, I3).verdict != "linearly_stable":
            continue
        two.append(ms(lambda b1=b1, b2=b2: birkhoff.chain_normal_form(two_body_chain(b1, b2), [I3, I3])))
    print(
        f"two bodies, normal form per equilibrium: median {statistics.median(two):.0f} ms (max {max(two):.0f})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
