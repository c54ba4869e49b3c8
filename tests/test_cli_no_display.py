"""The real command line, run as a user runs it on a machine without a screen (no DISPLAY):
every window command starts the private Xvfb and works, or says in one line what is missing;
every mistake is one line on stderr and exit 2, never a traceback (issue 10).

Each check is a subprocess of ``python -m app`` with DISPLAY and WAYLAND_DISPLAY removed;
outputs go to tmp_path. Puppet loads are slow, so checks that share one are grouped."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import PUPPETS, REPO

from app.cli import COMMANDS

FROG = PUPPETS / "frog.xml"
NEEDS_XVFB = pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")
PROGRESS = re.compile(r"[\w .-]+: \d+%")
QT_ABORT = ("qt.qpa", "could not connect to display", "xcb", "Aborted")


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM", "PUPPET_STUDIO_DEBUG")}
    env.update(extra)
    return env


def run_cli(*args: str | Path, timeout: float = 300, **env: str
            ) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "app", *map(str, args)], cwd=REPO,
                          env=_env(**env), capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def one_line(result: subprocess.CompletedProcess[str], code: int = 2) -> str:
    """The single stderr line of a command that exits ``code`` (export's progress lines,
    ``simulating: 10%``, are not messages and are left out)."""
    lines = [line for line in result.stderr.strip().splitlines()
             if not PROGRESS.fullmatch(line)]
    assert result.returncode == code, (result.returncode, result.stderr)
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def take(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 0.3 s raw take of the simulated glove (what ``perform --record`` writes)."""
    from app.control.performance import ClockedSimulatedGlove
    from app.devices.takes import write_take

    glove = ClockedSimulatedGlove("talk")
    glove.open()
    frames = [glove.read() for _ in range(36)]
    glove.close()
    return write_take(tmp_path_factory.mktemp("take") / "talk.take", frames, glove.info)


def _path_without(*tools: str, fakes: dict[str, str] | None = None,
                  folder: Path) -> str:
    """A PATH with only ``fakes`` (name → shell script) and none of ``tools``."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, script in (fakes or {}).items():
        tool = folder / name
        tool.write_text("#!/bin/sh\n" + script, encoding="utf-8")
        tool.chmod(0o755)
    assert all(shutil.which(tool, path=str(folder)) is None for tool in tools)
    return str(folder)


# -- window commands without a display -----------------------------------------------------------
@NEEDS_XVFB
def test_a_screenshot_without_a_display_starts_xvfb_and_draws_the_frog(tmp_path: Path) -> None:
    shot = tmp_path / "studio.png"
    result = run_cli("--screenshot", shot, FROG)
    assert result.returncode == 0, result.stderr
    assert not any(word in result.stderr for word in QT_ABORT), result.stderr
    from PIL import Image

    with Image.open(shot) as image:
        assert image.size == (1600, 1000)
        colours = image.convert("RGB").resize((64, 40)).getcolors(64 * 40)
    assert colours is not None and len(colours) > 50  # a drawn studio, not a blank grab


def _children(pid: int) -> list[int]:
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        text = (task / "children").read_text()
        found += [int(p) for p in text.split()]
    return found


def _display_of(xvfb: int) -> str | None:
    """The display number a running X server listens on, from its sockets' inodes."""
    inodes = set()
    for fd in Path(f"/proc/{xvfb}/fd").iterdir():
        target = os.readlink(fd) if fd.is_symlink() else ""
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    for line in Path("/proc/net/unix").read_text().splitlines()[1:]:
        parts = line.split()
        if len(parts) >= 8 and parts[6] in inodes:
            match = re.search(r"/tmp/\.X11-unix/X(\d+)$", parts[7])
            if match:
                return f":{match.group(1)}"
    return None


@NEEDS_XVFB
@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux /proc")
@pytest.mark.parametrize("args", [(), ("open", str(FROG))], ids=["no-args", "open-FILE"])
def test_the_studio_window_opens_on_a_private_xvfb_and_takes_it_along(args) -> None:
    studio = subprocess.Popen([sys.executable, "-m", "app", *args], cwd=REPO, env=_env(),
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    xvfb = None
    try:
        window = ""
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and studio.poll() is None:
            time.sleep(0.5)
            servers = [p for p in _children(studio.pid)
                       if Path(f"/proc/{p}/comm").read_text().strip() == "Xvfb"]
            if not servers:
                continue
            xvfb = servers[0]
            display = _display_of(xvfb)
            if display is None or shutil.which("xwininfo") is None:
                continue
            tree = subprocess.run(["xwininfo", "-root", "-tree", "-display", display],
                                  capture_output=True, text=True, timeout=30).stdout
            if "Puppet Studio" in tree:
                window = tree
                break
        assert studio.poll() is None, studio.communicate()[1]
        assert xvfb is not None, "no private Xvfb was started"
        if shutil.which("xwininfo") is not None:
            assert "Puppet Studio" in window, "the studio window did not appear"
    finally:
        studio.send_signal(signal.SIGKILL)  # even a kill takes the private server along
        _, err = studio.communicate(timeout=30)
    assert not any(word in err for word in QT_ABORT), err
    if xvfb is not None:
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and Path(f"/proc/{xvfb}").exists() and \
                "zombie" not in Path(f"/proc/{xvfb}/status").read_text():
            time.sleep(0.1)
        assert not Path(f"/proc/{xvfb}").exists() or \
            "zombie" in Path(f"/proc/{xvfb}/status").read_text()


@NEEDS_XVFB
def test_mp4_and_png_export_without_a_display_render_on_the_private_xvfb(
        take: Path, tmp_path: Path) -> None:
    video = tmp_path / "talk.mp4"
    result = run_cli("export", FROG, "--take", take, "--out", video, "--fps", "10",
                     "--size", "160x90")
    assert result.returncode == 0, result.stderr
    assert video.stat().st_size > 1000
    frames = tmp_path / "frames.png"
    result = run_cli("export", FROG, "--take", take, "--out", frames, "--fps", "10",
                     "--size", "160x90")
    assert result.returncode == 0, result.stderr
    assert not any(word in result.stderr for word in QT_ABORT), result.stderr
    assert len(list(tmp_path.rglob("*.png"))) >= 3


def test_without_xvfb_every_window_command_says_what_to_install(take: Path,
                                                                tmp_path: Path) -> None:
    path = _path_without("Xvfb", "xvfb-run", folder=tmp_path / "bin")
    for args in ((), ("open", FROG), ("--screenshot", tmp_path / "s.png"),
                 ("export", FROG, "--take", take, "--out", tmp_path / "x.mp4")):
        line = one_line(run_cli(*args, PATH=path))
        assert "Xvfb" in line and "apt-get install xvfb" in line, (args, line)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bin"]  # nothing written


def test_without_the_xcb_libraries_the_line_names_them_and_their_packages(
        tmp_path: Path) -> None:
    # a stand-in ldd reports what a machine without libxcb-cursor0 reports
    path = _path_without(fakes={"ldd": 'echo "\tlibxcb-cursor.so.0 => not found"\n'
                                       'echo "\tlibc.so.6 => /lib/libc.so.6 (0x1)"\n'},
                         folder=tmp_path / "bin")
    for args in ((), ("--screenshot", tmp_path / "s.png")):
        line = one_line(run_cli(*args, PATH=path))
        assert "libxcb-cursor.so.0" in line and "apt-get install libxcb-cursor0" in line
    assert not (tmp_path / "s.png").exists()


# -- every mistake: one line, exit 2 ------------------------------------------------------------
def test_arguments_are_checked_before_anything_is_loaded(tmp_path: Path) -> None:
    """A puppet that does not exist is never reached: each bad argument is named first."""
    missing = tmp_path / "not-loaded.xml"
    cases = {
        ("--record", "/missing-dir/x.take"): "/missing-dir",
        ("--device", "bogus"): "unknown device",
        ("--vmc-out", "nowhere"): "HOST:PORT",
        ("--vmc-out", "127.0.0.1:99999"): "not a UDP port",
        ("--device", "simulated", "--script", "dance"): "dance",
    }
    for extra, words in cases.items():
        line = one_line(run_cli("perform", missing, "--seconds", "1", *extra))
        assert words in line and "not-loaded" not in line, (extra, line)
    line = one_line(run_cli("perform", FROG))
    assert "--seconds" in line and "--help" in line
    line = one_line(run_cli("frobnicate"))
    assert "neither a command" in line and "frobnicate" in line
    line = one_line(run_cli("perfom", FROG, "--seconds", "1"))
    assert "neither a command" in line and "did you mean 'perform'" in line
    line = one_line(run_cli("--screenshot", "/missing-dir/s.png"))
    assert "/missing-dir" in line
    line = one_line(run_cli("open", tmp_path / "nowhere.xml"))
    assert "nowhere.xml" in line and "no such file" in line
    assert list(tmp_path.iterdir()) == []


def test_an_euler_skin_at_spring_constant_7_performs_and_exports(take: Path,
                                                                  tmp_path: Path) -> None:
    """Once NaN at frame 15 and a scipy traceback; the explicit solvers now cut their timestep
    into stable pieces (issue 13), so the dock's values simply work."""
    puppet = tmp_path / "frog.xml"
    text = FROG.read_text(encoding="utf-8")
    text, solvers = re.subn(r'SOLVER="\w+"', 'SOLVER="euler"', text)
    text, springs = re.subn(r'SPRINGCONSTANT="[^"]*"', 'SPRINGCONSTANT="7"', text)
    assert solvers == springs == 1
    puppet.write_text(text, encoding="utf-8")
    shutil.copy(PUPPETS / "frog.obj", tmp_path / "frog.obj")
    result = run_cli("perform", puppet, "--seconds", "1", "--json", "--record",
                     tmp_path / "x.take")
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr
    report = json.loads(result.stdout)
    for key in ("mouth_open_corr", "mouth_open_max_deg", "max_penetration"):
        assert isinstance(report[key], float), (key, report[key])  # a number, not null
    assert report["mouth_open_max_deg"] > 10.0  # the glove still talks through the skin
    result = run_cli("export", puppet, "--take", take, "--out", tmp_path / "x.glb")
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr
    assert (tmp_path / "x.glb").stat().st_size > 0


def test_a_puppet_no_finger_can_move_is_refused(take: Path, tmp_path: Path) -> None:
    mesh = PUPPETS / "frog.obj"
    line = one_line(run_cli("perform", mesh, "--seconds", "1"))
    assert "cannot be performed" in line and "nothing is rigged" in line
    line = one_line(run_cli("export", mesh, "--take", take, "--out", tmp_path / "x.glb"))
    assert "cannot export" in line and "nothing is rigged" in line
    assert list(tmp_path.iterdir()) == []


def test_a_device_that_sends_nothing_ends_with_exit_2(tmp_path: Path) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    result = run_cli("perform", FROG, "--device", f"osc:{port}", "--seconds", "1",
                     "--record", tmp_path / "silence.take")
    line = one_line(result)
    assert line == f"osc:{port}: no frames from osc:{port} in 1 s"
    assert result.stdout == "" and list(tmp_path.iterdir()) == []  # no empty take


def test_midi_without_a_sequencer_is_one_line_without_alsa_text() -> None:
    pytest.importorskip("rtmidi")
    result = run_cli("perform", "/nowhere/puppet.xml", "--device", "midi:No Such Port",
                     "--seconds", "1")
    line = one_line(result)
    assert line.startswith("midi:No Such Port: MIDI") and "ALSA lib" not in result.stderr


def test_an_internal_error_is_one_line_and_exit_1_and_debug_shows_the_traceback() -> None:
    probe = ("import sys, app.cli as cli\n"
             "def broken(paths):\n    return 1 / 0\n"
             "cli.validate = broken\n"
             "sys.exit(cli.main(sys.argv[1:]))\n")
    base = [sys.executable, "-c", probe, "validate", str(FROG)]
    result = subprocess.run(base, cwd=REPO, env=_env(), capture_output=True, text=True,
                            timeout=120)
    line = one_line(result, code=1)
    assert "internal error (ZeroDivisionError" in line and "report" in line
    assert "--debug" in line
    result = subprocess.run([*base, "--debug"], cwd=REPO, env=_env(), capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 1 and "Traceback" in result.stderr
    assert result.stderr.strip().splitlines()[-1] == line
    # the machine refusing a file is the user's to fix, not a bug: exit 2, still one line
    refused = probe.replace("return 1 / 0", "raise PermissionError(13, 'Permission denied', "
                                            "'/srv/puppets/frog.xml')")
    result = subprocess.run([sys.executable, "-c", refused, "validate", str(FROG)], cwd=REPO,
                            env=_env(), capture_output=True, text=True, timeout=120)
    assert one_line(result) == "/srv/puppets/frog.xml: Permission denied"


# -- help and README ----------------------------------------------------------------------------
def _options(parser) -> set[str]:
    return {o for action in parser._actions for o in action.option_strings
            if o.startswith("--") and o != "--help"}


def _readme_synopsis() -> dict[str, str]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = text.split("## Command line", 1)[1].split("```text", 1)[1].split("```", 1)[0]
    entries: dict[str, str] = {}
    current = None
    for line in block.splitlines():
        match = re.match(r"puppet-studio(?: (\w+))?", line)
        if match:
            current = match.group(1) if match.group(1) in COMMANDS else ""
            entries[current] = entries.get(current, "") + line + "\n"
        elif current is not None:
            entries[current] += line + "\n"
    return entries


def _help_entry(text: str, command: str) -> str:
    """The (wrapped) usage of ``command`` in the top-level --help's epilog."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines)
                 if line.strip().startswith(f"puppet-studio {command} "))
    entry = [lines[start]]
    for line in lines[start + 1:]:
        if not line.startswith(" " * 8):
            break
        entry.append(line)
    return " ".join(entry)


def test_top_level_help_and_the_readme_list_every_option_of_every_command() -> None:
    from app.cli import _command_parser, _parser

    result = run_cli("--help")
    assert result.returncode == 0, result.stderr
    synopsis = _readme_synopsis()
    readme_all = "".join(synopsis.values())
    for command in COMMANDS:
        options = _options(_command_parser(command))
        usage = _help_entry(result.stdout, command)
        for option in options:
            assert re.search(rf"{re.escape(option)}\b", usage), (command, option, usage)
            if option == "--debug":
                assert "--debug" in readme_all
                continue
            assert re.search(rf"{re.escape(option)}\b", synopsis[command]), (command, option)
    for option in _options(_parser()):
        assert option in result.stdout and option in readme_all, option
    assert re.search(r"\[--device DEVICE\]", synopsis["perform"])
    assert "default simulated" in synopsis["perform"]


def test_bench_ik_without_the_peers_says_not_measured_and_how_to_install(monkeypatch) -> None:
    """The whole ``bench ik`` runs for minutes: its verdicts are checked on the peers' own
    runners with the peers made unimportable, as on a machine without the bench extras."""
    from app.bench import ik

    for name in ("ikpy", "ikpy.chain", "ikpy.link", "pybullet"):
        monkeypatch.setitem(sys.modules, name, None)  # import raises ImportError
    chain_case = ik.make_case(3, targets=2)
    ikpy = ik.run_ikpy(chain_case.chain, chain_case.goals, chain_case.tol, chain_case.tip)
    bullet = ik.run_pybullet(chain_case.chain, chain_case.goals, chain_case.tol,
                             chain_case.tip)
    assert ikpy.get("missing") and bullet.get("missing")
    out = {"kinematics_vs_ikpy_speedup": None, "dls_vs_pybullet_time_ratio": None}
    goals = ik.peer_goals(out, {"success_rate": 1.0}, bullet)
    assert set(goals.values()) == {None}
    lines = ik.goal_lines({**goals, "success >= 99%": True, "t40/t10 <= 4.5": False})
    assert "  [not measured] kinematics vs ikpy >= 500x" in lines
    assert "  [not measured] dls time <= pybullet (equal accuracy)" in lines
    assert "  [met] success >= 99%" in lines and "  [NOT met] t40/t10 <= 4.5" in lines
    assert lines[-1].endswith('pip install -e ".[bench]"')
    measured = ik.peer_goals({"kinematics_vs_ikpy_speedup": 800.0,
                              "dls_vs_pybullet_time_ratio": 1.5},
                             {"success_rate": 1.0}, {"success_rate": 1.0})
    assert measured == {"kinematics vs ikpy >= 500x": True,
                        "dls time <= pybullet (equal accuracy)": False}
    assert not any("not measured" in line for line in ik.goal_lines(measured))
