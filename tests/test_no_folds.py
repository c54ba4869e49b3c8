"""No folds (issue 13): under every simulated glove script the exported hull has no more
self-intersecting triangle pairs (the exact triangle–triangle test of
app.solver.triangle_intersection, every checked frame at 10 Hz) than at rest, on the bundled
frog (none: 49 under talk, 22 under open-close, 7 under wave and 2 under idle before) and on
Suzanne rigged by the mouth assistant (86, her eyes pass through her head: 95 under talk
before), while the mouth still opens with the hand."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS

from app.control.performance import ClockedSimulatedGlove, Performance, perform
from app.devices.simulated import SCRIPTS
from app.model.io.documents import puppet_from_mesh
from app.model.io.puppet_xml import load_puppet
from app.model.skin_parameters import SKIN_PRESETS
from app.solver.binding import smooth_vertex_weights

SECONDS = 4.0
STIFF_FOAM = next(p for p in SKIN_PRESETS if p.name == "Stiff foam")


def test_every_script_is_judged() -> None:
    assert {"talk", "open-close", "wave", "idle"} <= set(SCRIPTS)


@pytest.mark.parametrize("script", sorted(SCRIPTS))
def test_the_frog_never_folds_under_any_script(script: str) -> None:
    puppet = load_puppet(PUPPETS / "frog.xml")
    assert STIFF_FOAM.matches(puppet.skin)
    report = perform(puppet, ClockedSimulatedGlove(script), SECONDS,
                     performance=Performance(puppet))
    assert report.self_intersections_rest == 0
    assert report.self_intersections_max == 0, report.self_intersections_max
    assert report.lip_crossings == 0
    if script in ("talk", "open-close"):  # ... and the mouth still opens with the hand
        assert report.mouth_open_max_deg >= 25.0
        assert report.mouth_open_corr >= 0.9


def test_a_vertex_keeps_every_influence_it_gets() -> None:
    """Keeping only the largest few cut a weight off where it dropped to the fifth place:
    a crease between two neighbouring faces (the frog's lower lip under a curl)."""
    puppet = load_puppet(PUPPETS / "frog.xml")
    hull = puppet.hull
    bound = {e.id: e.bound_points for e in [*puppet.rig.bones.values()]}
    weights = smooth_vertex_weights(bound, hull.vertices, hull.faces,
                                    puppet.inner_layer.vertex_to_inner)
    dense = weights.dense()
    assert np.allclose(dense.sum(axis=1), 1.0)
    assert (np.count_nonzero(dense > 1e-9, axis=1) > 4).any()  # five or more do occur
    # the frog's six bones and the rest pose: every one is kept, none cut off
    assert weights.columns.shape[1] == len(weights.element_ids) + 1 == 7


@pytest.mark.shared
def test_suzanne_rigged_by_the_assistant_never_folds_beyond_its_rest_pose(shared_meshes
                                                                           ) -> None:
    from test_mouth_assistant import SUZANNE_CORNERS, rig_with_assistant

    puppet = puppet_from_mesh(shared_meshes / "suzanne.obj")
    rig_with_assistant(puppet, SUZANNE_CORNERS)
    assert STIFF_FOAM.matches(puppet.skin)  # the assistant's material
    for script in sorted(SCRIPTS):
        report = perform(puppet, ClockedSimulatedGlove(script), SECONDS,
                         performance=Performance(puppet))
        # Suzanne's eyes pass through her head already at rest: 86 pairs
        assert report.self_intersections_rest > 0
        assert report.self_intersections_max <= report.self_intersections_rest, (
            script, report.self_intersections_max, report.self_intersections_rest)
        if script in ("talk", "open-close"):
            assert report.mouth_open_max_deg >= 25.0 and report.mouth_open_corr >= 0.9


def test_the_assistant_gives_its_rig_the_stiff_foam_skin_in_the_same_undo_step() -> None:
    from test_mouth_assistant import FROG_CORNERS, rig_with_assistant

    puppet = puppet_from_mesh(PUPPETS / "frog.obj")
    before = puppet.skin
    assert not STIFF_FOAM.matches(before)
    history = rig_with_assistant(puppet, FROG_CORNERS)
    assert STIFF_FOAM.matches(puppet.skin)
    assert puppet.skin.blend_width == before.blend_width  # only the material changes
    history.undo()
    assert puppet.skin == before and not puppet.rig.bones
