"""The studio's language: Qt Linguist catalogues from ``translations/`` (``app_de.qm`` …),
chosen by the ``PUPPET_STUDIO_LANGUAGE`` environment variable, else the studio's language
setting, else the system locale.
English is the source language and needs no catalogue."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QCoreApplication, QLocale, QTranslator

TRANSLATIONS = Path(__file__).resolve().parents[2] / "translations"
LANGUAGE_VARIABLE = "PUPPET_STUDIO_LANGUAGE"


def wanted_language(setting: str = "") -> str:
    """Two-letter language code: the environment's choice, else the user's setting
    (Options → Language), else the system locale's."""
    chosen = os.environ.get(LANGUAGE_VARIABLE) or setting or QLocale.system().name()
    return chosen.split("_")[0].split("-")[0].lower() or "en"


def available_languages() -> list[str]:
    return ["en", *sorted(p.stem.split("_", 1)[1] for p in TRANSLATIONS.glob("app_*.qm"))]


_installed: dict[int, QTranslator] = {}  # per application: keeps the translator alive


def install_translator(app: QCoreApplication, language: str | None = None) -> QTranslator | None:
    """Load and install the catalogue for ``language`` (default: :func:`wanted_language`),
    replacing one installed earlier. Returns the translator, or None for English or a
    language we do not ship (the studio then speaks English)."""
    previous = _installed.pop(id(app), None)
    if previous is not None:
        app.removeTranslator(previous)
    language = language or wanted_language()
    if language == "en":
        return None
    translator = QTranslator(app)
    if not translator.load(f"app_{language}", str(TRANSLATIONS)):
        return None
    app.installTranslator(translator)
    _installed[id(app)] = translator
    return translator
