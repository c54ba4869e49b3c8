"""The live session without Qt, driven only by commands: what the Data Glove dock sets
(filter, calibration), the Expressions dock (apply, release) and the options (whole-puppet
motion) is what the puppet does."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import PUPPETS

from app.control.live_session import (
    ApplyExpression,
    CaptureRest,
    LiveSession,
    ReleaseExpression,
    SetFilter,
    SetMotion,
    SetProfile,
    StartRange,
    StopRange,
    SwapDevice,
)
from app.control.performance import ClockedSimulatedGlove, Performance
from app.control.puppet_motion import MotionParams
from app.devices.frame import GloveFrame, Valid
from app.devices.one_euro import FilterSettings, OneEuroParams
from app.model.glove_profile import GloveProfile, ProfileStore
from app.model.io.puppet_xml import load_puppet, save_puppet

RATE = 120.0


@pytest.fixture(scope="module")
def frog_performance() -> Performance:
    # one skin for the module (building and warming it is the slow part); every session
    # resets it, and each test gives it a fresh calibration
    return Performance(load_puppet(PUPPETS / "frog.xml"))


def session_for(perf: Performance, glove, **kw) -> LiveSession:
    perf.calibrator.profile = GloveProfile(device=glove.identity)
    perf.puppet.glove_profile = GloveProfile()
    perf.filter.configure(perf.config.filters)
    perf.reset()
    return LiveSession(perf.puppet, glove, performance=perf, **kw)


def run(session: LiveSession, frames: int) -> list:
    return [session.tick() for _ in range(frames)]


class RawTap:
    """Keeps the raw samples the session read."""

    def __init__(self) -> None:
        self.frames: list[GloveFrame | None] = []

    def __call__(self, frame, snap) -> None:
        self.frames.append(frame)


def settings(min_cutoff: float = 1.5, beta: float = 8.0, enabled: bool = True) -> FilterSettings:
    return FilterSettings(bends=(OneEuroParams(min_cutoff, beta, 2.0),) * 5, enabled=enabled)


def test_filter_off_the_puppet_sees_the_raw_bends(frog_performance):
    glove = ClockedSimulatedGlove("idle", noise=0.03)
    tap = RawTap()
    session = session_for(frog_performance, glove, taps=[tap])
    on = run(session, 60)
    raw_on = np.array([f.bend_norm for f in tap.frames])
    filtered = np.array([s.bends for s in on])
    # filtering on: the puppet's bends are not the raw ones, and much steadier
    assert np.abs(filtered - raw_on).max() > 0.01
    assert np.diff(filtered[20:], axis=0).std() < 0.5 * np.diff(raw_on[20:], axis=0).std()
    session.submit(SetFilter(settings(enabled=False)))
    tap.frames.clear()
    off = run(session, 60)
    raw_off = np.array([f.bend_norm for f in tap.frames])
    # the identity calibration (range 0..1) maps bends onto themselves: bit for bit raw
    np.testing.assert_array_equal(np.array([s.bends for s in off]), raw_off)
    assert off[-1].glove.filter_lag == 0.0 and on[-1].glove.filter_lag > 0.0
    session.close()


def _lag_frames(raw: np.ndarray, out: np.ndarray) -> int:
    """The shift (frames) that best lines the output up with the raw input."""
    errors = [np.abs(out[k:] - raw[:len(raw) - k]).mean() for k in range(0, 30)]
    return int(np.argmin(errors))


def test_a_larger_speed_coefficient_lags_less_as_the_dock_says(frog_performance):
    lags, readouts = {}, {}
    for beta in (0.2, 8.0):
        glove = ClockedSimulatedGlove("talk")
        tap = RawTap()
        session = session_for(frog_performance, glove, taps=[tap])
        session.submit(SetFilter(settings(min_cutoff=1.0, beta=beta)))
        snaps = run(session, 240)
        raw = np.array([f.bend_norm[1] for f in tap.frames])[40:]
        out = np.array([s.bends[1] for s in snaps])[40:]
        lags[beta] = _lag_frames(raw, out)
        readouts[beta] = np.mean([s.glove.filter_lag for s in snaps[40:]])
        session.close()
    assert lags[8.0] < lags[0.2]
    assert lags[0.2] - lags[8.0] >= 3  # at least 25 ms less at 120 Hz
    assert readouts[8.0] < readouts[0.2]  # the dock's "Adds lag" readout agrees


def test_an_expression_applied_then_released_gives_the_glove_back_within_0_3_s(
        frog_performance):
    perf = frog_performance
    glove = ClockedSimulatedGlove("talk")
    session = session_for(perf, glove)
    twin = ClockedSimulatedGlove("talk")  # the same hand with no expression, for reference
    reference = []
    reader = type(session.reader)(twin, RATE)
    session.submit(ApplyExpression("Happy"))
    snaps = []
    for _ in range(60):
        snaps.append(session.tick())
        reference.append(reader.poll(0.0)[0])
    happy = perf.expressions.preset("Happy").bends
    assert snaps[-1].expression.name == "Happy" and snaps[-1].expression.weight == 1.0
    np.testing.assert_allclose(snaps[-1].openness, happy, atol=1e-9)
    session.submit(ReleaseExpression())
    after = run(session, round(0.3 * RATE))
    assert after[-1].expression.name is None and after[-1].expression.weight == 0.0
    # the glove drives again: the openness is what the live hand gives, not the pose
    live = [perf._openness(s.bends, perf.rest) for s in after[-3:]]
    np.testing.assert_allclose([s.openness for s in after[-3:]], live, atol=1e-12)
    assert np.ptp([s.openness[1] for s in after]) > 0.05  # and it moves with the talking
    session.close()


class ThumbDropsOut(ClockedSimulatedGlove):
    """The talk script, with the thumb flagged invalid (reading 0) from sample ``at`` on."""

    def __init__(self, at: int) -> None:
        super().__init__("talk")
        self.at = at

    def sample(self, n: int, t: float) -> GloveFrame:
        frame = super().sample(n, t)
        if n < self.at:
            return frame
        bends = (0.0, *frame.bend_norm[1:])
        return dataclasses.replace(frame, bend=bends, bend_norm=bends,
                                   valid=frame.valid & ~Valid.THUMB)


def test_an_invalid_finger_holds_its_last_value_then_fades_to_rest(frog_performance):
    perf = frog_performance
    at = 100
    session = session_for(perf, ThumbDropsOut(at))
    snaps = run(session, at - 1 + round(1.7 * RATE))
    held = snaps[at - 2].bends[0]  # the last valid thumb
    assert held > 0.1  # the talk script keeps the thumb well away from 0 here
    grace = round(perf.config.grace * RATE)
    for s in snaps[at - 1:at - 1 + grace]:
        assert s.bends[0] == held  # holds, whatever the invalid channel reads
    rest = perf.rest[0]
    fading = [s.bends[0] for s in snaps[at - 1 + grace:]]
    assert np.all(np.diff(fading) * np.sign(rest - held) >= -1e-12)  # moves toward rest
    assert fading[-1] == pytest.approx(rest, abs=1e-9)  # and arrives (grace + fade = 1.5 s)
    assert all(s.bends[1] != held for s in snaps[at:at + 5])  # the other fingers still live
    session.close()


def test_a_captured_calibration_survives_reconnect_and_is_saved_in_puppet_and_profile(
        frog_performance, tmp_path):
    perf = frog_performance
    store = ProfileStore(tmp_path / "gloves")
    glove = ClockedSimulatedGlove("idle")
    session = session_for(perf, glove, profile_store=store)
    session.profile_store = store
    run(session, 70)
    rest_cmd = session.submit(CaptureRest())
    session.submit(StartRange())
    session.tick()
    assert rest_cmd.done.result() is None  # carried out at the top of the tick
    session.submit(SetProfile(session.profile_copy))  # (a round trip through the dock)
    session.submit(StopRange())
    run(session, 2)
    captured = [f.rest for f in perf.calibrator.profile.fingers]
    assert captured[0] == pytest.approx(0.35, abs=0.03)  # the idle hand rests half closed
    # in the puppet (GLOVEPROFILE) ...
    assert [f.rest for f in session.puppet.glove_profile.fingers] == captured
    path = tmp_path / "frog.xml"
    save_puppet(session.puppet, path)
    reread = load_puppet(path)
    assert [f.rest for f in reread.glove_profile.fingers] == pytest.approx(captured, abs=1e-6)
    assert reread.glove_profile.device == glove.identity
    # ... and in the device's profile
    kept = store.load(glove.identity)
    assert kept is not None and [f.rest for f in kept.fingers] == captured
    # the device goes away and comes back within the session: the calibration stays
    session.submit(SwapDevice(ClockedSimulatedGlove("idle")))
    run(session, 3)
    assert [f.rest for f in perf.calibrator.profile.fingers] == captured
    session.close()
    # a new session (disconnect, connect) on a puppet without the profile starts from the
    # device's saved one
    fresh = load_puppet(PUPPETS / "frog.xml")
    again = LiveSession(fresh, ClockedSimulatedGlove("idle"), profile_store=store,
                        normals=False)
    assert [f.rest for f in again.performance.calibrator.profile.fingers] == captured
    assert again.performance.rest == pytest.approx(again.performance.calibrator.rest_norm())
    again.close()


def test_whole_puppet_motion_is_applied_when_switched_on(frog_performance):
    perf = frog_performance
    session = session_for(perf, ClockedSimulatedGlove("wave"))
    still = run(session, 60)
    assert all(np.array_equal(s.puppet_transform, np.eye(4)) for s in still)
    session.submit(SetMotion(MotionParams(enabled=True)))
    moving = run(session, 120)
    shifts = np.array([s.puppet_transform[:3, 3] for s in moving])
    assert np.ptp(shifts[:, 0]) > 0.05  # the hand sways 0.2 m in x: the puppet travels
    turns = [np.degrees(np.arccos(np.clip((np.trace(s.puppet_transform[:3, :3]) - 1) / 2,
                                          -1, 1))) for s in moving]
    assert max(turns) > 5.0
    session.submit(SetMotion(MotionParams(enabled=False)))
    assert np.array_equal(session.tick().puppet_transform, np.eye(4))
    session.close()


def _reference_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted normals the slow, obvious way (face by face)."""
    out = np.zeros_like(vertices)
    for a, b, c in faces:
        n = np.cross(vertices[b] - vertices[a], vertices[c] - vertices[a])
        out[[a, b, c]] += n
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def test_snapshots_carry_unit_normals_of_their_own_vertices(frog_performance):
    session = session_for(frog_performance, ClockedSimulatedGlove("talk"))
    snap = run(session, 30)[-1]
    assert snap.normals is not None and snap.normals.shape == snap.vertices.shape
    np.testing.assert_allclose(np.linalg.norm(snap.normals, axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(
        snap.normals, _reference_normals(snap.vertices, frog_performance.pipe.faces),
        atol=1e-9)
    assert not snap.normals.flags.writeable
    session.close()


def test_swapping_the_puppet_keeps_calibration_and_filter_and_skin_params_apply(
        frog_performance):
    import copy

    from app.control.live_session import SetSkinParams, SwapPuppet

    perf = frog_performance
    session = session_for(perf, ClockedSimulatedGlove("idle"))
    session.submit(SetFilter(settings(min_cutoff=0.7, beta=1.0)))
    run(session, 70)
    session.submit(CaptureRest())
    skin = copy.deepcopy(perf.puppet.skin)
    skin.spring_velocity_damping = 0.15
    session.submit(SetSkinParams(skin))
    session.tick()
    assert perf.pipe.params.spring_velocity_damping == 0.15  # the next frame steps with them
    captured = copy.deepcopy(perf.calibrator.profile)
    session.submit(SwapPuppet(load_puppet(PUPPETS / "frog.xml")))
    snap = session.tick()
    assert session.performance is not perf and snap.index == 0  # a fresh performance
    assert session.performance.calibrator.profile == captured
    assert session.performance.filter.settings == settings(min_cutoff=0.7, beta=1.0)
    assert session.puppet.glove_profile == captured
    session.close()
