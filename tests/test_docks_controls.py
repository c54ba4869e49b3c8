"""The thesis docks as a user meets them: every control explains itself, every change is one
undo step, the stiffness colour follows the slider."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractItemView,
    QAbstractSlider,
    QAbstractSpinBox,
    QComboBox,
    QGroupBox,
    QHeaderView,
    QScrollBar,
    QWidget,
)
from window_support import frog_window

from app.model.io.puppet_xml import load_puppet, save_puppet
from app.widgets.main_window import MainWindow

CONTROLS = (QAbstractButton, QAbstractSpinBox, QComboBox, QAbstractSlider, QAbstractItemView,
            QGroupBox)


@pytest.fixture
def window(qtbot, monkeypatch) -> MainWindow:
    return frog_window(qtbot, monkeypatch)


def test_every_control_of_every_dock_has_a_tooltip(window):
    docks = window.all_docks()
    assert {d.objectName() for d in docks} >= {
        "skeletonDock", "linkOptionsDock", "actionsDock", "dataGloveDock",
        "connectionMatrixDock", "skinSimulationDock", "expressionsDock"}
    checked = 0
    for dock in docks:
        assert dock.objectName(), dock.windowTitle()
        for control in [w for w in dock.findChildren(QWidget) if isinstance(w, CONTROLS)]:
            if isinstance(control, QHeaderView | QScrollBar) or \
                    control.parent().objectName() == "qt_scrollarea_viewport":
                continue
            if control.objectName().startswith("qt_") or not control.isVisibleTo(dock):
                continue
            if isinstance(control, QAbstractButton) and not control.text() and \
                    not control.objectName():
                continue  # Qt's own (tab scrollers, spin arrows)
            assert control.toolTip(), (
                f"{dock.objectName()}: {type(control).__name__} {control.objectName()!r} "
                f"{getattr(control, 'text', lambda: '')()!r} has no tooltip")
            checked += 1
    assert checked > 80


def test_a_skin_parameter_change_is_one_undo_step_and_bad_values_are_refused(window):
    dock = window.docks["skinSimulationDock"]
    stack = window.session.undo_stack
    spin = dock.editors["spring_constant"]
    spin.setValue(1.25)
    assert window.puppet.skin.spring_constant == 1.25 and stack.count() == 1
    assert window.isWindowModified()
    window.undo_action.trigger()
    assert window.puppet.skin.spring_constant == 0.7 and spin.value() == 0.7
    assert not dock.set_value("maximum_spring_length", 0.5)  # < 1: the solver cannot use it
    assert "maximum" in dock.problem_label.text() and stack.index() == 0


def test_an_extra_skin_layer_is_added_and_edited_as_undo_steps(window):
    dock = window.docks["skinSimulationDock"]
    stack = window.session.undo_stack
    assert window.puppet.skin.extra_layers == () and not dock.layer_editors["mass"].isEnabled()
    dock.add_layer_button.click()
    assert [layer.name for layer in window.puppet.skin.extra_layers] == ["fat"]
    assert stack.count() == 1 and dock.layer_editors["mass"].isEnabled()
    dock.layer_editors["mass"].setValue(6.5)
    assert window.puppet.skin.extra_layers[0].mass == 6.5 and stack.count() == 2
    window.undo_action.trigger()
    assert window.puppet.skin.extra_layers[0].mass == 4.0
    assert dock.layer_editors["mass"].value() == 4.0
    window.undo_action.trigger()  # the add itself
    assert window.puppet.skin.extra_layers == () and dock.layer_choice.count() == 0
    window.redo_action.trigger()
    assert dock.layer_choice.currentText() == "1: fat"
    dock.add_layer_button.click()
    assert dock.layer_choice.currentText() == "2: muscle"  # the new one is shown
    dock.remove_layer_button.click()
    assert [layer.name for layer in window.puppet.skin.extra_layers] == ["fat"]
    steps = stack.index()
    assert not dock.set_layer_value("mass", -1.0)  # the solver cannot use it
    assert "mass must be positive" in dock.problem_label.text() and stack.index() == steps


def test_the_joint_colour_follows_the_stiffness_slider_and_a_drag_is_one_step(window, qtbot):
    dock = window.docks["linkOptionsDock"]
    link = window.puppet.rig.links[2]
    window.session.select_link(2)
    stack = window.session.undo_stack
    before = link.stiffness
    stiff_colour = None
    dock.stiffness_slider.sliderPressed.emit()
    for value in (80, 50, 10):
        dock.stiffness_slider.setValue(value)
        assert link.stiffness == value / 100  # live preview
        colour = dock.stiffness_swatch.property("jointColor")
        assert colour != stiff_colour
        stiff_colour = colour
    dock.stiffness_slider.sliderReleased.emit()
    assert stack.count() == 1 and link.stiffness == 0.1
    window.undo_action.trigger()
    assert link.stiffness == before and dock.stiffness_slider.value() == round(before * 100)


def test_cut_binds_as_one_undoable_step(window):
    puppet = window.puppet
    for bone in puppet.rig.bones.values():
        bone.bound_points = bone.bound_points[:0]
    dock = window.docks["skeletonDock"]
    dock.cut_button.click()
    assert sum(len(b.bound_points) for b in puppet.rig.bones.values()) > 0
    assert window.session.undo_stack.count() == 1
    window.undo_action.trigger()
    assert sum(len(b.bound_points) for b in puppet.rig.bones.values()) == 0


def test_connection_list_selects_the_active_chain_and_modes_follow_the_menu(window):
    dock = window.docks["skeletonDock"]
    dock.connection_list.setCurrentRow(1)
    assert window.session.active_connection == 2
    window.mode_actions[next(iter(window.mode_actions))].trigger()
    from app.widgets.session import EditMode

    window.mode_actions[EditMode.KINEMATIC].trigger()
    assert window.session.mode is EditMode.KINEMATIC
    assert window.docks["actionsDock"].mode_radios[EditMode.KINEMATIC].isChecked()
    window.layer_actions["wireframe"].trigger()
    assert window.session.layers["wireframe"]


def test_the_connection_matrix_writes_the_finger_objects_as_an_undo_step(window):
    dock = window.docks["connectionMatrixDock"]
    combo = dock.target_combos[0]
    index = dock.find_target(1, 1)
    assert index > 0
    combo.setCurrentIndex(index)
    combo.activated.emit(index)
    assert window.puppet.fingers[0].related_link == 1
    dock.gain_spins[0].setValue(2.0)
    assert [e.gain for e in dock.matrix().for_finger(0)] == [2.0]
    window.undo_action.trigger()  # the gain was its own step
    assert window.puppet.fingers[0].related_link == 1 and window.puppet.fingers[0].gain == 1.0
    window.undo_action.trigger()
    assert window.puppet.fingers[0].related_link == 3


def test_a_finger_gain_is_one_undo_step_and_is_saved_with_the_puppet(window, tmp_path):
    dock = window.docks["connectionMatrixDock"]
    stack = window.session.undo_stack
    emitted = []
    dock.matrix_changed.connect(emitted.append)
    finger = next(o.finger for o in window.puppet.fingers if o.related_link >= 0)
    dock.gain_spins[finger].setValue(2.5)
    assert stack.count() == 1 and window.puppet.fingers[finger].gain == 2.5
    assert [e.gain for e in emitted[-1].for_finger(finger)] == [2.5]  # the performance's
    dock.invert_checks[finger].click()
    combo = dock.mode_combos[finger]
    combo.setCurrentIndex(combo.findData("rate"))
    combo.activated.emit(combo.currentIndex())
    assert stack.count() == 3 and window.puppet.fingers[finger].mode == "rate"
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert not window.puppet.fingers[finger].invert and combo.currentData() == "relative"
    window.undo_action.trigger()
    assert window.puppet.fingers[finger].gain == 1.0 and dock.gain_spins[finger].value() == 1.0
    assert [e.gain for e in emitted[-1].for_finger(finger)] == [1.0]
    window.redo_action.trigger()
    assert dock.gain_spins[finger].value() == 2.5
    save_puppet(window.puppet, tmp_path / "frog.xml")
    reloaded = load_puppet(tmp_path / "frog.xml")
    assert reloaded.fingers[finger].gain == 2.5
    window.set_puppet(reloaded)
    assert dock.gain_spins[finger].value() == 2.5


def test_joint_axes_turn_in_the_dock_one_undo_step_each_and_the_solver_follows(window):
    from app.solver.chain import build_chain

    dock = window.docks["linkOptionsDock"]
    rig = window.puppet.rig
    window.session.select_link(2)
    link = rig.links[2]
    stack = window.session.undo_stack
    cid = next(c for c, conn in rig.connections.items() if 2 in conn.links)
    dof = int(np.flatnonzero(build_chain(rig, cid).joint_link == 2)[0])
    first = build_chain(rig, cid).joint_first[dof]
    before_axis = build_chain(rig, cid).axis[first].copy()
    dock.turn_spins[2].setValue(90.0)  # about the parent's z
    assert stack.count() == 1
    after_axis = build_chain(rig, cid).axis[first]
    assert abs(float(before_axis @ after_axis)) < 0.99  # the hinge turned
    assert "Free axes" in dock.axes_label.text()
    dock.turn_spins[0].setValue(-30.0)
    assert stack.count() == 2 and dock.turn_spins[2].value() == pytest.approx(90.0)
    dock.reset_axes()
    assert stack.count() == 3 and np.array_equal(link.axis_orientation, [1.0, 0, 0, 0])
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert np.allclose(build_chain(rig, cid).axis[first], after_axis)
    assert dock.turn_spins[2].value() == pytest.approx(90.0)
    window.undo_action.trigger()
    assert np.allclose(build_chain(rig, cid).axis[first], before_axis)


def test_keep_end_direction_is_one_undo_step_and_is_saved(window, tmp_path):
    dock = window.docks["linkOptionsDock"]
    window.session.select_link(2)
    dock.keep_direction_check.click()
    assert window.puppet.rig.links[2].keep_direction and window.session.undo_stack.count() == 1
    save_puppet(window.puppet, tmp_path / "frog.xml")
    assert load_puppet(tmp_path / "frog.xml").rig.links[2].keep_direction
    window.undo_action.trigger()
    assert not window.puppet.rig.links[2].keep_direction
    assert not dock.keep_direction_check.isChecked()
