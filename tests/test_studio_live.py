"""The studio performs through the same live session as ``perform``: the Data Glove dock's
filter reaches the puppet (its frame-to-frame jitter with a noisy glove changes when the
filter is switched), and a take gives the studio the very hull vertices ``perform`` gives."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtWidgets import QMessageBox

from app.control.performance import perform
from app.model.io.puppet_xml import load_puppet
from app.takes.headless import headless_device
from app.widgets.main_window import MainWindow


@pytest.fixture(autouse=True)
def no_questions(monkeypatch):
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


@pytest.fixture
def window(qtbot):
    w = MainWindow()
    qtbot.addWidget(w)
    w.set_puppet(load_puppet(PUPPETS / "frog.xml"))
    w.show()
    yield w
    w.stop_performance()


class EveryFrame:
    """A tap on the running session (worker thread): every tick's index, vertices and
    whether the filter was on."""

    def __init__(self) -> None:
        self.log: list[tuple[int, np.ndarray, bool]] = []

    def __call__(self, frame, snap) -> None:
        self.log.append((snap.index, snap.vertices, snap.glove.filter_lag > 0))

    def frames(self) -> dict[int, np.ndarray]:
        return {i: v for i, v, _ in list(self.log)}

    def phases(self) -> list[tuple[bool, list[np.ndarray]]]:
        """Consecutive ticks with the filter in one state: (on, vertices)."""
        out: list[tuple[bool, list[np.ndarray]]] = []
        last = None
        for i, v, on in list(self.log):
            if not out or on != out[-1][0] or i != last + 1:
                out.append((on, []))
            out[-1][1].append(v)
            last = i
        return out


def jitter(frames: list[np.ndarray]) -> float:
    """Mean over frame pairs of the largest vertex move between consecutive frames."""
    v = np.asarray(frames)
    return float(np.abs(np.diff(v, axis=0)).max(axis=(1, 2)).mean())


def test_the_dock_filter_changes_the_puppets_jitter_with_a_noisy_glove(window, qtbot):
    dock = window.glove_dock
    dock.cutoff_spin.setValue(0.5)  # steady: a low cutoff and no speed term
    dock.beta_spin.setValue(0.0)
    assert window.start_performance("simulated:idle?noise=0.04")
    tap = EveryFrame()
    window.live.taps.append(tap)

    def last_phase(on: bool) -> bool:
        phases = tap.phases()
        return bool(phases) and phases[-1][0] == on and len(phases[-1][1]) >= 90

    qtbot.waitUntil(lambda: last_phase(True), timeout=120000)
    dock.filter_check.setChecked(False)  # the user switches smoothing off mid-performance
    qtbot.waitUntil(lambda: last_phase(False), timeout=120000)
    dock.filter_check.setChecked(True)
    qtbot.waitUntil(lambda: last_phase(True), timeout=120000)
    window.stop_performance()
    # the three phases (on, off, on again); the first 30 frames of each let the skin settle
    phases = [p for p in tap.phases() if len(p[1]) >= 60]
    assert [on for on, _ in phases[-3:]] == [True, False, True]
    on1, off, on2 = (jitter(frames[30:]) for _, frames in phases[-3:])
    assert off > 3.0 * max(on1, on2), (on1, off, on2)


def test_a_take_gives_the_studio_the_hull_vertices_perform_gives_bit_for_bit(
        window, qtbot, tmp_path):
    from app.control.performance import PerformanceConfig
    from app.devices.one_euro import FilterSettings, OneEuroParams

    # recorded through a filter unlike the dock's: the take carries it, so the studio
    # replays it through that filter (issue 11: "a take recorded with a custom filter must
    # replay identically")
    laggy = FilterSettings(bends=(OneEuroParams(min_cutoff=0.4, beta=0.5, d_cutoff=1.0),) * 5)
    take = tmp_path / "talk.take"
    live = perform(load_puppet(PUPPETS / "frog.xml"), headless_device("simulated", "talk"),
                   1.0, record=take, measure=False, keep_vertices=True,
                   config=PerformanceConfig(filters=laggy)).vertices
    headless = perform(load_puppet(PUPPETS / "frog.xml"), headless_device(f"take:{take}"),
                       1.0, measure=False, keep_vertices=True).vertices
    assert len(headless) == 120
    assert all(np.array_equal(a, b) for a, b in zip(live, headless, strict=True))
    assert window.glove_dock.filter_settings() != laggy
    assert window.start_performance(f"take:{take}")
    tap = EveryFrame()
    window.live.taps.append(tap)
    qtbot.waitUntil(lambda: max(tap.frames(), default=0) >= 119, timeout=120000)
    window.stop_performance()
    frames = tap.frames()
    compared = [i for i in sorted(frames) if i < 120]
    assert len(compared) >= 100  # the tap joined a few ticks in
    for i in compared:
        np.testing.assert_array_equal(frames[i], headless[i])


def test_docks_drive_the_session_by_commands_calibration_and_expressions(window, qtbot):
    from app.model.glove_profile import ProfileStore

    assert window.start_performance("simulated:idle")
    live = window.live
    qtbot.waitUntil(lambda: live.latest is not None and live.latest.index > 80, timeout=120000)
    # Capture Rest: the session captures on its tick, the puppet keeps it as one undo step
    window.glove_dock.rest_button.click()
    qtbot.waitUntil(lambda: window.puppet.glove_profile.fingers[1].rest > 0.2, timeout=20000)
    captured = [f.rest for f in window.puppet.glove_profile.fingers]
    assert window.session.undo_stack.undoText() == "Capture glove calibration"
    assert [f.rest for f in ProfileStore().load("simulated").fingers] == captured
    # Happy, then Normal: the mouth is the glove's again (nothing latched)
    window.expressions_dock.choose(window.puppet.expressions[1])
    qtbot.waitUntil(lambda: live.latest.expression.weight == 1.0, timeout=20000)
    window.expressions_dock.choose(window.puppet.expressions[0])  # "Normal"
    qtbot.waitUntil(lambda: live.latest.expression.weight == 0.0, timeout=20000)
    assert live.latest.expression.name is None
    # disconnect, connect: the new session starts from the captured calibration
    window.stop_performance()
    assert window.start_performance("simulated:idle")
    assert [f.rest for f in window.live.performance.calibrator.profile.fingers] == captured


def test_a_skin_that_blows_up_is_put_back_and_the_status_bar_says_so(window, qtbot,
                                                                      monkeypatch):
    from app.model.skin_parameters import SkinSolver
    from app.solver import skin as skin_module

    puppet = window.puppet
    puppet.skin.solver = SkinSolver.EULER
    puppet.skin.spring_constant = 100.0
    puppet.skin.timestep = 1.0
    # uncut, the thesis's explicit step at this stiffness diverges in a frame or two
    monkeypatch.setattr(skin_module, "explicit_pieces", lambda system, params: 1)
    assert window.start_performance("simulated:talk")
    qtbot.waitUntil(lambda: "last good state" in window.statusBar().currentMessage(),
                    timeout=120000)
    latest = window.live.latest
    assert latest.skin_recoveries > 0
    assert np.isfinite(latest.vertices).all()  # what the views are given is never NaN
