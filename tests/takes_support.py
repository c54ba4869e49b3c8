"""Short frog takes for the takes / export tests (recorded once per session: the
simulation is the slow part)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from app.model.io.documents import open_document

PUPPETS = Path(__file__).resolve().parents[1] / "resources" / "puppets"


@lru_cache(maxsize=1)
def frog():
    return open_document(PUPPETS / "frog.xml")


@lru_cache(maxsize=4)
def recorded_take(seconds: float = 1.0, script: str = "talk", countdown: float = 0.1):
    """(take, live hull vertices per recorded tick) from the simulated glove."""
    from app.control.performance import ClockedSimulatedGlove, Performance
    from app.takes.take import RecordState, TakeRecording

    perf = Performance(frog())
    glove = ClockedSimulatedGlove(script)
    glove.open()
    recording = TakeRecording(perf, countdown=countdown, seconds=seconds)
    live = []
    while recording.state != RecordState.DONE:
        counting = recording.state == RecordState.COUNTDOWN
        snap = recording.step(glove.read())
        if not counting:
            live.append(snap.vertices.copy())
    glove.close()
    return recording.stop(), live


@lru_cache(maxsize=2)
def baked(seconds: float = 1.0, fps: float = 30.0):
    from app.takes.bake import bake_take

    take, _ = recorded_take(seconds)
    return bake_take(frog(), take, fps)
