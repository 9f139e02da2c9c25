"""The stability chart in the (e, alpha) plane like Figures 1-3 of seed 002: unstable regions shaded, resonances drawn."""

from __future__ import annotations

import base64
import io
from dataclasses import dataclass

import numpy as np

from mechanics.precession.hamiltonian import J4, PrecessionParameters
from mechanics.precession.lambdas import circular_modes
from mechanics.precession.monodromy import monodromy_grid
from mechanics.precession.regions import regions_from_fractions
from mechanics.precession.resonance import table1, table3
from mechanics.precession.stability import characteristic_coefficients, stability_margin


@dataclass(frozen=True)
class ChartGrid:
    """The first-approximation verdict on a grid: stable[i, j] at alpha[i], e[j], and the fractional lambdas."""

    e: np.ndarray
    alpha: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    stable: np.ndarray
    frac_lambda: np.ndarray
    """shape (2, n_alpha, n_e): lambda_k mod 1 in (-1/2, 1/2], NaN where unstable or unassigned"""
    region: np.ndarray
    """shape (n_alpha, n_e): the region I..X of Figure 1 (object array), None where unstable or unassigned"""


def _fractional_lambdas(X: np.ndarray, alpha: np.ndarray, beta: float, stable: np.ndarray) -> np.ndarray:
    """lambda_k mod 1 from the Krein-positive eigenvectors of X(2 pi), mode k the dominant e = 0 mode at nu = 0."""
    n_a, n_e = stable.shape
    out = np.full((2, n_a, n_e), np.nan)
    values, vectors = np.linalg.eig(X)
    for i in range(n_a):
        base = circular_modes(PrecessionParameters(float(alpha[i]), 0.0, beta))
        if base is None:
            continue
        Ninv = np.linalg.inv(base.N)
        for j in np.nonzero(stable[i])[0]:
            vals, vecs = values[i, j], vectors[i, j]
            for idx in np.argsort(-vals.imag)[:2]:
                u, v = vecs[:, idx], vals[idx]
                if float(u.real @ J4 @ u.imag) < 0:
                    u, v = u.conj(), v.conjugate()
                y = Ninv @ u
                strength = [abs(y[m] - 1j * y[2 + m]) for m in range(2)]
                out[int(np.argmax(strength)), i, j] = np.angle(v) / (2 * np.pi)
    return out


def chart_grid(
    e_range: tuple[float, float],
    alpha_range: tuple[float, float],
    e_points: int,
    alpha_points: int,
    beta: float = -1.0,
    steps: int = 256,
    progress=None,
    lambdas: bool = True,
) -> ChartGrid:
    """Integrate every grid point at once (vectorised RK4) and apply the test of section 2.3."""
    e = np.linspace(*e_range, e_points)
    alpha = np.linspace(*alpha_range, alpha_points)
    A, E = np.meshgrid(alpha, e, indexing="ij")
    X = monodromy_grid(A, E, beta, steps=steps, progress=progress)
    a1, a2 = characteristic_coefficients(X)
    stable = stability_margin(a1, a2) > 0
    frac = _fractional_lambdas(X, alpha, beta, stable) if lambdas else np.full((2,) + stable.shape, np.nan)
    region = (
        regions_from_fractions(frac[0], frac[1], A, E)
        if beta == -1.0
        else np.full(stable.shape, None, dtype=object)
    )
    return ChartGrid(e=e, alpha=alpha, a1=a1, a2=a2, stable=stable, frac_lambda=frac, region=region)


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
