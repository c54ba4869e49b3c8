"""Every declared boolean, int and list setting comes back as its type after a restart: one
process writes, a fresh process reads (QSettings' INI store gives strings back — 'false' for
a bool was read as True)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import REPO

from app.widgets import app_settings

TYPED = {k: s for k, s in app_settings.SETTINGS.items() if s.type in (bool, int, list)}


def other_value(setting: app_settings.Setting) -> object:
    """A value unlike the default, so reading the default back cannot pass by accident."""
    if setting.type is bool:
        return not setting.default
    if setting.type is int:
        return int(setting.default) + 7  # type: ignore[call-overload]
    return ["/tmp/a puppet.xml", "/tmp/b.xml"]


WRITE = """
import json, sys
from app.widgets import app_settings
values = json.loads(sys.argv[1])
settings = app_settings.open_settings()
for key, value in values.items():
    settings.setValue(key, value)
settings.sync()
"""

READ = """
import json
from app.widgets import app_settings
settings = app_settings.open_settings()
out = {}
for key in app_settings.SETTINGS:
    setting = app_settings.SETTINGS[key]
    if setting.type in (bool, int, list):
        value = app_settings.value(settings, key)
        out[key] = [type(value).__name__, value]
print(json.dumps(out))
"""


def run(code: str, folder, *args: str) -> str:
    env = {**os.environ, app_settings.SETTINGS_DIR_ENV: str(folder),
           "QT_QPA_PLATFORM": "offscreen"}
    done = subprocess.run([sys.executable, "-c", code, *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.mark.parametrize("flip", [False, True], ids=["changed", "changed back"])
def test_typed_settings_round_trip_through_a_fresh_process(tmp_path, flip):
    assert {s.type for s in TYPED.values()} == {bool, int, list}
    assert app_settings.LIVE_OUT_ENABLED in TYPED
    written = {k: other_value(s) for k, s in TYPED.items()}
    run(WRITE, tmp_path, json.dumps(written))
    if flip:  # and again with the defaults: False after True must read False
        written = {k: s.default for k, s in TYPED.items()}
        run(WRITE, tmp_path, json.dumps(written))
    read = json.loads(run(READ, tmp_path))
    for key, setting in TYPED.items():
        kind, value = read[key]
        assert kind == setting.type.__name__, (key, kind, value)
        assert value == written[key], key


def test_a_one_element_list_and_junk_read_as_their_type(tmp_path):
    run(WRITE, tmp_path, json.dumps({app_settings.RECENT_FILES: ["/only/one.xml"],
                                     app_settings.LIVE_OUT_ENABLED: "maybe",
                                     app_settings.LIVE_OUT_PORT: "not a port"}))
    read = json.loads(run(READ, tmp_path))
    assert read[app_settings.RECENT_FILES] == ["list", ["/only/one.xml"]]
    assert read[app_settings.LIVE_OUT_ENABLED] == ["bool", False]  # the default
    assert read[app_settings.LIVE_OUT_PORT] == ["int", 39540]
