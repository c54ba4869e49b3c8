"""MIDI: controllers act as fingers, notes as buttons and expression triggers, through the same
parsing code the device uses (mido messages; no MIDI backend needed)."""

from __future__ import annotations

import mido
import pytest
from devices_support import no_stray_threads  # noqa: F401

from app.devices.base import DeviceLost, DeviceStatus
from app.devices.frame import Button, Valid
from app.devices.midi import MidiDecoder, MidiGlove, MidiMapping


def test_controllers_drive_fingers_and_notes_press_buttons() -> None:
    d = MidiDecoder()
    f = d.feed(mido.Message("control_change", control=17, value=127), 0.0)
    assert f.bend_norm == (0.0, 1.0, 0.0, 0.0, 0.0) and f.is_valid(Valid.INDEX)
    assert not f.is_valid(Valid.THUMB)  # never moved: not valid yet
    f = d.feed(mido.Message("note_on", note=36, velocity=90), 0.1)
    assert f.pressed(Button.EXPRESSION_1)
    f = d.feed(mido.Message("note_on", note=36, velocity=0), 0.2)  # velocity 0 = note off
    assert not f.pressed(Button.EXPRESSION_1)
    d.feed(mido.Message("note_on", note=60), 0.3)
    f = d.feed(mido.Message("note_off", note=62), 0.4)
    assert f.buttons == Button.A
    assert d.feed(mido.Message("control_change", control=99, value=5), 0.5) is None
    assert d.feed(mido.Message("pitchwheel", pitch=100), 0.5) is None


def test_custom_mapping_and_channel_filter() -> None:
    d = MidiDecoder(MidiMapping(finger_cc=(1, 2, 3, 4, 5), note_buttons={10: Button.D},
                                channel=2))
    assert d.feed(mido.Message("control_change", channel=0, control=1, value=64), 0.0) is None
    f = d.feed(mido.Message("control_change", channel=2, control=1, value=64), 0.0)
    assert f.bend_norm[0] == pytest.approx(64 / 127) and f.bend[0] == 64.0


class FakePort:
    def __init__(self, messages) -> None:
        self.messages = list(messages)
        self.closed = False
        self.gone = False

    def poll(self):
        if self.gone:
            raise OSError("device removed")
        return self.messages.pop(0) if self.messages else None

    def close(self) -> None:
        self.closed = True


def test_device_reads_a_port_and_reports_loss() -> None:
    port = FakePort([mido.Message("control_change", control=16, value=127),
                     mido.Message("clock"),
                     mido.Message("control_change", control=20, value=0)])
    glove = MidiGlove("nanoKONTROL", port_factory=lambda name: port)
    glove.open()
    assert glove.read(0.1).bend_norm[0] == 1.0
    assert glove.read(0.1).bend_norm == (1.0, 0.0, 0.0, 0.0, 0.0)
    assert glove.read(0.02) is None
    port.gone = True
    with pytest.raises(DeviceLost):
        glove.read(0.05)
    assert glove.status == DeviceStatus.LOST and port.closed
    glove.close()
    assert glove.identity == "midi:nanoKONTROL"


def test_learn_gives_a_finger_the_next_controller_that_moves() -> None:
    d = MidiDecoder()
    d.learn(2)  # "move the control you want" for the middle finger
    assert d.feed(mido.Message("note_on", note=60), 0.0) is not None  # notes do not learn
    f = d.feed(mido.Message("control_change", control=74, value=127), 0.1)
    assert d.learned == (2, 74) and d.learning is None
    assert d.mapping.finger_cc == (16, 17, 74, 19, 20)
    assert f.bend_norm[2] == 1.0  # the learning move already drives the finger
    f = d.feed(mido.Message("control_change", control=18, value=127), 0.2)
    assert f is None  # the middle finger's old controller is free now
    # taking a controller another finger has swaps them: no two fingers share one
    d.learn(0)
    d.feed(mido.Message("control_change", control=74, value=10), 0.3)
    assert d.mapping.finger_cc == (74, 17, 16, 19, 20)


def test_a_learned_mapping_is_kept_in_the_device_spec() -> None:
    from app.devices.base import DeviceError
    from app.devices.registry import open_device

    glove = MidiGlove("pads", port_factory=lambda name: FakePort([]))
    glove.learn(4)
    glove.decoder.feed(mido.Message("control_change", control=7, value=1), 0.0)
    assert glove.info.spec == "midi:pads?cc=16,17,18,19,7"
    assert glove.identity == "midi:pads"  # the calibration profile stays the same
    again = open_device(glove.info.spec)
    assert again.decoder.mapping.finger_cc == (16, 17, 18, 19, 7)
    with pytest.raises(DeviceError, match="five"):
        open_device("midi:pads?cc=1,2,3")
