"""Export speed as a ratio to real time: a take of the frog from the simulated glove is
re-simulated (bake) and written as GLB, BVH and — when an X server with OpenGL is there —
MP4. A ratio above 1 means faster than real time.

Headline keys: ``mp4_with_bake_x_realtime`` — the take's length over the time to bake it and
render + encode the MP4, as the studio's export does one after the other (goal: at least 1.5);
``glb_mb_per_minute`` — the GLB's size per minute of take (goal: at most 40)."""

from __future__ import annotations

import json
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


def run(as_json: bool) -> int:
    from app.takes.bake import bake_take
    from app.takes.export_bvh import export_bvh
    from app.takes.export_glb import export_glb

    puppet, take = _frog_take(SECONDS)
    results: dict[str, dict] = {}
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
            from app.widgets.video_export import export_video

            t = time.perf_counter()
            export_video(Path(folder) / "frog.mp4", puppet, bake, SIZE)
            results["mp4"] = {"seconds": time.perf_counter() - t}
        except Exception as error:  # no X server / GL: report, do not fail the others
            results["mp4"] = {"skipped": f"{type(error).__name__}: {error}"}
    for key, r in results.items():
        if "seconds" in r:
            r["ratio_to_real_time"] = SECONDS / r["seconds"] if r["seconds"] > 0 else 0.0
            if key != "bake":
                total = results["bake"]["seconds"] + r["seconds"]
                r["with_bake_ratio"] = SECONDS / total
    # the file's size per minute of take (the goal: at most 40 MB for the frog)
    glb_mb_per_minute = results["glb"]["mb"] * 60.0 / bake.duration
    mp4 = results["mp4"]
    out = {"take_seconds": SECONDS, "fps": FPS, "frames": bake.frame_count,
           "size": f"{SIZE[0]}x{SIZE[1]}", "glb_mb_per_minute": glb_mb_per_minute,
           "mp4_with_bake_x_realtime": mp4.get("with_bake_ratio"), "results": results}
    if as_json:
        print(json.dumps(out))
    else:
        print(f"export of a {SECONDS:g} s frog take at {FPS:g} fps "
              f"({bake.frame_count} frames); ratio > 1 = faster than real time")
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
            print(f"  MP4 with the bake {mp4['with_bake_ratio']:.2f}x real time (goal >= 1.5)")
    return 0
