"""``python -m app export PUPPET --take TAKE --out FILE.glb|FILE.bvh|FILE.mp4|DIR.png
[--fps N] [--size WxH]``: re-simulate a take and write it. Progress goes to stderr; bad input
(a damaged puppet or take, an unknown format, a bad size) is one line and exit 2. A video
has the main view's start look, as the studio's export when the view was not turned, and is
rendered while the take is re-simulated."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from app.model.errors import PuppetFileError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
FORMATS = (".glb", ".bvh", ".mp4", ".png")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", type=Path, metavar="PUPPET", help="puppet XML")
    parser.add_argument("--take", required=True,
                        help="a take file (.pstake, or a .take from perform --record) or the "
                             "name of a take in PUPPET.takes/")
    parser.add_argument("--out", required=True, type=Path, metavar="FILE",
                        help="FILE.glb | FILE.bvh | FILE.mp4 | NAME.png (PNG sequence folder)")
    parser.add_argument("--fps", type=float, default=30.0, metavar="N",
                        help="frames per second (30)")
    parser.add_argument("--size", default="640x360", metavar="WxH", help="video size WxH (640x360)")
    parser.add_argument("--samples", type=int, default=4, choices=(0, 4),
                        help="video: 4 smooths edges by multisampling as the main view does "
                             "(default); 0 renders ~3x faster on a software renderer")


class _StderrProgress:
    """``stage: NN%`` lines on stderr, one per 10 % step (no flood on long takes)."""

    def __init__(self, stage: str) -> None:
        self.stage, self.last = stage, -1

    def __call__(self, done: int, total: int) -> bool:
        pct = int(100 * done / max(1, total)) // 10 * 10
        if pct != self.last:
            self.last = pct
            print(f"{self.stage}: {pct}%", file=sys.stderr, flush=True)
        return False


def resolve_take(puppet_path: Path, take: str) -> Path:
    path = Path(take)
    if path.exists():
        return path
    from app.takes.take import TakeLibrary

    library = TakeLibrary(puppet_path)
    try:
        candidate = library.path(take)
    except ValueError:
        candidate = path
    if candidate.exists():
        return candidate
    known = ", ".join(library.names()) or "none"
    raise PuppetFileError(take, f"no such take file, and no take of that name next to the "
                                f"puppet (takes there: {known})")


def run(options: argparse.Namespace) -> int:
    from app.model.io.documents import open_document
    from app.takes.bake import bake_take
    from app.takes.export_video import parse_size
    from app.takes.take import read_any_take

    out: Path = options.out
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        return _bad(f"{out}: unknown export format {out.suffix or '(none)'}; use "
                    + ", ".join(FORMATS))
    if not options.fps > 0 or options.fps > 1000:
        return _bad(f"--fps {options.fps}: must be above 0 and at most 1000")
    try:
        size = parse_size(options.size)
    except ValueError as error:
        return _bad(f"--size: {error}")
    if suffix == ".mp4" and (size[0] % 2 or size[1] % 2):
        return _bad(f"--size {options.size}: MP4 needs an even width and height")
    if not out.parent.is_dir():
        return _bad(f"{out}: the folder {out.parent} does not exist")
    if suffix in (".mp4", ".png"):
        from app.widgets.virtual_display import NoDisplayError, prepare_display

        try:  # before the bake: a missing display or Xvfb is known in a moment
            prepare_display()
        except NoDisplayError as error:
            return _bad(f"{out}: cannot render: {error}")
    try:
        puppet = open_document(options.file)
        take_path = resolve_take(options.file, options.take)
        take = read_any_take(take_path)
    except PuppetFileError as error:
        return _bad(str(error))
    from app.cli import say_load_warnings, unperformable

    say_load_warnings(puppet)
    why = unperformable(puppet)
    if why is not None:  # a still puppet exported from a take is no export
        return _bad(f"{options.file}: cannot export a take: {why}")
    if take.ticks == 0:
        return _bad(f"{take_path}: the take has no frames")
    start = time.perf_counter()
    simulating = _StderrProgress("simulating")
    try:
        progress = _StderrProgress(f"writing {out.name}")
        if suffix in (".mp4", ".png"):
            bake = _video(out, puppet, take, options, size, simulating, progress)
        else:
            bake = bake_take(puppet, take, options.fps, progress=simulating)
        if suffix == ".glb":
            from app.takes.export_glb import export_glb

            export_glb(out, puppet, bake, progress)
        elif suffix == ".bvh":
            from app.takes.export_bvh import export_bvh

            export_bvh(out, puppet, bake, progress)
    except PuppetFileError as error:  # the file's own one line, nothing written
        return _bad(str(error))
    except ValueError as error:
        return _bad(f"{options.file}: cannot export: {error}")
    except OSError as error:
        print(f"{out}: cannot write ({error.strerror or error})", file=sys.stderr)
        return EXIT_FAILED
    except RuntimeError as error:  # GL trouble (GLSetupError): no X server with OpenGL
        print(f"{out}: cannot render: {error}", file=sys.stderr)
        return EXIT_FAILED
    wall = time.perf_counter() - start
    print(f"{out}: {bake.frame_count} frames at {bake.fps:g} fps ({bake.duration:.2f} s) in "
          f"{wall:.1f} s ({bake.duration / wall if wall > 0 else 0:.2f}x real time)",
          file=sys.stderr)
    return EXIT_OK


def _video(out: Path, puppet, take, options: argparse.Namespace, size: tuple[int, int],
           simulating: _StderrProgress, progress: _StderrProgress):
    """The studio's video export: the main view's look when it has just opened the puppet
    (its start camera, the floor), each frame rendered and encoded as soon as the bake —
    on a thread of its own — has it (the camera need not wait for the whole take)."""
    import threading

    from app.takes.bake import BakeStream
    from app.widgets.video_export import export_video, start_look

    stop = threading.Event()  # the video failed: the bake stops at its next tick

    def simulate(done: int, total: int) -> bool:
        simulating(done, total)
        return stop.is_set()

    stream = BakeStream(puppet, take, options.fps).start(simulate)
    try:
        export_video(out, puppet, stream, size, progress,
                     look=start_look(puppet, size[0] / size[1]), samples=options.samples)
    except BaseException:
        stop.set()
        raise
    finally:
        stream.join()
    return stream


def _bad(message: str) -> int:
    print(message, file=sys.stderr)
    return EXIT_BAD_INPUT
