"""The message an export ends with: what was written, how big, and "Show in Folder", which
opens the folder it is in with the desktop's file manager (issue 16: an export that ends
silently leaves the user hunting for the file)."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QCoreApplication, Qt, QUrl
from PySide6.QtGui import QDesktopServices
from PySide6.QtWidgets import QMessageBox, QPushButton, QWidget


def shown_folder(written: Path) -> Path:
    """The folder "Show in Folder" opens: the one holding a file, or a PNG sequence's own."""
    return written if written.is_dir() else written.parent


def _size(written: Path) -> int:
    if written.is_dir():
        return sum(p.stat().st_size for p in written.iterdir() if p.is_file())
    return written.stat().st_size if written.exists() else 0


def show_in_folder(folder: Path) -> bool:
    """Open ``folder`` in the file manager (False when the desktop cannot)."""
    return QDesktopServices.openUrl(QUrl.fromLocalFile(str(folder)))


def notify_exported(parent: QWidget | None, written: Path) -> QMessageBox:
    """A non-blocking message naming the export, with a "Show in Folder" button; returned so
    the caller (and tests) can reach it. It deletes itself when closed."""
    def tr(text: str) -> str:
        return QCoreApplication.translate("export", text)

    folder = shown_folder(written)
    box = QMessageBox(parent)
    box.setObjectName("exportDoneMessage")
    box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    box.setIcon(QMessageBox.Icon.Information)
    box.setWindowTitle(tr("Export finished"))
    box.setText(tr("Exported {0} ({1:.1f} MB).").format(written.name, _size(written) / 1e6))
    box.setInformativeText(tr("It is in {0}").format(folder))
    button = QPushButton(tr("Show in Folder"), box)
    button.setObjectName("showInFolderButton")
    button.setToolTip(tr("Open the folder the export is in"))
    button.setProperty("folder", str(folder))
    box.addButton(button, QMessageBox.ButtonRole.ActionRole)
    ok = box.addButton(QMessageBox.StandardButton.Ok)
    ok.setToolTip(tr("Close this message"))
    button.clicked.connect(lambda: show_in_folder(folder))
    box.setModal(False)
    box.setWindowModality(Qt.WindowModality.NonModal)
    box.show()
    return box
