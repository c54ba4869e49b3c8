"""Helpers shared by the tests/test_devices_*.py files: a fixture that fails a test leaving a
thread running, and a fake hidapi handle for the P5 path."""

from __future__ import annotations

import threading
import time

import pytest


@pytest.fixture(autouse=True)
def no_stray_threads():
    before = set(threading.enumerate())
    yield
    deadline = time.monotonic() + 2.0
    while True:
        extra = [t for t in threading.enumerate() if t not in before and t.is_alive()]
        if not extra or time.monotonic() > deadline:
            break
        time.sleep(0.01)
    assert not extra, f"threads left running: {[t.name for t in extra]}"


class FakeHid:
    """Stands in for ``hid.device``: serves queued chunks, records feature reports, and can be
    'unplugged' (every call raises OSError, as hidapi does) and 'replugged'."""

    def __init__(self, chunks: list[bytes] | None = None, features: dict | None = None) -> None:
        self.chunks = list(chunks or [])
        self.features = features or {}
        self.sent: list[list[int]] = []
        self.opened = False
        self.closed = False
        self.plugged = True
        self.lock = threading.Lock()

    def open_path(self, path: bytes) -> None:
        if not self.plugged:
            raise OSError("open failed")
        self.opened, self.closed = True, False

    def read(self, max_length: int, timeout_ms: int = 0) -> list[int]:
        if not self.plugged:
            raise OSError("read error")
        with self.lock:
            if self.chunks:
                return list(self.chunks.pop(0))[:max_length]
        time.sleep(min(timeout_ms, 5) / 1000.0)
        return []

    def send_feature_report(self, data) -> int:
        if not self.plugged:
            raise OSError("write error")
        self.sent.append(list(data))
        return len(data)

    def get_feature_report(self, report_num: int, max_length: int) -> list[int]:
        if report_num not in self.features:
            raise OSError("no such report")
        return list(self.features[report_num])[:max_length]

    def close(self) -> None:
        self.closed = True
        self.opened = False
