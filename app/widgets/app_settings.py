"""The studio's persistent settings: every QSettings key declared once, with its meaning.

Tests (and anyone who wants a throw-away profile) point the studio at another place with the
environment variable ``PUPPET_STUDIO_SETTINGS_DIR``: settings then go to an INI file in that
directory and the real user configuration is never read or written.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QSettings

ORGANIZATION = "PuppetStudio"
APPLICATION = "Puppet Studio"
SETTINGS_DIR_ENV = "PUPPET_STUDIO_SETTINGS_DIR"

MAX_RECENT_FILES = 8
WINDOW_STATE_VERSION = 1  # bump when docks/toolbars change so an old layout is not restored

# key: meaning
RECENT_FILES = "files/recent"  # list[str], newest first, at most MAX_RECENT_FILES
LAST_DIRECTORY = "files/last_directory"  # str, where the Open/Save dialogs start
WINDOW_GEOMETRY = "window/geometry"  # QByteArray from QMainWindow.saveGeometry()
WINDOW_STATE = "window/state"  # QByteArray from QMainWindow.saveState(WINDOW_STATE_VERSION)


def open_settings() -> QSettings:
    """The studio's settings store (the env override first, else the platform's native one)."""
    override = os.environ.get(SETTINGS_DIR_ENV)
    if override:
        directory = Path(override)
        directory.mkdir(parents=True, exist_ok=True)
        return QSettings(str(directory / f"{APPLICATION}.ini"), QSettings.Format.IniFormat)
    return QSettings(ORGANIZATION, APPLICATION)


def _as_list(value: object) -> list[str]:
    # QSettings gives a str for a one-element list in INI files and None when unset
    if value is None or value == "":
        return []
    if isinstance(value, str):
        return [value]
    return [str(v) for v in value]  # type: ignore[union-attr]


def recent_files(settings: QSettings) -> list[Path]:
    return [Path(p) for p in _as_list(settings.value(RECENT_FILES))][:MAX_RECENT_FILES]


def set_recent_files(settings: QSettings, paths: list[Path]) -> None:
    unique: list[str] = []
    for path in paths:
        text = str(path)
        if text not in unique:
            unique.append(text)
    settings.setValue(RECENT_FILES, unique[:MAX_RECENT_FILES])
    settings.sync()


def add_recent_file(settings: QSettings, path: Path) -> list[Path]:
    """Put ``path`` (absolute) first in the recent list; returns the new list."""
    path = Path(path).resolve()
    paths = [path] + [p for p in recent_files(settings) if p != path]
    set_recent_files(settings, paths)
    return recent_files(settings)


def prune_recent_files(settings: QSettings) -> list[Path]:
    """Drop recent files that no longer exist; returns the dropped ones."""
    paths = recent_files(settings)
    missing = [p for p in paths if not p.is_file()]
    if missing:
        set_recent_files(settings, [p for p in paths if p.is_file()])
    return missing
