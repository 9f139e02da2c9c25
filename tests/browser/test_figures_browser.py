"""The three-body figure renders in a real browser (headless Chromium screenshot, then pixels checked)."""

from __future__ import annotations

import numpy as np
from chromium import needs_chromium, screenshot
from fastapi.testclient import TestClient

from service.app import create_app

ROD = {"A": 0, "B": "1/3", "C": "1/3"}
RODS = {
    "body1": {"mass": 1, "inertia": ROD, "hinge": 1},
    "body2": {"mass": 1, "inertia": ROD, "hinge": -1},
    "body3": {"mass": 1, "inertia": ROD, "hinges": [-1, 1]},
}


@needs_chromium
def test_three_rod_figure_renders_in_chromium(tmp_path):
    r = TestClient(create_app()).post("/v1/three-body-planar/figure", json={**RODS, "columns": 4})
    assert r.status_code == 200
    img = screenshot(r.text, 1060, 900, str(tmp_path))
    rgb = img[..., :3]
    assert rgb.shape[0] == 900 and rgb.shape[1] == 1060
    # not blank: many distinct colours, and the bodies' colours are there (blue 1, red 2, green 3)
    assert rgb.std() > 0.05
    assert len(np.unique((rgb * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 50
    blue = (rgb[..., 2] > 0.55) & (rgb[..., 0] < 0.3) & (rgb[..., 1] > 0.3) & (rgb[..., 1] < 0.6)
    red = (rgb[..., 0] > 0.7) & (rgb[..., 1] < 0.3) & (rgb[..., 2] < 0.3)
    green = (rgb[..., 1] > 0.5) & (rgb[..., 0] < 0.3) & (rgb[..., 2] < 0.3)
    assert blue.sum() > 200 and red.sum() > 200 and green.sum() > 200
    # dark text and arrows are drawn too
    assert ((rgb < 0.25).all(axis=-1)).sum() > 2000
