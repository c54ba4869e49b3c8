"""The Skin Simulation dock as an artist meets it (issue 13): materials up front, one undo
step each; the physics under a collapsible "Advanced"; the blend width and FFD reachable;
every editor's range is the model's declared one; a warning when the explicit solvers would
need more steps a frame than they take."""

from __future__ import annotations

import pytest
from PySide6.QtWidgets import QCheckBox, QComboBox
from window_support import frog_window

from app.model.ranges import declared_ranges
from app.model.skin_parameters import SKIN_PRESETS, SkinParameters, SkinSolver
from app.widgets.main_window import MainWindow


@pytest.fixture
def window(qtbot, monkeypatch) -> MainWindow:
    return frog_window(qtbot, monkeypatch)


def test_a_material_preset_is_one_undo_step_and_the_choice_follows_the_values(window):
    dock = window.docks["skinSimulationDock"]
    stack = window.session.undo_stack
    before = window.puppet.skin
    assert dock.preset_choice.currentData() == "Stiff foam"  # the sample frog's material
    jelly = dock.preset_choice.findData("Jelly")
    dock.preset_choice.activated.emit(jelly)
    skin = window.puppet.skin
    assert skin.compliance == 1e-4 and skin.solver is SkinSolver.XPBD and stack.count() == 1
    assert dock.preset_choice.currentData() == "Jelly" and not skin.problems()
    dock.set_value("compliance", 2e-5)  # a hand-made value: no material any more
    assert dock.preset_choice.currentData() is None
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert window.puppet.skin == before
    assert dock.preset_choice.currentData() == "Stiff foam"
    assert all(not p.applied(SkinParameters()).problems() for p in SKIN_PRESETS)


def test_the_physics_fold_away_under_advanced(window):
    dock = window.docks["skinSimulationDock"]
    spring = dock.editors["spring_constant"]
    assert not spring.isVisibleTo(dock) and dock.preset_choice.isVisibleTo(dock)
    dock.advanced_button.click()
    assert spring.isVisibleTo(dock) and dock.advanced_button.toolTip()
    dock.advanced_button.click()
    assert not spring.isVisibleTo(dock)


def test_blend_width_and_ffd_are_editable_and_undoable(window):
    dock = window.docks["skinSimulationDock"]
    dock.editors["blend_width"].setValue(0.3)
    assert window.puppet.skin.blend_width == pytest.approx(0.3)
    check = dock.editors["use_ffd"]
    assert isinstance(check, QCheckBox) and check.isVisibleTo(dock) and check.toolTip()
    check.click()
    assert window.puppet.skin.use_ffd
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert window.puppet.skin.blend_width == 0.15 and not window.puppet.skin.use_ffd


def test_every_editor_offers_exactly_the_declared_range(window):
    dock = window.docks["skinSimulationDock"]
    for name, r in declared_ranges(SkinParameters).items():
        editor = dock.editors[name]
        assert not isinstance(editor, QComboBox)
        step = 10.0 ** -editor.decimals() if hasattr(editor, "decimals") else 1
        low = r.low + step if r.low_open else r.low
        assert editor.minimum() == pytest.approx(low), name
        assert editor.maximum() == pytest.approx(r.high), name


def test_a_costly_explicit_setting_is_taken_in_slow_motion_and_the_dock_says_so(window):
    dock = window.docks["skinSimulationDock"]
    assert not dock.warning_label.text()
    dock.set_value("solver", SkinSolver.EULER)
    assert not dock.warning_label.text()  # the thesis's defaults fit in a frame
    dock.set_value("spring_constant", 20.0)
    dock.set_value("timestep", 2.0)
    text = dock.warning_label.text()
    assert "% speed" in text and "steps" in text


def test_keeping_small_pieces_rigid_is_an_artist_option_and_one_undo_step(window):
    dock = window.docks["skinSimulationDock"]
    check = dock.editors["rigid_pieces"]
    assert isinstance(check, QCheckBox) and check.isVisibleTo(dock) and check.toolTip()
    assert check.isChecked() and window.puppet.skin.rigid_pieces  # on by default
    before = window.puppet.skin
    check.click()
    assert not window.puppet.skin.rigid_pieces
    assert window.session.undo_stack.count() == 1
    window.undo_action.trigger()
    assert window.puppet.skin == before and check.isChecked()
