"""Shared fixtures: paths of the repository, its sample puppets and the third-party meshes and
hand photos in ../shared (tests that need those skip when ../shared is absent).

PUPPET_STUDIO_SHARED names another ../shared (a path that does not exist runs the suite as a
fresh clone without one would)."""

from __future__ import annotations

import getpass
import os
import tempfile
import types
from collections.abc import Iterator
from pathlib import Path

import hypothesis
import pytest
from hypothesis.configuration import set_hypothesis_home_dir
from hypothesis.database import DirectoryBasedExampleDatabase

REPO = Path(__file__).resolve().parents[1]
PUPPETS = REPO / "resources" / "puppets"
SHARED = Path(os.environ.get("PUPPET_STUDIO_SHARED") or REPO.parent / "shared")
SHARED_MESHES = SHARED / "meshes"
SHARED_HANDS = SHARED / "hands"
# Hypothesis keeps its example database and caches in a .hypothesis folder of the current
# directory (the checkout) unless told otherwise: a folder of the user's temp directory instead.
HYPOTHESIS_HOME = Path(tempfile.gettempdir()) / f"puppet-studio-hypothesis-{getpass.getuser()}"
set_hypothesis_home_dir(HYPOTHESIS_HOME)
hypothesis.settings.register_profile(
    "puppet-studio", database=DirectoryBasedExampleDatabase(HYPOTHESIS_HOME / "examples"))
hypothesis.settings.load_profile("puppet-studio")

# Fixtures that hand out ../shared: a test using one must carry @pytest.mark.shared, so that
# `-m "not shared"` really runs without it (checked at collection below).
SHARED_FIXTURES = frozenset({"shared_meshes", "shared_hands"})


@pytest.fixture
def shared_meshes() -> Path:
    if not SHARED_MESHES.is_dir():
        pytest.skip("../shared/meshes is absent")
    return SHARED_MESHES


@pytest.fixture
def shared_hands() -> Path:
    if not (SHARED_HANDS / "labels.json").is_file():
        pytest.skip("../shared/hands is absent")
    return SHARED_HANDS


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    unmarked = [item.nodeid for item in items
                if SHARED_FIXTURES & set(getattr(item, "fixturenames", ()))
                and item.get_closest_marker("shared") is None]
    if unmarked:
        raise pytest.UsageError("tests that use ../shared without @pytest.mark.shared: "
                                + ", ".join(unmarked))


@pytest.fixture
def sample_puppets() -> list[Path]:
    found = sorted(PUPPETS.glob("*.xml"))
    assert found, f"no sample puppets in {PUPPETS}"
    return found


@pytest.fixture(scope="session", autouse=True)
def qt_application() -> Iterator[object | None]:
    """One QApplication for the whole session, made before the first test the way the studio
    makes it. Code under test creates a bare QGuiApplication when none exists (an offscreen
    render for a video export); had one such test run first, every later test needing widgets
    would find the wrong kind of application and fail. Without a display (no Xvfb for
    pytest-xvfb) nothing is created here, and the tests that need one say so themselves."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            or os.environ.get("QT_QPA_PLATFORM")):
        yield None
        return
    from PySide6.QtGui import QSurfaceFormat
    from PySide6.QtWidgets import QApplication

    from app.widgets.viewport import default_surface_format

    app = QApplication.instance()
    if app is None:
        QSurfaceFormat.setDefaultFormat(default_surface_format())
        app = QApplication(["pytest"])
    assert isinstance(app, QApplication), f"{app!r} was made before the session started"
    yield app


@pytest.fixture(autouse=True)
def private_user_dirs(tmp_path_factory: pytest.TempPathFactory,
                      monkeypatch: pytest.MonkeyPatch) -> None:
    """No test ever reads or writes the real user's settings, glove profiles or data, and
    every test sees the English UI whatever the machine's locale (tests that want German
    ask)."""
    home = tmp_path_factory.mktemp("user")
    monkeypatch.setenv("PUPPET_STUDIO_SETTINGS_DIR", str(home / "settings"))
    monkeypatch.setenv("PUPPET_STUDIO_CONFIG_DIR", str(home / "config"))
    monkeypatch.setenv("PUPPET_STUDIO_LANGUAGE", "en")
    # ... nor anything else in the user's home: the data folder (takes of the bundled
    # puppets), platformdirs' XDG folders, and a dialog's home-folder default all point into
    # this test's folder (subprocesses inherit it)
    monkeypatch.setenv("HOME", str(home))
    for variable, folder in (("XDG_DATA_HOME", "data"), ("XDG_CONFIG_HOME", "xdg-config"),
                             ("XDG_STATE_HOME", "state"), ("XDG_CACHE_HOME", "cache")):
        monkeypatch.setenv(variable, str(home / folder))
    monkeypatch.delenv("PUPPET_STUDIO_DATA_DIR", raising=False)


# ------------------------------------------------------------------ tracebacks pytest can show


def line_numbered(tb: types.TracebackType | None) -> types.TracebackType | None:
    """``tb`` again, with a line number on every entry, or ``None`` when it had them all.

    On Python 3.11 an entry's ``tb_lineno`` is None when the frame stood on an instruction the
    compiler gave no line (cleanup code it generated itself); pytest's long report subtracts 1
    from it and the whole session ends in an INTERNALERROR (exit 3) at the first such failing
    test, hiding every result after it. Such an entry gets its frame's current line, else the
    first line of its function."""
    entries = []
    while tb is not None:
        entries.append(tb)
        tb = tb.tb_next
    if all(entry.tb_lineno is not None for entry in entries):
        return None
    rebuilt = None
    for entry in reversed(entries):
        line = entry.tb_lineno
        if line is None:
            line = entry.tb_frame.f_lineno or entry.tb_frame.f_code.co_firstlineno
        rebuilt = types.TracebackType(rebuilt, entry.tb_frame, entry.tb_lasti, line)
    return rebuilt


def _repair_chain(error: BaseException, seen: set[int]) -> None:
    if id(error) in seen:
        return
    seen.add(id(error))
    repaired = line_numbered(error.__traceback__)
    if repaired is not None:
        error.__traceback__ = repaired
    for linked in (error.__cause__, error.__context__,
                   *getattr(error, "exceptions", ())):
        if isinstance(linked, BaseException):
            _repair_chain(linked, seen)


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]):
    """Before any report is made, every traceback of a failing test (its exception and the
    chain behind it) has line numbers, so pytest's report of it cannot crash."""
    excinfo = call.excinfo
    if excinfo is not None and isinstance(excinfo.value, BaseException):
        _repair_chain(excinfo.value, set())
        repaired = line_numbered(excinfo.tb)
        if repaired is not None:
            call.excinfo = pytest.ExceptionInfo.from_exc_info(
                (excinfo.type, excinfo.value, repaired))
    return (yield)


# ------------------------------------------------------------------ the checkout stays clean


def _checkout_status() -> str | None:
    """``git status --porcelain`` of the checkout (ignored files aside), or None without git."""
    import subprocess

    try:
        result = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"],
                                cwd=REPO, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    return result.stdout if result.returncode == 0 else None


def pytest_sessionstart(session: pytest.Session) -> None:
    session.config.stash[_STATUS_BEFORE] = _checkout_status()


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    """Nothing a test or a command it runs does may write into the checkout: a file that
    appeared or changed there during the run fails the session, named."""
    before = session.config.stash.get(_STATUS_BEFORE, None)
    after = _checkout_status()
    if before is None or after is None or after == before:
        return
    new = sorted(set(after.splitlines()) - set(before.splitlines()))
    if not new:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    lines = ["the tests wrote into the checkout (git status):", *new]
    if reporter is not None:
        reporter.write_sep("=", "checkout changed", red=True)
        for line in lines:
            reporter.write_line(line)
    session.exitstatus = pytest.ExitCode.TESTS_FAILED


_STATUS_BEFORE = pytest.StashKey[str | None]()
