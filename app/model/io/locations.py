"""Where the studio keeps what it writes on its own (takes of the bundled puppets) and which
files belong to the installation.

The bundled sample puppets live in the install folder (``resources/``), which may be
read-only, shared by several users, or a source checkout under version control: nothing the
studio writes by default goes there. The user's data folder is platformdirs'
``user_data_dir`` (on Linux ``$XDG_DATA_HOME/puppet-studio``, by default
``~/.local/share/puppet-studio``); ``PUPPET_STUDIO_DATA_DIR`` overrides it."""

from __future__ import annotations

import os
from pathlib import Path

RESOURCES = Path(__file__).resolve().parents[3] / "resources"
DATA_ENV = "PUPPET_STUDIO_DATA_DIR"
APP_NAME = "puppet-studio"


def data_dir() -> Path:
    """The user's data folder for Puppet Studio (not created here)."""
    override = os.environ.get(DATA_ENV)
    if override:
        return Path(override)
    import platformdirs

    return Path(platformdirs.user_data_dir(APP_NAME, appauthor=False))


def is_bundled(path: str | Path) -> bool:
    """True for a file that ships with the studio (under its ``resources/`` folder)."""
    try:
        return Path(path).resolve().is_relative_to(RESOURCES.resolve())
    except (OSError, ValueError):
        return False
