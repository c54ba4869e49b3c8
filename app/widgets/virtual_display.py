"""A private X server for rendering without a screen (``export … --out take.mp4`` over SSH, in
CI): Qt's ``offscreen`` platform cannot create OpenGL contexts, Xvfb + Mesa can.

:func:`ensure_display` does nothing when a display is there; otherwise it starts ``Xvfb`` on a
free display number, points ``DISPLAY`` at it and stops it when the process exits. Without
Xvfb it raises :class:`NoDisplayError` with a sentence that says what to install."""

from __future__ import annotations

import atexit
import contextlib
import os
import shutil
import subprocess
import sys

STARTUP_SECONDS = 10.0


class NoDisplayError(RuntimeError):
    """No screen to render on, and no way to make one."""


_server: subprocess.Popen | None = None


def has_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def ensure_display() -> None:
    """Make sure Qt can open an OpenGL-capable display (see the module docstring)."""
    global _server
    if not sys.platform.startswith("linux") or has_display() or _server is not None:
        return
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise NoDisplayError(
            "rendering needs a display, and there is none; install Xvfb "
            "(Debian/Ubuntu: apt-get install xvfb) or run under xvfb-run")
    read_end, write_end = os.pipe()
    try:
        # -displayfd: Xvfb picks a free display number and writes it to us once it is ready
        _server = subprocess.Popen(
            [xvfb, "-displayfd", str(write_end), "-screen", "0", "1920x1200x24", "-nolisten",
             "tcp"], pass_fds=(write_end,), stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(write_end)
        number = _read_display_number(read_end)
    finally:
        os.close(read_end)
    if number is None:
        _stop()
        raise NoDisplayError("rendering needs a display, and Xvfb did not start")
    os.environ["DISPLAY"] = f":{number}"
    atexit.register(_stop)


def _read_display_number(fd: int) -> str | None:
    import select

    ready, _, _ = select.select([fd], [], [], STARTUP_SECONDS)
    if not ready:
        return None
    text = os.read(fd, 64).decode(errors="replace").strip()
    return text if text.isdigit() else None


def _stop() -> None:
    global _server
    server, _server = _server, None
    if server is not None and server.poll() is None:
        server.terminate()
        with contextlib.suppress(subprocess.TimeoutExpired):
            server.wait(5)
