"""Options → Inner Layer…: the inner layer's density (about how many inner points) and inset
(how far toward the medial surface they sit) as puppet settings, saved with the puppet;
Rebuild makes a new layer with them and cuts the cut elements again, as one undo step."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QApplication,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QSpinBox,
    QWidget,
)

from app.model.errors import MeshVolumeError
from app.model.puppet import InnerLayerParameters
from app.model.ranges import range_of
from app.solver.inner_layer_edit import rebuild_inner_layer_edit
from app.widgets.session import StudioSession


class InnerLayerDialog(QDialog):
    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("innerLayerDialog")
        self.setWindowTitle(self.tr("Inner Layer"))
        self.session = session
        form = QFormLayout(self)
        layer = session.puppet.inner_layer
        current = layer.parameters if layer is not None else InnerLayerParameters()
        self.count_spin = QSpinBox(self)
        self.count_spin.setObjectName("innerLayerCount")
        r = range_of(InnerLayerParameters, "target_count")
        self.count_spin.setRange(int(r.low), int(r.high))
        self.count_spin.setValue(int(current.target_count))
        self.count_spin.setToolTip(self.tr(
            "About how many inner points the reduced model has: more follow the shape more "
            "closely, fewer make the skin cheaper (never more than the hull's vertices)"))
        form.addRow(self.tr("Density (points)"), self.count_spin)
        self.inset_spin = QDoubleSpinBox(self)
        self.inset_spin.setObjectName("innerLayerInset")
        r = range_of(InnerLayerParameters, "inset")
        self.inset_spin.setRange(r.low, r.high)
        self.inset_spin.setDecimals(2)
        self.inset_spin.setSingleStep(0.05)
        self.inset_spin.setValue(float(current.inset))
        self.inset_spin.setToolTip(self.tr(
            "How far the inner points sit from the hull toward its middle: 0 on the hull, "
            "1 on the medial surface"))
        form.addRow(self.tr("Inset"), self.inset_spin)
        self.info_label = QLabel(self)
        self.info_label.setObjectName("innerLayerInfo")
        self.info_label.setWordWrap(True)
        self.info_label.setToolTip(self.tr("The inner layer the puppet has now"))
        form.addRow(self.info_label)
        buttons = QDialogButtonBox(self)
        self.rebuild_button = buttons.addButton(self.tr("Rebuild"),
                                                QDialogButtonBox.ButtonRole.AcceptRole)
        self.rebuild_button.setObjectName("innerLayerRebuild")
        self.rebuild_button.setToolTip(self.tr(
            "Build the inner layer again with these settings and cut the cut bones and boxes "
            "again (one undo step)"))
        self.rebuild_button.clicked.connect(self.rebuild)
        close = buttons.addButton(QDialogButtonBox.StandardButton.Close)
        close.setToolTip(self.tr("Close without rebuilding"))
        close.clicked.connect(self.reject)
        form.addRow(buttons)
        self._show_info()

    def _show_info(self) -> None:
        layer = self.session.puppet.inner_layer
        if layer is None:
            self.info_label.setText(self.tr("The puppet has no hull yet."))
            self.rebuild_button.setEnabled(False)
            return
        self.info_label.setText(self.tr("Now: {0} inner points for {1} hull vertices.").format(
            len(layer.points), len(layer.vertex_to_inner)))

    def parameters(self) -> InnerLayerParameters:
        return InnerLayerParameters(target_count=self.count_spin.value(),
                                    inset=round(self.inset_spin.value(), 6))

    def rebuild(self) -> bool:
        """Rebuild with the chosen settings as one undo step; False (and why) on failure."""
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            edit = rebuild_inner_layer_edit(self.session.puppet, self.parameters())
        except (ValueError, MeshVolumeError) as error:
            self.info_label.setText(str(error))
            return False
        finally:
            QApplication.restoreOverrideCursor()
        self.session.push(edit)
        self._show_info()
        return True
