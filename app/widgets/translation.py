"""The studio's language: Qt Linguist catalogues from ``translations/`` (``app_de.qm`` …),
chosen by the ``PUPPET_STUDIO_LANGUAGE`` environment variable, else the studio's language
setting, else the system locale.
English is the source language and needs no catalogue."""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QCoreApplication, QLocale, Qt, QTranslator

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
    _current[id(app)] = "en"
    language = language or wanted_language()
    if language == "en":
        return None
    translator = QTranslator(app)
    if not translator.load(f"app_{language}", str(TRANSLATIONS)):
        return None
    app.installTranslator(translator)
    _installed[id(app)] = translator
    _current[id(app)] = language
    return translator


def current_language(app: QCoreApplication) -> str:
    """The language the studio speaks now ("en" when no catalogue is installed)."""
    return _current.get(id(app), "en")


_current: dict[int, str] = {}
_catalogues: dict[str, dict[tuple[str, str], str]] = {}


def catalogue(language: str) -> dict[tuple[str, str], str]:
    """(context, source) → translation from ``translations/app_<language>.ts`` (finished
    entries only; English: empty)."""
    if language == "en":
        return {}
    if language not in _catalogues:
        from lxml import etree

        path = TRANSLATIONS / f"app_{language}.ts"
        table: dict[tuple[str, str], str] = {}
        if path.is_file():
            parser = etree.XMLParser(resolve_entities=False, no_network=True)
            for context in etree.parse(str(path), parser).iter("context"):
                name = context.findtext("name") or ""
                for message in context.iter("message"):
                    source = message.findtext("source")
                    translation = message.find("translation")
                    if source is None or translation is None or not translation.text \
                            or translation.get("type") in ("unfinished", "obsolete"):
                        continue
                    table[(name, source)] = translation.text
        _catalogues[language] = table
    return _catalogues[language]


class Retranslator:
    """Maps a text shown in one language to the same text in another, through the
    catalogues: a text that is a translated (or source) string of the studio changes, any
    other text (a puppet's names, numbers, formatted messages) stays as it is."""

    def __init__(self, old: str, new: str) -> None:
        self.new = catalogue(new)
        self.sources: dict[str, tuple[str, str]] = {}
        if old == "en":
            for context, source in [*catalogue(new), *self._all_keys()]:
                self.sources.setdefault(source, (context, source))
        else:
            for (context, source), text in catalogue(old).items():
                self.sources.setdefault(text, (context, source))
        self.changed = 0

    @staticmethod
    def _all_keys() -> list[tuple[str, str]]:
        keys: list[tuple[str, str]] = []
        for path in TRANSLATIONS.glob("app_*.ts"):
            keys.extend(catalogue(path.stem.split("_", 1)[1]))
        return keys

    def __call__(self, text: str) -> str:
        if not text:
            return text
        key = self.sources.get(text)
        if key is None:
            return text
        result = self.new.get(key, key[1])
        if result != text:
            self.changed += 1
        return result


def retranslate_widgets(roots, old: str, new: str) -> int:
    """Every text of the widgets under ``roots`` (and their actions) from language ``old``
    to ``new``: titles, labels, buttons, group boxes, tabs, combo items, table headers,
    spin box suffixes, placeholders, tooltips and status tips. Returns how many changed.

    The studio builds its widgets in code (no .ui files), so instead of every widget
    re-running its construction, the texts are mapped through the catalogues; widgets
    with texts made from data (``{0}`` filled in) refresh those with a ``retranslate()``
    method, called afterwards."""
    from PySide6.QtGui import QAction
    from PySide6.QtWidgets import (
        QAbstractButton,
        QAbstractSpinBox,
        QComboBox,
        QGroupBox,
        QLabel,
        QLineEdit,
        QMenu,
        QTabBar,
        QTableWidget,
        QWidget,
    )

    tr = Retranslator(old, new)
    widgets: list[QWidget] = []
    for root in roots:
        widgets.append(root)
        widgets.extend(root.findChildren(QWidget))
    actions: dict[int, QAction] = {}
    for widget in widgets:
        widget.setWindowTitle(tr(widget.windowTitle()))
        widget.setToolTip(tr(widget.toolTip()))
        widget.setStatusTip(tr(widget.statusTip()))
        for action in widget.actions():
            actions[id(action)] = action
        for action in widget.findChildren(QAction):
            actions[id(action)] = action
        if isinstance(widget, (QLabel, QAbstractButton)):
            widget.setText(tr(widget.text()))
        elif isinstance(widget, (QGroupBox, QMenu)):
            widget.setTitle(tr(widget.title()))
        elif isinstance(widget, QTabBar):
            for i in range(widget.count()):
                widget.setTabText(i, tr(widget.tabText(i)))
                widget.setTabToolTip(i, tr(widget.tabToolTip(i)))
        elif isinstance(widget, QComboBox):
            for i in range(widget.count()):
                widget.setItemText(i, tr(widget.itemText(i)))
                tip = widget.itemData(i, Qt.ItemDataRole.ToolTipRole)
                if isinstance(tip, str):
                    widget.setItemData(i, tr(tip), Qt.ItemDataRole.ToolTipRole)
        elif isinstance(widget, QLineEdit):
            widget.setPlaceholderText(tr(widget.placeholderText()))
        elif isinstance(widget, QTableWidget):
            for header in (widget.horizontalHeaderItem, widget.verticalHeaderItem):
                count = widget.columnCount() if header == widget.horizontalHeaderItem \
                    else widget.rowCount()
                for i in range(count):
                    item = header(i)
                    if item is not None:
                        item.setText(tr(item.text()))
                        item.setToolTip(tr(item.toolTip()))
        if isinstance(widget, QAbstractSpinBox):
            for name in ("suffix", "prefix"):
                getter = getattr(widget, name, None)
                if getter is not None:
                    getattr(widget, "set" + name.capitalize())(tr(getter()))
            widget.setSpecialValueText(tr(widget.specialValueText()))
    for action in actions.values():
        action.setText(tr(action.text()))
        action.setIconText(tr(action.iconText()))
        action.setToolTip(tr(action.toolTip()))
        action.setStatusTip(tr(action.statusTip()))
    for widget in widgets:
        hook = getattr(widget, "retranslate", None)
        if callable(hook):
            hook()
    return tr.changed


def switch_language(app: QCoreApplication, language: str, roots) -> int:
    """Speak ``language`` from now on, in the widgets under ``roots`` at once (no
    restart): the catalogue is installed for what is built from now on, and what is
    already shown is retranslated. Returns how many texts changed."""
    old = current_language(app)
    install_translator(app, language)
    new = current_language(app)
    if new == old:
        return 0
    return retranslate_widgets(roots, old, new)
