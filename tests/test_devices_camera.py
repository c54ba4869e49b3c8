"""The webcam as a glove (issue 15): the device spec, the camera glove's frames (held fingers,
the hand leaving the picture, which hand drives), a camera that disappears, files that end,
the ``track`` command, the performance of the frog from a video and an image folder, the live
preview in the Data Glove dock, and one clear line for every bad input."""

from __future__ import annotations

import json
import math
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from camera_support import (
    MemoryPictures,
    ScriptedTracker,
    camera_or_skip,
    coded_image,
    right_hand,
    seen,
)
from conftest import PUPPETS
from devices_support import no_stray_threads  # noqa: F401 - autouse fixture

from app.cli import main
from app.control.performance import perform
from app.devices import camera, camera_backend, camera_track
from app.devices.base import DeviceError, DeviceLost, DeviceStatus
from app.devices.camera import CameraGlove, CameraOptions, parse_camera_spec
from app.devices.camera_sources import LiveCamera
from app.devices.frame import DROPOUT_EXTRA, Valid
from app.devices.registry import discover, open_device
from app.devices.worker import DeviceWorker
from app.model.io.puppet_xml import load_puppet
from app.takes.headless import headless_device

FROG = PUPPETS / "frog.xml"
OPEN, FIST, AWAY, TWO, EDGE, FLIP = 1, 2, 3, 4, 5, 6


@pytest.fixture
def backend() -> None:
    camera_or_skip()


@pytest.fixture
def photos(shared_hands: Path) -> Path:
    return shared_hands


def scripted(codes: list[int], *, hand: str = "any", fps: float = 30.0,
             clock_rate: float | None = 120.0) -> tuple[CameraGlove, ScriptedTracker]:
    left = right_hand(0.0) * np.array([-1.0, 1.0, 1.0])
    tracker = ScriptedTracker({
        OPEN: [seen(right_hand(0.0))],
        FIST: [seen(right_hand(80.0, thumb="folded"))],
        TWO: [seen(left, "left", 0.9, centre=(160.0, 240.0)),
              seen(right_hand(80.0, thumb="folded"), "right", 0.8, centre=(480.0, 240.0))],
        EDGE: [seen(right_hand(0.0), centre=(320.0, 100.0))],  # long fingers above the top
    })
    glove = CameraGlove(CameraOptions(target="memory", hand=hand), clock_rate=clock_rate,
                        source=MemoryPictures(codes, fps), tracker_factory=lambda _o: tracker)
    return glove, tracker


def read_all(glove: CameraGlove, limit: int = 10000) -> list:
    frames = []
    with glove:
        for _ in range(limit):
            frame = glove.read(0.01)
            if frame is not None:
                frames.append(frame)
            elif glove.status == DeviceStatus.FINISHED:
                break
    return frames


# -- the spec ---------------------------------------------------------------------------------
def test_the_camera_spec_takes_its_options_and_refuses_bad_ones():
    o = parse_camera_spec("clip.mp4?hand=left&model=full&flip=1&loop=yes&fov=70&confidence=.6")
    assert (o.target, o.hand, o.model, o.flip, o.loop, o.fov, o.confidence) == (
        "clip.mp4", "left", "full", True, True, 70.0, 0.6)
    assert parse_camera_spec("").target == "0" and parse_camera_spec("2").flip is None
    assert parse_camera_spec("shots?fps=2").fps == 2.0
    for bad, words in (("0?hand=middle", "hand"), ("0?model=huge", "model"),
                       ("0?fps=0", "fps"), ("0?zoom=2", "unknown option"),
                       ("0?flip=maybe", "flip"), ("0?fov=wide", "number")):
        with pytest.raises(DeviceError, match=words):
            parse_camera_spec(bad)


def test_without_the_camera_extra_the_list_and_the_cli_say_how_to_get_it(monkeypatch, capsys,
                                                                          tmp_path):
    for module in (camera, camera_track):
        monkeypatch.setattr(module, "available", lambda: False)
    entries = [d for d in discover() if d.kind == "camera"]
    assert len(entries) == 1 and camera_backend.INSTALL_HINT in entries[0].name
    with pytest.raises(DeviceError, match=r'pip install -e "\.\[camera\]"'):
        open_device("camera:0")
    assert main(["track", str(tmp_path / "a.jpg")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and camera_backend.INSTALL_HINT in err[0]
    assert main(["perform", str(FROG), "--device", "camera:0", "--seconds", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and camera_backend.INSTALL_HINT in err[0]


# -- frames -----------------------------------------------------------------------------------
def test_open_and_fist_pictures_give_open_and_bent_frames_with_a_pose(backend):
    frames = read_all(scripted([OPEN, FIST])[0])
    opened, fist = frames
    assert opened.valid == Valid.BENDS | Valid.POSITION | Valid.ORIENTATION
    assert max(opened.bend_norm) < 0.3 and min(fist.bend_norm) > 0.95
    assert opened.position[2] < 0 and opened.orientation is not None
    assert opened.extra("hand_right") == 1.0 and fist.extra("flexion_middle_deg") > 180
    assert fist.t - opened.t == pytest.approx(1 / 30)  # clocked: stamped with media time


def test_a_finger_outside_the_picture_is_held_and_a_lost_hand_is_a_dropout(backend):
    fist, edge, away, later = read_all(scripted([FIST, EDGE, AWAY, AWAY, AWAY, AWAY])[0])[:4]
    assert edge.valid & Valid.BENDS == Valid.THUMB  # the long fingers left the picture
    assert edge.bend_norm[1:] == fist.bend_norm[1:]  # held, not zeroed (nor opened)
    assert edge.bend_norm[0] < 0.3  # the thumb is still seen: spread
    assert away.valid == Valid.NONE and away.bend_norm == edge.bend_norm
    assert away.extra(DROPOUT_EXTRA) == pytest.approx(1 / 30)  # since the hand was last seen
    assert later.extra(DROPOUT_EXTRA) == pytest.approx(2 / 30)


def test_the_chosen_hand_drives_when_both_are_in_view(backend):
    right = read_all(scripted([TWO], hand="right")[0])[0]
    left = read_all(scripted([TWO], hand="left")[0])[0]
    assert min(right.bend_norm[1:]) > 0.95 and max(left.bend_norm[1:]) < 0.05
    assert right.extra("hand_right") == 1.0 and left.extra("hand_right") == 0.0
    lone = read_all(scripted([OPEN], hand="left")[0])[0]  # one hand in view: it drives
    assert lone.valid & Valid.BENDS


def test_a_label_that_flickers_for_a_picture_or_two_does_not_turn_the_hand(backend):
    glove, tracker = scripted([OPEN, FLIP, FLIP, OPEN] + [FLIP] * 6)
    tracker.video = True  # pictures that follow on from each other
    tracker.script[FLIP] = [seen(right_hand(0.0), "left")]
    frames = read_all(glove)
    hand = [f.extra("hand_right") for f in frames]
    assert hand[:8] == [1.0] * 8 and hand[8:] == [0.0, 0.0]  # the fifth left one in a row
    assert frames[2].orientation == pytest.approx(frames[0].orientation)
    photos, photo_tracker = scripted([OPEN, FLIP])
    photo_tracker.video = False  # separate photos: each label as the tracker reads it
    photo_tracker.script[FLIP] = [seen(right_hand(0.0), "left")]
    assert [f.extra("hand_right") for f in read_all(photos)] == [1.0, 0.0]


def test_a_live_camera_is_mirrored_and_files_are_not(backend):
    glove, tracker = scripted([OPEN])
    read_all(glove)
    assert not glove.mirrored and tracker.seen[0][0, 0, 0] == OPEN
    live = CameraGlove(CameraOptions(target="0"), source=LiveCamera(0))
    assert live.mirrored and live.paced


def test_an_image_folder_plays_on_the_clock_and_ends_after_its_last_picture(backend):
    glove, _ = scripted([OPEN, FIST, OPEN], fps=2.0, clock_rate=120.0)
    reads = []
    with glove:
        while glove.status != DeviceStatus.FINISHED and len(reads) < 1000:
            reads.append(glove.read(0.01))
    got = [i for i, f in enumerate(reads) if f is not None]
    assert got == [0, 60, 120]  # every half second of simulated time (read 0 is at 1/120 s)
    assert len(reads) == 181  # the last picture has its half second, then the end
    assert "ended after 1.5 s (3 pictures tracked)" in glove.ended_message


def test_paced_files_come_in_real_time(backend):
    glove, _ = scripted([OPEN, OPEN, OPEN], fps=10.0, clock_rate=None)
    start = time.monotonic()
    frames = read_all(glove)
    assert len(frames) == 3 and time.monotonic() - start >= 0.19  # 0, 0.1, 0.2 s


# -- loss and dropout through the performance -------------------------------------------------
def test_a_hand_that_leaves_the_picture_holds_then_fades_the_frog_to_rest(backend):
    glove, _ = scripted([FIST] * 15 + [OPEN] * 45 + [AWAY] * 90)
    snaps = []
    report = perform(load_puppet(FROG), glove, 4.0, measure=False,
                     on_snapshot=lambda s: snaps.append((s.device, s.mouth_angle)))
    status = [s for s, _ in snaps]
    angle = np.array([a for _, a in snaps])
    first_gone = status.index("holding")
    assert angle[first_gone - 1] > math.radians(25)  # the open hand opened the mouth
    holding = [i for i, s in enumerate(status) if s == "holding"]
    assert 0.45 <= len(holding) / 120 <= 0.55 and np.allclose(angle[holding], angle[holding[0]])
    fading = [i for i, s in enumerate(status) if s == "fading"]
    assert fading and np.all(np.diff(angle[fading]) <= 1e-9)
    assert status[-1] == "rest" and abs(angle[-1]) < math.radians(1)
    assert report.losses == 0  # the camera itself was there all along


class FakeCapture:
    """Stands in for cv2.VideoCapture: ``pictures`` frames at ~60 Hz, then it is unplugged."""

    def __init__(self, pictures: int) -> None:
        self.left = pictures
        self.released = False

    def read(self):
        time.sleep(1 / 60)
        if self.left <= 0:
            return False, None
        self.left -= 1
        return True, coded_image(OPEN)

    def release(self) -> None:
        self.released = True


def unplugging_camera(pictures: int) -> tuple[CameraGlove, FakeCapture]:
    capture = FakeCapture(pictures)
    live = LiveCamera(97)
    opened = []

    def open_once() -> None:  # once unplugged, it does not come back
        if opened:
            raise DeviceLost("camera 97: no such camera")
        opened.append(True)
        live.start_grabbing(capture)

    live.open = open_once
    tracker = ScriptedTracker({OPEN: [seen(right_hand(0.0))]})
    glove = CameraGlove(CameraOptions(target="97"), source=live,
                        tracker_factory=lambda _o: tracker)
    return glove, capture


def test_a_camera_that_disappears_is_lost_for_the_worker(backend):
    glove, capture = unplugging_camera(6)
    worker = DeviceWorker(glove, reconnect_interval=0.05).start()
    try:
        assert worker.wait_frame(0, timeout=5.0) is not None
        deadline = time.monotonic() + 5.0
        while worker.status != DeviceStatus.LOST and time.monotonic() < deadline:
            time.sleep(0.01)
        assert worker.status == DeviceStatus.LOST and worker.lost_since is not None
        assert worker.stats().losses == 1  # the pictures stopped: then it could not reopen
        assert "no such camera" in worker.stats().last_error
    finally:
        assert worker.stop()
    assert capture.released


def test_a_camera_that_disappears_holds_then_fades_like_any_glove(backend):
    glove, _ = unplugging_camera(20)
    snaps = []
    report = perform(load_puppet(FROG), glove, 3.0, measure=False,
                     on_snapshot=lambda s: snaps.append(s.device))
    assert report.losses == 1 and "live" in snaps
    after = snaps[snaps.index("holding"):]
    assert after[0] == "holding" and "fading" in after and after[-1] == "rest"
    assert "live" not in after  # it never came back


# -- the acceptance on real photos ------------------------------------------------------------
@pytest.mark.shared
def test_track_calibrated_on_palm_and_fist_reads_every_photo_right(backend, photos, capsys):
    labels = json.loads((photos / "labels.json").read_text())
    shots = [str(photos / f"{name}.jpg") for name in labels]
    code = main(["track", "--calibrate", str(photos / "palm.jpg"), str(photos / "fist.jpg"),
                 *shots, "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["calibrated"] and len(out["frames"]) == len(labels)
    for frame, (name, label) in zip(out["frames"], labels.items(), strict=True):
        assert frame["source"].endswith(f"{name}.jpg") and frame["frame"] == 0
        assert frame["handedness"] in ("left", "right") and frame["distance_m"] > 0
        thumb, *fingers = frame["bends"]
        for bend, extended in zip(fingers, label["fingers"], strict=True):
            assert (bend < 0.35) if extended else (bend > 0.65), (name, frame["bends"])
        assert (thumb < 0.35) if label["thumb_spread"] else (thumb > 0.65), (name, thumb)


def palm_and_fist_video(photos: Path, path: Path, seconds_each: float = 1.0, fps: float = 30,
                        pairs: int = 3) -> None:
    cv2 = camera_backend.cv2_module()
    fist, palm = (cv2.resize(cv2.imread(str(photos / f"{n}.jpg")), (300, 300))
                  for n in ("fist", "palm"))
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (300, 300))
    assert writer.isOpened()
    for _ in range(pairs):
        for image in (fist, palm):
            for _ in range(round(seconds_each * fps)):
                writer.write(image)
    writer.release()


@pytest.mark.shared
def test_perform_the_frog_from_a_video_of_palm_and_fist(backend, photos, tmp_path, capsys):
    video = tmp_path / "palm-fist.mp4"
    palm_and_fist_video(photos, video)
    assert main(["perform", str(FROG), "--device", f"camera:{video}", "--seconds", "10",
                 "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["mouth_open_corr"] >= 0.9 and report["mouth_open_max_deg"] > 20
    assert report["pacing"] == "unpaced, simulated time"
    assert 6.0 - 0.1 <= report["simulated_seconds"] <= 6.0 + 0.1  # the video's length
    assert "the video ended after 6.0 s (180 pictures tracked)" in report["ended"]


@pytest.mark.shared
def test_perform_the_frog_from_a_folder_of_palm_and_fist_photos(backend, photos, tmp_path,
                                                               capsys):
    folder = tmp_path / "shots"
    folder.mkdir()
    for i in range(6):
        shutil.copy(photos / ("fist.jpg" if i % 2 == 0 else "palm.jpg"), folder / f"{i}.jpg")
    (folder / "notes.txt").write_text("not a picture: a folder's other files are left alone")
    assert main(["perform", str(FROG), "--device", f"camera:{folder}?fps=1",
                 "--seconds", "10"]) == 0
    out = capsys.readouterr().out
    assert ": 720 frames from" in out  # six pictures, a second each
    assert float(re.search(r"correlation (-?[\d.]+)", out).group(1)) >= 0.9
    assert "stopped early: " in out and "image sequence ended after 6.0 s" in out


@pytest.mark.shared
def test_track_reads_every_frame_of_a_video(backend, photos, tmp_path, capsys):
    video = tmp_path / "clip.mp4"
    palm_and_fist_video(photos, video, seconds_each=0.2, pairs=1)
    assert main(["track", str(video), "--json"]) == 0
    frames = json.loads(capsys.readouterr().out)["frames"]
    assert [f["frame"] for f in frames] == list(range(12))
    assert frames[0]["bends"][2] > 0.8 and frames[-1]["bends"][2] < 0.3  # fist, then palm


# -- bad inputs ------------------------------------------------------------------------------
@pytest.mark.parametrize("make,words", [
    (lambda d: "97", "camera 97: no such camera"),
    (lambda d: str(d / "missing.mp4"), "no such file or folder"),
    (lambda d: str(_write(d / "clip.mp4", b"not a video at all")), "not an image or a video"),
    (lambda d: str(_mkdir(d / "empty")), "no images in this folder"),
    (lambda d: str(_write(d / "notes.txt", b"hello")), "not an image or a video"),
    (lambda d: str(_write(d / "broken.jpg", b"\xff\xd8 not really")), "not an image"),
])
def test_bad_sources_give_one_line_and_exit_2(backend, tmp_path, capsys, make, words):
    source = make(tmp_path)
    assert main(["track", source]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and not captured.out
    assert main(["perform", str(FROG), "--device", f"camera:{source}", "--seconds", "1"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and words in lines[0]


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def _mkdir(path: Path) -> Path:
    path.mkdir()
    return path


@pytest.mark.shared
def test_calibrating_needs_a_hand_in_two_different_photos(backend, photos, tmp_path, capsys):
    blank = tmp_path / "blank.png"
    camera_backend.cv2_module().imwrite(str(blank), coded_image(90))
    palm = str(photos / "palm.jpg")
    assert main(["track", "--calibrate", str(blank), palm, palm]) == 2
    assert "no hand found to calibrate with" in capsys.readouterr().err
    assert main(["track", "--calibrate", palm, palm, palm]) == 2
    assert "the same in both photos" in capsys.readouterr().err
    assert main(["track", str(blank)]) == 0
    assert capsys.readouterr().out.strip().endswith("no hand")


def test_headless_camera_devices_run_on_the_simulated_clock(backend, tmp_path):
    shot = tmp_path / "a.png"
    camera_backend.cv2_module().imwrite(str(shot), coded_image(OPEN))
    device = headless_device(f"camera:{shot}")
    assert isinstance(device, CameraGlove) and not device.paced and device.clock_rate == 120.0


@pytest.mark.shared
def test_the_camera_benchmark_measures_both_models_on_a_followed_hand(backend, photos):
    from app.bench.devices import camera_latency, camera_pictures

    pictures = camera_pictures(6)
    assert pictures[0].shape == (480, 640, 3)
    for model in ("lite", "full"):
        result = camera_latency(model, pictures)
        assert result[f"camera_{model}_hand_found"] == 1.0  # every picture gave bends
        assert 0 < result[f"camera_{model}_p50_ms"] <= result[f"camera_{model}_p99_ms"]
        # the peer, MediaPipe alone on the same pictures, was timed in turn with the glove
        floor = result[f"camera_{model}_floor_p99_ms"]
        assert 0 < result[f"camera_{model}_floor_p50_ms"] <= floor
        assert result[f"camera_{model}_p99_over_floor"] == pytest.approx(
            result[f"camera_{model}_p99_ms"] / floor)
