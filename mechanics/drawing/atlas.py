"""The atlas as a picture of what was computed, and nothing between: over one swept parameter, a marker at each
value solved (the grid, and the ends of each refined boundary interval or its exact point); over two, a coloured
square at each grid point, with the bifurcation curves the boundaries met drawn as the zero sets of their
polynomials and the refined boundaries marked. Points on families are crossed (issue 30, item 3)."""

from __future__ import annotations

import io

import matplotlib
import numpy as np
import sympy
from matplotlib import patheffects

from mechanics.atlas.grid import Atlas
from mechanics.atlas.spec import MARGINS, PointCount
from mechanics.core.numbers.rationals import to_sympy
from mechanics.models import MODELS


def _value(r: PointCount, show: str) -> float:
    if r.excluded is not None:
        return float("nan")
    if show in MARGINS:
        m = (r.margins or {}).get(show)
        return float("nan") if m is None else (m[0] + m[1]) / 2
    return float(r.count if show == "count" else r.by_verdict.get(show, 0))


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges around grid values (midpoints, extended by half a step at the ends)."""
    if len(values) == 1:
        return np.array([values[0] - 0.5, values[0] + 0.5])
    mid = (values[1:] + values[:-1]) / 2
    return np.concatenate([[2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]])


_FAMILY_MARK = {
    "marker": "x",
    "ls": "",
    "mew": 1.2,
    "color": "white",
    "label": "families there (isolated equilibria counted)",
    "path_effects": [patheffects.withStroke(linewidth=2.5, foreground="black")],
}


def computed_1d(atlas: Atlas) -> list[tuple[float, PointCount]]:
    """Every value of the one swept parameter that was solved, with its counts, in order: the grid points, each
    boundary's exact point, and the ends of each narrowed interval."""
    name = atlas.spec.sweeps[0].name
    seen = {float(p.values[name]): p.result for p in atlas.points}
    for b in atlas.boundaries:
        seen.setdefault(float(b.interval[0]), b.counts[0])
        seen.setdefault(float(b.interval[1]), b.counts[1])
    return sorted(seen.items(), key=lambda item: item[0])


def _square_points(ax, fig, nx: int, ny: int) -> float:
    """The side, in points, of a square marker filling about 70% of a grid cell: gaps between cells say that no
    point between grid values was computed."""
    box = ax.get_position()
    w, h = fig.get_size_inches()
    return 0.7 * 72 * min(box.width * w / max(nx, 1), box.height * h / max(ny, 1))


def _on_families(r: PointCount) -> bool:
    return r.excluded is None and r.families > 0


def _curve_colours(n: int) -> list:
    """n distinct colours for the condition curves (tab10, Dark2, Set1: none white, none repeated below 27)."""
    cycle = [c for name in ("tab10", "Dark2", "Set1") for c in matplotlib.colormaps[name].colors]
    return [cycle[k % len(cycle)] for k in range(n)]


def _met_conditions(atlas: Atlas):
    names = {c.name for b in atlas.boundaries for c in b.crossings}
    return [c for c in MODELS[atlas.spec.model].conditions if c.name in names]


def _title(atlas: Atlas, show: str) -> str:
    fixed = ", ".join(f"{k} = {v}" for k, v in atlas.spec.fixed.items())
    what = "real equilibria" if show == "count" else f"{show.replace('_', ' ')} equilibria"
    head = f"margin: {show.replace('_', ' ')} (midpoint)" if show in MARGINS else f"number of {what}"
    return f"{atlas.spec.model}: {head}" + (f" ({fixed})" if fixed else "")


def render(atlas: Atlas, show: str = "count", fmt: str = "svg") -> bytes:
    """PNG or SVG bytes of the atlas."""
    import matplotlib.pyplot as plt

    fig = figure(atlas, show)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def figure(atlas: Atlas, show: str = "count"):
    """The matplotlib figure of the atlas (the caller closes it)."""
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spec = atlas.spec
    fig, ax = plt.subplots(figsize=(8, 6), dpi=100)
    met = _met_conditions(atlas)
    if len(spec.sweeps) == 1:
        s = spec.sweeps[0]
        solved = computed_1d(atlas)
        x = np.array([v for v, _ in solved])
        y = np.array([_value(r, show) for _, r in solved])
        ax.plot(x, y, "o", color="#1f77b4", ms=4, ls="", label=show)
        fam = np.array([_on_families(r) for _, r in solved])
        if fam.any():
            ax.plot(x[fam], y[fam], ms=7, **_FAMILY_MARK)
        if show == "count":
            ys = np.array([_value(r, "stable") for _, r in solved])
            ax.plot(x, ys, "s", color="#2ca02c", ms=3, ls="", label="stable")
        for b in atlas.boundaries:
            for c in b.crossings:
                ax.axvline(c.approx, color="#d62728", ls="--", lw=0.8)
                ax.annotate(
                    c.name, (c.approx, ax.get_ylim()[1]), rotation=90, fontsize=7, va="top", ha="right"
                )
            if not b.crossings and b.interval[0] != b.interval[1]:
                ax.axvspan(float(b.interval[0]), float(b.interval[1]), color="#999", alpha=0.3, lw=0)
        ax.set_xlabel(s.name)
        ax.set_ylabel(show.replace("_", " ") if show in MARGINS else "number")
        ax.legend(loc="best", fontsize=8)
    else:
        sx, sy = spec.sweeps
        x = np.array([float(v) for v in sx.values()])
        y = np.array([float(v) for v in sy.values()])
        z = np.array(atlas.grid(lambda r: _value(r, show)), dtype=float)  # z[i][j]: x_i, y_j
        gx, gy = np.meshgrid(x, y, indexing="ij")
        known = ~np.isnan(z)
        side = _square_points(ax, fig, len(x), len(y))
        mesh = ax.scatter(gx[known], gy[known], c=z[known], s=side**2, marker="s", cmap="viridis", lw=0)
        ax.set_xlim(_edges(x)[[0, -1]])
        ax.set_ylim(_edges(y)[[0, -1]])
        fig.colorbar(mesh, ax=ax, label=show)
        X, Y = np.meshgrid(np.linspace(x.min(), x.max(), 400), np.linspace(y.min(), y.max(), 400))
        fixed = {sympy.Symbol(k): to_sympy(v) for k, v in spec.fixed.items()}
        colours = _curve_colours(len(met))
        handles = []
        on_families = [
            (float(p.values[sx.name]), float(p.values[sy.name]))
            for p in atlas.points
            if _on_families(p.result)
        ] + [
            (float(b.interval[0]), float(b.at[sy.name]))
            if b.axis == sx.name
            else (float(b.at[sx.name]), float(b.interval[0]))
            for b in atlas.boundaries
            if b.kind == "point" and _on_families(b.counts[0])
        ]
        if on_families:
            fx, fy = zip(*on_families)
            handles.append(ax.plot(fx, fy, ms=5, **_FAMILY_MARK)[0])
        for k, c in enumerate(met):
            f = sympy.lambdify(
                (sympy.Symbol(sx.name), sympy.Symbol(sy.name)), c.polynomial.subs(fixed), "numpy"
            )
            F = np.broadcast_to(np.asarray(f(X, Y), dtype=float), X.shape)
            if np.nanmin(F) < 0 < np.nanmax(F):
                ax.contour(X, Y, F, levels=[0], colors=colours[k], linewidths=1.2)
                handles.append(plt.Line2D([], [], color=colours[k], label=c.name))
        mids = [
            ((float(b.interval[0]) + float(b.interval[1])) / 2, float(b.at[sy.name]))
            if b.axis == sx.name
            else (float(b.at[sx.name]), (float(b.interval[0]) + float(b.interval[1])) / 2)
            for b in atlas.boundaries
        ]
        if mids:
            px, py = zip(*mids)
            ax.plot(px, py, "k.", ms=2)
            handles.append(plt.Line2D([], [], color="k", marker=".", ls="", label="refined boundary"))
        if handles:
            ax.legend(
                handles=handles,
                loc="upper center",
                bbox_to_anchor=(0.5, -0.12),
                ncol=2,
                fontsize=7,
                frameon=False,
            )
        ax.set_xlabel(sx.name)
        ax.set_ylabel(sy.name)
    ax.set_title(_title(atlas, show), fontsize=10)
    return fig
