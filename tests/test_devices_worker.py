"""The device worker: newest sample handed over, faults never kill it, clean stop."""

from __future__ import annotations

import time

from devices_support import no_stray_threads  # noqa: F401

from app.devices.base import DeviceError, DeviceInfo, DeviceStatus, GloveDevice
from app.devices.frame import GloveFrame
from app.devices.simulated import SimulatedGlove
from app.devices.worker import DeviceWorker


def test_hands_over_the_newest_sample_and_measures_the_rate() -> None:
    with DeviceWorker(SimulatedGlove("wave", rate=200.0)) as worker:
        first = worker.wait_frame(0, timeout=2.0)
        time.sleep(0.3)
        newest = worker.latest()
        assert worker.status == DeviceStatus.LIVE
    assert first is not None and newest.seq > first.seq + 20
    assert 150 < worker.stats().rate_hz < 250
    assert worker.status == DeviceStatus.CLOSED and not worker.running


class Flaky(GloveDevice):
    """Raises a driver bug every third read, fails to open twice with a bad setting."""

    kind = "flaky"

    def __init__(self) -> None:
        super().__init__()
        self.opens = 0
        self.reads = 0

    @property
    def info(self) -> DeviceInfo:
        return DeviceInfo("flaky", "flaky", "Flaky", "flaky")

    def _open(self) -> None:
        self.opens += 1
        if self.opens <= 2:
            raise DeviceError("Flaky: bad setting")

    def _close(self) -> None:
        pass

    def _read(self, timeout: float) -> GloveFrame | None:
        self.reads += 1
        time.sleep(0.002)
        if self.reads % 3 == 0:
            raise ZeroDivisionError("driver bug")
        return GloveFrame(t=time.monotonic(), bend=(0.0,) * 5, bend_norm=(0.0,) * 5)


def test_faults_and_callback_errors_never_stop_the_worker() -> None:
    statuses = []

    def bad_callback(frame: GloveFrame) -> None:
        raise RuntimeError("consumer bug")

    worker = DeviceWorker(Flaky(), on_frame=bad_callback, on_status=statuses.append,
                          reconnect_interval=0.02)
    with worker:
        assert worker.wait_frame(5, timeout=3.0) is not None
        assert worker.running
    stats = worker.stats()
    assert statuses[0] == DeviceStatus.ERROR  # the bad setting was reported first
    assert stats.errors >= 5  # driver bugs and consumer bugs, all counted
    assert "consumer bug" in stats.last_error or "driver bug" in stats.last_error
    assert not worker.running


def test_stop_is_prompt_even_while_waiting_to_reconnect() -> None:
    class Absent(Flaky):
        def _open(self) -> None:
            raise DeviceError("Absent: not plugged in")

    worker = DeviceWorker(Absent(), reconnect_interval=5.0).start()
    time.sleep(0.05)
    start = time.monotonic()
    assert worker.stop(timeout=2.0)
    assert time.monotonic() - start < 0.5
    assert worker.wait_frame(0, timeout=0.05) is None


def test_stop_twice_and_restart() -> None:
    worker = DeviceWorker(SimulatedGlove("idle", rate=500.0))
    worker.start()
    assert worker.wait_frame(0, timeout=2.0) is not None
    assert worker.stop() and worker.stop()
    worker.start()
    count = worker.frame_count
    assert worker.wait_frame(count, timeout=2.0) is not None
    assert worker.stop()
