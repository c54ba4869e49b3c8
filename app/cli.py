"""The command line: ``python -m app [open FILE | validate FILE… | info FILE [--json] |
bench NAME | perform PUPPET … | export PUPPET … | track SOURCE… | --screenshot PATH [FILE] |
--version]``.
With no arguments it opens the studio on the frog.

Every command that meets a bad file prints one line ``path:line: what is wrong`` on stderr
and exits 2 — never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from app import __version__
from app.model.errors import PuppetFileError

EXIT_OK = 0
EXIT_BAD_FILE = 2

COMMANDS = ("open", "validate", "info", "bench", "perform", "export", "track")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="puppet-studio",
        description="Rig any 3D puppet model and perform it live with the mouse or a glove.",
        epilog="commands: open FILE | validate FILE... | info FILE [--json] | bench NAME [--json]"
               " | perform PUPPET --device DEVICE --seconds S [--script NAME] [--record TAKE]"
               " [--json] | export PUPPET --take TAKE --out FILE.glb|.bvh|.mp4 [--fps N]"
               " [--size WxH] | track [--calibrate OPEN_IMAGE CLOSED_IMAGE] SOURCE... [--json]",
    )
    parser.add_argument("--version", action="version", version=f"Puppet Studio {__version__}")
    parser.add_argument("--screenshot", metavar="PATH", type=Path,
                        help="open FILE (default: the frog), render it, save the window as PNG")
    parser.add_argument("file", nargs="?", type=Path, help="puppet XML or mesh to open")
    return parser


def _command_parser(command: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=f"puppet-studio {command}")
    if command == "open":
        parser.add_argument("file", type=Path, help="puppet XML or mesh to open")
    elif command == "validate":
        parser.add_argument("files", nargs="+", type=Path, help="puppet XML or mesh files")
    elif command == "info":
        parser.add_argument("file", type=Path, help="puppet XML or mesh")
        parser.add_argument("--json", action="store_true", help="print one JSON object")
    elif command == "bench":
        from app.bench import available

        names = available()
        parser.add_argument("name", choices=sorted(names),
                            help="; ".join(f"{k}: {v}" for k, v in sorted(names.items())))
        parser.add_argument("--json", action="store_true", help="print one JSON object")
    elif command == "export":
        from app.export_cli import add_arguments

        add_arguments(parser)
    elif command == "track":
        from app.devices.camera_track import add_arguments as add_track_arguments

        add_track_arguments(parser)
    elif command == "perform":
        parser.add_argument("file", type=Path, help="puppet XML")
        parser.add_argument("--device", default="simulated",
                            help="simulated[:SCRIPT], take:PATH, p5, lucidgloves:PORT, osc, midi, "
                            "camera[:INDEX|:VIDEO|:IMAGE_DIR]")
        parser.add_argument("--script", help="simulated glove script (talk, open-close, wave, "
                            "idle)")
        parser.add_argument("--seconds", type=float, required=True, help="simulated seconds")
        parser.add_argument("--record", type=Path, help="save the raw glove frames as a take")
        parser.add_argument("--vmc-out", metavar="HOST:PORT",
                            help="also stream every frame over VMC/OSC (UDP) to HOST:PORT")
        parser.add_argument("--json", action="store_true", help="print one JSON object")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        return _dispatch(args)
    except PuppetFileError as error:
        _say_bad(error)
        return EXIT_BAD_FILE


def _dispatch(args: list[str]) -> int:
    if args and args[0] in COMMANDS:
        options = _command_parser(args[0]).parse_args(args[1:])
        if args[0] == "validate":
            return validate(options.files)
        if args[0] == "info":
            return info(options.file, as_json=options.json)
        if args[0] == "bench":
            from app.bench import run

            return run(options.name, as_json=options.json)
        if args[0] == "export":
            from app.export_cli import run as run_export

            return run_export(options)
        if args[0] == "track":
            from app.devices.camera_track import run as run_track

            return run_track(options)
        if args[0] == "perform":
            return perform(options.file, options.device, options.seconds, script=options.script,
                           record=options.record, as_json=options.json,
                           vmc_out=options.vmc_out)
        return _studio(options.file, screenshot=None)
    options = _parser().parse_args(args)
    return _studio(options.file, screenshot=options.screenshot)


def _studio(path: Path | None, screenshot: Path | None) -> int:
    from app.widgets.studio import run_studio  # no path: run_studio opens the sample frog

    return run_studio(path, screenshot=screenshot)


def _say_bad(error: PuppetFileError) -> None:
    print(str(error), file=sys.stderr)


def validate(paths: Sequence[Path]) -> int:
    """Exit 0 when every file is valid, else one line per bad file and exit 2."""
    from app.model.io.documents import validate_document

    bad = 0
    for path in paths:
        try:
            problems = validate_document(path)
        except Exception as exc:  # a loader bug must still give one line, not a traceback
            problems = [PuppetFileError(path, f"cannot be read ({type(exc).__name__}: {exc})")]
        if problems:
            bad += 1
            _say_bad(problems[0])
    return EXIT_BAD_FILE if bad else EXIT_OK


def document_summary(path: Path) -> dict[str, int]:
    """Counts a user asks about first: the keys of ``info --json``."""
    from app.model.io.documents import open_document

    puppet = open_document(path)
    rig = puppet.rig
    return {
        "hull_vertices": 0 if puppet.hull is None else len(puppet.hull.vertices),
        "hull_faces": 0 if puppet.hull is None else len(puppet.hull.faces),
        "inner_points": 0 if puppet.inner_layer is None else len(puppet.inner_layer.points),
        "bones": len(rig.bones),
        "boxes": len(rig.boxes),
        "connections": len(rig.connections),
        "links": len(rig.links),
        "fingers": sum(1 for f in puppet.fingers if f.active and f.related_conn != -1),
    }


def info(path: Path, as_json: bool = False) -> int:
    try:
        summary = document_summary(path)
    except PuppetFileError as error:
        _say_bad(error)
        return EXIT_BAD_FILE
    except Exception as exc:  # a loader bug must still give one line, not a traceback
        _say_bad(PuppetFileError(path, f"cannot be read ({type(exc).__name__}: {exc})"))
        return EXIT_BAD_FILE
    if as_json:
        print(json.dumps({"file": str(path), **summary}))
    else:
        print(path)
        for key, value in summary.items():
            print(f"  {key.replace('_', ' ')}: {value}")
    return EXIT_OK


def _vmc_sender(target: str, puppet):
    """A VMC/OSC sender for ``HOST:PORT`` (ValueError with a sentence when it is not one)."""
    from app.devices.vmc_out import VmcSender, part_names_for

    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError("give the receiver as HOST:PORT, e.g. 127.0.0.1:39540")
    return VmcSender(host, int(port), part_names_for(puppet.rig))


def perform(path: Path, device_spec: str, seconds: float, script: str | None = None,
            record: Path | None = None, as_json: bool = False, vmc_out: str | None = None) -> int:
    """Headless performance: the studio's frame pipeline without a window (app.control)."""
    from app.control.performance import Performance, headless_device
    from app.control.performance import perform as run_perform
    from app.devices.base import DeviceError
    from app.model.io.documents import open_document

    if seconds <= 0:
        print(f"{path}: --seconds must be positive", file=sys.stderr)
        return EXIT_BAD_FILE
    try:
        puppet = open_document(path)
        performance = Performance(puppet)
    except PuppetFileError as error:
        _say_bad(error)
        return EXIT_BAD_FILE
    except ValueError as error:  # no hull / inner layer / bad skin parameters
        _say_bad(PuppetFileError(path, f"cannot be performed: {error}"))
        return EXIT_BAD_FILE
    try:
        device = headless_device(device_spec, script)
        device.open()  # fail early and clearly on a bad device or take
    except DeviceError as error:
        print(f"{device_spec}: {error}", file=sys.stderr)
        return EXIT_BAD_FILE
    try:
        sender = None if vmc_out is None else _vmc_sender(vmc_out, puppet)
    except ValueError as error:
        print(f"--vmc-out {vmc_out}: {error}", file=sys.stderr)
        return EXIT_BAD_FILE
    try:
        report = run_perform(puppet, device, seconds, record=record, performance=performance,
                             on_snapshot=None if sender is None else sender.send_snapshot)
    finally:
        if sender is not None:
            sender.close()
    if as_json:
        print(json.dumps({"file": str(path), **report.to_json()}))
    else:
        print(f"{path}: {report.frames} frames from {report.device} ({report.pacing})")
        print(f"  latency p50 {report.latency_p50_ms:.2f} ms, p99 {report.latency_p99_ms:.2f} ms")
        print(f"  mouth opening follows the hand: correlation {report.mouth_open_corr:.3f}, "
              f"widest {report.mouth_open_max_deg:.1f}°")
        print(f"  lip crossings: {report.lip_crossings}")
        if report.ended:
            print(f"  stopped early: {report.ended}")
        if report.record:
            print(f"  take saved: {report.record}")
    return EXIT_OK
