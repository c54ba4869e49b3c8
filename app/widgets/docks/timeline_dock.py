"""The Timeline dock (issue 7): the puppet's takes, play / pause / scrub / loop, recording from
the live performance (armed channels, countdown, slow motion) and layering (per take: the
channels it drives and a punch-in range).

Takes live in ``PUPPET.takes/`` (:class:`~app.takes.take.TakeLibrary`); a puppet that has no
file yet keeps them in memory until it is saved. Recording runs on the frame worker's thread
(:class:`~app.widgets.take_jobs.SessionRecorder`). Playback shows baked frames at real time:
a take is baked once on a background thread (its frames are shown as they become ready) and
kept by its simulation key (:func:`app.takes.bake.simulation_key`: the take, the puppet's
rig, skin, connections, calibration, the filter it was recorded through), so playing it again,
or going back to it, re-simulates nothing; an edit the simulation notices re-bakes it.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QSlider,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from app.model.errors import PuppetFileError
from app.takes.bake import simulation_key
from app.takes.playback import LayerStack, PlaybackClock
from app.takes.take import Channel, PerformanceTake, RecordState, TakeLibrary, channels_for
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import StudioSession
from app.widgets.take_jobs import (
    BackgroundJob,
    PlaybackFrames,
    SessionRecorder,
    playback_cache,
    puppet_for_thread,
    simulate_for_playback,
)

DISPLAY_MS = 16
RECORD_POLL_MS = 50
REBAKE_AFTER_MS = 400  # an edit re-bakes the playback once the user has paused editing
SLOW_MOTION = (1, 2, 3, 4, 5, 6, 8, 10)  # record at 1/n speed
PLAY_SPEEDS = (0.25, 0.5, 1.0, 2.0)
NAME_ROLE = Qt.ItemDataRole.UserRole


@dataclass
class LayerSettings:
    """How one take is layered: the channels it drives (None: those it was armed with) and
    its punch-in range in timeline seconds (None: its whole length)."""

    channels: frozenset[str] | None = None
    punch: tuple[float, float] | None = None


def _widget_name(channel: str) -> str:
    return channel.replace(":", "_")


class TimelineDock(StudioDock):
    record_requested = Signal()  # Record pressed while nothing is performed: start the glove
    takes_changed = Signal()
    status_message = Signal(str)

    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("timelineDock", self.tr("Timeline"), session, parent)
        self.describe_toggle(self.tr("Show or hide the timeline: takes, playback, recording"))
        self.view = None  # anything with set_frame(vertices): the main view
        self.matrix_provider: Callable[[], object] | None = None
        self.library: TakeLibrary | None = None
        self.takes: dict[str, PerformanceTake] = {}
        self.unsaved: set[str] = set()  # recorded, not on disk yet (the puppet has no file)
        self.broken: dict[str, str] = {}  # take files that cannot be read: name → why
        self.layer_settings: dict[str, LayerSettings] = {}
        self.clock: PlaybackClock | None = None
        self.frames: PlaybackFrames | None = None
        self._sim_job: BackgroundJob | None = None
        self._tap: SessionRecorder | None = None
        self._recording = None
        self._shown: int | None = None
        self._last_wall = time.monotonic()
        self._updating = False
        self._build()
        self._display = QTimer(self)
        self._display.setInterval(DISPLAY_MS)
        self._display.timeout.connect(self._on_display)
        self._record_timer = QTimer(self)
        self._record_timer.setInterval(RECORD_POLL_MS)
        self._record_timer.timeout.connect(self._on_record_poll)
        self.bake_cache = playback_cache()
        self._rebake = QTimer(self)
        self._rebake.setSingleShot(True)
        self._rebake.setInterval(REBAKE_AFTER_MS)
        self._rebake.timeout.connect(self._on_document_edited)
        session.puppet_replaced.connect(self.reload)
        session.document_changed.connect(lambda _topic: self._rebake.start())
        self.reload()

    # --- building -------------------------------------------------------------------------
    def _build(self) -> None:
        # compact for the strip under the viewports: transport on top, the take list beside
        # tabs for recording and layering
        self.body_layout.addLayout(self._build_transport())
        columns = QHBoxLayout()
        self.body_layout.addLayout(columns, 1)
        columns.addWidget(self._build_takes(), 2)
        self.tabs = QTabWidget(self)
        self.tabs.setObjectName("timelineTabs")
        self.tabs.setUsesScrollButtons(False)  # two short tabs; no unexplained arrows
        self.tabs.addTab(self._build_recording(), self.tr("Record"))
        self.tabs.addTab(self._build_layering(), self.tr("Layering"))
        self.tabs.setTabToolTip(0, self.tr("Record a take from the live performance"))
        self.tabs.setTabToolTip(1, self.tr("What the selected take drives when takes are "
                                           "layered"))
        columns.addWidget(self.tabs, 3)

    def _build_transport(self) -> QVBoxLayout:
        row = QHBoxLayout()
        self.play_button = QPushButton(self.tr("Play"), self)
        self.play_button.setObjectName("timelinePlayButton")
        self.play_button.setCheckable(True)
        explain(self.play_button, self.tr("Play or pause the take (re-simulated from what "
                                          "was recorded)"))
        self.play_button.clicked.connect(self._on_play_clicked)
        self.rewind_button = QPushButton(self.tr("To Start"), self)
        self.rewind_button.setObjectName("timelineRewindButton")
        explain(self.rewind_button, self.tr("Go back to the start of the take"))
        self.rewind_button.clicked.connect(lambda: self.seek(0.0))
        self.slider = QSlider(Qt.Orientation.Horizontal, self)
        self.slider.setObjectName("timelineSlider")
        explain(self.slider, self.tr("Scrub through the take"))
        self.slider.valueChanged.connect(self._on_slider)
        self.time_label = QLabel(self)
        self.time_label.setObjectName("timelineTimeLabel")
        explain(self.time_label, self.tr("Time in the take / its length; while the take is "
                                         "still being simulated, how much is ready"))
        self.loop_check = QCheckBox(self.tr("Loop"), self)
        self.loop_check.setObjectName("timelineLoopCheck")
        explain(self.loop_check, self.tr("Start again from the beginning at the end"))
        self.loop_check.toggled.connect(self._on_loop)
        self.speed_combo = QComboBox(self)
        self.speed_combo.setObjectName("timelineSpeedCombo")
        for speed in PLAY_SPEEDS:
            self.speed_combo.addItem(self.tr("{0:g}×").format(speed), speed)
        self.speed_combo.setCurrentIndex(PLAY_SPEEDS.index(1.0))
        explain(self.speed_combo, self.tr("Playback speed"))
        self.speed_combo.currentIndexChanged.connect(self._on_speed)
        # the slider gets a row of its own: squeezed beside the buttons it is unusable
        scrub = QHBoxLayout()
        scrub.addWidget(self.slider, 1)
        scrub.addWidget(self.time_label)
        for widget in (self.play_button, self.rewind_button, self.loop_check,
                       self.speed_combo):
            row.addWidget(widget)
        row.addStretch(1)
        for widget in self._build_record_controls():
            row.addWidget(widget)
        rows = QVBoxLayout()
        rows.setSpacing(2)
        rows.addLayout(scrub)
        rows.addLayout(row)
        return rows

    def _build_takes(self) -> QGroupBox:
        box = QGroupBox(self.tr("Takes"), self)
        box.setObjectName("timelineTakesGroup")
        explain(box, self.tr("The takes of this puppet"))
        layout = QVBoxLayout(box)
        self.take_list = QListWidget(box)
        self.take_list.setObjectName("timelineTakeList")
        explain(self.take_list, self.tr("Select a take to play and export it; tick several "
                                        "to play them layered (top of the list at the "
                                        "bottom of the stack)"))
        self.take_list.currentItemChanged.connect(lambda *_: self._on_take_selected())
        self.take_list.itemChanged.connect(lambda _item: self._on_layers_changed())
        layout.addWidget(self.take_list)
        self.take_list.setMinimumHeight(48)
        self.storage_label = QLabel(box)
        self.storage_label.setObjectName("timelineStorageLabel")
        self.storage_label.setWordWrap(True)
        explain(self.storage_label, self.tr("Where the takes are kept"))
        layout.addWidget(self.storage_label)
        return box

    def _build_layering(self) -> QWidget:
        box = QWidget(self)
        box.setObjectName("timelineLayeringPage")
        layout = QVBoxLayout(box)
        self.mask_box = QWidget(box)
        self.mask_layout = QGridLayout(self.mask_box)
        self.mask_layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.mask_box)
        self.mask_checks: dict[str, QCheckBox] = {}
        punch = QHBoxLayout()
        self.punch_check = QCheckBox(self.tr("Punch in"), box)
        self.punch_check.setObjectName("timelinePunchCheck")
        explain(self.punch_check, self.tr("Use the selected take only between the two times"))
        self.punch_from = QDoubleSpinBox(box)
        self.punch_to = QDoubleSpinBox(box)
        for spin, name, tip in ((self.punch_from, "timelinePunchFrom",
                                 self.tr("Punch in from this second")),
                                (self.punch_to, "timelinePunchTo",
                                 self.tr("Punch out at this second"))):
            spin.setObjectName(name)
            spin.setDecimals(2)
            spin.setSingleStep(0.1)
            spin.setSuffix(self.tr(" s"))
            spin.setKeyboardTracking(False)
            explain(spin, tip)
            spin.valueChanged.connect(lambda _v: self._on_mask_changed())
        self.punch_check.toggled.connect(lambda _on: self._on_mask_changed())
        punch.addWidget(self.punch_check)
        punch.addWidget(self.punch_from)
        punch.addWidget(self.punch_to)
        layout.addLayout(punch)
        layout.addStretch(1)
        return box

    def _build_recording(self) -> QWidget:
        box = QWidget(self)
        box.setObjectName("timelineRecordPage")
        layout = QVBoxLayout(box)
        self.arm_box = QWidget(box)
        self.arm_layout = QGridLayout(self.arm_box)
        self.arm_layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.arm_box)
        self.arm_checks: dict[str, QCheckBox] = {}
        row = QHBoxLayout()
        self.countdown_spin = QDoubleSpinBox(box)
        self.countdown_spin.setObjectName("timelineCountdownSpin")
        self.countdown_spin.setRange(0.0, 10.0)
        self.countdown_spin.setDecimals(1)
        self.countdown_spin.setValue(3.0)
        self.countdown_spin.setPrefix(self.tr("Countdown "))
        self.countdown_spin.setSuffix(self.tr(" s"))
        explain(self.countdown_spin, self.tr("Seconds to get ready before recording starts "
                                             "(the puppet goes back to rest meanwhile)"))
        self.slow_combo = QComboBox(box)
        self.slow_combo.setObjectName("timelineSlowMotionCombo")
        for n in SLOW_MOTION:
            text = self.tr("Normal speed") if n == 1 else self.tr("Slow motion 1/{0}").format(n)
            self.slow_combo.addItem(text, 1.0 / n)
        explain(self.slow_combo, self.tr("Act slowly, play back at normal speed: at 1/2 a "
                                         "second of take takes two seconds to perform"))
        row.addWidget(self.countdown_spin)
        row.addWidget(self.slow_combo)
        layout.addLayout(row)
        layout.addStretch(1)
        return box

    def _build_record_controls(self) -> list[QWidget]:
        """Record and its state: in the transport row, always in view."""
        self.record_button = QPushButton(self.tr("Record"), self)
        self.record_button.setObjectName("timelineRecordButton")
        self.record_button.setCheckable(True)
        explain(self.record_button, self.tr("Start recording the armed channels from the "
                                            "glove (it is connected if it is not yet); press "
                                            "again to stop"))
        self.record_button.clicked.connect(self._on_record_clicked)
        self.record_label = QLabel(self.tr("Not recording"), self)
        self.record_label.setObjectName("timelineRecordLabel")
        explain(self.record_label, self.tr("Countdown and recorded take time"))
        return [self.record_button, self.record_label]

    def _channels(self) -> list[Channel]:
        puppet = self.session.puppet
        matrix = self.matrix_provider() if self.matrix_provider is not None else None
        try:
            return channels_for(puppet, matrix)
        except (ValueError, KeyError, IndexError):
            return []

    def _channel_label(self, channel: Channel) -> str:
        """The channel's name in the studio's language (a chain keeps its connection's
        name from the puppet)."""
        fixed = {"mouth": self.tr("Mouth"), "motion": self.tr("Whole-puppet motion"),
                 "buttons": self.tr("Expressions (buttons)")}
        return fixed.get(channel.name, channel.label)

    def _fill_checks(self, layout: QGridLayout, checks: dict[str, QCheckBox], prefix: str,
                     tip: str, on_toggle: Callable[[], None]) -> None:
        for check in checks.values():
            layout.removeWidget(check)
            check.hide()  # deleteLater waits for the event loop; gone from sight now
            check.deleteLater()
        checks.clear()
        for i, channel in enumerate(self._channels()):
            label = self._channel_label(channel)
            check = QCheckBox(label, self)
            check.setObjectName(f"{prefix}_{_widget_name(channel.name)}")
            check.setChecked(True)
            explain(check, tip.format(label))
            check.toggled.connect(lambda _on: on_toggle())
            layout.addWidget(check, i // 3, i % 3)
            checks[channel.name] = check

    # --- the takes ------------------------------------------------------------------------
    def reload(self) -> None:
        """A different puppet: its takes (the in-memory ones of the last puppet are gone)."""
        self.stop_playback_job()
        self.clock, self.frames = None, None
        path = self.session.puppet.path
        self.library = TakeLibrary(path) if path is not None else None
        self.takes, self.unsaved, self.broken, self.layer_settings = {}, set(), {}, {}
        if self.library is not None:
            for name in self.library.names():
                try:
                    self.takes[name] = self.library.load(name)
                except PuppetFileError as error:
                    self.broken[name] = str(error)
        self._fill_checks(self.arm_layout, self.arm_checks, "arm",
                          self.tr("Record “{0}” in the next take"), lambda: None)
        self._fill_checks(self.mask_layout, self.mask_checks, "mask",
                          self.tr("The selected take drives “{0}” when layered"),
                          self._on_mask_changed)
        self._refresh_list()
        self._on_take_selected()

    def _refresh_list(self, select: str | None = None) -> None:
        current = select or self.selected_name()
        checked = set(self.layered_names())
        self.take_list.blockSignals(True)
        self.take_list.clear()
        for name in sorted([*self.takes, *self.broken]):
            item = QListWidgetItem(name)
            item.setData(NAME_ROLE, name)
            if name in self.broken:
                item.setText(self.tr("{0} (damaged)").format(name))
                item.setToolTip(self.broken[name])
                item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEnabled)
            else:
                take = self.takes[name]
                extra = "" if take.speed == 1 else self.tr(", slow motion 1/{0:g}").format(
                    round(1 / take.speed))
                unsaved = self.tr(", not saved") if name in self.unsaved else ""
                item.setText(self.tr("{0} · {1:.1f} s{2}{3}").format(
                    name, take.duration, extra, unsaved))
                item.setToolTip(self.tr("Recorded {0}; drives {1}").format(
                    take.created or "?", ", ".join(sorted(take.armed)) or "—"))
                item.setFlags(item.flags() | Qt.ItemFlag.ItemIsUserCheckable)
                item.setCheckState(Qt.CheckState.Checked if name in checked
                                   else Qt.CheckState.Unchecked)
            self.take_list.addItem(item)
            if name == current:
                self.take_list.setCurrentItem(item)
        if self.take_list.currentItem() is None and self.takes:
            first = sorted(self.takes)[0]
            for row in range(self.take_list.count()):
                if self.take_list.item(row).data(NAME_ROLE) == first:
                    self.take_list.setCurrentRow(row)
        self.take_list.blockSignals(False)
        if self.session.puppet.path is None:
            self.storage_label.setText(self.tr("This puppet has no file yet: takes are kept in "
                                               "memory until you save the puppet."))
        elif self.library is not None:
            self.storage_label.setText(self.tr("Takes are saved in {0}").format(
                self.library.folder.name))
        self.takes_changed.emit()

    def take_names(self) -> list[str]:
        return sorted(self.takes)

    def selected_name(self) -> str | None:
        item = self.take_list.currentItem()
        name = None if item is None else item.data(NAME_ROLE)
        return name if name in self.takes else None

    def select(self, name: str) -> None:
        for row in range(self.take_list.count()):
            if self.take_list.item(row).data(NAME_ROLE) == name:
                self.take_list.setCurrentRow(row)

    def layered_names(self) -> list[str]:
        out = []
        for row in range(self.take_list.count()):
            item = self.take_list.item(row)
            name = item.data(NAME_ROLE)
            if name in self.takes and item.checkState() == Qt.CheckState.Checked:
                out.append(name)
        return out

    def set_layered(self, name: str, on: bool) -> None:
        for row in range(self.take_list.count()):
            item = self.take_list.item(row)
            if item.data(NAME_ROLE) == name:
                item.setCheckState(Qt.CheckState.Checked if on else Qt.CheckState.Unchecked)

    def add_take(self, take: PerformanceTake) -> str:
        """A new take: saved next to the puppet, or kept in memory when it has no file."""
        used = set(self.takes) | set(self.broken)
        name = take.name if take.name and take.name not in used else self._next_name(used)
        take.name = name
        self.takes[name] = take
        if self.library is not None:
            try:
                self.library.save(take, name)
            except (OSError, PuppetFileError) as error:
                self.unsaved.add(name)
                self.status_message.emit(self.tr("The take {0} could not be saved: {1}")
                                         .format(name, error))
        else:
            self.unsaved.add(name)
        self._refresh_list(select=name)
        self._on_take_selected()
        return name

    @staticmethod
    def _next_name(used: set[str]) -> str:
        n = 1
        while f"take-{n:03d}" in used:
            n += 1
        return f"take-{n:03d}"

    def puppet_saved(self) -> None:
        """The puppet has a (new) file: its takes go into the library beside it."""
        path = self.session.puppet.path
        if path is None:
            return
        library = TakeLibrary(path)
        moved = library.folder != (self.library.folder if self.library else None)
        failed = []
        for name, take in self.takes.items():
            if name in self.unsaved or moved:
                try:
                    library.save(take, name)
                    self.unsaved.discard(name)
                except (OSError, PuppetFileError, ValueError) as error:
                    failed.append(f"{name}: {error}")
        self.library = library
        if failed:
            self.status_message.emit(self.tr("Some takes could not be saved: {0}")
                                     .format("; ".join(failed)))
        self._refresh_list()

    # --- layering -------------------------------------------------------------------------
    def _on_take_selected(self) -> None:
        name = self.selected_name()
        take = self.takes.get(name) if name else None
        enabled = take is not None
        for widget in (self.mask_box, self.punch_check, self.punch_from, self.punch_to):
            widget.setEnabled(enabled)
        self._updating = True
        try:
            if take is not None:
                settings = self.layer_settings.get(name, LayerSettings())
                mask = settings.channels if settings.channels is not None else (
                    take.armed or frozenset(self.mask_checks))
                for channel, check in self.mask_checks.items():
                    check.setChecked(channel in mask)
                for spin in (self.punch_from, self.punch_to):
                    spin.setRange(0.0, max(0.01, take.start + take.duration))
                punch = settings.punch
                self.punch_check.setChecked(punch is not None)
                self.punch_from.setValue(punch[0] if punch else take.start)
                self.punch_to.setValue(punch[1] if punch else take.start + take.duration)
        finally:
            self._updating = False
        self.rebuild_playback()

    def _on_mask_changed(self) -> None:
        name = self.selected_name()
        if self._updating or name is None:
            return
        take = self.takes[name]
        mask = frozenset(c for c, check in self.mask_checks.items() if check.isChecked())
        default = take.armed or frozenset(self.mask_checks)
        punch = None
        if self.punch_check.isChecked():
            low, high = sorted((self.punch_from.value(), self.punch_to.value()))
            punch = (low, high)
        self.layer_settings[name] = LayerSettings(None if mask == default else mask, punch)
        self.rebuild_playback()

    def _on_layers_changed(self) -> None:
        self.rebuild_playback()

    def take_factory(self) -> tuple[str, Callable[[], PerformanceTake]] | None:
        """(label, make_take) for what the timeline plays: the ticked takes layered, or the
        selected take alone. ``make_take`` may run on another thread (its own puppet)."""
        names = self.layered_names()
        if not names:
            selected = self.selected_name()
            if selected is None:
                return None
            names = [selected]
        layers = [(self.takes[n], self.layer_settings.get(n, LayerSettings())) for n in names]
        if len(layers) == 1 and layers[0][1] == LayerSettings():
            take = layers[0][0]
            return names[0], lambda: take
        puppet = puppet_for_thread(self.session.puppet)
        matrix = self.matrix_provider() if self.matrix_provider is not None else None

        def compose() -> PerformanceTake:
            stack = LayerStack(puppet, matrix=matrix)
            for take, settings in layers:
                stack.add(take, settings.channels, None, settings.punch)
            return stack.compose()

        return " + ".join(names), compose

    # --- playback -------------------------------------------------------------------------
    def _performance_factory(self) -> Callable[[float], object]:
        from app.control.performance import Performance, PerformanceConfig

        puppet = puppet_for_thread(self.session.puppet)
        matrix = self.matrix_provider() if self.matrix_provider is not None else None

        def make(rate: float):
            return Performance(puppet, PerformanceConfig(rate_hz=rate), matrix=matrix)

        return make

    def _bake_key(self) -> Callable[[PerformanceTake], str]:
        """The simulation key of a take performed by the puppet as it is now."""
        puppet = puppet_for_thread(self.session.puppet)
        matrix = self.matrix_provider() if self.matrix_provider is not None else None
        entries = tuple(getattr(matrix, "entries", ()))
        return lambda take: simulation_key(puppet, take, entries)

    def _on_document_edited(self) -> None:
        """The puppet was edited: bake what the timeline plays again if the edit changed the
        simulation (the cache answers at once when it did not)."""
        if self.clock is None or self._recording is not None:
            return
        source = self.take_factory()
        if source is not None and self.frames is not None and self.frames.key:
            try:
                if self._bake_key()(source[1]()) == self.frames.key:
                    return  # nothing the simulation sees changed: keep the bake (or baking)
            except (ValueError, KeyError, IndexError):
                pass  # rebuilding says why the take cannot be played
        self.rebuild_playback()

    def rebuild_playback(self) -> None:
        """Bake what the timeline plays (in the background, or from the cache) and put the
        clock on it."""
        was = self.clock.time if self.clock is not None else 0.0
        playing = self.clock is not None and self.clock.playing
        self.stop_playback_job()
        self.clock, self.frames, self._shown = None, None, None
        source = self.take_factory()
        if source is not None and self.session.puppet.hull is not None:
            try:
                self.frames, self._sim_job = simulate_for_playback(
                    source[1], self._performance_factory(), self.bake_cache,
                    self._bake_key())
            except (ValueError, KeyError, IndexError) as error:
                self.status_message.emit(self.tr("The take cannot be played: {0}")
                                         .format(error))
        if self.frames is not None:
            duration = self.frames.ticks / self.frames.rate
            self.clock = PlaybackClock(duration, self.frames.rate, self.loop_check.isChecked(),
                                       float(self.speed_combo.currentData()))
            self.clock.seek(min(was, duration))
            if playing:
                self.clock.play()
        self._update_transport()
        self._display.start()

    def stop_playback_job(self) -> None:
        job, self._sim_job = self._sim_job, None
        if job is not None:
            job.stop()

    @property
    def playing(self) -> bool:
        return self.clock is not None and self.clock.playing

    def play(self) -> None:
        if self.clock is None or self._recording is not None:
            self.play_button.setChecked(False)
            return
        self.clock.play()
        self._last_wall = time.monotonic()
        self._display.start()
        self._update_transport()

    def pause(self) -> None:
        if self.clock is not None:
            self.clock.pause()
        self._update_transport()

    def toggle_play(self) -> None:
        self.pause() if self.playing else self.play()

    def seek(self, seconds: float) -> None:
        if self.clock is not None:
            self.clock.seek(seconds)
            self._show_current()
            self._update_transport()

    def _on_play_clicked(self, on: bool) -> None:
        self.play() if on else self.pause()

    def _on_slider(self, value: int) -> None:
        if self._updating or self.clock is None:
            return
        self.clock.seek_tick(value)
        self._show_current()
        self._update_transport()

    def _on_loop(self, on: bool) -> None:
        if self.clock is not None:
            self.clock.loop = on

    def _on_speed(self) -> None:
        if self.clock is not None:
            self.clock.speed = float(self.speed_combo.currentData())

    def _on_display(self) -> None:
        now = time.monotonic()
        wall, self._last_wall = now - self._last_wall, now
        clock, frames = self.clock, self.frames
        if clock is None or frames is None:
            self._display.stop()
            return
        job = self._sim_job
        if job is not None and job.done and job.error is not None:
            self.status_message.emit(self.tr("The take cannot be played: {0}").format(job.error))
            self._sim_job = None
        simulating = job is not None and job.running
        if clock.playing:
            ahead = (clock.time + wall * clock.speed) * frames.rate
            if not simulating or ahead < frames.ready_ticks():
                clock.advance(wall)  # otherwise wait for the simulation (buffering)
        self._show_current()
        self._update_transport()
        if not clock.playing and not simulating and self._shown == clock.tick:
            self._display.stop()  # nothing moves until the next play or scrub

    def _show_current(self) -> None:
        if self.clock is None or self.frames is None:
            return
        tick = self.clock.tick
        index = tick // self.frames.stride
        if index == self._shown:
            return
        vertices = self.frames.frame(tick)
        if vertices is not None and self.view is not None:
            self.view.set_frame(vertices)
            self._shown = index
        if not self._display.isActive():
            self._display.start()

    def _update_transport(self) -> None:
        clock, frames = self.clock, self.frames
        self._updating = True
        try:
            has = clock is not None and frames is not None
            for widget in (self.play_button, self.rewind_button, self.slider):
                widget.setEnabled(has and self._recording is None)
            self.play_button.setChecked(has and clock.playing)
            self.play_button.setText(self.tr("Pause") if has and clock.playing
                                     else self.tr("Play"))
            if not has:
                self.slider.setRange(0, 0)
                self.time_label.setText(self.tr("No take"))
                return
            self.slider.setRange(0, max(0, frames.ticks - 1))
            self.slider.setValue(clock.tick)
            text = self.tr("{0:.2f} / {1:.2f} s").format(clock.time, clock.duration)
            if frames.ready_ticks() < frames.ticks:
                text += self.tr(" (simulating {0}%)").format(
                    int(100 * frames.ready_ticks() / max(1, frames.ticks)))
            self.time_label.setText(text)
        finally:
            self._updating = False

    # --- recording ------------------------------------------------------------------------
    def attach_source(self, source) -> None:
        """The live performance started (its ``LiveSession``) or stopped (None)."""
        if source is None:
            if self._recording is not None:
                self.stop_recording()
            self._tap = None
        else:
            self._tap = SessionRecorder(source)

    @property
    def can_record(self) -> bool:
        return self._tap is not None

    @property
    def recording(self) -> bool:
        return self._recording is not None

    def armed_channels(self) -> frozenset[str]:
        return frozenset(c for c, check in self.arm_checks.items() if check.isChecked())

    def set_slow_motion(self, divisor: int) -> None:
        self.slow_combo.setCurrentIndex(SLOW_MOTION.index(divisor))

    def _on_record_clicked(self, on: bool) -> None:
        if on:
            if self._tap is None:
                self.record_button.setChecked(False)
                self.record_requested.emit()
                return
            self.start_recording()
        else:
            self.stop_recording()

    def start_recording(self) -> bool:
        """Arm and count down (the worker records from then on). False without a live
        performance or nothing armed."""
        if self._tap is None or self._recording is not None:
            return False
        armed = self.armed_channels()
        if not armed:
            self.record_button.setChecked(False)
            self.status_message.emit(self.tr("Arm at least one channel to record."))
            return False
        self.pause()
        try:
            self._recording = self._tap.begin(
                armed=armed, speed=float(self.slow_combo.currentData()),
                countdown=float(self.countdown_spin.value()))
        except ValueError as error:
            self.record_button.setChecked(False)
            self.status_message.emit(self.tr("Cannot record: {0}").format(error))
            return False
        self.record_button.setChecked(True)
        self.record_button.setText(self.tr("Stop"))
        self._record_timer.start()
        self._on_record_poll()
        self._update_transport()
        return True

    def stop_recording(self) -> str | None:
        """Stop; the take goes into the list (and is selected). Returns its name."""
        if self._recording is None:
            return None
        self._record_timer.stop()
        take = self._tap.finish() if self._tap is not None else self._recording.stop()
        self._recording = None
        self.record_button.setChecked(False)
        self.record_button.setText(self.tr("Record"))
        self.record_label.setText(self.tr("Not recording"))
        self._update_transport()
        if take is None:
            self.status_message.emit(self.tr("Nothing was recorded (stopped in the countdown)."))
            return None
        name = self.add_take(take)
        self.status_message.emit(self.tr("Recorded {0} ({1:.1f} s)").format(name, take.duration))
        return name

    def _on_record_poll(self) -> None:
        recording = self._recording
        if recording is None:
            return
        if recording.state == RecordState.COUNTDOWN:
            self.record_label.setText(self.tr("Recording in {0}…").format(
                max(1, int(recording.countdown_left + 0.999))))
        elif recording.state == RecordState.RECORDING:
            self.record_label.setText(self.tr("● Recording {0:.1f} s").format(
                recording.recorded_seconds))
        else:
            self.stop_recording()

    # --- the end ----------------------------------------------------------------------------
    def shutdown(self) -> None:
        """Stop timers and threads (the window closes)."""
        self._display.stop()
        self._record_timer.stop()
        if self._recording is not None:
            self.stop_recording()
        self.stop_playback_job()
