"""The layers hold (pyproject [tool.importlinter], also run by .ci/run): model below solver
below control below takes below widgets; devices import no solver, control, takes or
widgets; the device interface knows no driver (the registry does); nothing outside the
widgets imports Qt. import-linter walks every module's imports, lazy ones inside functions
included, not only what happens to be imported at load time."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from conftest import REPO


def test_the_import_contracts_are_kept() -> None:
    lint = Path(sys.executable).with_name("lint-imports")
    result = subprocess.run([str(lint), "--no-cache"], cwd=REPO, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    assert "Contracts: 4 kept, 0 broken." in result.stdout
