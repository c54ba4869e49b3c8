"""The Data Glove dock's device choices: an OSC / VMC listener with its port and bind address
(loopback unless asked), and MIDI controls chosen by moving them (learn)."""

from __future__ import annotations

import threading

import mido
from devices_support import no_stray_threads  # noqa: F401

from app.control.live_session import LiveSession
from app.devices.midi import MidiGlove
from app.devices.registry import open_device
from app.model.puppet import Puppet
from app.widgets.docks.data_glove_dock import DataGloveDock
from app.widgets.session import StudioSession


def test_osc_vmc_input_is_in_the_device_list_with_port_and_bind_address(qtbot):
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    dock.show()
    index = next(i for i in range(dock.device_combo.count())
                 if str(dock.device_combo.itemData(i)).startswith("osc"))
    assert not dock.osc_options.isVisible()
    dock.device_combo.setCurrentIndex(index)
    assert dock.osc_options.isVisible()
    assert dock.osc_port_spin.toolTip() and dock.osc_all_check.toolTip()
    assert dock.chosen_spec() == "osc:39539"  # loopback by default
    dock.osc_port_spin.setValue(9100)
    dock.osc_all_check.setChecked(True)
    requested: list[str] = []
    dock.device_requested.connect(requested.append)
    dock.connect_button.click()
    assert requested == ["osc:0.0.0.0:9100"]
    glove = open_device(requested[0])
    assert (glove.host, glove.port) == ("0.0.0.0", 9100)


class QueuePort:
    """A MIDI input the test feeds (mido messages), read on the device's thread."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.messages: list = []

    def send(self, message) -> None:
        with self.lock:
            self.messages.append(message)

    def poll(self):
        with self.lock:
            return self.messages.pop(0) if self.messages else None

    def close(self) -> None:
        pass


def test_midi_controls_are_chosen_by_moving_them(qtbot):
    dock = DataGloveDock(StudioSession())
    qtbot.addWidget(dock)
    dock.show()
    port = QueuePort()
    glove = MidiGlove("pads", port_factory=lambda name: port)
    session = LiveSession(Puppet(), glove, glove_only=True)
    specs: list[str] = []
    dock.device_spec_changed.connect(specs.append)
    try:
        dock.set_input(session)
        assert dock.midi_learn.isVisible()
        dock.learn_buttons[2].click()
        assert "Move the control you want for the middle" in dock.learn_label.text()
        port.send(mido.Message("control_change", control=74, value=100))
        qtbot.waitUntil(lambda: bool(specs), timeout=5000)
        assert dock.learn_label.text() == "Middle follows control 74"
        assert specs == ["midi:pads?cc=16,17,74,19,20"]
        assert glove.decoder.mapping.finger_cc[2] == 74
    finally:
        dock.set_input(None)
        session.close()
    assert not dock.midi_learn.isVisible()
