"""MP4 and PNG-sequence export rendered offscreen (needs Xvfb + Mesa: pytest-xvfb)."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
import pytest
from conftest import PUPPETS
from takes_support import baked, frog

from app.takes.bake import Bake, Cancelled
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


def _rest_bake(hull) -> Bake:
    rest = np.asarray(hull.vertices, dtype=np.float64)
    return Bake(30.0, np.zeros(0, np.int64), np.zeros((1, 0, 4, 4)),
                rest[None].astype(np.float32), np.asarray(hull.faces), rest)


def test_a_frame_looks_as_the_main_view_shows_the_puppet(qtbot, tmp_path, monkeypatch):
    """Camera (after the user turned it) and floor grid: the exported frame of the rest pose
    is the main view's own picture, pixel for pixel within rounding."""
    from PySide6.QtWidgets import QMessageBox
    from scene_support import pixels

    from app.model.io.puppet_xml import load_puppet
    from app.widgets.main_window import MainWindow
    from app.widgets.video_export import view_look

    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    window = MainWindow()
    qtbot.addWidget(window)
    window.resize(1000, 700)
    window.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    window.show()
    qtbot.waitExposed(window)
    window.session.set_layer("rig_in_main_view", False)  # the final puppet, as the video
    view = window.viewport
    view.camera.orbit(0.5, 0.2)  # the user turned the view and came closer
    view.camera.zoom(0.8)
    for floor in (True, False):
        view.set_floor_visible(floor)
        shown = pixels(view.grabFramebuffer()).astype(float)
        h, w = shown.shape[:2]
        out = export_video(tmp_path / f"look{floor}.png", window.puppet,
                           _rest_bake(window.puppet.hull), (w, h), look=view_look(view))
        frame = imageio.imread(sorted(out.glob("*.png"))[0]).astype(float)
        assert np.abs(frame - shown).mean() < 1.0, floor
        if floor:
            with_floor = frame
    # the floor really is in the picture (and goes with the view's switch)
    assert np.abs(with_floor - frame).max(axis=2).mean() > 0.005


def test_a_narrower_video_keeps_the_sides_the_view_shows():
    from app.widgets.camera import OrbitCamera
    from app.widgets.video_export import ViewLook, video_camera

    camera = OrbitCamera()
    wide = ViewLook(camera=camera, aspect=2.0)
    same = video_camera(wide, 2.0)
    assert same.fov_y == pytest.approx(camera.fov_y) and same is not camera
    narrow = video_camera(wide, 1.0)
    assert narrow.fov_x(1.0) == pytest.approx(camera.fov_x(2.0))
    assert video_camera(ViewLook(), 1.0) is None  # no view: frame the take


def test_a_video_rendered_while_its_bake_streams_in_is_the_finished_bakes(tmp_path):
    """The frames are drawn as the bake thread hands them over: the same pictures as from
    the finished bake, and the timings say where the time went."""
    from takes_support import recorded_take

    from app.takes.bake import BakeStream
    from app.widgets.video_export import start_look

    bake = baked(1.0)
    look = start_look(frog(), 4 / 3)
    done = export_video(tmp_path / "done.png", frog(), bake, (64, 48), look=look)
    stream = BakeStream(frog(), recorded_take(1.0)[0], 30.0).start()
    timings: dict[str, float] = {}
    streamed = export_video(tmp_path / "streamed.png", frog(), stream, (64, 48), look=look,
                            timings=timings)
    stream.join(120.0)
    a, b = sorted(done.glob("*.png")), sorted(streamed.glob("*.png"))
    assert len(a) == len(b) == 30
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(imageio.imread(x), imageio.imread(y))
    assert timings["render"] > 0 and timings["render_cpu"] > 0 and timings["bake_wait"] >= 0
    mp4_timings: dict[str, float] = {}
    video = export_video(tmp_path / "again.mp4", frog(), bake, (64, 48), look=look,
                         timings=mp4_timings)
    assert mp4_timings["encode"] > 0  # ffmpeg's own CPU time, once it has finished
    reader = imageio.get_reader(video)
    encoded = reader.get_data(10).astype(float)
    reader.close()
    # the video's frame is the PNG's picture (background laid on the encoder's thread), to
    # the H.264 compression error
    assert np.abs(encoded - imageio.imread(a[10]).astype(float)).mean() < 4.0


def test_without_multisampling_only_the_edges_differ(tmp_path):
    """The faster choice (no multisampling) draws the same picture; only the outline and the
    floor lines are stepped instead of smoothed."""
    bake = baked(1.0)
    pictures = {}
    for samples in (4, 0):
        out = export_video(tmp_path / f"s{samples}.png", frog(), bake, (160, 90),
                           samples=samples)
        pictures[samples] = imageio.imread(sorted(out.glob("*.png"))[10]).astype(float)
    diff = np.abs(pictures[4] - pictures[0]).max(axis=2)
    assert diff.mean() < 3.0  # the same picture ...
    assert (diff > 20).mean() > 0.002  # ... with edges that are not smoothed


def _frog_renderer(samples: int = 4, floor: bool = True, size: tuple[int, int] = (320, 180)):
    from app.widgets.offscreen_render import OffscreenRenderer, floor_grid
    from app.widgets.video_export import start_look, video_camera

    hull = frog().hull
    verts = np.asarray(hull.vertices)
    grid = floor_grid(np.array([verts.min(axis=0), verts.max(axis=0)])) if floor else None
    camera = video_camera(start_look(frog(), size[0] / size[1]), size[0] / size[1])
    return OffscreenRenderer(hull, *size, samples=samples, camera=camera, floor=grid)


def test_a_frame_drawn_over_the_floor_drawn_once_is_the_frame_drawn_whole(monkeypatch):
    """Each frame is drawn only where the puppet can reach, over the gradient and floor grid
    drawn once: the same picture as drawn whole with its floor, but for a few pixels where a
    grid line meets the outline."""
    bake = baked(1.0)
    for samples in (4, 0):
        with _frog_renderer(samples) as renderer:
            raw = renderer.render_raw(bake.vertices[15], bake.model[15])
            assert not raw.floor_drawn  # the floor is in the background ...
            h, w = raw.rgba.shape[:2]
            assert h * w < 0.5 * renderer.width * renderer.height  # ... the puppet's region
            fast = [renderer.render(bake.vertices[f], bake.model[f]) for f in (0, 15, 29)]
            monkeypatch.setattr(renderer, "_stands_on_floor", lambda *a: False)
            assert renderer.render_raw(bake.vertices[15], bake.model[15]).floor_drawn
            whole = [renderer.render(bake.vertices[f], bake.model[f]) for f in (0, 15, 29)]
        for a, b in zip(fast, whole, strict=True):
            diff = np.abs(a.astype(float) - b.astype(float)).max(axis=2)
            assert diff.mean() < 0.05, samples
            assert (diff > 2).mean() < 0.001, samples


def test_the_floor_grid_shows_over_a_puppet_sunk_below_it():
    """A puppet moved partly under the floor has the grid lines drawn over its sunk part (the
    floor drawn with each such frame); standing on the floor, none cross it."""
    from scipy.ndimage import binary_erosion

    hull = frog().hull
    rest = np.asarray(hull.vertices, dtype=np.float32)
    height = float(rest[:, 1].max() - rest[:, 1].min())
    sunk = np.eye(4)
    sunk[1, 3] = -0.4 * height
    crossing = {}
    for name, model in (("standing", np.eye(4)), ("sunk", sunk)):
        pictures = {}
        for floor in (True, False):
            with _frog_renderer(floor=floor) as renderer:
                pictures[floor] = renderer.render(rest, model).astype(float)
                background = renderer.background.astype(float)
        inside = binary_erosion(np.abs(pictures[False] - background).max(axis=2) > 30,
                                iterations=2)
        crossing[name] = (np.abs(pictures[True] - pictures[False]).max(axis=2)[inside] > 8
                          ).mean()
    assert crossing["standing"] < 0.001
    assert crossing["sunk"] > 0.01


def test_back_faces_of_a_closed_hull_are_culled_without_changing_the_picture():
    """The frog's hull is closed and wound outward: its back faces are never the nearest,
    so leaving them out (half the rasterizing) draws the same picture. A hull with a hole,
    or wound inward, keeps them (its inside can show)."""
    from app.widgets.offscreen_render import closed_outward

    hull = frog().hull
    assert closed_outward(hull.vertices, hull.faces)
    assert not closed_outward(hull.vertices, np.asarray(hull.faces)[:, ::-1])
    assert not closed_outward(hull.vertices, np.asarray(hull.faces)[1:])  # a hole
    bake = baked(1.0)
    with _frog_renderer() as renderer:
        assert renderer.closed
        for f in (0, 10, 20, 29):
            culled = renderer.render(bake.vertices[f], bake.model[f]).astype(float)
            assert renderer._culling
            renderer.closed = False
            whole = renderer.render(bake.vertices[f], bake.model[f]).astype(float)
            renderer.closed = True
            diff = np.abs(culled - whole).max(axis=2)
            assert (diff > 0).mean() < 2e-4, f  # a stray pixel where two faces meet
