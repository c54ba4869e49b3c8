"""File → Export…: the options dialog (GLB / BVH / MP4 / PNG sequence, frame rate, size) and
the run with a progress dialog that can be cancelled.

The bake and the GLB / BVH writing run on a background thread (``app.widgets.take_jobs``);
video frames are rendered with OpenGL on the GUI thread, one frame per event-loop turn, so the
window keeps repainting either way. Every exporter writes atomically: a cancelled or failed
export leaves no file behind. Problems are a dialog naming the file.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from PySide6.QtCore import QCoreApplication, QEventLoop, Qt, QTimer
from PySide6.QtWidgets import (
    QApplication,
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLineEdit,
    QMessageBox,
    QProgressDialog,
    QPushButton,
    QSpinBox,
    QWidget,
)

from app.model.errors import PuppetFileError
from app.model.puppet import Puppet
from app.takes.bake import Bake, BakeStream, Cancelled
from app.takes.take import PerformanceTake
from app.widgets.docks.common import explain
from app.widgets.take_jobs import (
    EXPORT_FORMATS,
    BackgroundJob,
    ExportOptions,
    bake_and_write,
    puppet_for_thread,
    target_path,
)

POLL_MS = 40
STEPS = 1000


class ExportDialog(QDialog):
    """Asks where and how to export the take the timeline plays."""

    def __init__(self, take_name: str, start: Path, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("exportDialog")
        self.setWindowTitle(self.tr("Export “{0}”").format(take_name))
        form = QFormLayout(self)
        self.format_combo = QComboBox(self)
        self.format_combo.setObjectName("exportFormatCombo")
        for kind, text in (("glb", self.tr("glTF binary (.glb): skin and rig")),
                           ("bvh", self.tr("BVH motion (.bvh): the rig's chains")),
                           ("mp4", self.tr("MP4 video (.mp4)")),
                           ("png", self.tr("PNG sequence (a folder of images)"))):
            self.format_combo.addItem(text, kind)
        explain(self.format_combo, self.tr("What to write: a 3D file or rendered images"))
        self.format_combo.currentIndexChanged.connect(self._on_format_changed)
        form.addRow(self.tr("Format"), self.format_combo)
        row = QHBoxLayout()
        self.path_edit = QLineEdit(str(start), self)
        self.path_edit.setObjectName("exportPathEdit")
        explain(self.path_edit, self.tr("The file (or, for PNG, the folder) to write"))
        browse = QPushButton(self.tr("Browse…"), self)
        browse.setObjectName("exportBrowseButton")
        explain(browse, self.tr("Choose the file to write"))
        browse.clicked.connect(self._browse)
        row.addWidget(self.path_edit, 1)
        row.addWidget(browse)
        form.addRow(self.tr("File"), row)
        self.fps_spin = QDoubleSpinBox(self)
        self.fps_spin.setObjectName("exportFpsSpin")
        self.fps_spin.setRange(1.0, 240.0)
        self.fps_spin.setDecimals(1)
        self.fps_spin.setValue(30.0)
        self.fps_spin.setSuffix(self.tr(" fps"))
        explain(self.fps_spin, self.tr("Frames per second written (the skin is still "
                                       "simulated at the performance rate)"))
        form.addRow(self.tr("Frame rate"), self.fps_spin)
        self.width_spin, self.height_spin = QSpinBox(self), QSpinBox(self)
        for spin, name, value, tip in (
                (self.width_spin, "exportWidthSpin", 640, self.tr("Video width in pixels")),
                (self.height_spin, "exportHeightSpin", 360, self.tr("Video height in pixels"))):
            spin.setObjectName(name)
            spin.setRange(16, 4096)
            spin.setSingleStep(2)
            spin.setValue(value)
            explain(spin, tip)
        size = QHBoxLayout()
        size.addWidget(self.width_spin)
        size.addWidget(self.height_spin)
        form.addRow(self.tr("Size (video)"), size)
        self.smooth_check = QCheckBox(self.tr("Smooth edges"), self)
        self.smooth_check.setObjectName("exportSmoothCheck")
        self.smooth_check.setChecked(True)
        explain(self.smooth_check, self.tr(
            "Smooth the puppet's outline and the floor lines (4x multisampling, as the main "
            "view draws them). Off renders about three times faster without a graphics card, "
            "with stepped edges."))
        form.addRow("", self.smooth_check)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self)
        buttons.button(QDialogButtonBox.StandardButton.Ok).setText(self.tr("Export"))
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self._on_format_changed()

    @property
    def kind(self) -> str:
        return str(self.format_combo.currentData())

    def _on_format_changed(self) -> None:
        video = self.kind in ("mp4", "png")
        self.width_spin.setEnabled(video)
        self.height_spin.setEnabled(video)
        self.smooth_check.setEnabled(video)
        text = self.path_edit.text().strip()
        if text:
            self.path_edit.setText(str(Path(text).with_suffix(EXPORT_FORMATS[self.kind])))

    def _browse(self) -> None:
        suffix = EXPORT_FORMATS[self.kind]
        name, _ = QFileDialog.getSaveFileName(
            self, self.tr("Export To"), self.path_edit.text(),
            self.tr("{0} files (*{1})").format(self.kind.upper(), suffix))
        if name:
            self.path_edit.setText(name)

    def options(self) -> ExportOptions | None:
        text = self.path_edit.text().strip()
        if not text:
            return None
        path = Path(text).expanduser()
        suffix = EXPORT_FORMATS[self.kind]
        if path.suffix.lower() != suffix:
            path = path.with_name(path.name + suffix)
        return ExportOptions(path, self.kind, float(self.fps_spin.value()),
                             (int(self.width_spin.value()), int(self.height_spin.value())),
                             samples=4 if self.smooth_check.isChecked() else 0)


def ask_export_options(take_name: str, start: Path, parent: QWidget | None) -> \
        ExportOptions | None:
    dialog = ExportDialog(take_name, start, parent)
    try:
        if dialog.exec() != QDialog.DialogCode.Accepted:
            return None
        return dialog.options()
    finally:
        dialog.deleteLater()


def _problem(options: ExportOptions) -> str | None:
    """Refuse up front what cannot work (before any simulation runs)."""
    target = target_path(options)
    if not target.parent.is_dir():
        return QCoreApplication.translate("export", "The folder {0} does not exist.").format(
            target.parent)
    if options.kind == "mp4" and (options.size[0] % 2 or options.size[1] % 2):
        return QCoreApplication.translate("export", "MP4 needs an even width and height.")
    if options.kind == "png" and target.exists() and any(target.iterdir()):
        return QCoreApplication.translate(
            "export", "The folder {0} is not empty; choose a new folder for the PNG "
            "sequence.").format(target)
    return None


def show_export_error(parent: QWidget | None, options: ExportOptions, message: str) -> None:
    target = target_path(options)
    title = QCoreApplication.translate("export", "Cannot export")
    text = QCoreApplication.translate("export", "The file {0} could not be written.").format(
        target.name)
    QMessageBox.critical(parent, title, f"{text}\n\n{message}\n\n{target}")


def run_export(parent: QWidget | None, puppet: Puppet, make_take: Callable[[], PerformanceTake],
               options: ExportOptions, look=None) -> Path | None:
    """Export with a progress dialog; returns what was written, or None (cancelled, failed:
    then nothing is on disk and the user has been told why). ``look``
    (``app.widgets.video_export.ViewLook``, the main view's) is how a video is framed."""
    problem = _problem(options)
    if problem is not None:
        show_export_error(parent, options, problem)
        return None
    dialog = QProgressDialog(parent)
    dialog.setObjectName("exportProgressDialog")
    dialog.setWindowTitle(QCoreApplication.translate("export", "Exporting {0}").format(
        target_path(options).name))
    dialog.setLabelText(QCoreApplication.translate("export", "Simulating the take…"))
    dialog.setCancelButtonText(QCoreApplication.translate("export", "Cancel"))
    dialog.setRange(0, STEPS)
    dialog.setWindowModality(Qt.WindowModality.WindowModal)
    dialog.setMinimumDuration(0)
    dialog.setAutoClose(False)
    dialog.setAutoReset(False)
    dialog.setValue(0)
    job = bake_and_write(puppet_for_thread(puppet), make_take, options)
    video = options.kind in ("mp4", "png")
    try:
        # a video is rendered from the bake as it comes (the job hands it over at once)
        _wait(job, dialog, handed=video)
        if job.cancelled or dialog.wasCanceled():
            return None
        if job.error is not None:
            show_export_error(parent, options, _describe(job.error))
            return None
        if video and isinstance(job.handed, Bake | BakeStream):
            return _render_video(parent, puppet, job.handed, options, dialog, look)
        return target_path(options)
    finally:
        job.stop()
        dialog.reset()
        dialog.close()
        dialog.deleteLater()


def _wait(job: BackgroundJob, dialog: QProgressDialog, handed: bool = False) -> None:
    """Keep the window alive while the job runs (with ``handed``: until it has handed
    something over); Cancel tells the job to stop."""
    loop = QEventLoop()
    timer = QTimer()
    timer.setInterval(POLL_MS)

    def poll() -> None:
        done, total = job.progress()
        dialog.setValue(int(STEPS * min(done, total) / total))
        if job.stage == "writing":
            dialog.setLabelText(QCoreApplication.translate("export", "Writing the file…"))
        if dialog.wasCanceled():
            job.cancel()
        if not job.running or (handed and job.handed_over):
            loop.quit()

    timer.timeout.connect(poll)
    timer.start()
    if job.running and not (handed and job.handed_over):
        loop.exec()
    timer.stop()


def _render_video(parent, puppet: Puppet, bake: Bake | BakeStream, options: ExportOptions,
                  dialog: QProgressDialog, look=None) -> Path | None:
    """Render the frames here (OpenGL lives on the GUI thread) as the bake thread hands them
    over, letting the event loop run after each one — and while a frame is still being
    simulated — so the window repaints and Cancel is heard."""
    from app.widgets.video_export import export_video

    dialog.setLabelText(QCoreApplication.translate("export", "Simulating and rendering the "
                                                             "video…"))

    def progress(done: int, total: int) -> bool:
        dialog.setValue(int(STEPS * done / max(1, total)))  # frames written of all
        QApplication.processEvents()
        return dialog.wasCanceled()

    try:
        return export_video(options.path, puppet, bake, options.size, progress, look,
                            samples=options.samples)
    except Cancelled:
        return None
    except (ValueError, OSError, RuntimeError) as error:
        show_export_error(parent, options, _describe(error))
        return None


def _describe(error: BaseException) -> str:
    if isinstance(error, PuppetFileError):
        return str(error)
    if isinstance(error, OSError):
        return error.strerror or str(error)
    return str(error)


__all__ = ["Cancelled", "ExportDialog", "ask_export_options", "run_export"]
