"""The atlas figure draws what was computed and nothing between (issue 30, item 3): every data marker sits at a
value that was solved, with that value's count; no data line joins two values; families are crossed where they were
found, and only there."""

from __future__ import annotations

from fractions import Fraction as F

import matplotlib.pyplot as plt
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mechanics.atlas.grid import compute_atlas
from mechanics.atlas.spec import AtlasSpec, Sweep
from mechanics.drawing.atlas import computed_1d, figure
from mechanics.models import MODELS


def rigid_atlas(lo: F, hi: F, steps: int, C: F):
    """A rigid-body atlas over B with A = 1 fixed: families exactly where B meets A or C (the inertia ellipsoid is
    one of revolution), 24 isolated equilibria elsewhere."""
    model = MODELS["rigid-body"]
    spec = AtlasSpec("rigid-body", {"A": F(1), "C": C}, (Sweep("B", lo, hi, steps),))
    return compute_atlas(model, spec, lambda ps, progress: [model.count(p) for p in ps], refine=0)


def data_lines(ax):
    """Every line but the vertical guides at the crossings (axvline: one x twice)."""
    return [
        line for line in ax.lines if len(set(map(float, line.get_xdata()))) > 1 or len(line.get_xdata()) == 1
    ]


@settings(max_examples=8, deadline=None, derandomize=True)
@given(
    st.fractions(min_value=F(11, 10), max_value=F(19, 10), max_denominator=10),
    st.integers(min_value=2, max_value=5),
)
def test_one_sweep_marks_each_solved_value_and_joins_none(C, steps):
    atlas = rigid_atlas(F(11, 10), F(2), steps, C)
    solved = computed_1d(atlas)
    values = {x: r for x, r in solved}
    grid = {float(v) for v in atlas.spec.sweeps[0].values()}
    assert grid <= set(values)
    fig = figure(atlas, "count")
    try:
        ax = fig.axes[0]
        lines = data_lines(ax)
        assert lines
        for line in lines:
            assert line.get_linestyle() in ("None", "", " ")  # markers only: nothing drawn between two values
            for x, y in zip(line.get_xdata(), line.get_ydata()):
                assert float(x) in values
                r = values[float(x)]
                assert y in (r.count, r.by_verdict.get("stable", 0))
        crossed = {float(x) for line in lines if line.get_marker() == "x" for x in line.get_xdata()}
        assert crossed == {x for x, r in solved if r.families > 0}
        if (
            F(11, 10) < C < F(2)
        ):  # B = C inside the sweep: probed there, and families found at that value only
            assert float(C) in crossed
    finally:
        plt.close(fig)


def test_two_sweeps_colour_grid_points_only():
    model = MODELS["rigid-body"]
    spec = AtlasSpec(
        "rigid-body", {"A": F(1)}, (Sweep("B", F(11, 10), F(2), 4), Sweep("C", F(11, 10), F(2), 3))
    )
    atlas = compute_atlas(
        model, spec, lambda ps, progress: [model.count(p) for p in ps], refine=0, probe=False
    )
    fig = figure(atlas, "count")
    try:
        ax = fig.axes[0]
        (squares,) = [c for c in ax.collections if len(c.get_offsets()) == 12]
        offsets = {(round(x, 12), round(y, 12)) for x, y in np.asarray(squares.get_offsets())}
        grid = {(round(float(p.values["B"]), 12), round(float(p.values["C"]), 12)) for p in atlas.points}
        assert offsets == grid
        assert list(squares.get_array()) == [float(p.result.count) for p in atlas.points]
    finally:
        plt.close(fig)
