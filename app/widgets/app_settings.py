"""The studio's persistent settings: every QSettings key declared once, with its type, default
and meaning (:data:`SETTINGS`), and typed access through :func:`value`.

Tests (and anyone who wants a throw-away profile) point the studio at another place with the
environment variable ``PUPPET_STUDIO_SETTINGS_DIR``: settings then go to an INI file in that
directory and the real user configuration is never read or written.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QByteArray, QSettings

ORGANIZATION = "PuppetStudio"
APPLICATION = "Puppet Studio"
SETTINGS_DIR_ENV = "PUPPET_STUDIO_SETTINGS_DIR"

MAX_RECENT_FILES = 8
# bump when docks/toolbars change so an old layout is not restored (2: the thesis docks,
# 3: the Rig and Perform workspaces, each with its own state)
WINDOW_STATE_VERSION = 3


@dataclass(frozen=True)
class Setting:
    """One key of the settings store."""

    key: str
    type: type
    default: object
    doc: str


SETTINGS: dict[str, Setting] = {}


def _declare(key: str, kind: type, default: object, doc: str) -> str:
    if key in SETTINGS:
        raise ValueError(f"setting {key!r} is declared twice")
    SETTINGS[key] = Setting(key, kind, default, doc)
    return key


RECENT_FILES = _declare("files/recent", list, [],
                        "list[str], newest first, at most MAX_RECENT_FILES")
LAST_DIRECTORY = _declare("files/last_directory", str, "",
                          "where the Open/Save dialogs start")
WINDOW_GEOMETRY = _declare("window/geometry", QByteArray, None,
                           "QMainWindow.saveGeometry() of the last session")
WINDOW_STATE = _declare("window/state", QByteArray, None,
                        "before the workspaces (version 2) the one dock layout; no longer read "
                        "(each workspace keeps its own: RIG_STATE, PERFORM_STATE)")
LANGUAGE = _declare("ui/language", str, "",
                    "two-letter UI language; empty = the system locale")
AUTOSAVE_SECONDS = _declare("recovery/autosave_seconds", int, 60,
                            "seconds between autosaves of a modified puppet; 0 = never")
DISPLAY_RATE_HZ = _declare("performance/display_rate_hz", int, 60,
                           "how often the views take the newest frame while performing")
PIPELINE_RATE_HZ = _declare("performance/pipeline_rate_hz", int, 120,
                            "fixed rate of the frame pipeline (device → solver → skin)")
LIVE_OUT_ENABLED = _declare("output/vmc_enabled", bool, False,
                            "stream every performed frame over VMC/OSC (UDP)")
LIVE_OUT_HOST = _declare("output/vmc_host", str, "127.0.0.1",
                         "where the VMC/OSC stream goes (a receiver such as a VMC performer)")
LIVE_OUT_PORT = _declare("output/vmc_port", int, 39540,
                         "UDP port of the VMC/OSC receiver (39540: the VMC performer side)")
VMC_BONE_MAPS = _declare("output/vmc_bone_maps", str, "{}",
                         "JSON: puppet name → {part name: humanoid bone} sent as "
                         "/VMC/Ext/Bone/Pos (Options → VMC Bone Map…)")
PUPPET_MOTION = _declare("performance/puppet_motion", bool, False,
                         "the glove's position and orientation move the whole puppet")
WORKSPACE = _declare("ui/workspace", str, "rig",
                      "the workspace shown: rig or perform (app.widgets.workspaces)")
RIG_STATE = _declare("window/state_rig", QByteArray, None,
                     "QMainWindow.saveState(WINDOW_STATE_VERSION) of the Rig workspace")
PERFORM_STATE = _declare("window/state_perform", QByteArray, None,
                         "QMainWindow.saveState(WINDOW_STATE_VERSION) of the Perform workspace")
START_PAGE = _declare("ui/start_page", bool, True,
                      "show the start page when the studio starts")
GLOVE_DEVICE = _declare("input/device", str, "simulated",
                        "spec of the glove opened last (see app.devices.registry.open_device)")


def open_settings() -> QSettings:
    """The studio's settings store (the env override first, else the platform's native one)."""
    override = os.environ.get(SETTINGS_DIR_ENV)
    if override:
        directory = Path(override)
        directory.mkdir(parents=True, exist_ok=True)
        return QSettings(str(directory / f"{APPLICATION}.ini"), QSettings.Format.IniFormat)
    return QSettings(ORGANIZATION, APPLICATION)


def settings_directory(settings: QSettings) -> Path:
    """The folder the settings file lives in (recovery files go beside it)."""
    return Path(settings.fileName()).parent


TRUE_WORDS = frozenset({"true", "1", "yes", "on"})
FALSE_WORDS = frozenset({"false", "0", "no", "off"})


def value(settings: QSettings, key: str) -> object:
    """The stored value of a declared key as its declared type, or its default. INI files
    (and some platform stores) give every value back as a string — ``'false'`` for a bool,
    which ``bool()`` would read as True — so each type is parsed; a stored value that is
    not of its type reads as the default."""
    setting = SETTINGS[key]
    raw = settings.value(key)
    if raw is None or raw == "" and setting.type is not str:
        return copy.copy(setting.default)
    if setting.type is list:
        return _as_list(raw)
    if setting.type is bool:
        if isinstance(raw, bool):
            return raw
        word = str(raw).strip().lower()
        if word in TRUE_WORDS:
            return True
        return False if word in FALSE_WORDS else setting.default
    if setting.type is int:
        if isinstance(raw, bool):
            return setting.default
        try:
            return int(str(raw).strip())
        except (TypeError, ValueError):
            return setting.default
    if setting.type is str:
        return str(raw)
    if setting.type is QByteArray:
        return raw if isinstance(raw, QByteArray) else setting.default
    return raw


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
