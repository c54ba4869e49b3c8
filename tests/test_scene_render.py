"""Every layer of Options → Puppet Visualization really draws on the frog (THESIS §8): real
pixels from Mesa under Xvfb, compared with the layer on and off."""

from __future__ import annotations

import numpy as np
import pytest
from scene_support import (
    blue,
    close_session,
    frog_session,
    needs_gl,
    orange,
    red,
    region,
    render,
    show_view,
)

from app.model.edits import AddItem
from app.model.rig import Box
from app.widgets.scene.render_items import RenderItem
from app.widgets.session import EditMode

pytestmark = pytest.mark.gl


@pytest.fixture(autouse=True)
def _gl(qapp) -> None:
    needs_gl()


@pytest.fixture
def session():
    session = frog_session()
    yield session
    close_session(session)


def toggled(view, session, layer: str) -> tuple[np.ndarray, np.ndarray]:
    session.set_layer(layer, True)
    on = render(view)
    session.set_layer(layer, False)
    off = render(view)
    return on, off


def test_bones_are_red_and_the_active_chain_blue(qtbot, session):
    view = show_view(qtbot, session)
    rig = session.puppet.rig
    assert session.active_connection == 1  # the upper lip
    on, off = toggled(view, session, "bones")
    lower = rig.bones[4].midpoint + [0.05, 0.0, 0.0]
    upper = rig.bones[1].midpoint + [0.05, 0.0, 0.0]
    assert red(region(on, view, lower, 6)).sum() > red(region(off, view, lower, 6)).sum() + 15
    assert blue(region(on, view, upper, 6)).sum() > 15
    assert blue(region(off, view, upper, 6)).sum() == 0
    assert blue(region(on, view, lower, 6)).sum() == 0

    session.set_layer("bones", True)
    session.set_active_connection(2)  # the Connection List picks the lower lip
    swapped = render(view)
    assert blue(region(swapped, view, lower, 6)).sum() > 15
    assert blue(region(swapped, view, upper, 6)).sum() == 0


def test_effectors_are_tori_and_the_active_one_is_blue(qtbot, session):
    view = show_view(qtbot, session)
    tip = session.puppet.rig.bones[5].end  # the lower lip's right end effector
    on, off = toggled(view, session, "bones")
    assert orange(region(on, view, tip)).sum() > 20
    assert orange(region(off, view, tip)).sum() == 0
    ring = region(on, view, tip, 3)  # the torus is a ring: its hole shows the bone
    assert orange(ring).sum() < orange(region(on, view, tip)).sum()

    session.set_layer("bones", True)
    session.set_layer("influence", False)  # the selected bone's translucent region covers it
    session.set_mode(EditMode.KINEMATIC)
    session.select_element(5)
    active = render(view)
    assert blue(region(active, view, tip)).sum() > 20
    assert orange(region(active, view, tip)).sum() < orange(region(on, view, tip)).sum() / 3


def test_the_hand_model_shows_red_fingertip_spheres(qtbot, session):
    view = show_view(qtbot, session)
    session.set_layer("bones", False)  # the lip bones pass through the fingertips
    session.set_layer("magnets", False)
    tip = session.puppet.hand.fingertips[0]
    on, off = toggled(view, session, "hand")
    assert red(region(on, view, tip, 8)).sum() > 40
    assert red(region(off, view, tip, 8)).sum() < 10


@pytest.mark.parametrize("layer", ["hull", "wireframe", "inner_points", "bound_points",
                                   "influence", "ranges", "magnets", "boxes"])
def test_each_layer_draws_and_hides(qtbot, session, layer):
    session.select_element(0)  # influence shows the selected bone's region
    session.push(AddItem("boxes", Box(id=10, center=np.array([0.0, 0.3, 0.1]),
                                      half_extents=np.array([0.2, 0.15, 0.2]))))
    view = show_view(qtbot, session)
    on, off = toggled(view, session, layer)
    changed = np.abs(on - off).max(axis=2) > 20
    assert changed.sum() > 60, f"the {layer} layer changed only {changed.sum()} pixels"


def test_a_failing_item_is_skipped_and_the_view_keeps_drawing(qtbot, session, caplog):
    class Broken(RenderItem):
        layer = "bones"
        name = "broken"

        def batches(self, ctx):
            raise RuntimeError("boom")

    view = show_view(qtbot, session)
    before = render(view)
    view.items.insert(0, Broken())
    view._on_scene_changed()
    after = render(view)
    assert view.error is None
    assert "broken layer cannot be drawn" in caplog.text
    tip = session.puppet.rig.bones[5].end
    assert orange(region(after, view, tip)).sum() > 20  # the other layers still draw
    assert np.abs(after - before).max() < 40


def test_worker_frames_move_the_hull_in_every_view(qtbot, session):
    front = show_view(qtbot, session, "front")
    main = show_view(qtbot, session, "main")
    for layer in session.layers:
        session.set_layer(layer, layer == "hull")
    before_front, before_main = render(front), render(main)
    moved = session.puppet.hull.vertices + [0.3, 0.0, 0.0]
    main.set_frame(moved)
    after_front, after_main = render(front), render(main)
    assert (np.abs(after_front - before_front).max(axis=2) > 20).mean() > 0.05
    assert (np.abs(after_main - before_main).max(axis=2) > 20).mean() > 0.03
