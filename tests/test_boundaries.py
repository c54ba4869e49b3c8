"""The core stays Qt-free: app.model, app.solver, app.devices and app.control never pull in
PySide6 or app.widgets."""

from __future__ import annotations

import subprocess
import sys

from conftest import REPO


def test_model_and_solver_import_no_qt() -> None:
    code = (
        "import sys, pkgutil, importlib, app.model, app.solver, app.devices, app.control\n"
        "for pkg in (app.model, app.solver, app.devices, app.control):\n"
        "    for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + '.'):\n"
        "        importlib.import_module(m.name)\n"
        "bad = [m for m in sys.modules if m.startswith(('PySide6', 'shiboken6', 'app.widgets'))]\n"
        "assert not bad, bad\n"
        "print('checked', len([m for m in sys.modules if m.startswith('app.')]))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert int(result.stdout.split()[-1]) >= 10  # the walk really imported the modules
