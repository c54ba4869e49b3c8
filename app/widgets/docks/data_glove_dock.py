"""Input → Data Glove (THESIS §6): the devices plugged in, with live status; "Glove Fingers"
shows live bend bars per finger (pyqtgraph: the filtered device bend and the calibrated one,
the rest marker, the captured range); capturing the rest pose and the range; the One Euro
filter with the lag it adds; and calibration profiles saved per device, imported, exported.
A camera glove adds a live preview of what its hand tracker sees, landmarks drawn in: the
device thread draws a small picture only while the preview shows, and the dock takes the
newest one at display rate (older ones are superseded, never queued).

The dock never reads a device itself, nor reaches into the worker thread: it sends commands to
the live session (:mod:`app.control.live_session`: set the filter, capture rest and range, use a
profile) and the main window hands it each displayed :class:`GloveReadout`."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSize, Qt, QTimer, Signal
from PySide6.QtGui import QImage, QPixmap
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QMessageBox,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

from app.control.live_session import (
    CaptureRest,
    Command,
    GloveReadout,
    LiveSession,
    SetFilter,
    SetProfile,
    StartRange,
    StopRange,
)
from app.control.performance import PERFORMANCE_BEND
from app.devices.base import DeviceInfo, DeviceStatus
from app.devices.calibration import CalibrationError
from app.devices.camera_backend import available as camera_available
from app.devices.camera_sources import IMAGE_SUFFIXES, VIDEO_SUFFIXES
from app.devices.one_euro import FilterSettings, OneEuroParams
from app.devices.registry import discover
from app.devices.vmc_osc import ANY_INTERFACE, VMC_PORT, OscGlove
from app.model.errors import PuppetFileError
from app.model.glove_profile import ProfileStore, export_profile, import_profile
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import StudioSession
from app.widgets.worker import PipelineThread

BAR_X = np.arange(5, dtype=float)
FINGER_ROW_PX = 24  # height of one finger's bar row
PREVIEW_HZ = 30
PREVIEW_MAX_HEIGHT = 240
STATUS_COLORS = {DeviceStatus.LIVE: "#2e9d4f", DeviceStatus.OPEN: "#c9a227",
                 DeviceStatus.LOST: "#c0392b", DeviceStatus.ERROR: "#c0392b"}


class DataGloveDock(StudioDock):
    device_requested = Signal(str)  # spec to open (app.devices.registry.open_device)
    device_spec_changed = Signal(str)  # the connected device now reopens as this spec
    disconnect_requested = Signal()
    guided_calibration_requested = Signal()  # the window opens the calibration wizard
    readout_shown = Signal(object)  # each GloveReadout the bars showed (the wizard listens)

    def __init__(self, session: StudioSession, parent: QWidget | None = None,
                 store: ProfileStore | None = None) -> None:
        super().__init__("dataGloveDock", self.tr("Data Glove"), session, parent)
        self.describe_toggle(self.tr("Show or hide the glove, its calibration and live bends"))
        self.store = store or ProfileStore()
        self.input: LiveSession | None = None
        self.readouts_shown = 0
        self._build()
        self.refresh_devices()
        self.set_input(None)

    # --- building -------------------------------------------------------------------------
    def _build(self) -> None:
        devices = QGroupBox(self.tr("Device"), self)
        explain(devices, self.tr("The glove the studio reads"))
        grid = QGridLayout(devices)
        self.device_combo = explain(QComboBox(devices),
                                    self.tr("Gloves found on this computer"))
        self.device_combo.setObjectName("deviceCombo")
        # a long entry (the camera's install hint) must not widen the dock: it shows whole
        # in the list and as its tooltip
        self.device_combo.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.device_combo.setMinimumContentsLength(12)
        self.rescan_button = explain(QPushButton(self.tr("Rescan"), devices),
                                     self.tr("Look again for plugged-in gloves"))
        self.rescan_button.setObjectName("rescanButton")
        self.rescan_button.clicked.connect(self.refresh_devices)
        self.connect_button = explain(QPushButton(self.tr("Connect"), devices),
                                      self.tr("Start reading the chosen glove"))
        self.connect_button.setObjectName("connectButton")
        self.connect_button.clicked.connect(self._on_connect_clicked)
        self.video_button = explain(
            QPushButton(self.tr("Video…"), devices),
            self.tr("Perform from a video or a photo of your hand, tracked as by a webcam"))
        self.video_button.setObjectName("cameraVideoButton")
        self.video_button.clicked.connect(self.choose_video)
        self.status_label = explain(QLabel(devices),
                                    self.tr("Whether samples are arriving from the glove"))
        self.status_label.setObjectName("deviceStatusLabel")
        self.status_label.setWordWrap(True)
        grid.addWidget(self.device_combo, 0, 0, 1, 3)
        grid.addWidget(self.rescan_button, 1, 0)
        grid.addWidget(self.video_button, 1, 1)
        grid.addWidget(self.connect_button, 1, 2)
        grid.addWidget(self.status_label, 2, 0, 1, 3)
        self.osc_options = self._build_osc_options(devices)
        grid.addWidget(self.osc_options, 3, 0, 1, 3)
        self.midi_learn = self._build_midi_learn(devices)
        grid.addWidget(self.midi_learn, 4, 0, 1, 3)
        self.device_combo.currentIndexChanged.connect(self._on_device_chosen)
        self.body_layout.addWidget(devices)

        self.preview_box = self._build_preview()
        self.body_layout.addWidget(self.preview_box)

        self.fingers_check = explain(
            QCheckBox(self.tr("Glove Fingers"), self),
            self.tr("Show a live bar per finger: raw and calibrated bend, rest and range"))
        self.fingers_check.setObjectName("gloveFingersCheck")
        self.fingers_check.setChecked(True)
        self.body_layout.addWidget(self.fingers_check)
        self.plot = self._build_plot()
        self.finger_bars = self._build_finger_bars(self.plot)
        self.fingers_check.toggled.connect(self.finger_bars.setVisible)
        self.body_layout.addWidget(self.finger_bars)

        calibration = QGroupBox(self.tr("Calibration"), self)
        explain(calibration, self.tr("Rest pose and range of this wearer's fingers"))
        column = QVBoxLayout(calibration)
        self.guided_button = explain(
            QPushButton(self.tr("Guided Calibration…"), calibration),
            self.tr("Step by step with a countdown: open hand, fist, rest; checks that the "
                    "hand really moved"))
        self.guided_button.setObjectName("guidedCalibrationButton")
        self.guided_button.clicked.connect(self.guided_calibration_requested)
        column.addWidget(self.guided_button)
        row = QHBoxLayout()
        column.addLayout(row)
        self.rest_button = explain(
            QPushButton(self.tr("Capture Rest"), calibration),
            self.tr("Relax the hand inside the puppet, then click: motion from here drives it"))
        self.rest_button.setObjectName("captureRestButton")
        self.rest_button.clicked.connect(self.capture_rest)
        self.range_button = explain(
            QPushButton(self.tr("Capture Range"), calibration),
            self.tr("Click, open and close the hand fully a few times, click again"))
        self.range_button.setObjectName("captureRangeButton")
        self.range_button.setCheckable(True)
        self.range_button.toggled.connect(self._on_range_toggled)
        row.addWidget(self.rest_button)
        row.addWidget(self.range_button)
        self.body_layout.addWidget(calibration)

        filtering = QGroupBox(self.tr("Filter"), self)
        explain(filtering, self.tr("One Euro filter: less jitter at rest, little lag in motion"))
        form = QFormLayout(filtering)
        form.setRowWrapPolicy(QFormLayout.RowWrapPolicy.WrapLongRows)  # a narrow dock
        self.filter_check = explain(QCheckBox(self.tr("Smooth the bends"), filtering),
                                    self.tr("Filter the glove's jitter (adds a little lag)"))
        self.filter_check.setObjectName("filterCheck")
        self.filter_check.setChecked(True)
        self.cutoff_spin = explain(QDoubleSpinBox(filtering),
                                   self.tr("Lower = steadier at rest but more lag"))
        self.cutoff_spin.setObjectName("minCutoffSpin")
        self.cutoff_spin.setRange(0.05, 30.0)
        self.cutoff_spin.setSingleStep(0.1)
        self.cutoff_spin.setSuffix(self.tr(" Hz"))
        self.cutoff_spin.setValue(PERFORMANCE_BEND.min_cutoff)
        self.beta_spin = explain(QDoubleSpinBox(filtering),
                                 self.tr("Higher = less lag when the fingers move fast"))
        self.beta_spin.setObjectName("betaSpin")
        self.beta_spin.setRange(0.0, 50.0)
        self.beta_spin.setSingleStep(0.1)
        self.beta_spin.setValue(PERFORMANCE_BEND.beta)
        self.lag_label = explain(QLabel(filtering),
                                 self.tr("The most lag the filter adds (with the hand still)"))
        self.lag_label.setObjectName("filterLagLabel")
        form.addRow(self.filter_check)
        form.addRow(self.tr("Minimum cutoff"), self.cutoff_spin)
        form.addRow(self.tr("Speed coefficient"), self.beta_spin)
        form.addRow(self.tr("Adds lag"), self.lag_label)
        for signal in (self.filter_check.toggled, self.cutoff_spin.valueChanged,
                       self.beta_spin.valueChanged):
            signal.connect(self._on_filter_changed)
        self.body_layout.addWidget(filtering)

        profiles = QGroupBox(self.tr("Profiles"), self)
        explain(profiles, self.tr("Calibrations kept per glove"))
        grid = QGridLayout(profiles)
        buttons = (
            ("saveProfileButton", self.tr("Save"),
             self.tr("Keep this calibration for this glove"), self.save_profile),
            ("loadProfileButton", self.tr("Load"),
             self.tr("Use the calibration kept for this glove"), self.load_profile),
            ("importProfileButton", self.tr("Import…"),
             self.tr("Read a calibration from a file"), self.import_profile),
            ("exportProfileButton", self.tr("Export…"),
             self.tr("Write this calibration to a file"), self.export_profile),
        )
        self.profile_buttons: dict[str, QPushButton] = {}
        for index, (name, text, tip, slot) in enumerate(buttons):
            button = explain(QPushButton(text, profiles), tip)
            button.setObjectName(name)
            button.clicked.connect(slot)
            grid.addWidget(button, index // 2, index % 2)
            self.profile_buttons[name] = button
        self.body_layout.addWidget(profiles)
        self.finish()
        self._on_filter_changed()

    def _build_preview(self) -> QGroupBox:
        box = QGroupBox(self.tr("Camera"), self)
        box.setObjectName("cameraPreviewBox")
        explain(box, self.tr("What the hand tracker sees: the driving hand green, others grey"))
        layout = QGridLayout(box)
        self.preview_label = explain(
            QLabel(box), self.tr("Live camera picture with the tracked hand drawn in"))
        self.preview_label.setObjectName("cameraPreview")
        self.preview_label.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.preview_label.setMinimumSize(160, 120)
        self.preview_label.setMaximumHeight(PREVIEW_MAX_HEIGHT)
        self.preview_caption = explain(QLabel(box),
                                       self.tr("Which hand drives and how sure the tracker is"))
        self.preview_caption.setObjectName("cameraPreviewCaption")
        layout.addWidget(self.preview_label, 0, 0)
        layout.addWidget(self.preview_caption, 1, 0)
        box.setVisible(False)
        self.previews_shown = 0
        self._preview_seq = -1
        self._preview_timer = QTimer(self)
        self._preview_timer.setInterval(round(1000 / PREVIEW_HZ))
        self._preview_timer.timeout.connect(self.show_preview)
        return box

    def _camera_preview(self):
        """The camera glove's preview mailbox, or None for any other device."""
        device = getattr(self.input, "device", None)
        return getattr(device, "preview", None)

    def _start_preview(self) -> None:
        preview = self._camera_preview()
        self.preview_box.setVisible(preview is not None)
        if preview is None:
            self._preview_timer.stop()
            return
        preview.wanted = True
        self._preview_seq = -1
        self.preview_label.clear()
        self.preview_caption.setText(self.tr("Waiting for the camera…"))
        self._preview_timer.start()

    def _stop_preview(self) -> None:
        preview = self._camera_preview()
        if preview is not None:
            preview.wanted = False
        self._preview_timer.stop()
        self.preview_box.setVisible(False)

    def show_preview(self) -> bool:
        """Show the newest camera picture if there is a new one (GUI thread). The picture is
        drawn and scaled on the device thread; here it is only wrapped and shown."""
        preview = self._camera_preview()
        picture = preview.latest() if preview is not None else None
        if picture is None or picture.seq == self._preview_seq:
            return False
        self._preview_seq = picture.seq
        h, w = picture.rgb.shape[:2]
        image = QImage(picture.rgb.data, w, h, 3 * w, QImage.Format.Format_RGB888)
        pixmap = QPixmap.fromImage(image)  # copies the pixels
        room = self.preview_label.contentsRect().size().boundedTo(QSize(w, PREVIEW_MAX_HEIGHT))
        if room.width() < w or room.height() < h:
            pixmap = pixmap.scaled(room, Qt.AspectRatioMode.KeepAspectRatio,
                                   Qt.TransformationMode.FastTransformation)
        self.preview_label.setPixmap(pixmap)
        if picture.hands:
            hand = self.tr("left hand") if picture.label == "left" else self.tr("right hand")
            self.preview_caption.setText(self.tr("{0}, {1:.0%} sure · {2} in view").format(
                hand, picture.score, picture.hands))
        else:
            self.preview_caption.setText(self.tr("No hand in view"))
        self.previews_shown += 1
        return True

    def _build_plot(self) -> pg.PlotWidget:
        """One horizontal bar per finger, thumb on top: the finger names stand to the left
        as labels with all the room they need (German “Kleiner Finger” too), never as axis
        ticks crowding each other under narrow bars."""
        plot = pg.PlotWidget(self, background=None)
        plot.setObjectName("gloveFingersPlot")
        explain(plot, self.tr("Grey: filtered glove bend · green: calibrated · "
                              "line: rest pose · frame: captured range"))
        plot.setMinimumHeight(FINGER_ROW_PX * 5)
        plot.setMouseEnabled(False, False)
        plot.hideButtons()
        plot.setMenuEnabled(False)
        plot.setXRange(0.0, 1.0, padding=0.02)
        plot.setYRange(-0.5, 4.5, padding=0)  # one row per fifth: beside its label
        plot.getViewBox().invertY(True)
        plot.hideAxis("bottom")
        plot.hideAxis("left")
        plot.getPlotItem().layout.setContentsMargins(0, 0, 0, 0)
        zeros = np.zeros(5)
        self.range_bars = pg.BarGraphItem(x0=zeros, y=BAR_X, width=np.ones(5), height=0.8,
                                          brush=pg.mkBrush(80, 120, 200, 40),
                                          pen=pg.mkPen(80, 120, 200, 160))
        self.raw_bars = pg.BarGraphItem(x0=zeros, y=BAR_X - 0.17, width=zeros, height=0.3,
                                        brush=pg.mkBrush(150, 150, 150), pen=None)
        self.calibrated_bars = pg.BarGraphItem(x0=zeros, y=BAR_X + 0.17, width=zeros,
                                               height=0.3, brush=pg.mkBrush(46, 157, 79),
                                               pen=None)
        self.rest_markers = pg.ScatterPlotItem(x=zeros, y=BAR_X, symbol="|", size=24,
                                               pen=pg.mkPen(20, 20, 20, width=2))
        for item in (self.range_bars, self.raw_bars, self.calibrated_bars, self.rest_markers):
            plot.addItem(item)
        return plot

    def finger_names(self) -> list[str]:
        return [self.tr("Thumb"), self.tr("Index"), self.tr("Middle"), self.tr("Ring"),
                self.tr("Pinky")]

    def _build_finger_bars(self, plot: pg.PlotWidget) -> QWidget:
        """The finger names in a column, each level with its bar."""
        box = QWidget(self)
        box.setObjectName("gloveFingerBars")
        grid = QGridLayout(box)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setVerticalSpacing(0)
        self.finger_name_labels: list[QLabel] = []
        for i, name in enumerate(self.finger_names()):
            label = explain(QLabel(name, box), self.tr("The bar beside: this finger's bend"))
            label.setObjectName(f"fingerName{i}Label")
            label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            grid.addWidget(label, i, 0)
            grid.setRowStretch(i, 1)
            self.finger_name_labels.append(label)
        grid.addWidget(plot, 0, 1, 5, 1)
        grid.setColumnStretch(1, 1)
        return box

    # --- devices --------------------------------------------------------------------------
    def _build_osc_options(self, parent: QWidget) -> QWidget:
        """Port and bind address of the OSC / VMC listener (shown when it is chosen)."""
        box = QWidget(parent)
        box.setObjectName("oscOptions")
        row = QHBoxLayout(box)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(QLabel(self.tr("UDP port"), box))
        self.osc_port_spin = explain(QSpinBox(box),
                                     self.tr("The UDP port OSC / VMC senders send to"))
        self.osc_port_spin.setObjectName("oscPortSpin")
        self.osc_port_spin.setRange(1, 65535)
        self.osc_port_spin.setValue(VMC_PORT)
        self.osc_all_check = explain(
            QCheckBox(self.tr("Listen on all interfaces"), box),
            self.tr("Also take packets from other devices on the network (a phone, a second "
                    "computer); off: only programs on this computer can send"))
        self.osc_all_check.setObjectName("oscAllInterfacesCheck")
        row.addWidget(self.osc_port_spin)
        row.addWidget(self.osc_all_check)
        row.addStretch(1)
        box.hide()
        return box

    def _build_midi_learn(self, parent: QWidget) -> QWidget:
        """Learn: the next MIDI control that moves drives the chosen finger."""
        box = QWidget(parent)
        box.setObjectName("midiLearn")
        grid = QGridLayout(box)
        grid.setContentsMargins(0, 0, 0, 0)
        names = (self.tr("Thumb"), self.tr("Index"), self.tr("Middle"), self.tr("Ring"),
                 self.tr("Pinky"))
        self.learn_buttons: list[QPushButton] = []
        for i, name in enumerate(names):
            button = explain(QPushButton(name, box),
                             self.tr("Learn: click, then move the MIDI control that should "
                                     "drive this finger"))
            button.setObjectName(f"midiLearn{i}Button")
            button.clicked.connect(lambda _=False, f=i: self.learn_midi(f))
            grid.addWidget(button, 0, i)
            self.learn_buttons.append(button)
        self.learn_label = explain(QLabel(self.tr("Choose each finger's control by moving it"),
                                          box),
                                   self.tr("Which MIDI control drives which finger"))
        self.learn_label.setObjectName("midiLearnLabel")
        grid.addWidget(self.learn_label, 1, 0, 1, 5)
        self._learn_timer = QTimer(self)
        self._learn_timer.setInterval(100)
        self._learn_timer.timeout.connect(self._poll_learn)
        box.hide()
        return box

    def device_label(self, info: DeviceInfo) -> str:
        """The device's name in the studio's language (the device layer names it in
        English, for logs and the command line)."""
        if info.kind == "simulated":
            script = info.spec.partition(":")[2].partition("?")[0] or "talk"
            scripts = {"talk": self.tr("talk"), "open-close": self.tr("open-close"),
                       "wave": self.tr("wave"), "idle": self.tr("idle"),
                       "sliders": self.tr("sliders")}
            return self.tr("Simulated glove ({0})").format(scripts.get(script, script))
        if info.kind == "osc":
            port = info.identity.partition(":")[2]
            where = (self.tr("all interfaces") if ANY_INTERFACE in info.spec
                     else info.name.rpartition("(")[2].rstrip(")"))
            return self.tr("OSC / VMC on UDP port {0} ({1})").format(port, where)
        if info.identity == "camera:unavailable":
            hint = info.name.partition(":")[2].strip()
            return self.tr("Camera hand tracking — install: {0}").format(hint)
        if info.kind == "camera" and info.name.endswith(" (hand tracking)"):
            return self.tr("{0} (hand tracking)").format(
                info.name.removesuffix(" (hand tracking)").replace("Camera", self.tr("Camera"),
                                                                  1))
        return info.name

    def retranslate(self) -> None:
        """After a language switch: the device names and the status in the new one."""
        self.refresh_devices()
        status = self.status_label.property("deviceStatus")
        self._show_status(DeviceStatus(status) if status else DeviceStatus.CLOSED)

    def chosen_spec(self) -> str | None:
        """The device the Connect button opens: the chosen entry, with the OSC listener's
        port and bind address filled in."""
        spec = self.device_combo.currentData()
        if not spec:
            return None
        if str(spec).startswith("osc"):
            port = self.osc_port_spin.value()
            return (f"osc:{ANY_INTERFACE}:{port}" if self.osc_all_check.isChecked()
                    else f"osc:{port}")
        return str(spec)

    def _on_device_chosen(self, *_args) -> None:
        self.osc_options.setVisible(str(self.device_combo.currentData() or "").startswith(
            "osc"))

    # --- MIDI learn -----------------------------------------------------------------------
    def _midi_device(self):
        device = getattr(self.input, "device", None)
        return device if hasattr(device, "learn") and hasattr(device, "decoder") else None

    def learn_midi(self, finger: int) -> None:
        """"Move the control you want": the next controller that moves drives ``finger``."""
        device = self._midi_device()
        if device is None:
            return
        device.learn(finger)
        self.learn_label.setText(self.tr("Move the control you want for the {0}…")
                                 .format(self.learn_buttons[finger].text().lower()))
        self._learn_timer.start()

    def _poll_learn(self) -> None:
        device = self._midi_device()
        if device is None:
            self._learn_timer.stop()
            return
        learned = device.decoder.learned
        if learned is None:
            return
        self._learn_timer.stop()
        finger, control = learned
        self.learn_label.setText(self.tr("{0} follows control {1}")
                                 .format(self.learn_buttons[finger].text(), control))
        self.device_spec_changed.emit(device.info.spec)  # reopened with this mapping

    def refresh_devices(self) -> list[DeviceInfo]:
        found = discover()
        # an OSC / VMC listener can always be started (senders: phones, trackers, tools)
        found.append(OscGlove().info)
        current = self.device_combo.currentData()
        self.device_combo.clear()
        for info in found:
            self.device_combo.addItem(self.device_label(info), info.spec)
            row = self.device_combo.count() - 1
            self.device_combo.setItemData(row, info.identity, 3)
            self.device_combo.setItemData(row, self.device_label(info),
                                          Qt.ItemDataRole.ToolTipRole)
            if info.identity == "camera:unavailable":  # the line says how to install it
                self.device_combo.model().item(row).setEnabled(False)
        self.video_button.setEnabled(camera_available())
        index = self.device_combo.findData(current)
        if index < 0:  # the first device that can be chosen
            index = next((i for i in range(self.device_combo.count())
                          if self.device_combo.model().item(i).isEnabled()), 0)
        self.device_combo.setCurrentIndex(index)
        return found

    def choose_video(self, path: str | Path | None = None) -> str | None:
        """Play a video (or one photo) as the camera glove: asks for the file, then
        requests the device ``camera:PATH``."""
        if path is None:
            suffixes = " ".join(f"*{x}" for x in (*VIDEO_SUFFIXES, *IMAGE_SUFFIXES))
            path, _ = QFileDialog.getOpenFileName(
                self, self.tr("Perform from a Video"), "",
                self.tr("Videos and photos ({0})").format(suffixes))
            if not path:
                return None
        spec = f"camera:{path}"
        self.device_requested.emit(spec)
        return spec

    def _on_connect_clicked(self) -> None:
        if self.input is not None:
            self.disconnect_requested.emit()
        elif self.chosen_spec():
            self.device_requested.emit(str(self.chosen_spec()))

    def set_input(self, glove: LiveSession | None) -> None:
        """The live session now running (None: none). It starts from the profile kept for
        its glove, if any."""
        if glove is not self.input:
            self._stop_preview()
        self.input = glove
        connected = glove is not None
        self.midi_learn.setVisible(self._midi_device() is not None)
        self.connect_button.setText(self.tr("Disconnect") if connected else self.tr("Connect"))
        for widget in (self.rest_button, self.range_button, *self.profile_buttons.values()):
            widget.setEnabled(connected)
        self.profile_buttons["importProfileButton"].setEnabled(connected)
        if not connected:
            self.range_button.setChecked(False)
            self._show_status(DeviceStatus.CLOSED)
            return
        self._show_filter(glove.performance.filter.settings)
        self._start_preview()
        for message in list(glove.messages):  # e.g. a damaged saved profile
            self._warn(self.tr("Damaged glove profile"), message)
        glove.messages.clear()

    def _send(self, command: Command, wait: float = 0.0) -> Command:
        """Queue a command for the session's next tick; ``wait`` > 0 waits that long for it
        to be carried out (its error then raises here). Without a ticking thread (the
        performance stopped) the session carries it out at once."""
        assert self.input is not None
        self.input.submit(command)
        window = self.window()
        pipeline = getattr(window, "pipeline", None)
        if not isinstance(pipeline, PipelineThread) or not pipeline.running:
            self.input.drain()
        if wait > 0:
            try:
                error = command.done.exception(timeout=wait)
            except TimeoutError:  # the worker is busy: it is carried out all the same
                return command
            if error is not None:
                raise error
        return command

    def send(self, command: Command, wait: float = 0.0) -> Command:
        """Send a command to the live session (the calibration wizard's way in)."""
        return self._send(command, wait)

    def _status_text(self, status: DeviceStatus) -> str:
        return {
            DeviceStatus.CLOSED: self.tr("Not connected"),
            DeviceStatus.OPEN: self.tr("Connected, waiting for samples"),
            DeviceStatus.LIVE: self.tr("Live"),
            DeviceStatus.LOST: self.tr("Lost — plug the glove back in"),
            DeviceStatus.FINISHED: (self.tr("Video ended") if self._camera_preview() is not None
                                    else self.tr("Take finished")),
            DeviceStatus.ERROR: self.tr("Cannot be opened"),
        }[status]

    def _show_status(self, status: DeviceStatus) -> None:
        self.status_label.setText(self._status_text(status))
        color = STATUS_COLORS.get(status, "palette(text)")
        self.status_label.setStyleSheet(f"color: {color}; font-weight: bold;")
        self.status_label.setProperty("deviceStatus", status.value)

    # --- live bars ------------------------------------------------------------------------
    def show_readout(self, readout: GloveReadout | None) -> None:
        """One displayed frame (GUI thread, at display rate)."""
        if readout is None:
            return
        self._show_status(readout.status)
        self.readouts_shown += 1
        self.readout_shown.emit(readout)
        if not self.plot.isVisible():
            return
        low, high = np.array(readout.minimum), np.array(readout.maximum)
        self.range_bars.setOpts(x0=low, width=np.maximum(high - low, 0.0))
        self.raw_bars.setOpts(width=np.array(readout.raw))
        self.calibrated_bars.setOpts(width=np.array(readout.calibrated))
        self.rest_markers.setData(x=np.array(readout.rest), y=BAR_X)
        self.lag_label.setText(self.tr("{0:.0f} ms").format(1000 * readout.filter_lag))

    def bar_heights(self) -> tuple[np.ndarray, np.ndarray]:
        """(raw, calibrated) bar lengths as drawn."""
        return (np.array(self.raw_bars.opts["width"], dtype=float),
                np.array(self.calibrated_bars.opts["width"], dtype=float))

    # --- calibration ----------------------------------------------------------------------
    def capture_rest(self) -> None:
        if self.input is None:
            return
        try:
            self._send(CaptureRest(), wait=2.0)
        except CalibrationError as error:
            self._warn(self.tr("Rest pose not captured"), str(error))

    def _on_range_toggled(self, tracking: bool) -> None:
        if self.input is None:
            return
        if tracking:
            self._send(StartRange())
            self.range_button.setText(self.tr("Stop Range"))
        else:
            self._send(StopRange())
            self.range_button.setText(self.tr("Capture Range"))

    def filter_settings(self) -> FilterSettings:
        # the dock starts from the performance's own bend filter, so the puppet is filtered
        # exactly as ``perform`` filters it until the user changes something
        params = OneEuroParams(self.cutoff_spin.value(), self.beta_spin.value(),
                               PERFORMANCE_BEND.d_cutoff)
        return FilterSettings(bends=(params,) * 5, enabled=self.filter_check.isChecked())

    def _show_filter(self, settings: FilterSettings) -> None:
        """Show the filter the session runs (the dock's own, or the one a replayed take was
        recorded through) without sending it back."""
        widgets = (self.filter_check, self.cutoff_spin, self.beta_spin)
        for widget in widgets:
            widget.blockSignals(True)
        try:
            self.filter_check.setChecked(settings.enabled)
            self.cutoff_spin.setValue(settings.bends[0].min_cutoff)
            self.beta_spin.setValue(settings.bends[0].beta)
        finally:
            for widget in widgets:
                widget.blockSignals(False)
        for spin in (self.cutoff_spin, self.beta_spin):
            spin.setEnabled(settings.enabled)
        lag = max(p.lag() for p in settings.bends) if settings.enabled else 0.0
        self.lag_label.setText(self.tr("{0:.0f} ms").format(1000 * lag))

    def _on_filter_changed(self, *_args) -> None:
        settings = self.filter_settings()
        for spin in (self.cutoff_spin, self.beta_spin):
            spin.setEnabled(settings.enabled)
        lag = max(settings.bends[i].lag() for i in range(5)) if settings.enabled else 0.0
        self.lag_label.setText(self.tr("{0:.0f} ms").format(1000 * lag))
        if self.input is not None:
            self._send(SetFilter(settings))

    # --- profiles -------------------------------------------------------------------------
    def _warn(self, title: str, text: str) -> None:
        QMessageBox.warning(self, title, text)

    def save_profile(self) -> Path | None:
        if self.input is None:
            return None
        profile = self.input.profile_copy
        profile.device = self.input.identity
        try:
            return self.store.save(profile)
        except (OSError, ValueError) as error:
            self._warn(self.tr("Profile not saved"), str(error))
            return None

    def load_profile(self) -> bool:
        if self.input is None:
            return False
        try:
            profile = self.store.load(self.input.identity)
        except PuppetFileError as error:
            self._warn(self.tr("Damaged glove profile"), str(error))
            return False
        if profile is None:
            self._warn(self.tr("No profile"),
                       self.tr("No calibration has been saved for this glove yet."))
            return False
        self._send(SetProfile(profile))
        return True

    def import_profile(self, path: str | Path | None = None) -> bool:
        if self.input is None:
            return False
        if path is None:
            path, _ = QFileDialog.getOpenFileName(self, self.tr("Import Glove Profile"), "",
                                                  self.tr("Glove profiles (*.json)"))
            if not path:
                return False
        try:
            profile = import_profile(path)
        except PuppetFileError as error:
            self._warn(self.tr("Cannot import profile"), str(error))
            return False
        profile.device = self.input.identity
        self._send(SetProfile(profile))
        return True

    def export_profile(self, path: str | Path | None = None) -> Path | None:
        if self.input is None:
            return None
        if path is None:
            path, _ = QFileDialog.getSaveFileName(self, self.tr("Export Glove Profile"),
                                                  "glove-profile.json",
                                                  self.tr("Glove profiles (*.json)"))
            if not path:
                return None
        try:
            return export_profile(self.input.profile_copy, path)
        except (OSError, PuppetFileError) as error:
            self._warn(self.tr("Cannot export profile"), str(error))
            return None
