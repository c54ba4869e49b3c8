"""Export speed as a ratio to real time: a take of the frog from the simulated glove is
re-simulated (bake) and written as GLB, BVH and — when an X server with OpenGL is there —
MP4. A ratio above 1 means faster than real time.

Headline keys: ``mp4_with_bake_x_realtime`` — the take's length over the wall time from
the start of the bake to the finished MP4, as the studio's export runs it: the bake on a
thread of its own, each frame rendered (main view's start look, 4x multisampling) as soon
as it is baked, ffmpeg encoding in its own process (goal: at least 1.5);
``glb_mb_per_minute`` — the GLB's size per minute of take (goal: at most 40).

Where that time goes, per exported frame: ``mp4_bake_ms_per_frame`` (the bake thread's wall
time — four 120 Hz skin ticks a 30 fps frame), ``mp4_render_ms_per_frame`` (drawing, readback
and compositing on the render thread, waiting for the bake left out),
``mp4_encode_ms_per_frame`` (ffmpeg's CPU time); ``mp4_no_msaa_x_realtime`` is the MP4 with
"Smooth edges" off (no multisampling). The parts run at once, so the total is
about the largest of them when the cores are free, their sum when they are not: ``load``
is the 1-minute load average at the start, beside ``cores``.

The bake copies the pipeline bound for the recording (as the studio's export copies the
live view's): ``bind_seconds`` is what binding the frog from scratch costs (the CLI's
export pays it once). OpenGL is started (one offscreen frame) before the MP4s are timed, as
the studio's window has started it before an export: ``mp4_gl_start_seconds`` is what that
first frame took."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

SUMMARY = "export speed (bake, GLB, BVH, MP4) of a 4 s frog take as a ratio to real time"
SECONDS = 4.0
FPS = 30.0
SIZE = (640, 360)


def _frog_take(seconds: float):
    from app.control.performance import ClockedSimulatedGlove, Performance
    from app.model.io.documents import open_document
    from app.takes.take import RecordState, TakeRecording

    puppet = open_document(Path(__file__).resolve().parents[2] / "resources" / "puppets"
                           / "frog.xml")
    perf = Performance(puppet)
    glove = ClockedSimulatedGlove("talk")
    glove.open()
    rec = TakeRecording(perf, countdown=0.0, seconds=seconds)
    while rec.state != RecordState.DONE:
        rec.step(glove.read())
    return puppet, rec.stop()


def _mp4(folder: str, puppet, take, samples: int = 4) -> dict:
    """The studio's MP4 export: bake streamed on a thread, rendered and encoded meanwhile."""
    from app.takes.bake import BakeStream
    from app.widgets.video_export import export_video, start_look

    stream = BakeStream(puppet, take, FPS)
    timings: dict[str, float] = {}
    start = time.perf_counter()
    stream.start()
    export_video(Path(folder) / "frog.mp4", puppet, stream, SIZE,
                 look=start_look(puppet, SIZE[0] / SIZE[1]), samples=samples,
                 timings=timings)
    seconds = time.perf_counter() - start
    stream.join()
    frames = stream.frame_count
    return {"seconds": seconds, "frames": frames,
            "bake_ms_per_frame": 1e3 * stream.seconds / frames,
            "bake_cpu_ms_per_frame": 1e3 * stream.cpu_seconds / frames,
            "render_cpu_ms_per_frame": 1e3 * timings.get("render_cpu", 0.0) / frames,
            "render_ms_per_frame": 1e3 * timings.get("render", 0.0) / frames,
            "encode_ms_per_frame": 1e3 * timings.get("encode", 0.0) / frames,
            "bake_wait_ms_per_frame": 1e3 * timings.get("bake_wait", 0.0) / frames,
            "mb": (Path(folder) / "frog.mp4").stat().st_size / 1e6}


def _gl_start(puppet) -> float:
    """Seconds the process's first offscreen frame takes (Qt's and Mesa's OpenGL start-up,
    the numba helpers loaded): paid before the timed exports, as the studio has paid it when
    its main view first drew."""
    from app.widgets.offscreen_render import OffscreenRenderer

    start = time.perf_counter()
    with OffscreenRenderer(puppet.hull, *SIZE) as renderer:
        renderer.render(puppet.hull.vertices)
    return time.perf_counter() - start


def run(as_json: bool) -> int:
    from app.solver.pipeline import build_pipeline
    from app.takes.bake import bake_take
    from app.takes.export_bvh import export_bvh
    from app.takes.export_glb import export_glb

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    gl_start = None
    puppet, take = _frog_take(SECONDS)
    results: dict[str, dict] = {}
    t = time.perf_counter()
    build_pipeline(puppet)
    bind_seconds = time.perf_counter() - t
    t = time.perf_counter()
    bake = bake_take(puppet, take, FPS)
    results["bake"] = {"seconds": time.perf_counter() - t}
    with tempfile.TemporaryDirectory() as folder:
        for name, write in (("glb", export_glb), ("bvh", export_bvh)):
            t = time.perf_counter()
            out = write(Path(folder) / f"frog.{name}", puppet, bake)
            results[name] = {"seconds": time.perf_counter() - t,
                             "mb": out.stat().st_size / 1e6}
        try:
            gl_start = _gl_start(puppet)
            results["mp4"] = _mp4(folder, puppet, take)
            results["mp4_no_msaa"] = _mp4(folder, puppet, take, samples=0)
        except Exception as error:  # no X server / GL: report, do not fail the others
            results["mp4"] = {"skipped": f"{type(error).__name__}: {error}"}
    for key, r in results.items():
        if "seconds" in r:
            r["ratio_to_real_time"] = SECONDS / r["seconds"] if r["seconds"] > 0 else 0.0
            if key in ("glb", "bvh"):  # written after the bake
                r["with_bake_ratio"] = SECONDS / (results["bake"]["seconds"] + r["seconds"])
    mp4 = results["mp4"]
    for key in ("mp4", "mp4_no_msaa"):
        if "seconds" in results.get(key, {}):  # the bake is inside their time
            results[key]["with_bake_ratio"] = results[key]["ratio_to_real_time"]
    # the file's size per minute of take (the goal: at most 40 MB for the frog)
    glb_mb_per_minute = results["glb"]["mb"] * 60.0 / bake.duration
    out = {"take_seconds": SECONDS, "fps": FPS, "frames": bake.frame_count,
           "size": f"{SIZE[0]}x{SIZE[1]}", "load": load, "cores": os.cpu_count(),
           "glb_mb_per_minute": glb_mb_per_minute,
           "mp4_with_bake_x_realtime": mp4.get("with_bake_ratio"),
           "mp4_bake_ms_per_frame": mp4.get("bake_ms_per_frame"),
           "mp4_render_ms_per_frame": mp4.get("render_ms_per_frame"),
           "mp4_encode_ms_per_frame": mp4.get("encode_ms_per_frame"),
           # CPU time of the bake thread / the render thread: what the load does not stretch
           "mp4_bake_cpu_ms_per_frame": mp4.get("bake_cpu_ms_per_frame"),
           "mp4_render_cpu_ms_per_frame": mp4.get("render_cpu_ms_per_frame"),
           # the same without multisampling (the export's "Smooth edges" off)
           "mp4_no_msaa_x_realtime": results.get("mp4_no_msaa", {}).get("with_bake_ratio"),
           "bind_seconds": bind_seconds, "mp4_gl_start_seconds": gl_start,
           "results": results}
    if as_json:
        print(json.dumps(out))
    else:
        print(f"export of a {SECONDS:g} s frog take at {FPS:g} fps "
              f"({bake.frame_count} frames); ratio > 1 = faster than real time; load "
              f"{load if load is not None else '?'} on {os.cpu_count()} cores")
        for key, r in results.items():
            if "skipped" in r:
                print(f"  {key:5s} skipped ({r['skipped']})")
                continue
            extra = f", {r['with_bake_ratio']:.2f}x with the bake" if "with_bake_ratio" in r \
                else ""
            print(f"  {key:5s} {r['seconds']:7.2f} s  {r['ratio_to_real_time']:6.2f}x real time"
                  f"{extra}")
        print(f"  GLB size {glb_mb_per_minute:.1f} MB per minute of take (goal <= 40)")
        if "with_bake_ratio" in mp4:
            print(f"  MP4 with the bake {mp4['with_bake_ratio']:.2f}x real time (goal >= 1.5); "
                  f"per frame: bake {mp4['bake_ms_per_frame']:.1f} ms, render "
                  f"{mp4['render_ms_per_frame']:.1f} ms, encode "
                  f"{mp4['encode_ms_per_frame']:.1f} ms (at once); CPU: bake "
                  f"{mp4['bake_cpu_ms_per_frame']:.1f} ms, render "
                  f"{mp4['render_cpu_ms_per_frame']:.1f} ms")
        print(f"  binding the frog from scratch: {bind_seconds:.2f} s (the bake copies it)")
        if gl_start is not None:
            print(f"  OpenGL start-up (the process's first frame, before the MP4s): "
                  f"{gl_start:.2f} s")
    return 0
