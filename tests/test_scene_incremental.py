"""Drags stay responsive: a change rebuilds only the render items that depend on it, and the
items that move rigidly with the rig are drawn where the pose puts them (THESIS §8)."""

from __future__ import annotations

import numpy as np
import pytest
from scene_support import close_session, frog_session, needs_gl, render, show_view

from app.solver import kinematics
from app.widgets.scene.layout import build_layout, current_state
from app.widgets.scene.render_items import (
    BoundPointsItem,
    InfluenceItem,
    SceneContext,
    posed_inner_points,
)
from app.widgets.session import EditMode

STILL_UNDER_POSE = {"bound points", "hand model", "influence", "bones", "effectors",
                    "joint ranges", "boxes"}


@pytest.fixture
def session():
    session = frog_session()
    yield session
    close_session(session)


def lower_lip_pose(session):
    """The lower lip's end effector pulled down and right (a live-CCD step)."""
    rig = session.puppet.rig
    goal = rig.bones[5].end + np.array([0.05, -0.15, 0.0])
    state, _ = kinematics.solve(rig, current_state(rig, None), [kinematics.Goal(5, goal)])
    return state


def drawn_points(batches, ctx: SceneContext) -> np.ndarray:
    """World positions of point batches, each moved by its element's transform."""
    out = []
    for b in batches:
        if b.kind == "points":
            m = ctx.transform(b.element)
            out.append(b.positions @ m[:3, :3].T + m[:3, 3])
    return np.concatenate(out)


def test_rigid_items_draw_bound_points_and_handles_where_the_pose_puts_them(session):
    session.select_element(5)
    pose = lower_lip_pose(session)
    puppet = session.puppet
    layout = build_layout(puppet, pose, 5, session.active_connection, posed=True)
    ctx = SceneContext(puppet=puppet, layout=layout)
    expected = posed_inner_points(ctx)
    moved = np.linalg.norm(expected - puppet.inner_layer.points, axis=1)
    assert moved.max() > 0.03  # the pose really moves points

    drawn = drawn_points(BoundPointsItem().batches(ctx), ctx)
    bound = sorted({int(i) for e in [*puppet.rig.bones.values(), *puppet.rig.boxes.values()]
                    for i in e.bound_points})
    assert len(drawn) >= len(bound)
    # every drawn point is a posed bound point, and every posed bound point is drawn
    gap = np.linalg.norm(drawn[:, None, :] - expected[bound][None, :, :], axis=2)
    assert gap.min(axis=1).max() < 1e-9 and gap.min(axis=0).max() < 1e-9

    handles = [b for b in InfluenceItem().batches(ctx) if b.kind == "lit"]
    (cubes,) = handles
    m = ctx.transform(cubes.element)
    world = cubes.positions @ m[:3, :3].T + m[:3, 3]
    centres = world.reshape(6, -1, 3).mean(axis=1)  # six equal cubes, merged in order
    for h, centre in zip(layout.handles_of("influence"), centres, strict=True):
        assert np.allclose(centre, h.position, atol=1e-9)  # a cube sits on each posed handle


@pytest.mark.gl
def test_a_pose_change_rebuilds_only_the_items_that_do_not_move_rigidly(qtbot, qapp,
                                                                          session):
    needs_gl()
    session.set_mode(EditMode.KINEMATIC)
    session.select_element(5)
    session.set_layer("influence", False)  # its translucent region covers the lower lip
    view = show_view(qtbot, session, "front")
    before = render(view)
    view.rebuild_counts.clear()

    session.pose = lower_lip_pose(session)
    posed = render(view)
    rebuilt = set(view.rebuild_counts)
    assert rebuilt == {"magnets"}, f"a pose change rebuilt {sorted(rebuilt)}"
    assert not rebuilt & STILL_UNDER_POSE
    assert (np.abs(posed - before).max(axis=2) > 20).sum() > 200  # the rig did move

    fresh = show_view(qtbot, session, "front")  # everything built from scratch at the pose
    fresh.camera = view.camera
    fresh.update()
    assert (np.abs(render(fresh) - posed).max(axis=2) > 40).sum() < 30


@pytest.mark.gl
def test_gesture_previews_rebuild_only_what_they_change(qtbot, qapp, session):
    needs_gl()
    session.select_element(1)
    view = show_view(qtbot, session, "front")
    render(view)
    hub = view.hub

    view.rebuild_counts.clear()
    hub.preview_bone = (np.zeros(3), np.array([0.2, 0.2, 0.0]))  # drawing a new bone
    hub.request_repaint({"preview"})
    render(view)
    assert set(view.rebuild_counts) == {"bones", "boxes"}  # the gizmos that show previews

    view.rebuild_counts.clear()
    bone = session.puppet.rig.bones[1]
    bone.influence.radii = np.asarray(bone.influence.radii) * 1.2  # an influence handle drag
    hub.request_repaint({"influence"})
    render(view)
    assert set(view.rebuild_counts) == {"influence"}

    view.rebuild_counts.clear()
    session.set_layer("hand", False)  # hiding a layer rebuilds nothing
    render(view)
    assert not view.rebuild_counts
