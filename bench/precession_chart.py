"""Time a 400 x 400 stability chart of seed 002 (grid integration + figure); prints the median wall time."""

from __future__ import annotations

import statistics
import sys
import time

from mechanics.drawing.precession_chart import render
from mechanics.precession.chart import chart_grid


def main(runs: int = 3, n: int = 400) -> None:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        grid = chart_grid((0.0, 0.9), (0.8, 2.0), n, n)
        render(grid, "png")
        times.append(time.perf_counter() - start)
    print(
        f"{n}x{n} chart (256 RK4 steps, resonance curves, PNG): median {statistics.median(times):.1f} s over {runs} runs {[f'{t:.1f}' for t in times]}"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
