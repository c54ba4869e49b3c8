"""Show Cut highlights exactly the points Cut will bind, with their count; Cut says "N points
bound to BONE" in the status bar and warns when N is 0 or points lie in two regions."""

from __future__ import annotations

import copy

import numpy as np
from conftest import PUPPETS

from app.model.io.puppet_xml import load_puppet
from app.model.rig import Bone, Superquadric
from app.solver.binding import cut
from app.solver.cut_report import plan_cut
from app.widgets.scene.layout import SceneLayout
from app.widgets.scene.render_items import CUT_CONTESTED, CUT_PLAN, CutPlanItem, SceneContext


def frog():
    return load_puppet(PUPPETS / "frog.xml")


def test_the_plan_is_what_cut_binds_for_one_bone_and_for_all():
    puppet = frog()
    points = puppet.inner_layer.points
    for chosen in ([0], [4], None):
        plan = plan_cut(puppet.rig, points, chosen)
        trial = copy.deepcopy(puppet.rig)
        cut(trial, points, chosen)
        for eid, bound in plan.bound.items():
            assert np.array_equal(bound, trial.bones[eid].bound_points), (chosen, eid)
        assert set(plan.bound) == (set(chosen) if chosen else set(trial.bones))
    one = plan_cut(puppet.rig, points, [0])
    assert one.message() == f"{len(one.bound[0])} points bound to upper lip left"
    assert len(one.bound[0]) > 10 and not one.empty


def test_an_empty_region_and_points_in_two_regions_are_warned_about():
    puppet = frog()
    rig = puppet.rig
    far = np.array([9.0, 9.0, 9.0])
    rig.bones[99] = Bone(id=99, tail=far, end=far + [0.1, 0, 0], name="stray",
                         influence=Superquadric(radii=np.array([0.01, 0.01, 0.01])))
    plan = plan_cut(rig, puppet.inner_layer.points, [99])
    assert plan.count == 0 and plan.empty == [99] and plan.warns
    assert plan.message().startswith("0 points bound to stray; warning: no point lies")
    # a region widened after the last Cut: cutting only that bone takes points its
    # neighbour still holds (claimed twice) — the report says so
    rig.bones[1].influence.radii = rig.bones[1].influence.radii * 2.5
    widened = plan_cut(rig, puppet.inner_layer.points, [1])
    assert len(widened.contested) > 0
    assert "still bound to another element" in widened.message()
    assert not plan_cut(rig, puppet.inner_layer.points).contested.size  # cutting all: none


def test_show_cut_draws_exactly_the_planned_points():
    puppet = frog()
    layout = SceneLayout.__new__(SceneLayout)
    layout.selected_element = 0
    layout.transforms = {}
    batches = CutPlanItem().batches(SceneContext(puppet=puppet, layout=layout))
    drawn = np.concatenate([b.positions for b in batches])
    plan = plan_cut(puppet.rig, puppet.inner_layer.points, [0])
    expected = puppet.inner_layer.points[plan.points]
    assert len(drawn) == len(expected) == len(plan.bound[0])
    assert {tuple(p) for p in np.round(drawn, 9)} == {tuple(p) for p in np.round(expected, 9)}
    colors = np.concatenate([b.colors for b in batches])
    plain = np.isclose(colors, CUT_PLAN).all(axis=1)
    contested = np.isclose(colors, CUT_CONTESTED).all(axis=1)
    assert np.all(plain | contested) and plain.any()


def test_the_cut_button_reports_in_the_status_bar(qtbot):
    from PySide6.QtWidgets import QMessageBox  # noqa: F401 (Qt loaded before the window)

    from app.widgets.main_window import MainWindow

    window = MainWindow()
    window.save_layout_on_close = False
    window.offer_recovery_on_show = False
    qtbot.addWidget(window)
    window.set_puppet(frog())
    dock = window.docks["skeletonDock"]
    window.session.select_element(3)
    with qtbot.waitSignal(dock.status_message, timeout=5000) as shown:
        dock.show_cut_button.click()
    assert shown.args[0].startswith("Show Cut: ") and "points bound to lower lip left" in \
        shown.args[0]
    dock.cut_button.click()
    message = window.statusBar().currentMessage()
    count = len(window.session.puppet.rig.bones[3].bound_points)
    assert message.startswith(f"{count} points bound to lower lip left")
