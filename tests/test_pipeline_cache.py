"""A second performance of the same puppet copies the built pipeline (no re-binding) and
steps exactly as a fresh build does; an edit builds anew."""

from __future__ import annotations

import copy

import numpy as np
from conftest import PUPPETS

from app.model.io.documents import open_document
from app.solver import pipeline_cache
from app.solver.pipeline import build_pipeline, run_frame


def _steps(pipe, ids, frames: int = 3) -> np.ndarray:
    out = []
    for k in range(frames):
        mats = np.tile(np.eye(4), (len(ids), 1, 1))
        mats[:, 1, 3] = 0.01 * (k + 1)  # the rig lifts: the skin lags and springs back
        run_frame(pipe, ids, mats)
        out.append(pipe.hull_vertices().copy())
    return np.asarray(out)


def test_a_copy_steps_bit_for_bit_as_a_fresh_build_and_an_edit_rebuilds(monkeypatch):
    pipeline_cache.clear()
    puppet = open_document(PUPPETS / "egg.xml")
    builds = []
    real = build_pipeline

    def counting(*args, **kwargs):
        builds.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(pipeline_cache, "build_pipeline", counting)
    first = pipeline_cache.cached_pipeline(puppet)
    ids = np.asarray(sorted([*puppet.rig.bones, *puppet.rig.boxes]), dtype=np.int64)
    fresh = _steps(first, ids)  # the first one is stepped: the kept one must not move
    again = pipeline_cache.cached_pipeline(copy.deepcopy(puppet))  # another copy, same state
    assert len(builds) == 1
    assert again is not first and again.skin.system.pos is not first.skin.system.pos
    np.testing.assert_array_equal(_steps(again, ids), fresh)
    edited = copy.deepcopy(puppet)
    edited.skin = copy.deepcopy(puppet.skin)
    edited.skin.spring_velocity_damping = 0.5
    pipeline_cache.cached_pipeline(edited)
    assert len(builds) == 2
    pipeline_cache.clear()
