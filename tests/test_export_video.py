"""MP4 and PNG-sequence export rendered offscreen (needs Xvfb + Mesa: pytest-xvfb)."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
import pytest
from takes_support import baked, frog

from app.takes.bake import Cancelled
from app.takes.export_video import parse_size
from app.widgets.video_export import export_video

pytestmark = pytest.mark.gl


def test_mp4_has_the_frame_count_and_duration(tmp_path):
    bake = baked(1.0)
    path = export_video(tmp_path / "frog.mp4", frog(), bake, (160, 120))
    reader = imageio.get_reader(path)
    meta = reader.get_meta_data()
    assert reader.count_frames() == bake.frame_count == 30
    assert meta["fps"] == pytest.approx(30.0)
    assert meta["duration"] == pytest.approx(1.0, abs=0.05)
    assert meta["size"] == (160, 120)
    first, middle = reader.get_data(0).astype(float), reader.get_data(15).astype(float)
    reader.close()
    centre = (slice(30, 90), slice(40, 120))
    assert np.abs(first[centre] - middle[centre]).mean() > 0.5  # the mouth moved on screen
    assert first[centre].std() > 10  # a shaded puppet, not a blank frame


def test_png_sequence_and_cancel(tmp_path):
    bake = baked(1.0)
    out = export_video(tmp_path / "frames.png", frog(), bake, (64, 48))
    files = sorted(out.glob("*.png"))
    assert len(files) == 30 and imageio.imread(files[0]).shape == (48, 64, 3)
    with pytest.raises(Cancelled):
        export_video(tmp_path / "gone.mp4", frog(), bake, (64, 48),
                     progress=lambda done, total: done >= 3)
    assert not any(p.name.endswith(".mp4") for p in tmp_path.iterdir())


def test_bad_sizes_are_refused(tmp_path):
    with pytest.raises(ValueError, match="640x360"):
        parse_size("big")
    with pytest.raises(ValueError, match="even"):
        export_video(tmp_path / "odd.mp4", frog(), baked(1.0), (161, 120))
