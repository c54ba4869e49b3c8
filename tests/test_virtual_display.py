"""Rendering without a screen: the studio starts its own Xvfb, or says what is missing."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO

from app.widgets import virtual_display

PROBE = (
    "import os\n"
    "from app.widgets.offscreen_render import ensure_gui_app\n"
    "from PySide6.QtGui import QOpenGLContext\n"
    "ensure_gui_app()\n"
    "c = QOpenGLContext(); print(os.environ['DISPLAY'], c.create())\n"
)
NEEDS_XVFB = pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")

# An "Xvfb" that answers -displayfd the way the real one may: the digits, a pause, then the
# newline in a second write; it dies (as Xvfb does) when that write fails, and otherwise
# serves until terminated.
SLOW_XVFB = """#!{python}
import os, signal, sys, time
fd = int(sys.argv[sys.argv.index("-displayfd") + 1])
os.write(fd, b"57")
time.sleep(0.4)
try:
    os.write(fd, b"\\n")
except OSError:
    sys.exit("Cannot write display number to fd %d" % fd)
signal.signal(signal.SIGTERM, lambda *a: sys.exit(0))
while True:
    time.sleep(0.1)
"""


@NEEDS_XVFB
def test_without_a_display_a_private_xvfb_gives_opengl() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-c", PROBE], cwd=REPO, env=env,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    display, created = result.stdout.split()
    assert display.startswith(":") and created == "True"


def test_without_a_display_or_xvfb_the_error_says_what_to_install(monkeypatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("QT_QPA_PLATFORM", raising=False)
    monkeypatch.setattr(virtual_display.shutil, "which", lambda name: None)
    with pytest.raises(virtual_display.NoDisplayError, match="apt-get install xvfb"):
        virtual_display.ensure_display()


def test_a_number_written_in_two_parts_is_read_to_the_newline_and_the_server_lives(
        tmp_path: Path, monkeypatch) -> None:
    fake = tmp_path / "Xvfb"
    fake.write_text(SLOW_XVFB.format(python=sys.executable), encoding="utf-8")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", str(tmp_path))
    server = virtual_display.start_xvfb(timeout=20)
    try:
        assert server.display == ":57"
        time.sleep(0.8)  # past the second write: a closed pipe would have killed it
        assert server.running()
    finally:
        server.stop()
    assert not server.running()


def test_an_xvfb_that_dies_at_start_is_one_sentence_with_its_reason(tmp_path: Path,
                                                                    monkeypatch) -> None:
    fake = tmp_path / "Xvfb"
    fake.write_text("#!/bin/sh\necho '(EE) Fatal server error: no screens found' >&2\nexit 1\n",
                    encoding="utf-8")
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(virtual_display.NoDisplayError, match="no screens found") as caught:
        virtual_display.start_xvfb(timeout=20)
    assert "\n" not in str(caught.value)


@NEEDS_XVFB
def test_five_starts_in_a_row_all_come_up() -> None:
    """The old launcher lost 3 of 5 starts here ("Cannot write display number to fd 4")."""
    for _ in range(5):
        server = virtual_display.start_xvfb()
        try:
            time.sleep(0.3)
            assert server.running()
            number = server.display.removeprefix(":")
            assert Path(f"/tmp/.X11-unix/X{number}").exists() or _abstract_socket(number)
        finally:
            server.stop()


def _abstract_socket(number: str) -> bool:
    try:
        return f"@/tmp/.X11-unix/X{number}" in Path("/proc/net/unix").read_text()
    except OSError:
        return False


def test_debian_packages_of_missing_libraries() -> None:
    package = virtual_display._debian_package
    assert package("libxcb-cursor.so.0") == "libxcb-cursor0"
    assert package("libxkbcommon-x11.so.0") == "libxkbcommon-x11-0"
    assert package("libxcb-icccm.so.4") == "libxcb-icccm4"
    assert package("libX11-xcb.so.1") == "libx11-xcb1"
    assert package("libglib-2.0.so.0") == "libglib2.0-0"
    assert package("libEGL.so.1") == "libegl1"


def _unused_display() -> str:
    for number in range(917, 999):
        if not Path(f"/tmp/.X11-unix/X{number}").exists() and not _abstract_socket(str(number)):
            return f":{number}"
    pytest.skip("no unused display number")


@NEEDS_XVFB
def test_a_display_is_checked_before_qt_would_abort_on_it(tmp_path: Path) -> None:
    server = virtual_display.start_xvfb()
    try:
        assert virtual_display._display_answers(server.display) is True
    finally:
        server.stop()
    dead = _unused_display()
    if virtual_display._display_answers(dead) is None:
        pytest.skip("libxcb is not installed")
    assert virtual_display._display_answers(dead) is False
    env = {k: v for k, v in os.environ.items() if k not in ("WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    shot = tmp_path / "unused.png"
    result = subprocess.run([sys.executable, "-m", "app", "--screenshot", str(shot)],
                            cwd=REPO, env={**env, "DISPLAY": dead}, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and dead in lines[0] and "unset DISPLAY" in lines[0]
    assert not shot.exists()
