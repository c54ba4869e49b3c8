"""Link Options complete (issue 12): a translation link made in the window slides, cones and
twist limits are made and edited, the influence region's exponents and orientation, and motion
stoppers / magnets with strength and reach — each through the real dock's controls, each one
undo step, each kept by save and reload; and a puppet whose magnets were made in the window
performs with them."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import REPO
from window_support import frog_window

from app.model.io.puppet_xml import load_puppet, save_puppet
from app.model.rig import LinkType
from app.solver.chain import KIND_TRANSLATION, build_chain
from app.widgets.main_window import MainWindow


@pytest.fixture
def window(qtbot, monkeypatch) -> MainWindow:
    return frog_window(qtbot, monkeypatch)


def reloaded(window: MainWindow, tmp_path):
    path = tmp_path / "saved.xml"
    save_puppet(window.puppet, path)
    return load_puppet(path)


def test_a_translation_link_made_in_the_window_gets_a_slide_and_moves(window, tmp_path):
    dock = window.docks["linkOptionsDock"]
    rig, stack = window.puppet.rig, window.session.undo_stack
    window.session.select_link(2)
    link = rig.links[2]
    assert link.translation_range == (0.0, 0.0) and not dock.translation_box.isEnabled()
    dock.kind_radios[LinkType.TRANSLATION].click()
    assert stack.count() == 1 and link.kind is LinkType.TRANSLATION
    lo, hi = link.translation_range
    child = rig.bones[link.child]
    assert lo == pytest.approx(-0.5 * child.length) and hi == pytest.approx(0.5 * child.length)
    assert dock.translation_box.isEnabled()
    assert dock.translation_spins[1].value() == pytest.approx(hi, abs=1e-4)
    chain = build_chain(rig, 1)
    slider = np.flatnonzero(chain.kind == KIND_TRANSLATION)
    assert len(slider) == 1 and chain.hi[slider[0]] - chain.lo[slider[0]] > 0.1  # it can move
    dock.translation_spins[1].setValue(0.05)  # a typed Max: one step
    assert stack.count() == 2 and link.translation_range[1] == pytest.approx(0.05)
    dock.translation_spins[0].setValue(0.2)  # above Max: refused, said why, nothing pushed
    assert stack.count() == 2 and "Min" in dock.problem_label.text()
    assert dock.translation_spins[0].value() == pytest.approx(lo, abs=1e-4)
    back = reloaded(window, tmp_path).rig.links[2]
    assert back.kind is LinkType.TRANSLATION
    assert back.translation_range == pytest.approx((lo, 0.05))
    window.undo_action.trigger()
    assert link.translation_range[1] == pytest.approx(hi)
    window.undo_action.trigger()  # type and slide went together
    assert link.kind is LinkType.ROTATION and link.translation_range == (0.0, 0.0)


def test_a_cone_and_twist_limits_are_made_and_edited_one_step_each(window, tmp_path):
    dock = window.docks["linkOptionsDock"]
    rig, stack = window.puppet.rig, window.session.undo_stack
    window.session.select_link(2)
    link = rig.links[2]
    assert not dock.cone_check.isChecked() and not dock.cone_angle_spin.isEnabled()
    dock.cone_check.click()
    assert stack.count() == 1 and link.cone_half_angle == pytest.approx(math.radians(45))
    # the new cone points along the child's rest direction: the solver sees it there
    chain = build_chain(rig, 1)
    j = int(np.flatnonzero(chain.joint_link == 2)[0])
    assert float(chain.cone_axis[j] @ chain.rest_dir[j]) == pytest.approx(1.0)
    assert chain.cone_cos[j] == pytest.approx(math.cos(math.radians(45)))
    dock.cone_angle_spin.setValue(20.0)
    assert stack.count() == 2 and link.cone_half_angle == pytest.approx(math.radians(20))
    dock.cone_axis_spins[1].setValue(0.5)  # lean the axis: made unit length
    assert stack.count() == 3 and np.linalg.norm(link.cone_axis) == pytest.approx(1.0)
    assert link.cone_axis[1] > 0.3
    dock.cone_aim_button.click()
    assert stack.count() == 4 and link.cone_axis[1] == pytest.approx(0.0, abs=1e-9)
    dock.twist_spins[0].setValue(-30.0)
    dock.twist_spins[1].setValue(15.0)
    assert stack.count() == 6
    assert link.twist_range == pytest.approx((math.radians(-30), math.radians(15)))
    assert build_chain(rig, 1).twist_hi[j] == pytest.approx(math.radians(15))
    back = reloaded(window, tmp_path).rig.links[2]
    assert back.cone_half_angle == pytest.approx(math.radians(20))
    assert np.allclose(back.cone_axis, link.cone_axis)
    assert back.twist_range == pytest.approx(link.twist_range)
    for _ in range(6):
        window.undo_action.trigger()
    assert link.cone_axis is None and link.cone_half_angle == pytest.approx(math.pi)
    assert link.twist_range == pytest.approx((-math.pi, math.pi))
    assert not dock.cone_check.isChecked()


def test_the_influence_regions_exponents_and_orientation_are_set_in_the_window(window,
                                                                               tmp_path):
    from app.solver.influence import points_in_superquadric

    def inside(bone) -> int:
        q = bone.influence
        return len(points_in_superquadric(points, bone.midpoint, bone.frame(), q.radii, q.e,
                                          q.n))

    dock = window.docks["linkOptionsDock"]
    rig, stack = window.puppet.rig, window.session.undo_stack
    window.session.select_element(0)
    bone = rig.bones[0]
    assert "upper lip left" in dock.influence_label.text()
    assert dock.exponent_spins["e"].value() == pytest.approx(bone.influence.e)
    points = window.puppet.inner_layer.points
    before = inside(bone)
    dock.exponent_spins["e"].setValue(0.2)  # squarer across the bone: holds more
    dock.exponent_spins["n"].setValue(0.2)
    assert stack.count() == 2 and (bone.influence.e, bone.influence.n) == (0.2, 0.2)
    assert inside(bone) > before
    dock.region_turn_spins[2].setValue(30.0)
    assert stack.count() == 3
    turned = bone.influence.orientation.copy()
    assert not np.allclose(turned, [1.0, 0, 0, 0])
    back = reloaded(window, tmp_path).rig.bones[0]
    assert (back.influence.e, back.influence.n) == (0.2, 0.2)
    assert np.allclose(back.influence.orientation, turned)
    for _ in range(3):
        window.undo_action.trigger()
    assert (bone.influence.e, bone.influence.n) == (0.5, 0.6)
    assert np.allclose(bone.influence.orientation, [1.0, 0, 0, 0])
    assert dock.exponent_spins["e"].value() == pytest.approx(0.5)


def test_magnets_are_made_edited_copied_and_removed_in_the_window(window, tmp_path):
    dock = window.docks["linkOptionsDock"]
    puppet, stack = window.puppet, window.session.undo_stack
    rig = puppet.rig
    for bone in rig.bones.values():
        bone.magnet = None
    window.session.select_element(1)  # the upper lip's root: four fingers drive it
    dock.refresh()
    assert dock.magnet_box.isEnabled() and not dock.magnet_check.isChecked()
    assert not dock.magnet_spins["strength"].isEnabled()
    dock.magnet_check.click()
    magnet = rig.bones[1].magnet
    assert stack.count() == 1 and magnet is not None
    assert magnet.lower == pytest.approx(math.radians(-45))  # an upper jaw opens upward
    assert magnet.upper == pytest.approx(math.radians(5))
    dock.magnet_spins["strength"].setValue(2.0)
    dock.magnet_spins["reach"].setValue(15.0)
    dock.magnet_spins["lower"].setValue(-35.0)
    assert stack.count() == 4
    magnet = rig.bones[1].magnet
    assert (magnet.strength, magnet.reach, magnet.lower) == pytest.approx(
        (2.0, math.radians(15), math.radians(-35)))
    dock.magnet_spins["upper"].setValue(-40.0)  # below the lower one: refused
    assert stack.count() == 4 and "lower stopper" in dock.problem_label.text()
    dock.magnet_copy_button.click()
    assert stack.count() == 5
    assert rig.bones[0].magnet == rig.bones[2].magnet == rig.bones[1].magnet
    assert rig.bones[3].magnet is None  # the other jaw is another connection
    window.session.select_element(4)  # the lower lip: the thumb drives it, it opens down
    dock.magnet_check.click()
    assert rig.bones[4].magnet.upper == pytest.approx(math.radians(45))
    assert rig.bones[4].magnet.lower == pytest.approx(math.radians(-5))
    back = reloaded(window, tmp_path).rig
    assert back.bones[2].magnet == rig.bones[1].magnet and back.bones[4].magnet is not None
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert rig.bones[4].magnet is None and rig.bones[0].magnet is None
    window.session.select_element(1)
    assert dock.magnet_spins["strength"].value() == pytest.approx(2.0)
    dock.magnet_check.click()
    assert rig.bones[1].magnet is None and stack.index() == 5
    window.undo_action.trigger()
    assert rig.bones[1].magnet.strength == pytest.approx(2.0)


def perform_talk(path) -> dict:
    done = subprocess.run([sys.executable, "-m", "app", "perform", str(path), "--script",
                           "talk", "--seconds", "2", "--json"], cwd=REPO, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_a_puppet_whose_magnets_were_made_in_the_window_performs_with_them(window, tmp_path):
    """The frog as the window would have it before: no magnets and no EXTERNCONTROL. Its
    jaws turn the same way and the mouth stays shut; magnets made in the dock (one per
    jaw, copied over its connection) make it talk."""
    rig = window.puppet.rig
    for bone in rig.bones.values():
        bone.magnet = None
    for connection in rig.connections.values():
        connection.extern_control = False
    save_puppet(window.puppet, tmp_path / "bare.xml")
    bare = perform_talk(tmp_path / "bare.xml")
    dock = window.docks["linkOptionsDock"]
    # the upper lip's root (four fingers) opens up to its lower stopper, the lower lip's
    # (the thumb) down to its upper one; the artist narrows each new 45° stopper to 30°, as
    # wide as the frog's lips open without the corners folding (one crossing pair at 45°)
    for root, side, opened in ((1, "lower", -30.0), (4, "upper", 30.0)):
        window.session.select_element(root)
        dock.magnet_check.click()
        dock.magnet_spins[side].setValue(opened)
        dock.magnet_copy_button.click()
    assert window.session.undo_stack.count() == 6
    save_puppet(window.puppet, tmp_path / "magnets.xml")
    talked = perform_talk(tmp_path / "magnets.xml")
    # both jaws turn alike: the mouth stays shut (5.1 degrees of skin lag with the frog's
    # Stiff foam, against 25 or more when the magnets part the jaws)
    assert bare["mouth_open_max_deg"] < 8.0
    assert talked["mouth_open_max_deg"] > max(25.0, 4 * bare["mouth_open_max_deg"]), talked
    assert talked["mouth_open_corr"] >= 0.9
    assert talked["lip_crossings"] == 0


def test_a_new_magnet_opens_the_way_its_jaw_opens_before_any_finger_is_connected(window):
    from app.model.hand import FingerObject

    dock = window.docks["linkOptionsDock"]
    rig = window.puppet.rig
    window.puppet.fingers = [FingerObject(finger=i) for i in range(5)]
    for bone in rig.bones.values():
        bone.magnet = None
    for element, opens_up in ((0, True), (5, False)):  # upper lip left, lower lip right
        window.session.select_element(element)
        dock.magnet_check.click()
        magnet = rig.bones[element].magnet
        assert (abs(magnet.lower) > abs(magnet.upper)) == opens_up, element


def test_dock_and_view_edits_of_one_magnet_undo_in_any_order(window):
    """A view's stopper drag edits the element's magnet object (a Change on it); the dock's
    edits keep that object, so undoing past both restores every value."""
    from app.model.edits import Change

    dock = window.docks["linkOptionsDock"]
    bone = window.puppet.rig.bones[1]
    window.session.select_element(1)
    magnet = bone.magnet
    window.session.push(Change(magnet, "upper", magnet.upper, 0.3, text="Move magnet"))
    dock.magnet_spins["strength"].setValue(3.0)
    dock.magnet_check.click()  # take it away ...
    assert bone.magnet is None
    window.undo_action.trigger()  # ... and back: the very same object
    assert bone.magnet is magnet and magnet.strength == 3.0
    window.undo_action.trigger()
    window.undo_action.trigger()  # the view's drag is undone on the magnet the bone has
    assert bone.magnet.upper == pytest.approx(0.052359877) and bone.magnet.strength == 0.5
    for _ in range(3):
        window.redo_action.trigger()
    assert bone.magnet is None
    window.undo_action.trigger()
    assert (bone.magnet.upper, bone.magnet.strength) == (0.3, 3.0)


def test_a_cone_made_in_the_dock_holds_the_solver(window):
    from app.solver.kinematics import Goal, Kinematics

    dock = window.docks["linkOptionsDock"]
    rig = window.puppet.rig
    bone = rig.bones[2]
    rest = (bone.end - bone.tail) / bone.length
    goal = [Goal(element_id=2, position=bone.tail + np.array([0.0, 0.3, 0.2]))]

    def lean() -> float:
        kinematics = Kinematics(rig)
        _state, at = kinematics.solve(kinematics.rest_state(), goal)
        tail, end = at[2]
        d = (end - tail) / np.linalg.norm(end - tail)
        return math.degrees(math.acos(min(1.0, float(d @ rest))))

    free = lean()
    window.session.select_link(2)
    dock.cone_check.click()
    dock.cone_angle_spin.setValue(8.0)
    assert free > 15.0 and lean() <= 8.0 + 1e-3
