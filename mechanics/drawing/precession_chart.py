"""The stability chart of seed 002 drawn like Figures 1-3: unstable regions shaded, resonances and regions named."""

from __future__ import annotations

import base64
import io

import numpy as np

from mechanics.precession.chart import ChartGrid
from mechanics.precession.resonance import table1, table3


def _wrapped(x: np.ndarray) -> np.ndarray:
    """x mod 1 in (-1/2, 1/2], NaN near the jump so that contouring at 0 draws only true zeros."""
    d = (x + 0.5) % 1.0 - 0.5
    return np.where(np.abs(d) < 0.25, d, np.nan)


def _label_regions(ax, grid: ChartGrid, least: int = 12) -> None:
    """Write I..X at the point of each region nearest its centroid (in grid units), as on Figure 1."""
    for name in ("I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"):
        i, j = np.nonzero(grid.region == name)
        if i.size < least:
            continue
        k = int(np.argmin((i - i.mean()) ** 2 + (j - j.mean()) ** 2))
        ax.annotate(
            name, (grid.e[j[k]], grid.alpha[i[k]]), fontsize=8, ha="center", va="center", color="tab:green"
        )


def render(grid: ChartGrid, fmt: str = "png", resonance_curves: bool = True, beta: float = -1.0) -> bytes:
    """PNG or SVG of the chart: unstable shaded (Figure 1), Table 1 points on e = 0, fourth-order curves (Figure 2)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 7), dpi=100)
    ax.contourf(
        grid.e, grid.alpha, (~grid.stable).astype(float), levels=[0.5, 1.5], colors=["0.6"], hatches=["///"]
    )
    ax.contour(grid.e, grid.alpha, grid.stable.astype(float), levels=[0.5], colors="k", linewidths=0.8)
    if resonance_curves and np.isfinite(grid.frac_lambda).any():
        l1, l2 = grid.frac_lambda
        seen = set()
        for p in table3(beta):
            key = (p.n1, p.n2)
            if key in seen:
                continue
            seen.add(key)
            ax.contour(
                grid.e,
                grid.alpha,
                _wrapped(p.n1 * l1 + p.n2 * l2),
                levels=[0.0],
                colors="tab:blue",
                linewidths=0.5,
            )
    _label_regions(ax, grid)
    rows: dict[float, list[int]] = {}  # A_i carries the row numbers i of Table 1 (A3,4,5 at alpha = 1)
    for number, p in enumerate(table1(beta), start=1):
        if grid.alpha[0] <= p.alpha0 <= grid.alpha[-1]:
            rows.setdefault(round(p.alpha0, 9), []).append(number)
    ax.plot([grid.e[0]] * len(rows), list(rows), "o", color="tab:red", ms=4)
    for alpha0, numbers in rows.items():
        label = "A" + ",".join(map(str, numbers))
        ax.annotate(
            label, (grid.e[0], alpha0), textcoords="offset points", xytext=(4, 2), fontsize=7, color="tab:red"
        )
    ax.set_xlabel("e")
    ax.set_ylabel("alpha = C/A")
    ax.set_title(
        f"Cylindrical precession, beta = {beta:g}: unstable in the first approximation shaded", fontsize=9
    )
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt)
    plt.close(fig)
    return buf.getvalue()


def render_text(grid: ChartGrid, fmt: str, resonance_curves: bool = True, beta: float = -1.0) -> str:
    """The figure as text: SVG source, or PNG in base64."""
    data = render(grid, fmt, resonance_curves, beta)
    return data.decode("utf-8") if fmt == "svg" else base64.b64encode(data).decode("ascii")
