"""The command line: ``python -m app [open FILE | validate FILE… | info FILE [--json] |
bench NAME | perform PUPPET … | export PUPPET … | track SOURCE… | --screenshot PATH [FILE] |
--version]`` (``--help`` lists every option of every command).
With no arguments it opens the studio on the frog.

Exit codes, never a traceback: 0 done; 2 a mistake the user can fix — a bad file, option or
device, a missing display — with one line ``path:line: what is wrong`` on stderr; 1 a bug in
the studio itself, one line saying what was raised where and that it should be reported
(``--debug`` or ``PUPPET_STUDIO_DEBUG=1`` prints the traceback too).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import textwrap
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from app import __version__
from app.model.errors import PuppetFileError

EXIT_OK = 0
EXIT_INTERNAL = 1  # a bug in the studio (the last-resort handler in main)
EXIT_BAD_FILE = 2  # a bad file, option or device: the user can fix it
EXIT_INTERRUPTED = 130
DEBUG_ENV = "PUPPET_STUDIO_DEBUG"
DEFAULT_DEVICE = "simulated"
MAX_ECHO = 160  # characters of an exception's text echoed in the internal-error line
MAX_SECONDS = 24 * 3600.0

COMMANDS = ("open", "validate", "info", "bench", "perform", "export", "track")


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``puppet-studio perform: the following arguments are
    required: --seconds (see puppet-studio perform --help)`` and exit 2 — not the usage block
    followed by the error."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_FILE, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _add_debug(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--debug", action="store_true",
                        help=f"show the Python traceback of an internal error (also: "
                             f"{DEBUG_ENV}=1)")


def _parser(with_commands: bool = False) -> argparse.ArgumentParser:
    """The top level. ``with_commands`` (for --help only: building every command's options
    imports the benchmarks): the epilog gives every command with all its options, made from
    the command parsers themselves so it cannot fall behind them."""
    epilog = None
    if with_commands:
        usages = []
        for command in COMMANDS:
            usage = " ".join(_command_parser(command).format_usage().split())
            usages.append(textwrap.fill(usage.removeprefix("usage: "), width=96,
                                        initial_indent="  ", subsequent_indent=" " * 8,
                                        break_on_hyphens=False))
        epilog = ("commands (puppet-studio COMMAND --help says what each option means):\n"
                  + "\n".join(usages)
                  + f"\n\nA bad file or option: one line on stderr, exit {EXIT_BAD_FILE}. A bug in "
                    f"the studio: one line saying so, exit {EXIT_INTERNAL}.")
    parser = _Parser(
        prog="puppet-studio",
        description="Rig any 3D puppet model and perform it live with the mouse or a glove. "
                    "With no arguments: the studio on the frog.",
        epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"Puppet Studio {__version__}")
    parser.add_argument("--screenshot", metavar="PATH", type=Path,
                        help="open FILE (default: the frog), render it, save the window as PNG")
    _add_debug(parser)
    parser.add_argument("file", nargs="?", type=Path, help="puppet XML or mesh to open")
    return parser


def _command_parser(command: str) -> argparse.ArgumentParser:
    parser = _Parser(prog=f"puppet-studio {command}")
    if command == "open":
        parser.add_argument("file", type=Path, metavar="FILE", help="puppet XML or mesh to open")
    elif command == "validate":
        parser.add_argument("files", nargs="+", type=Path, metavar="FILE",
                            help="puppet XML or mesh files")
    elif command == "info":
        parser.add_argument("file", type=Path, metavar="FILE", help="puppet XML or mesh")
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
        parser.add_argument("file", type=Path, metavar="PUPPET", help="puppet XML")
        parser.add_argument("--device", default=DEFAULT_DEVICE,
                            help="simulated[:SCRIPT], take:PATH, p5, lucidgloves:PORT, "
                                 "osc[:PORT], midi[:PORT NAME], camera[:INDEX|:VIDEO|:IMAGE_DIR] "
                                 f"(default {DEFAULT_DEVICE})")
        parser.add_argument("--script", metavar="NAME",
                            help="simulated glove script (talk, open-close, wave, idle)")
        parser.add_argument("--seconds", type=float, required=True, metavar="S",
                            help="simulated seconds")
        parser.add_argument("--record", type=Path, metavar="TAKE",
                            help="save the raw glove frames as a take")
        parser.add_argument("--vmc-out", metavar="HOST:PORT",
                            help="also stream every frame over VMC/OSC (UDP) to HOST:PORT")
        parser.add_argument("--json", action="store_true", help="print one JSON object")
    _add_debug(parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; the exit code. Whatever goes wrong ends in one line on stderr: a bad
    file, option or device exits 2, a bug in the studio exits 1 (``--debug`` or
    ``PUPPET_STUDIO_DEBUG=1`` adds the traceback)."""
    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args or os.environ.get(DEBUG_ENV, "") not in ("", "0")
    from app.widgets.virtual_display import NoDisplayError  # no Qt in there

    try:
        return _dispatch(args)
    except PuppetFileError as error:
        _say_bad(error)
        return EXIT_BAD_FILE
    except NoDisplayError as error:
        print(f"puppet-studio: {error}", file=sys.stderr)
        return EXIT_BAD_FILE
    except KeyboardInterrupt:
        print("puppet-studio: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # `puppet-studio info … | head`: the reader left, nothing to say
        with open(os.devnull, "w") as sink:
            os.dup2(sink.fileno(), sys.stdout.fileno())
        return EXIT_INTERNAL
    except OSError as error:
        if debug:
            traceback.print_exc()
        if error.filename is None:
            print(internal_error_line(error), file=sys.stderr)
            return EXIT_INTERNAL
        # the machine said no (a full disk, a permission, a vanished folder): not a bug
        name = " ".join(str(error.filename).split())[:MAX_ECHO]
        print(f"{name}: {error.strerror or error}", file=sys.stderr)
        return EXIT_BAD_FILE
    except Exception as error:  # the last resort: a bug never shows as a traceback
        if debug:
            traceback.print_exc()
        print(internal_error_line(error), file=sys.stderr)
        return EXIT_INTERNAL


def internal_error_line(error: BaseException) -> str:
    """One line for a bug: what was raised, where in the studio's code, and what to do."""
    where = ""
    package = Path(__file__).resolve().parent
    for frame in reversed(traceback.extract_tb(error.__traceback__)):
        path = Path(frame.filename).resolve()
        if path.is_relative_to(package):
            where = f" at {path.relative_to(package.parent)}:{frame.lineno} in {frame.name}"
            break
    text = " ".join(str(error).split())
    if len(text) > MAX_ECHO:
        text = text[:MAX_ECHO] + "…"
    what = type(error).__name__ + (f": {text}" if text else "")
    return (f"puppet-studio: internal error ({what}{where}); this is a bug in Puppet Studio, "
            f"please report it on its issue tracker with the command you ran and this line "
            f"(--debug or {DEBUG_ENV}=1 shows the traceback)")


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
        if not options.file.exists():
            print(f"{options.file}: no such file", file=sys.stderr)
            return EXIT_BAD_FILE
        return _studio(options.file, screenshot=None)
    if args and not args[0].startswith("-") and not Path(args[0]).exists():
        import difflib

        near = difflib.get_close_matches(args[0], COMMANDS, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else " (see puppet-studio --help)"
        print(f"puppet-studio: {args[0][:200]!r} is neither a command "
              f"({', '.join(COMMANDS)}) nor a file{hint}", file=sys.stderr)
        return EXIT_BAD_FILE
    wants_help = any(a in ("-h", "--help") for a in args)
    options = _parser(with_commands=wants_help).parse_args(args)
    if options.file is not None and not options.file.exists():
        print(f"{options.file}: no such file", file=sys.stderr)
        return EXIT_BAD_FILE
    if options.screenshot is not None:
        problem = _output_problem(options.screenshot, "the screenshot")
        if problem:
            print(problem, file=sys.stderr)
            return EXIT_BAD_FILE
    return _studio(options.file, screenshot=options.screenshot)


def _output_problem(path: Path, what: str) -> str | None:
    """Why ``path`` cannot be written (one line), checked before any work is done."""
    if path.is_dir():
        return f"{path}: is a folder; give a file name for {what}"
    if not path.parent.is_dir():
        return f"{path}: cannot write {what}: the folder {path.parent} does not exist"
    if not os.access(path.parent, os.W_OK):
        return f"{path}: cannot write {what}: the folder {path.parent} is not writable"
    return None


def _studio(path: Path | None, screenshot: Path | None) -> int:
    from app.widgets.virtual_display import prepare_display

    # before Qt exists: without a screen the private Xvfb, without Qt's X11 libraries one
    # line naming them (NoDisplayError), never Qt's seven-line abort
    prepare_display()
    from app.widgets.studio import run_studio  # no path: run_studio opens the sample frog

    return run_studio(path, screenshot=screenshot)


def _say_bad(error: PuppetFileError) -> None:
    print(str(error), file=sys.stderr)


def say_load_warnings(puppet: object) -> None:
    """What the loader changed to open the file (an old skin value clamped), one line each
    on stderr: the puppet opened, but the user should know."""
    for line in getattr(puppet, "load_warnings", ()):
        print(f"warning: {line}", file=sys.stderr)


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
    say_load_warnings(puppet)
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


def unperformable(puppet) -> str | None:
    """Why no finger of the glove can move ``puppet`` (None when one can): what a user must
    add, for ``perform`` and ``export`` to refuse it instead of reporting a still puppet."""
    from app.control.hand_in_puppet import finger_drives

    rig = puppet.rig
    if finger_drives(puppet):
        return None
    if not rig.connections:
        return ("nothing is rigged (no connection of bones); rig it and connect a finger to "
                "a part in the studio first")
    if not any(f.active and f.related_conn >= 0 and f.related_link >= 0 for f in puppet.fingers):
        return ("no finger is connected to a part (FINGER01..05 name no connection and "
                "link); connect one in the studio's Fingers dock")
    return "the fingers name connections the rig does not have; connect them again"


def _vmc_target(target: str) -> tuple[str, int]:
    """``HOST:PORT`` → (host, port), the host resolved (ValueError with a sentence)."""
    import socket

    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError("give the receiver as HOST:PORT, e.g. 127.0.0.1:39540")
    if not 0 < int(port) < 65536:
        raise ValueError(f"port {port} is not a UDP port (1..65535)")
    try:
        socket.getaddrinfo(host.strip("[]"), int(port), type=socket.SOCK_DGRAM)
    except (OSError, UnicodeError) as error:
        raise ValueError(f"cannot resolve the host {host[:80]!r} "
                         f"({getattr(error, 'strerror', None) or error})") from None
    return host.strip("[]"), int(port)


def _vmc_sender(target: tuple[str, int], puppet):
    """The sender ``perform --vmc-out`` streams through: every part by name, and the humanoid
    bones of the suggested map (the jaw drives "Jaw", a head "Head") as ``/VMC/Ext/Bone/Pos``
    with local poses, as the studio sends for a puppet nobody has mapped."""
    from app.devices.vmc_out import VmcSender, part_names_for, rig_geometry, suggested_bone_map

    names = part_names_for(puppet.rig)
    parents, heads = rig_geometry(puppet.rig)
    return VmcSender(target[0], target[1], names, humanoid=suggested_bone_map(names),
                     parents=parents, heads=heads)


def perform(path: Path, device_spec: str, seconds: float, script: str | None = None,
            record: Path | None = None, as_json: bool = False, vmc_out: str | None = None) -> int:
    """Headless performance: the studio's frame pipeline without a window (app.control).
    Every argument (the record file's folder, the VMC target, the device) is checked before
    the puppet is loaded, which takes seconds; a puppet no finger moves and a device that
    sent nothing are refused with one line and exit 2."""
    if not (math.isfinite(seconds) and 0 < seconds <= MAX_SECONDS):
        print(f"{path}: --seconds {seconds:g}: must be above 0 and at most {MAX_SECONDS:g}",
              file=sys.stderr)
        return EXIT_BAD_FILE
    if record is not None:
        problem = _output_problem(record, "the take")
        if problem:
            print(f"--record {problem}", file=sys.stderr)
            return EXIT_BAD_FILE
    target = None
    if vmc_out is not None:
        try:
            target = _vmc_target(vmc_out)
        except ValueError as error:
            print(f"--vmc-out {vmc_out[:80]}: {error}", file=sys.stderr)
            return EXIT_BAD_FILE
    # the pipeline's imports take seconds (numba, scipy): after the checks that need none
    from app.control.performance import Performance
    from app.control.performance import perform as run_perform
    from app.devices.base import DeviceError
    from app.model.io.documents import open_document
    from app.takes.headless import headless_device

    try:
        device = headless_device(device_spec, script)
        device.open()  # fail early and clearly on a bad device or take
    except DeviceError as error:
        print(f"{device_spec[:200]}: {error}", file=sys.stderr)
        return EXIT_BAD_FILE
    try:
        puppet = open_document(path)
        say_load_warnings(puppet)
        why = unperformable(puppet)
        if why is not None:
            raise PuppetFileError(path, f"cannot be performed: {why}")
        performance = Performance(puppet)
    except ValueError as error:  # no hull / inner layer / bad skin parameters
        device.close()
        _say_bad(PuppetFileError(path, f"cannot be performed: {error}"))
        return EXIT_BAD_FILE
    except BaseException:
        device.close()
        raise
    sender = None if target is None else _vmc_sender(target, puppet)
    try:
        report = run_perform(puppet, device, seconds, record=record, performance=performance,
                             on_snapshot=None if sender is None else sender.send_snapshot)
    finally:
        if sender is not None:
            sender.close()
    if report.frames == report.held_frames:
        # the device never sent a sample: a performance of the rest pose is no result
        print(f"{report.device or device_spec}: no frames from {report.device or device_spec} "
              f"in {seconds:g} s", file=sys.stderr)
        return EXIT_BAD_FILE
    if as_json:
        print(json.dumps({"file": str(path), **report.to_json()}))
    else:
        print(f"{path}: {report.frames} frames from {report.device} ({report.pacing})")
        print(f"  latency p50 {report.latency_p50_ms:.2f} ms, p99 {report.latency_p99_ms:.2f} ms")
        print(f"  mouth opening follows the hand: correlation {report.mouth_open_corr:.3f}, "
              f"widest {report.mouth_open_max_deg:.1f}°")
        print(f"  lip crossings: {report.lip_crossings} checked frames "
              f"(at most {report.lip_intersections_max} triangle pairs through each other)")
        print(f"  skin folds: at most {report.self_intersections_max} crossing triangle pairs "
              f"({report.self_intersections_rest} at rest)")
        if report.skin_recoveries:
            print(f"  skin put back to its last good state {report.skin_recoveries} times")
        if report.ended:
            print(f"  stopped early: {report.ended}")
        if report.record:
            print(f"  take saved: {report.record}")
    return EXIT_OK
