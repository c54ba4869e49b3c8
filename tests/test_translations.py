"""The German catalogue is complete and current, and the studio speaks German with it."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import REPO
from lxml import etree

TS = REPO / "translations" / "app_de.ts"
QM = REPO / "translations" / "app_de.qm"
TOOLS = REPO / ".venv" / "bin"


def _messages(ts: Path) -> dict[str, etree._Element]:
    tree = etree.parse(str(ts), etree.XMLParser(resolve_entities=False, no_network=True))
    return {m.findtext("source"): m.find("translation") for m in tree.iter("message")}


def _tool(name: str) -> str:
    found = shutil.which(name) or (str(TOOLS / name) if (TOOLS / name).exists() else None)
    if found is None:
        pytest.skip(f"{name} is not installed")
    return found


def test_the_catalogue_lists_exactly_the_strings_of_the_sources(tmp_path: Path) -> None:
    fresh = tmp_path / "app_de.ts"
    shutil.copy(TS, fresh)
    widgets = REPO / "app" / "widgets"
    sources = sorted(str(p) for p in [*widgets.glob("*.py"), *widgets.glob("*/*.py")])
    subprocess.run([_tool("pyside6-lupdate"), *sources, "-ts", str(fresh), "-no-obsolete"],
                   check=True, capture_output=True, cwd=REPO, timeout=120)
    assert set(_messages(fresh)) == set(_messages(TS)), (
        "translations/app_de.ts is out of date: run tools/update_translations.sh")


def test_every_string_has_a_finished_german_translation() -> None:
    unfinished = [source for source, translation in _messages(TS).items()
                  if translation.get("type") in ("unfinished", "obsolete")
                  or not (translation.text or "").strip()]
    assert not unfinished, unfinished


def test_the_compiled_catalogue_matches_the_ts(tmp_path: Path) -> None:
    compiled = tmp_path / "app_de.qm"
    subprocess.run([_tool("pyside6-lrelease"), str(TS), "-qm", str(compiled)], check=True,
                   capture_output=True, timeout=120)
    assert compiled.read_bytes() == QM.read_bytes(), (
        "translations/app_de.qm is stale: run tools/update_translations.sh")


def test_the_german_studio_shows_german_menus(qtbot, monkeypatch: pytest.MonkeyPatch) -> None:
    from PySide6.QtWidgets import QApplication

    from app.widgets.main_window import MainWindow
    from app.widgets.translation import install_translator

    app = QApplication.instance()
    assert install_translator(app, "de") is not None
    try:
        window = MainWindow()
        qtbot.addWidget(window)
        titles = [action.text() for action in window.menuBar().actions()]
        assert titles == ["&Datei", "&Bearbeiten", "&Ansicht", "&Eingabe", "&Optionen",
                          "&Aktion", "&Hilfe"]
        docks = {dock.objectName(): dock.windowTitle() for dock in window.docks.values()}
        assert docks["dataGloveDock"] == "Datenhandschuh"
        assert docks["skinSimulationDock"] == "Hautsimulation"
        assert window.docks["skeletonDock"].cut_button.text() == "Schneiden"
    finally:
        install_translator(app, "en")
    english = MainWindow()
    qtbot.addWidget(english)
    assert english.menuBar().actions()[0].text() == "&File"
