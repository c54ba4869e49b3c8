"""Finding clipped text in a window: every visible label, button, check box, radio button,
group box title, combo box, tab title and dock title is measured with its font's
``horizontalAdvance`` against the room its widget gives it (the style's own metrics), and a
scroll area that scrolls sideways hides text too."""

from __future__ import annotations

import re

from PySide6 import QtGui
from PySide6.QtCore import QRect, Qt
from PySide6.QtGui import QFontMetrics, QTextDocument
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractScrollArea,
    QCheckBox,
    QComboBox,
    QDockWidget,
    QGroupBox,
    QLabel,
    QMainWindow,
    QPushButton,
    QRadioButton,
    QStyle,
    QStyleOptionComboBox,
    QStyleOptionDockWidget,
    QTabBar,
    QToolButton,
    QWidget,
)

SLACK = 1  # px: rounding of the style's metrics


def _plain(text: str) -> str:
    """The text as drawn: mnemonics' '&' gone ('&&' stays one '&')."""
    return text.replace("&&", "\0").replace("&", "").replace("\0", "&")


def _advance(metrics: QFontMetrics, text: str) -> int:
    return max((metrics.horizontalAdvance(line) for line in text.split("\n")), default=0)


def _name(widget: QWidget) -> str:
    path = []
    w: QWidget | None = widget
    while w is not None and len(path) < 3:
        path.append(w.objectName() or type(w).__name__)
        w = w.parentWidget()
    return "/".join(reversed(path))


def _shown(widget: QWidget) -> bool:
    return widget.isVisible() and widget.width() > 0


def _label_problem(label: QLabel) -> str | None:
    text = label.text()
    if not text or label.pixmap() is not None and not label.pixmap().isNull():
        return None
    metrics = label.fontMetrics()
    rich = label.textFormat() == Qt.TextFormat.RichText or (
        label.textFormat() == Qt.TextFormat.AutoText and QtGui.Qt.mightBeRichText(text))
    if rich:
        document = QTextDocument()
        document.setDefaultFont(label.font())
        document.setHtml(text)
        text = document.toPlainText()
    room = label.contentsRect().width() - 2 * label.margin() - max(label.indent(), 0)
    if label.wordWrap():
        # a wrapped label breaks between words: each word must fit
        need = max((metrics.horizontalAdvance(word) for word in re.split(r"\s+", text)),
                   default=0)
    else:
        need = _advance(metrics, _plain(text) if label.buddy() else text)
    if need > room + SLACK:
        return f"label {_name(label)} {text!r}: needs {need} px, has {room}"
    return None


def _button_problem(button: QAbstractButton) -> str | None:
    text = _plain(button.text())
    if not text:
        return None
    style = button.style()
    metrics = button.fontMetrics()
    need = _advance(metrics, text)
    if not button.icon().isNull():
        need += button.iconSize().width() + 4
    width = button.width()
    if isinstance(button, QCheckBox):
        room = width - style.pixelMetric(QStyle.PixelMetric.PM_IndicatorWidth, None, button) \
            - style.pixelMetric(QStyle.PixelMetric.PM_CheckBoxLabelSpacing, None, button)
    elif isinstance(button, QRadioButton):
        room = width - style.pixelMetric(QStyle.PixelMetric.PM_ExclusiveIndicatorWidth, None,
                                         button) \
            - style.pixelMetric(QStyle.PixelMetric.PM_RadioButtonLabelSpacing, None, button)
    elif isinstance(button, QPushButton):
        margin = style.pixelMetric(QStyle.PixelMetric.PM_ButtonMargin, None, button)
        frame = style.pixelMetric(QStyle.PixelMetric.PM_DefaultFrameWidth, None, button)
        room = width - margin - 2 * frame
        if button.menu() is not None:
            room -= style.pixelMetric(QStyle.PixelMetric.PM_MenuButtonIndicator, None, button)
    elif isinstance(button, QToolButton):
        room = width - 6
    else:
        room = width
    if need > room + SLACK:
        return f"button {_name(button)} {text!r}: needs {need} px, has {room}"
    return None


def _group_problem(box: QGroupBox) -> str | None:
    title = _plain(box.title())
    if not title:
        return None
    need = _advance(box.fontMetrics(), title)
    if box.isCheckable():
        need += box.style().pixelMetric(QStyle.PixelMetric.PM_IndicatorWidth, None, box) + 6
    room = box.width() - 14  # Fusion draws the title from x = 7, as far from the right edge
    if need > room + SLACK:
        return f"group box {_name(box)} {title!r}: needs {need} px, has {room}"
    return None


def _combo_problem(combo: QComboBox) -> str | None:
    if combo.isEditable():
        return None
    text = combo.currentText()
    if not text:
        return None
    option = QStyleOptionComboBox()
    option.initFrom(combo)
    option.rect = QRect(0, 0, combo.width(), combo.height())
    option.frame = combo.hasFrame()
    field = combo.style().subControlRect(QStyle.ComplexControl.CC_ComboBox, option,
                                         QStyle.SubControl.SC_ComboBoxEditField, combo)
    need = _advance(combo.fontMetrics(), text)
    if not combo.itemIcon(combo.currentIndex()).isNull():
        need += combo.iconSize().width() + 4
    if need > field.width() + SLACK:
        return f"combo box {_name(combo)} {text!r}: needs {need} px, has {field.width()}"
    return None


def _tab_problems(bar: QTabBar) -> list[str]:
    out = []
    for i in range(bar.count()):
        rect = bar.tabRect(i)
        hint = bar.tabSizeHint(i)
        text = _plain(bar.tabText(i))
        if rect.width() + SLACK < hint.width() or rect.right() > bar.width() + SLACK:
            out.append(f"tab {_name(bar)} {text!r}: needs {hint.width()} px, has "
                       f"{min(rect.width(), bar.width() - rect.left())}")
    return out


def _dock_problem(dock: QDockWidget) -> str | None:
    if dock.titleBarWidget() is not None or not dock.windowTitle():
        return None
    window = dock.parentWidget()
    if isinstance(window, QMainWindow) and window.tabifiedDockWidgets(dock) \
            and dock.visibleRegion().isEmpty():
        return None  # a tab behind another: its title is the tab's
    style = dock.style()
    option = QStyleOptionDockWidget()
    option.initFrom(dock)
    height = style.pixelMetric(QStyle.PixelMetric.PM_TitleBarHeight, None, dock)
    option.rect = QRect(0, 0, dock.width(), max(height, dock.fontMetrics().height() + 4))
    option.title = dock.windowTitle()
    features = dock.features()
    option.closable = bool(features & QDockWidget.DockWidgetFeature.DockWidgetClosable)
    option.floatable = bool(features & QDockWidget.DockWidgetFeature.DockWidgetFloatable)
    option.movable = bool(features & QDockWidget.DockWidgetFeature.DockWidgetMovable)
    text_rect = style.subElementRect(QStyle.SubElement.SE_DockWidgetTitleBarText, option, dock)
    room = text_rect.width()
    # the buttons sit at the right edge: the text stops before them
    buttons = 2 * (style.pixelMetric(QStyle.PixelMetric.PM_SmallIconSize, None, dock) + 4)
    room = min(room, dock.width() - buttons - 8)
    need = _advance(dock.fontMetrics(), _plain(dock.windowTitle()))
    if need > room + SLACK:
        return f"dock title {dock.objectName()} {dock.windowTitle()!r}: needs {need} px, " \
               f"has {room}"
    return None


def clipped_texts(root: QWidget) -> list[str]:
    """One line per text in ``root`` (shown widgets only) that does not fit its widget."""
    problems: list[str] = []
    for widget in [root, *root.findChildren(QWidget)]:
        if not _shown(widget):
            continue
        problem: str | None = None
        if isinstance(widget, QLabel):
            problem = _label_problem(widget)
        elif isinstance(widget, QAbstractButton):
            if isinstance(widget, QToolButton) and widget.parentWidget() is not None and \
                    isinstance(widget.parentWidget(), (QTabBar, QDockWidget)):
                continue  # scroll arrows of tab bars, close/float buttons of docks
            problem = _button_problem(widget)
        elif isinstance(widget, QGroupBox):
            problem = _group_problem(widget)
        elif isinstance(widget, QComboBox):
            problem = _combo_problem(widget)
        elif isinstance(widget, QTabBar):
            problems.extend(_tab_problems(widget))
        elif isinstance(widget, QDockWidget):
            problem = _dock_problem(widget)
        elif isinstance(widget, QAbstractScrollArea) and \
                widget.horizontalScrollBarPolicy() != Qt.ScrollBarPolicy.ScrollBarAlwaysOff \
                and widget.horizontalScrollBar().maximum() > 0 \
                and type(widget).__name__ == "QScrollArea":
            problem = (f"scroll area {_name(widget)} scrolls sideways by "
                       f"{widget.horizontalScrollBar().maximum()} px (text hidden)")
        if problem:
            problems.append(problem)
    return problems
