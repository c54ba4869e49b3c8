"""Inner-layer density and inset as puppet settings (issue 12): Rebuild makes a layer with
them, cuts the cut elements again against the new points, is one undo step, and the settings
are saved with the puppet."""

from __future__ import annotations

import numpy as np
from conftest import PUPPETS

from app.model.edits import EditHistory
from app.model.io.puppet_xml import load_puppet, save_puppet
from app.model.puppet import InnerLayerParameters
from app.solver.binding import element_r
from app.solver.inner_layer_edit import rebuild_inner_layer_edit


def test_rebuild_changes_the_density_recuts_and_undoes_in_one_step(tmp_path):
    puppet = load_puppet(PUPPETS / "egg.xml")
    old_points = puppet.inner_layer.points.copy()
    old_bound = {b.id: b.bound_points.copy() for b in puppet.rig.bones.values()}
    history = EditHistory(puppet)
    history.push(rebuild_inner_layer_edit(puppet, InnerLayerParameters(target_count=120,
                                                                       inset=0.5)))
    layer = puppet.inner_layer
    assert 100 <= len(layer.points) <= 120
    assert layer.parameters == InnerLayerParameters(target_count=120, inset=0.5)
    for bone in puppet.rig.bones.values():  # bound anew: inside its region, in the new layer
        assert bone.bound_points.size and bone.bound_points.max() < len(layer.points)
        assert np.all(element_r(layer.points[bone.bound_points], bone) < 1.0)
    saved = tmp_path / "egg.xml"
    save_puppet(puppet, saved)
    assert load_puppet(saved).inner_layer.parameters.target_count == 120
    assert history.undo()
    assert np.array_equal(puppet.inner_layer.points, old_points)
    for bone in puppet.rig.bones.values():
        assert np.array_equal(bone.bound_points, old_bound[bone.id])


def test_the_inner_layer_dialog_rebuilds_from_the_options_menu(qtbot):
    from app.widgets.main_window import MainWindow

    window = MainWindow()
    window.save_layout_on_close = False
    window.offer_recovery_on_show = False
    qtbot.addWidget(window)
    window.set_puppet(load_puppet(PUPPETS / "egg.xml"))
    action = window.inner_layer_action
    assert action.toolTip()
    action.trigger()
    dialog = window.inner_layer_dialog
    for widget in (dialog.count_spin, dialog.inset_spin, dialog.rebuild_button):
        assert widget.toolTip()
    assert dialog.count_spin.value() == 250  # the egg's saved density
    dialog.count_spin.setValue(90)
    dialog.rebuild_button.click()
    assert len(window.session.puppet.inner_layer.points) <= 90
    assert window.session.undo_stack.count() == 1
    count = len(window.session.puppet.inner_layer.points)
    assert f"{count} inner points" in window.counts_label.text()
    window.session.undo_stack.undo()
    assert len(window.session.puppet.inner_layer.points) > 200
