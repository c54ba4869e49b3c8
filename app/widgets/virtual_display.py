"""A private X server for rendering without a screen (``export … --out take.mp4`` over SSH, in
CI): Qt's ``offscreen`` platform cannot create OpenGL contexts, Xvfb + Mesa can.

:func:`ensure_display` does nothing when a display is there; otherwise it starts ``Xvfb`` on a
free display number, points ``DISPLAY`` at it and stops it when the process exits. Without
Xvfb it raises :class:`NoDisplayError` with a sentence that says what to install.

:func:`prepare_display` is what a command that opens a window calls before Qt exists: a
display (:func:`ensure_display`) and the X11 libraries Qt's ``xcb`` platform plugin links
against (:func:`missing_xcb_libraries`) — without them Qt prints seven lines and aborts
(exit 134); we say in one line which Debian packages bring them.

This module imports no Qt, so it can run before the QApplication is made."""

from __future__ import annotations

import atexit
import contextlib
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

STARTUP_SECONDS = 10.0
PR_SET_PDEATHSIG = 1  # linux/prctl.h
XVFB_PACKAGE = "xvfb"


class NoDisplayError(RuntimeError):
    """No screen to render on, and no way to make one (the message says what to install)."""


@dataclass(eq=False)
class XServer:
    """A running Xvfb: its display number, process and the ``-displayfd`` pipe's read end.
    The pipe stays open for the server's whole life: Xvfb writes the number and the newline
    in separate calls, and a closed pipe between them kills it ("Cannot write display
    number to fd N")."""

    display: str
    process: subprocess.Popen
    pipe: int

    def running(self) -> bool:
        return self.process.poll() is None

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                with contextlib.suppress(subprocess.TimeoutExpired):
                    self.process.wait(5)
        with contextlib.suppress(OSError):
            os.close(self.pipe)


_server: XServer | None = None


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _qt_wants_x11() -> bool:
    platform = os.environ.get("QT_QPA_PLATFORM", "").split(":")[0].strip().lower()
    return platform in ("", "xcb")


def start_xvfb(timeout: float = STARTUP_SECONDS) -> XServer:
    """Start Xvfb on a display number it picks itself (``-displayfd``); return once it has
    said that number — Xvfb writes it when it accepts connections. NoDisplayError when Xvfb
    is not installed or does not come up within ``timeout`` seconds."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise NoDisplayError(
            "there is no display (DISPLAY is not set) and Xvfb is not installed to make one: "
            f"install it (Debian/Ubuntu: apt-get install {XVFB_PACKAGE}) or run under xvfb-run")
    read_end, write_end = os.pipe()
    with tempfile.TemporaryFile() as log:  # Xvfb's own words, for when it fails
        try:
            process = subprocess.Popen(
                [xvfb, "-displayfd", str(write_end), "-screen", "0", "1920x1200x24",
                 "-nolisten", "tcp"], pass_fds=(write_end,), stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL, stderr=log, preexec_fn=_die_with_parent)
        except OSError as error:
            os.close(read_end)
            raise NoDisplayError(f"there is no display and {xvfb} could not be started: "
                                 f"{error.strerror or error}") from None
        finally:
            os.close(write_end)
        number = _read_display_number(read_end, process, timeout)
        if number is None:
            with contextlib.suppress(OSError):
                process.kill()
            with contextlib.suppress(subprocess.TimeoutExpired):
                process.wait(5)
            os.close(read_end)
            log.seek(0)
            why = _last_line(log.read().decode(errors="replace"))
            raise NoDisplayError("there is no display and the private Xvfb did not start"
                                 + (f": {why}" if why else f" within {timeout:g} s"))
    return XServer(f":{number}", process, read_end)


def _die_with_parent() -> None:
    """In the Xvfb child before exec: the kernel sends it SIGTERM when the studio dies, even
    by a signal that skips atexit (``kill``, a crash), so no server outlives the studio."""
    with contextlib.suppress(Exception):
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def _read_display_number(fd: int, process: subprocess.Popen, timeout: float) -> str | None:
    """The digits Xvfb writes to ``fd``, read up to the newline (they may come in several
    writes), or None when it exits, writes something else or takes longer than ``timeout``."""
    deadline = time.monotonic() + timeout
    text = b""
    while b"\n" not in text:
        left = deadline - time.monotonic()
        if left <= 0:
            return None
        ready, _, _ = select.select([fd], [], [], min(left, 0.2))
        if not ready:
            if process.poll() is not None:
                return None
            continue
        chunk = os.read(fd, 64)
        if not chunk:  # end of file: Xvfb exited without saying a number
            return None
        text += chunk
    number = text.split(b"\n", 1)[0].decode(errors="replace").strip()
    return number if number.isdigit() else None


def _last_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    fatal = [line for line in lines if "fatal" in line.lower() or "error" in line.lower()]
    line = (fatal or lines or [""])[-1]
    return line[:200]


def ensure_display() -> None:
    """Make sure Qt can open an OpenGL-capable display (see the module docstring)."""
    global _server
    if not sys.platform.startswith("linux") or has_display() or not _qt_wants_x11():
        return
    if _server is not None and _server.running():
        return
    _server = start_xvfb()
    os.environ["DISPLAY"] = _server.display
    atexit.register(_stop)


def _stop() -> None:
    global _server
    server, _server = _server, None
    if server is not None:
        server.stop()


# -- the libraries of Qt's xcb platform plugin --------------------------------------------------
# Debian package names whose pattern the generic rule in _debian_package() gets wrong
_PACKAGES = {
    "libglib-2.0.so.0": "libglib2.0-0",
    "libgthread-2.0.so.0": "libglib2.0-0",
    "libGL.so.1": "libgl1",
    "libEGL.so.1": "libegl1",
    "libGLX.so.0": "libglx0",
    "libOpenGL.so.0": "libopengl0",
    "libGLdispatch.so.0": "libglvnd0",
    "libdbus-1.so.3": "libdbus-1-3",
    "libfreetype.so.6": "libfreetype6",
    "libfontconfig.so.1": "libfontconfig1",
    "libstdc++.so.6": "libstdc++6",
}


def _debian_package(soname: str) -> str:
    """The Debian package that ships ``soname`` (``libxcb-cursor.so.0`` → ``libxcb-cursor0``,
    ``libxkbcommon-x11.so.0`` → ``libxkbcommon-x11-0``: Debian's library package naming)."""
    if soname in _PACKAGES:
        return _PACKAGES[soname]
    match = re.fullmatch(r"(lib[\w.+-]+?)\.so\.(\d+)(?:\.\d+)*", soname)
    if match is None:
        return soname
    base, version = match.group(1).lower(), match.group(2)
    return f"{base}-{version}" if base[-1].isdigit() else f"{base}{version}"


def xcb_plugin() -> Path | None:
    """Qt's xcb platform plugin shipped with PySide6 (None when it is not found)."""
    try:
        import importlib.util

        spec = importlib.util.find_spec("PySide6")
    except (ImportError, ValueError):
        return None
    if spec is None or spec.origin is None:
        return None
    plugin = Path(spec.origin).parent / "Qt" / "plugins" / "platforms" / "libqxcb.so"
    return plugin if plugin.is_file() else None


def missing_xcb_libraries(plugin: Path | None = None) -> list[str]:
    """Sonames the xcb platform plugin needs that the system cannot find (``ldd``; where
    there is no ``ldd``, the first one the dynamic loader names)."""
    plugin = plugin if plugin is not None else xcb_plugin()
    if plugin is None:
        return []
    ldd = shutil.which("ldd")
    if ldd is not None:
        try:
            out = subprocess.run([ldd, str(plugin)], capture_output=True, text=True,
                                 timeout=20, stdin=subprocess.DEVNULL).stdout
        except (OSError, subprocess.SubprocessError):
            out = None
        if out is not None:
            missing = re.findall(r"^\s*(\S+)\s*=>\s*not found", out, flags=re.MULTILINE)
            return list(dict.fromkeys(missing))
    import ctypes

    try:
        ctypes.CDLL(str(plugin))
    except OSError as error:
        match = re.match(r"\s*([^:\s]+\.so[.\d]*):", str(error))
        if match:
            return [match.group(1)]
    return []


def prepare_display() -> None:
    """Before a window or a GL context is made: a display to show it on (the private Xvfb
    when there is none) and the libraries Qt needs for it, or NoDisplayError saying in one
    sentence what is missing and which packages bring it."""
    if not sys.platform.startswith("linux") or not _qt_wants_x11() \
            or (os.environ.get("WAYLAND_DISPLAY") and not os.environ.get("DISPLAY")):
        return
    missing = missing_xcb_libraries()
    if missing:
        packages = " ".join(dict.fromkeys(_debian_package(name) for name in missing))
        raise NoDisplayError(
            f"Qt's X11 platform plugin cannot load: {', '.join(missing)} "
            f"{'is' if len(missing) == 1 else 'are'} missing; install them "
            f"(Debian/Ubuntu: apt-get install {packages})")
    display = os.environ.get("DISPLAY")
    if display and _display_answers(display) is False:
        raise NoDisplayError(
            f"DISPLAY is {display[:40]!r}, but no X server answers there (an SSH session "
            f"without X forwarding?); unset DISPLAY to render on a private Xvfb")
    ensure_display()


def _display_answers(display: str) -> bool | None:
    """Whether an X server accepts a connection on ``display`` (None: cannot tell, libxcb
    is not there). Qt aborts with exit 134 when it does not."""
    import ctypes
    import ctypes.util

    name = ctypes.util.find_library("xcb") or "libxcb.so.1"
    try:
        xcb = ctypes.CDLL(name)
    except OSError:
        return None
    xcb.xcb_connect.restype = ctypes.c_void_p
    xcb.xcb_connect.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
    xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
    xcb.xcb_disconnect.argtypes = [ctypes.c_void_p]
    connection = xcb.xcb_connect(display.encode(errors="replace"), None)
    if not connection:
        return False
    try:
        return xcb.xcb_connection_has_error(connection) == 0
    finally:
        xcb.xcb_disconnect(connection)  # also frees the error object xcb returns on failure
