"""The Data Glove dock's live camera preview: what the tracker sees, the driving hand drawn
in green, shown only for a camera glove and only while connected."""

from __future__ import annotations

import numpy as np
from camera_support import MemoryPictures, ScriptedTracker, camera_or_skip, right_hand, seen
from PySide6.QtGui import QImage

from app.control.live_session import LiveSession
from app.devices.camera import CameraGlove, CameraOptions
from app.devices.simulated import SimulatedGlove
from app.model.puppet import Puppet
from app.widgets.docks.data_glove_dock import DataGloveDock
from app.widgets.session import StudioSession


def green_pixels(image: QImage) -> int:
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    w, h = image.width(), image.height()
    data = np.frombuffer(image.constBits(), dtype=np.uint8,
                         count=image.bytesPerLine() * h).reshape(h, image.bytesPerLine())
    rgb = data[:, :w * 3].reshape(h, w, 3).astype(int)
    return int(((rgb[..., 1] > 150) & (rgb[..., 0] < 110) & (rgb[..., 2] < 140)).sum())


def test_a_camera_glove_shows_its_picture_with_the_hand_drawn_in(qtbot):
    camera_or_skip()
    session = StudioSession()
    dock = DataGloveDock(session)
    qtbot.addWidget(dock)
    dock.show()
    tracker = ScriptedTracker({1: [seen(right_hand(0.0))]})
    source = MemoryPictures([1] * 600, fps=60.0)
    glove = CameraGlove(CameraOptions(target="memory"), clock_rate=None, source=source,
                        tracker_factory=lambda _o: tracker)
    inputs = LiveSession(Puppet(), glove, glove_only=True)
    try:
        dock.set_input(inputs)
        assert dock.preview_box.isVisible() and glove.preview.wanted
        qtbot.waitUntil(lambda: dock.previews_shown >= 3, timeout=20000)
        pixmap = dock.preview_label.pixmap()
        assert not pixmap.isNull() and pixmap.width() <= 320
        assert green_pixels(pixmap.toImage()) > 50  # the hand's skeleton is drawn
        assert "right hand" in dock.preview_caption.text()
        assert "95%" in dock.preview_caption.text()
    finally:
        dock.set_input(None)
        inputs.close()
    assert not dock.preview_box.isVisible() and not glove.preview.wanted


def test_other_gloves_show_no_camera_preview(qtbot):
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    dock.show()
    inputs = LiveSession(Puppet(), SimulatedGlove("idle"), glove_only=True)
    try:
        dock.set_input(inputs)
        assert not dock.preview_box.isVisible() and not dock.show_preview()
    finally:
        dock.set_input(None)
        inputs.close()


def test_the_video_button_asks_for_the_camera_glove_on_that_file(qtbot, tmp_path):
    camera_or_skip()
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    assert dock.video_button.isEnabled() and dock.video_button.toolTip()
    clip = tmp_path / "my hand.mp4"
    with qtbot.waitSignal(dock.device_requested) as signal:
        dock.choose_video(clip)
    assert signal.args == [f"camera:{clip}"]
