"""The studio's own screenshot of the bundled frog, as README shows it (real X server)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import PUPPETS
from test_main_window import png_pixels

from app.widgets.viewport import probe_opengl

pytestmark = pytest.mark.gl


def test_the_frog_covers_a_sensible_share_of_the_view(qapp, tmp_path: Path) -> None:
    if probe_opengl() is not None:
        pytest.skip(f"no OpenGL 3.3 core context: {probe_opengl()}")
    from app.widgets.studio import run_studio

    shot = tmp_path / "frog.png"
    assert run_studio(PUPPETS / "frog.xml", shot, size=(1024, 768)) == 0
    image = png_pixels(shot)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    frog_green = (g > r + 25) & (g > b + 25)
    share = frog_green.mean()
    assert 0.06 < share < 0.6, f"the frog covers {share:.1%} of the window"
    rows, cols = np.nonzero(frog_green)
    height, width = frog_green.shape
    # framed: the frog's centre sits in the middle third of the window
    assert width / 3 < cols.mean() < 2 * width / 3
    assert height / 4 < rows.mean() < 3 * height / 4
    # it reads as a frog: a red mouth and dark pupils inside its silhouette
    box = (slice(rows.min(), rows.max()), slice(cols.min(), cols.max()))
    mouth_red = (r[box] > g[box] + 60) & (r[box] > b[box] + 40)
    pupil_dark = (image[box].max(axis=-1) < 45)
    assert mouth_red.sum() > 500 and pupil_dark.sum() > 200
