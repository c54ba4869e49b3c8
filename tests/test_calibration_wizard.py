"""The guided calibration: open hand → fist → rest with a countdown in real seconds (the
clock, not the ticks), a check that the hand really moved and held still, and "Again" when
it did not — a failed step leaves the calibration as it was."""

from __future__ import annotations

import time

import numpy as np
import pytest
from devices_support import no_stray_threads  # noqa: F401

from app.control.live_session import GloveReadout, LiveSession
from app.devices.base import DeviceStatus
from app.devices.registry import open_device
from app.model.puppet import Puppet
from app.widgets.calibration_wizard import CalibrationWizard, Step
from app.widgets.docks.data_glove_dock import DataGloveDock
from app.widgets.session import StudioSession

SECONDS = 2.0


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def readout(bends) -> GloveReadout:
    zeros = (0.0,) * 5
    return GloveReadout("simulated", DeviceStatus.LIVE, tuple(bends), tuple(bends), zeros,
                        zeros, (1.0,) * 5, 0.0)


@pytest.fixture
def rig(qtbot):
    """A Data Glove dock reading the simulated glove (no worker thread: the session runs
    each command at once, and the test ticks it so a rest capture has frames)."""
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    session = LiveSession(Puppet(), open_device("simulated:idle"), glove_only=True)
    dock.set_input(session)
    clock = Clock()
    wizard = CalibrationWizard(dock, dock, seconds=SECONDS, clock=clock)
    qtbot.addWidget(wizard)
    yield dock, session, wizard, clock
    wizard._timer.stop()
    session.close()


def run_step(wizard: CalibrationWizard, clock: Clock, bends, session=None, steps: int = 20):
    """Hold ``bends`` (a function of the fraction of the step, or a constant) for the step."""
    start = clock.now
    for i in range(steps + 1):
        clock.now = start + SECONDS * i / steps
        value = bends(i / steps) if callable(bends) else bends
        if session is not None:
            # the simulated glove is paced at 120 Hz in wall time: wait a sample's time, so
            # the ticks read frames however fast (or, under load, late) the loop runs
            time.sleep(1.0 / 100.0)
            session.tick()
        wizard.take_readout(readout(value))
        wizard.tick()


def test_the_countdown_is_in_real_seconds_whatever_the_ticks(rig):
    _dock, _session, wizard, clock = rig
    wizard.start()
    assert wizard.step is Step.OPEN
    assert wizard.countdown.text() == "2 s"
    for _ in range(50):  # many ticks, no time: the countdown does not move
        wizard.tick()
    assert wizard.step is Step.OPEN and wizard.countdown.text() == "2 s"
    clock.now += 1.2
    wizard.tick()
    assert wizard.countdown.text() == "1 s"
    clock.now += 0.8  # 2.0 s in all: the next step
    wizard.tick()
    assert wizard.step is Step.FIST


def test_a_hand_that_moves_and_rests_is_calibrated(rig):
    dock, session, wizard, clock = rig
    wizard.start()
    run_step(wizard, clock, [0.05] * 5)  # open
    assert wizard.step is Step.FIST
    run_step(wizard, clock, [0.9, 0.85, 0.9, 0.8, 0.75])  # fist
    assert wizard.step is Step.REST, wizard.message.text()
    assert np.all(wizard.travel() > 0.6)
    run_step(wizard, clock, [0.3] * 5, session=session)  # still
    assert wizard.step is Step.DONE, wizard.message.text()
    assert wizard.result == "calibrated"
    assert not wizard.again_button.isVisibleTo(wizard)
    assert [bar.value() for bar in wizard.bars] == [300] * 5  # the live bars follow


def test_a_hand_that_did_not_move_is_asked_again_and_nothing_changes(rig):
    dock, session, wizard, clock = rig
    before = session.profile_copy
    wizard.start()
    run_step(wizard, clock, [0.30] * 5)
    run_step(wizard, clock, [0.35, 0.32, 0.31, 0.30, 0.33])  # a twitch, not a fist
    assert wizard.result == "failed"
    assert wizard.step is Step.READY and wizard.failed_step is Step.OPEN
    assert wizard.again_button.isVisibleTo(wizard)
    assert "hardly moved" in wizard.message.text()
    assert session.profile_copy == before  # the twitch did not become the range
    wizard.again_button.click()
    assert wizard.step is Step.OPEN  # from the open hand again
    run_step(wizard, clock, [0.0] * 5)
    run_step(wizard, clock, [1.0] * 5)
    assert wizard.step is Step.REST


def test_moving_during_the_rest_pose_repeats_only_the_rest(rig):
    _dock, session, wizard, clock = rig
    wizard.start()
    run_step(wizard, clock, [0.0] * 5)
    run_step(wizard, clock, [1.0] * 5)
    assert wizard.step is Step.REST
    run_step(wizard, clock, lambda f: [0.2 + 0.5 * f] * 5, session=session)  # still moving
    assert wizard.result == "failed" and wizard.failed_step is Step.REST
    assert "moved during the rest" in wizard.message.text()
    wizard.again_button.click()
    assert wizard.step is Step.REST
    run_step(wizard, clock, [0.25] * 5, session=session)
    assert wizard.step is Step.DONE


def test_without_a_glove_it_asks_to_connect_one(qtbot):
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    wizard = CalibrationWizard(dock, dock, seconds=SECONDS)
    qtbot.addWidget(wizard)
    assert "Connect a glove" in wizard.instruction.text()
    assert not wizard.start_button.isEnabled()
    wizard.start()
    assert wizard.step is Step.READY
