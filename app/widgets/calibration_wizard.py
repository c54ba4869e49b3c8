"""The guided glove calibration: open hand → fist → rest, each with a countdown in real
seconds and live bars, and a check after each step that the hand did what was asked — the
fist really differs from the open hand, the rest pose was held still — with "Again" when it
did not. Nothing is accepted silently: a failed step changes nothing.

The wizard sends the Data Glove dock's live-session commands (``StartRange`` / ``StopRange``
track the range over the open and fist steps, ``CaptureRest`` averages the held rest pose,
``SetProfile`` puts the previous calibration back when the range step fails) and reads the
bends the dock shows (``DataGloveDock.readout_shown``)."""

from __future__ import annotations

import enum
import math
import time
from collections.abc import Callable

import numpy as np
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import (
    QDialog,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from app.control.live_session import CaptureRest, GloveReadout, SetProfile, StartRange, StopRange
from app.devices.calibration import CalibrationError

STEP_SECONDS = 3.0  # each step's countdown
SETTLE_FRACTION = 0.4  # the first part of a step is the hand getting there: not judged
MIN_TRAVEL = 0.15  # normalised bend between open hand and fist for a finger to count
MIN_FINGERS = 3  # fingers that must travel that far (a sensor may be dead, a thumb lazy)
MAX_REST_WOBBLE = 0.06  # largest per-finger spread (max − min) allowed while resting
TICK_MS = 50


class Step(enum.Enum):
    READY = "ready"
    OPEN = "open"
    FIST = "fist"
    REST = "rest"
    DONE = "done"


class CalibrationWizard(QDialog):
    """Open hand → fist → rest with countdowns. ``dock``: the Data Glove dock (its live
    session, its readouts). ``seconds`` per step and ``clock`` (monotonic seconds) are
    there for tests."""

    def __init__(self, dock, parent: QWidget | None = None, seconds: float = STEP_SECONDS,
                 clock: Callable[[], float] = time.monotonic) -> None:
        super().__init__(parent)
        self.setObjectName("calibrationWizard")
        self.setWindowTitle(self.tr("Guided Calibration"))
        self.dock = dock
        self.seconds = float(seconds)
        self.clock = clock
        self.step = Step.READY
        self.failed_step: Step | None = None
        self.started_at = 0.0
        self.samples: dict[Step, list[tuple[float, tuple[float, ...]]]] = {}
        self.previous_profile = None
        self.result = ""
        self._build()
        dock.readout_shown.connect(self.take_readout)
        self._timer = QTimer(self)
        self._timer.setInterval(TICK_MS)
        self._timer.timeout.connect(self.tick)
        self._show_step()

    # --- building -------------------------------------------------------------------------
    def _build(self) -> None:
        layout = QVBoxLayout(self)
        self.instruction = QLabel(self)
        self.instruction.setObjectName("calibrationInstruction")
        self.instruction.setToolTip(self.tr("What to do with the hand now"))
        self.instruction.setWordWrap(True)
        font = self.instruction.font()
        font.setPointSizeF(font.pointSizeF() * 1.3)
        font.setBold(True)
        self.instruction.setFont(font)
        layout.addWidget(self.instruction)
        self.countdown = QLabel(self)
        self.countdown.setObjectName("calibrationCountdown")
        self.countdown.setToolTip(self.tr("Seconds left in this step"))
        self.countdown.setAlignment(Qt.AlignmentFlag.AlignCenter)
        big = self.countdown.font()
        big.setPointSizeF(big.pointSizeF() * 2.4)
        self.countdown.setFont(big)
        layout.addWidget(self.countdown)
        bars = QGridLayout()
        self.bars: list[QProgressBar] = []
        for i, name in enumerate(self.dock.finger_names()):
            label = QLabel(name, self)
            label.setToolTip(self.tr("The bar beside: this finger's bend"))
            bar = QProgressBar(self)
            bar.setObjectName(f"calibrationBar{i}")
            bar.setToolTip(self.tr("This finger's bend as the glove reads it now"))
            bar.setRange(0, 1000)
            bar.setTextVisible(False)
            bars.addWidget(label, i, 0)
            bars.addWidget(bar, i, 1)
            self.bars.append(bar)
        layout.addLayout(bars)
        self.message = QLabel(self)
        self.message.setObjectName("calibrationMessage")
        self.message.setToolTip(self.tr("How the last step went"))
        self.message.setWordWrap(True)
        layout.addWidget(self.message)
        row = QHBoxLayout()
        self.start_button = QPushButton(self.tr("Start"), self)
        self.start_button.setObjectName("calibrationStartButton")
        self.start_button.setToolTip(
            self.tr("Begin: open the hand wide when the countdown runs"))
        self.start_button.clicked.connect(self.start)
        self.again_button = QPushButton(self.tr("Again"), self)
        self.again_button.setObjectName("calibrationAgainButton")
        self.again_button.setToolTip(self.tr("Repeat the step that did not work"))
        self.again_button.clicked.connect(self.again)
        self.close_button = QPushButton(self.tr("Cancel"), self)
        self.close_button.setObjectName("calibrationCloseButton")
        self.close_button.setToolTip(self.tr("Stop; what was not finished changes nothing"))
        self.close_button.clicked.connect(self.reject)
        row.addWidget(self.start_button)
        row.addWidget(self.again_button)
        row.addStretch(1)
        row.addWidget(self.close_button)
        layout.addLayout(row)
        self.resize(440, 380)

    # --- the steps ------------------------------------------------------------------------
    @property
    def connected(self) -> bool:
        return self.dock.input is not None

    def _instruction_text(self) -> str:
        return {
            Step.READY: self.tr("Put on the glove and press Start. Three steps follow, "
                                "{0:.0f} seconds each: open the hand, make a fist, rest.")
            .format(self.seconds),
            Step.OPEN: self.tr("1 / 3 · Open your hand wide, fingers stretched"),
            Step.FIST: self.tr("2 / 3 · Make a tight fist"),
            Step.REST: self.tr("3 / 3 · Relax the hand inside the puppet and hold still"),
            Step.DONE: self.tr("Calibrated."),
        }[self.step]

    def _show_step(self) -> None:
        running = self.step in (Step.OPEN, Step.FIST, Step.REST)
        if not self.connected and not running:
            self.instruction.setText(self.tr("Connect a glove in the Data Glove dock first."))
        else:
            self.instruction.setText(self._instruction_text())
        self.start_button.setVisible(self.step is Step.READY)
        self.start_button.setEnabled(self.connected)
        self.again_button.setVisible(self.failed_step is not None)
        self.close_button.setText(self.tr("Close") if self.step is Step.DONE
                                  else self.tr("Cancel"))
        if not running:
            self.countdown.setText("")

    def start(self) -> None:
        """From the top: open hand, fist, rest."""
        if not self.connected:
            self._show_step()
            return
        self.previous_profile = self.dock.input.profile_copy
        self.failed_step = None
        self.message.setText("")
        self.dock.send(StartRange())
        self._begin(Step.OPEN)

    def again(self) -> None:
        """Repeat the failed step: the range from the open hand, or only the rest pose."""
        failed, self.failed_step = self.failed_step, None
        if failed is Step.REST and self.connected:
            self.message.setText("")
            self._begin(Step.REST)
        else:
            self.step = Step.READY
            self.start()

    def _begin(self, step: Step) -> None:
        self.step = step
        self.samples[step] = []
        self.started_at = self.clock()
        self._show_step()
        self._timer.start()
        self.tick()

    def remaining(self) -> float:
        return max(0.0, self.seconds - (self.clock() - self.started_at))

    def tick(self) -> None:
        """Count down in real seconds (the clock, not the number of ticks: a busy machine
        ticks late, the countdown does not run slow); move on when a step's time is up."""
        if self.step not in (Step.OPEN, Step.FIST, Step.REST):
            self._timer.stop()
            return
        left = self.remaining()
        self.countdown.setText(self.tr("{0} s").format(math.ceil(left - 1e-9)))
        if left > 0.0:
            return
        if self.step is Step.OPEN:
            self._begin(Step.FIST)
        elif self.step is Step.FIST:
            self._finish_range()
        else:
            self._finish_rest()

    def take_readout(self, readout: GloveReadout) -> None:
        """One displayed glove frame: the bars move, and a running step keeps the bends."""
        raw = tuple(float(v) for v in readout.raw)
        for bar, value in zip(self.bars, raw, strict=False):
            bar.setValue(int(round(1000 * min(1.0, max(0.0, value)))))
        if self.step in self.samples and self.step in (Step.OPEN, Step.FIST, Step.REST):
            self.samples[self.step].append((self.clock() - self.started_at, raw))

    def _held(self, step: Step) -> np.ndarray:
        """The bends of ``step`` after the hand got there (the first part is skipped)."""
        rows = [raw for t, raw in self.samples.get(step, []) if t >= self.seconds
                * SETTLE_FRACTION]
        return np.array(rows, dtype=float).reshape(-1, 5) if rows else np.zeros((0, 5))

    def travel(self) -> np.ndarray:
        """Per finger how far the fist is from the open hand (normalised bend)."""
        opened, fist = self._held(Step.OPEN), self._held(Step.FIST)
        if not len(opened) or not len(fist):
            return np.zeros(5)
        return np.abs(np.median(fist, axis=0) - np.median(opened, axis=0))

    def _fail(self, step: Step, text: str) -> None:
        self._timer.stop()
        self.failed_step = step
        self.step = Step.READY  # "Again" repeats ``step``
        self.result = "failed"
        self.message.setText(text)
        self.countdown.setText("")
        self.start_button.setVisible(False)
        self.again_button.setVisible(True)
        self.again_button.setFocus()

    def _finish_range(self) -> None:
        self.dock.send(StopRange())
        travel = self.travel()
        moved = int((travel >= MIN_TRAVEL).sum())
        if moved < MIN_FINGERS:
            # the tracked range would be a twitch: the calibration from before stays
            if self.previous_profile is not None:
                self.dock.send(SetProfile(self.previous_profile))
            self._fail(Step.OPEN, self.tr(
                "The hand hardly moved: {0} of 5 fingers changed by {1:.0%} or more (the "
                "most: {2:.0%}). Open the hand wide and close it fully, then press "
                "Again.").format(moved, MIN_TRAVEL, float(travel.max())))
            return
        self.message.setText(self.tr("Range captured: {0} of 5 fingers moved.").format(moved))
        self._begin(Step.REST)

    def _finish_rest(self) -> None:
        held = self._held(Step.REST)
        wobble = float(np.ptp(held, axis=0).max()) if len(held) >= 2 else math.inf
        if wobble > MAX_REST_WOBBLE:
            text = (self.tr("No glove readings arrived during the rest pose.")
                    if not math.isfinite(wobble) else
                    self.tr("The hand moved during the rest pose (by {0:.0%}): hold it "
                            "still, then press Again.").format(wobble))
            self._fail(Step.REST, text)
            return
        try:
            self.dock.send(CaptureRest(), wait=2.0)
        except CalibrationError as error:
            self._fail(Step.REST, str(error))
            return
        self._timer.stop()
        self.step = Step.DONE
        self.failed_step = None
        self.result = "calibrated"
        self.message.setText(self.tr("Rest pose and range captured; the puppet follows your "
                                     "hand from this pose."))
        self._show_step()

    def closeEvent(self, event) -> None:  # noqa: N802 (Qt override)
        self._timer.stop()
        super().closeEvent(event)

    def reject(self) -> None:
        if self.step in (Step.OPEN, Step.FIST) and self.connected:
            self.dock.send(StopRange())
            if self.previous_profile is not None:
                self.dock.send(SetProfile(self.previous_profile))
        self._timer.stop()
        super().reject()
