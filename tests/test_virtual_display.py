"""Rendering without a screen: the studio starts its own Xvfb, or says what is missing."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest
from conftest import REPO

PROBE = (
    "import os\n"
    "from app.widgets.offscreen_render import ensure_gui_app\n"
    "from PySide6.QtGui import QOpenGLContext\n"
    "ensure_gui_app()\n"
    "c = QOpenGLContext(); print(os.environ['DISPLAY'], c.create())\n"
)


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")
def test_without_a_display_a_private_xvfb_gives_opengl() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    result = subprocess.run([sys.executable, "-c", PROBE], cwd=REPO, env=env,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    display, created = result.stdout.split()
    assert display.startswith(":") and created == "True"


def test_without_a_display_or_xvfb_the_error_says_what_to_install(monkeypatch) -> None:
    from app.widgets import virtual_display

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(virtual_display.shutil, "which", lambda name: None)
    with pytest.raises(virtual_display.NoDisplayError, match="install Xvfb"):
        virtual_display.ensure_display()
