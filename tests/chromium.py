"""Headless Chromium for the browser tests: where it is, how it is started, and the skip when it is absent."""

from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
HEADLESS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
"""Flags for a closed network: no background connections, no updates, no first-run pages."""

needs_chromium = pytest.mark.skipif(
    not CHROMIUM.exists(), reason="/usr/bin/chromium is absent (Debian: apt-get install -y chromium)"
)


def screenshot(svg: str, width: int, height: int, tmp: str) -> np.ndarray:
    """Render the SVG file in headless Chromium and read the PNG back as an RGB(A) array."""
    import matplotlib.image

    page = os.path.join(tmp, "figure.svg")
    png = os.path.join(tmp, "shot.png")
    with open(page, "w") as f:
        f.write(svg)
    profile = tempfile.mkdtemp(dir=tmp)
    subprocess.run(
        [
            str(CHROMIUM),
            *HEADLESS,
            f"--user-data-dir={profile}",
            f"--screenshot={png}",
            f"--window-size={width},{height}",
            "file://" + page,
        ],
        check=True,
        timeout=60,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    assert os.path.getsize(png) > 5000
    return matplotlib.image.imread(png)
