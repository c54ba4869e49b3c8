"""Glove devices: parser throughput per device and processing latency at 120 Hz."""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

SUMMARY = ("glove parsers (P5, LucidGloves, OSC, MIDI, takes), read→calibrated latency at "
           "120 Hz, camera picture→bends latency (lite and full hand model)")
LATENCY_SECONDS = 2.0
CAMERA_FRAMES = 330  # pictures a run: the first CAMERA_WARMUP are not timed
CAMERA_WARMUP = 30
CAMERA_SIZE = (640, 480)
HAND_PHOTOS = Path(__file__).resolve().parents[3] / "shared" / "hands"


def _rate(fn: Callable[[], int], min_seconds: float = 0.3) -> float:
    """Items per second, repeated until ``min_seconds`` have passed."""
    done = 0
    start = time.perf_counter()
    while True:
        done += fn()
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return done / elapsed


def _p5_reports(n: int) -> list[bytes]:
    from app.devices import p5_protocol as proto

    rng = np.random.default_rng(1)
    out = []
    for _ in range(n):
        leds = tuple(proto.LedReading(int(led), *(int(v) for v in rng.integers(-300, 300, 3)))
                     for led in rng.choice(8, 3, replace=False))
        out.append(proto.build_report(tuple(int(b) for b in rng.integers(0, 64, 5)), 1, leds))
    return out


def throughput() -> dict[str, float]:
    import mido
    from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
    from pythonosc.osc_message_builder import OscMessageBuilder

    from app.devices.lucidgloves import LucidDecoder
    from app.devices.midi import MidiDecoder
    from app.devices.p5 import P5Decoder
    from app.devices.simulated import SimulatedGlove
    from app.devices.takes import decode_take, encode_take
    from app.devices.vmc_osc import OscDecoder

    reports = _p5_reports(2000)
    p5 = P5Decoder()
    alpha = [f"A{i % 4096}B{(i * 7) % 4096}C1200D1300E1400F2048G2048P0IJ\n" for i in range(2000)]
    legacy = [f"{i % 1024}&200&300&400&500&512&512&0&0&1&0&0&0\n" for i in range(2000)]
    lucid = LucidDecoder(4095)
    bundle = OscBundleBuilder(IMMEDIATELY)
    for finger in ("Thumb", "Index", "Middle", "Ring", "Little"):
        for part in ("Proximal", "Intermediate", "Distal"):
            m = OscMessageBuilder("/VMC/Ext/Bone/Pos")
            for v in (f"Right{finger}{part}", 0.0, 0.0, 0.0, 0.0, 0.0, 0.38, 0.92):
                m.add_arg(v)
            bundle.add_content(m.build())
    dgram = bundle.build().dgram
    osc = OscDecoder()
    midi_messages = [mido.Message("control_change", control=16 + i % 5, value=i % 128)
                     for i in range(2000)]
    midi = MidiDecoder()
    sim = SimulatedGlove("wave", paced=False)
    frames = [sim.sample(n, n / 120.0) for n in range(1000)]

    def run_p5() -> int:
        for r in reports:
            p5.decode(r, 0.0)
        return len(reports)

    def run_alpha() -> int:
        for line in alpha:
            lucid.decode(line, 0.0)
        return len(alpha)

    def run_legacy() -> int:
        for line in legacy:
            lucid.decode(line, 0.0)
        return len(legacy)

    def run_osc() -> int:
        for _ in range(200):
            osc.feed(dgram, 0.0)
        return 200

    def run_midi() -> int:
        for m in midi_messages:
            midi.feed(m, 0.0)
        return len(midi_messages)

    def run_takes() -> int:
        decode_take(encode_take(frames))
        return len(frames)

    return {
        "p5_reports_per_s": _rate(run_p5),
        "lucid_alpha_lines_per_s": _rate(run_alpha),
        "lucid_legacy_lines_per_s": _rate(run_legacy),
        "vmc_bundles_per_s": _rate(run_osc),
        "midi_messages_per_s": _rate(run_midi),
        "take_frames_per_s": _rate(run_takes),
    }


def latency(seconds: float = LATENCY_SECONDS) -> dict[str, float]:
    """Simulated glove at 120 Hz → worker thread → hand-over → One Euro → calibration; the
    latency is from the read timestamp to the calibrated frame in the consumer."""
    from app.devices.calibration import Calibrator
    from app.devices.one_euro import GloveFilter
    from app.devices.simulated import SimulatedGlove
    from app.devices.worker import DeviceWorker

    glove = SimulatedGlove("talk", rate=120.0)
    filt, calib = GloveFilter(), Calibrator()
    lat: list[float] = []
    worker = DeviceWorker(glove).start()
    try:
        end = time.monotonic() + seconds
        seen = 0
        while time.monotonic() < end:
            frame = worker.wait_frame(seen, timeout=0.5)
            if frame is None:
                continue
            seen = worker.frame_count
            calib.apply(filt.apply(frame))
            lat.append((time.monotonic() - frame.t) * 1000.0)
    finally:
        worker.stop()
    arr = np.array(lat) if lat else np.array([float("nan")])
    return {"frames": float(len(lat)), "rate_hz": worker.stats().rate_hz,
            "latency_p50_ms": float(np.percentile(arr, 50)),
            "latency_p99_ms": float(np.percentile(arr, 99))}


def camera_pictures(n: int) -> list[np.ndarray]:
    """A webcam's view of a performer: 640×480 pictures, the hand (the shared palm and fist
    photos) drifting a little from picture to picture and opening and closing every half
    second — a hand the tracker follows, as in a live performance."""
    from app.devices.camera_sources import decode_image

    shots = [decode_image(HAND_PHOTOS / f"{name}.jpg") for name in ("palm", "fist")]
    w, h = CAMERA_SIZE
    out = []
    for i in range(n):
        shot = shots[(i // 15) % 2]
        canvas = np.full((h, w, 3), 200, dtype=np.uint8)
        sh, sw = shot.shape[:2]
        x = (w - sw) // 2 + int(40 * np.sin(i / 20.0))
        y = (h - sh) // 2 + int(20 * np.cos(i / 25.0))
        canvas[y:y + sh, x:x + sw] = shot
        out.append(canvas)
    return out


def _floor_tracker(model: str):
    """The peer: MediaPipe's legacy hands alone, as the camera glove configures it, fed the
    very picture the glove's tracker sees (mirrored, RGB, at the tracking size) with that
    preparation left out of the timing — the floor any code on this tracker can reach."""
    from app.devices.camera_backend import HandTracker

    return HandTracker(model, video=True, max_hands=1)


def _floor_picture(picture: np.ndarray) -> np.ndarray:
    from app.devices.camera_backend import TRACKING_WIDTH, cv2_module

    cv2 = cv2_module()
    rgb = cv2.cvtColor(cv2.flip(picture, 1), cv2.COLOR_BGR2RGB)
    h, w = rgb.shape[:2]
    size = (TRACKING_WIDTH, max(1, round(h * TRACKING_WIDTH / w)))
    return np.ascontiguousarray(cv2.resize(rgb, size, interpolation=cv2.INTER_AREA))


def camera_latency(model: str, pictures: list[np.ndarray]) -> dict[str, float]:
    """Picture in hand → GloveFrame out (mirror, colour conversion, MediaPipe in video mode,
    landmarks → bends and pose), per picture, through the camera glove itself; and, picture
    by picture in turn with it so both see the same load, MediaPipe alone on the same
    picture (``camera_{model}_floor_*``): the p99 goal cannot be beaten by more than the
    floor allows, and the ratio says what the glove adds."""
    from app.devices.camera import CameraGlove, CameraOptions
    from app.devices.camera_sources import ImageSequence, Picture

    class Memory(ImageSequence):
        continuous = True  # a video: the tracker follows the hand

        def _take(self, n: int) -> Picture:
            self._next = n + 1
            return Picture(pictures[n], n / self.fps, n, "bench")

        def open(self) -> None:
            self._next = 0

    source = Memory([Path("bench")] * len(pictures), name="bench")
    glove = CameraGlove(CameraOptions(target="bench", model=model, flip=True), paced=False,
                        source=source)
    floor_tracker = _floor_tracker(model)
    floor_pictures = [_floor_picture(p) for p in pictures]
    times, cpu, floor, found = [], [], [], 0
    warmup = min(CAMERA_WARMUP, len(pictures) // 2)
    with glove:
        # the first pictures find the hand (palm detector) and warm MediaPipe's threads and
        # caches (the slowest dozen pictures of a run are all among its first thirty): not a
        # steady cost, as a performer's camera runs long before the show
        for n in range(warmup):
            glove.read(1.0)
            floor_tracker.find(floor_pictures[n])
        n = warmup
        while True:
            start, cpu_start = time.perf_counter(), time.process_time()
            frame = glove.read(1.0)
            if frame is None:
                break
            times.append((time.perf_counter() - start) * 1000.0)
            # CPU time of the whole process (MediaPipe works on threads of its own): what the
            # picture costs here, whatever other programs load the machine with
            cpu.append((time.process_time() - cpu_start) * 1000.0)
            found += bool(frame.valid & frame.valid.BENDS)
            start = time.perf_counter()
            floor_tracker.find(floor_pictures[n])
            floor.append((time.perf_counter() - start) * 1000.0)
            n += 1
    glove.release()
    floor_tracker.close()
    arr, cpu_arr, floor_arr = np.array(times), np.array(cpu), np.array(floor)
    p99, floor_p99 = float(np.percentile(arr, 99)), float(np.percentile(floor_arr, 99))
    return {f"camera_{model}_p50_ms": float(np.percentile(arr, 50)),
            f"camera_{model}_p99_ms": p99,
            f"camera_{model}_cpu_p50_ms": float(np.percentile(cpu_arr, 50)),
            f"camera_{model}_cpu_p99_ms": float(np.percentile(cpu_arr, 99)),
            f"camera_{model}_floor_p50_ms": float(np.percentile(floor_arr, 50)),
            f"camera_{model}_floor_p99_ms": floor_p99,
            f"camera_{model}_p99_over_floor": p99 / floor_p99,
            f"camera_{model}_hand_found": found / max(1, len(times))}


def camera() -> dict[str, float]:
    from app.devices.camera_backend import MISSING, available

    if not available():
        print(f"camera latency skipped: {MISSING}", file=sys.stderr)
        return {}
    if not (HAND_PHOTOS / "palm.jpg").is_file():
        print(f"camera latency skipped: no hand photos in {HAND_PHOTOS}", file=sys.stderr)
        return {}
    pictures = camera_pictures(CAMERA_FRAMES)
    result: dict[str, float] = {}
    for model in ("lite", "full"):
        result.update(camera_latency(model, pictures))
    return result


def run(as_json: bool) -> int:
    result: dict[str, float] = {}
    result.update(throughput())
    result.update(latency())
    result.update(camera())
    if as_json:
        print(json.dumps({k: round(v, 3) for k, v in result.items()}))
    else:
        for key, value in result.items():
            print(f"{key:28s} {value:14.3f}")
    return 0
