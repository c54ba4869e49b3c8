"""Issue 6's acceptance, done as a new user does it: only mouse events on the views (at pixels
computed from each view's projection) and clicks on the docks' buttons and the menus' actions.
Nothing here calls a model method to make an edit; the model is only read to check."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PUPPETS
from PySide6.QtCore import QPoint, QRect, Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import (
    QAbstractButton,
    QApplication,
    QDockWidget,
    QMessageBox,
    QPushButton,
    QTabBar,
)
from scene_support import needs_gl, pixels, render

from app.widgets.main_window import MainWindow
from app.widgets.scene.editor_viewport import SceneViewport, scene_hub
from app.widgets.session import EditMode

pytestmark = pytest.mark.gl

LEFT = Qt.MouseButton.LeftButton
SHIFT = Qt.KeyboardModifier.ShiftModifier
NONE = Qt.KeyboardModifier.NoModifier
Y = 0.7  # the height of the sheet's middle, where the three bones go
XS = (-0.7, -0.25, 0.2, 0.65)  # the bones' nodes along the sheet


@pytest.fixture(autouse=True)
def _gl(qapp, monkeypatch) -> None:
    needs_gl()
    monkeypatch.setattr("app.widgets.main_window.QMessageBox.question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)


@pytest.fixture
def window(qtbot):
    window = MainWindow()
    window.offer_recovery_on_show = False
    qtbot.addWidget(window)
    window.resize(1280, 800)
    window.show()
    qtbot.waitExposed(window)
    yield window
    window.session.undo_stack.cleanChanged.disconnect()


def px(view: SceneViewport, point) -> QPoint:
    x, y = view.pixel_of(np.asarray(point, dtype=np.float64))
    return QPoint(round(x), round(y))


def drag(qtbot, view: SceneViewport, start: QPoint, end: QPoint, modifier=NONE,
         steps: int = 8) -> None:
    """Press, move in steps (each one painted, as a user sees it), release."""
    qtbot.mousePress(view, LEFT, modifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(view, start + (end - start) * (i / steps))
        view.repaint()
    qtbot.mouseRelease(view, LEFT, modifier, end)


def click(qtbot, view: SceneViewport, at: QPoint, modifier=NONE) -> None:
    qtbot.mouseClick(view, LEFT, modifier, at)


def button(window: MainWindow, name: str) -> QPushButton:
    found = window.findChild(QPushButton, name)
    assert found is not None and found.isVisible(), f"no visible {name}"
    return found


def click_tab(qtbot, window: MainWindow, title: str) -> None:
    """Bring the dock titled ``title`` to the front as the user does: click its tab when it
    shares a place with others; a workspace that shows it on its own needs no click."""
    for bar in window.findChildren(QTabBar):
        for index in range(bar.count()):
            if bar.tabText(index) == title and bar.isVisible():
                qtbot.mouseClick(bar, LEFT, NONE, bar.tabRect(index).center())
                return
    shown = [d for d in window.findChildren(QDockWidget)
             if d.windowTitle() == title and d.isVisible()]
    assert shown, f"no tab or visible dock {title!r}"


def front_view(qtbot, window: MainWindow) -> SceneViewport:
    dock = window.findChild(QDockWidget, "frontViewDock")
    assert dock is not None and dock.isVisible()
    view = dock.widget().scene_view
    qtbot.waitUntil(lambda: view.frames_rendered > 0 or view.error is not None, timeout=10000)
    assert view.error is None
    return view


def hull(window: MainWindow) -> np.ndarray:
    return np.array(scene_hub(window.session).hull_vertices(), dtype=np.float64)


def pose_values(pose) -> dict:
    return {(cid, lid): tuple(np.round(v, 9)) for cid, conn in pose.connections.items()
            for lid, v in conn.values.items()}


def test_a_new_user_rigs_the_sheet_poses_it_and_undoes_and_redoes_everything(qtbot, window):
    assert window.open_file(PUPPETS / "sheet.obj")
    session, stack = window.session, window.session.undo_stack
    rig = session.puppet.rig
    assert not rig.bones and not rig.links and not rig.connections
    rest = hull(window).copy()
    front = front_view(qtbot, window)
    gestures = 0

    # three bones drawn along the sheet, each armed with "New" and drawn press-drag-release
    for tail_x, end_x in zip(XS[:-1], XS[1:], strict=True):
        qtbot.mouseClick(button(window, "newElementButton"), LEFT)
        drag(qtbot, front, px(front, [tail_x, Y, 0.0]), px(front, [end_x, Y, 0.0]))
        gestures += 1
        assert len(rig.bones) == gestures and stack.count() == gestures
    ids = sorted(rig.bones)
    assert np.allclose([rig.bones[i].tail[0] for i in ids], XS[:-1], atol=0.02)
    assert np.allclose([rig.bones[i].end[0] for i in ids], XS[1:], atol=0.02)

    # Shift + click the end node of one bone, then the tail node of the next: linked
    for parent, child in zip(ids[:-1], ids[1:], strict=True):
        click(qtbot, front, px(front, rig.bones[parent].end), SHIFT)
        click(qtbot, front, px(front, rig.bones[child].tail), SHIFT)  # the same spot
        gestures += 1
        assert stack.count() == gestures
    assert sorted((link.parent, link.child) for link in rig.links.values()) == \
        list(zip(ids[:-1], ids[1:], strict=True))
    assert len(rig.connections) == 1

    # select each bone (a click on it), Show Cut shows its region, Cut binds it
    qtbot.mouseClick(button(window, "showCutButton"), LEFT)
    assert session.layers["inner_points"]
    for bone_id in ids:
        bone = rig.bones[bone_id]
        click(qtbot, front, px(front, (bone.tail + bone.end) / 2.0))
        assert session.selected_element == bone_id
        qtbot.mouseClick(button(window, "cutButton"), LEFT)
        gestures += 1
        assert stack.count() == gestures
        assert bone.cutmark and len(bone.bound_points) > 0

    # Kinematic Animation in the Actions dock; grab the end effector and drag it up
    click_tab(qtbot, window, "Actions")
    qtbot.waitUntil(lambda: window.docks["actionsDock"].isVisible())
    radio = window.docks["actionsDock"].mode_radios[EditMode.KINEMATIC]
    # on its circle, as a user clicks: a wide dock stretches the button past its label, and
    # a click on the empty rest of a radio button does nothing
    qtbot.mouseClick(radio, LEFT, NONE, QPoint(8, radio.height() // 2))
    assert session.mode is EditMode.KINEMATIC
    tip = np.array(rig.bones[ids[-1]].end)
    before_image, before_main = render(front), render(window.viewport)
    drag(qtbot, front, px(front, tip), px(front, tip + [-0.15, 0.3, 0.0]), steps=12)
    gestures += 1
    assert stack.count() == gestures
    posed = hull(window).copy()
    moved = np.linalg.norm(posed - rest, axis=1)
    assert moved.max() > 0.05, "the hull did not follow the effector"
    assert (moved < 1e-6).mean() > 0.2, "the far end of the sheet should stay put"
    after_image = render(front)
    # the sheet's right part moved up: the front view's picture changed there
    changed = np.abs(after_image - before_image).sum(axis=-1) > 60
    x0, y0 = px(front, [0.2, 1.25, 0.0]).x(), px(front, [0.2, 1.25, 0.0]).y()
    x1, y1 = px(front, [0.8, 0.2, 0.0]).x(), px(front, [0.8, 0.2, 0.0]).y()
    ratio = after_image.shape[1] / front.width()
    box = changed[int(y0 * ratio):int(y1 * ratio), int(x0 * ratio):int(x1 * ratio)]
    assert box.mean() > 0.02, "the screenshot of the front view did not change"
    main_changed = np.abs(render(window.viewport) - before_main).sum(axis=-1) > 60
    # A still view changes no pixel; the raised corner of the sheet changes some 350-450 of
    # the main view's 600x370 (how many depends on the inner layer's clustering and the skin)
    assert main_changed.sum() > 150, "the main view's puppet did not move"
    pose = session.pose

    # Edit → Undo, one gesture at a time, back to the empty rig and the resting hull
    undo, redo = window.undo_action, window.redo_action
    assert stack.count() == gestures
    for left in range(gestures, 0, -1):
        assert undo.isEnabled()
        undo.trigger()
        assert stack.index() == left - 1
        if left == gestures:  # the pose went back: the hull rests, the rig is still bound
            assert session.pose is None and np.allclose(hull(window), rest)
            assert all(rig.bones[i].cutmark for i in ids)
    assert not undo.isEnabled()
    assert not rig.bones and not rig.links and not rig.connections
    assert session.pose is None
    assert np.allclose(hull(window), rest)
    for _ in range(gestures):
        redo.trigger()
    assert not redo.isEnabled()
    assert sorted(rig.bones) == ids and len(rig.links) == 2 and len(rig.connections) == 1
    assert all(rig.bones[i].cutmark for i in ids)
    assert pose_values(session.pose) == pose_values(pose)
    assert np.allclose(hull(window), posed)


def test_the_german_studio_speaks_german_in_menus_docks_buttons_and_the_undo_entry(qtbot):
    """Beyond tests/test_translations.py (the menu bar, two dock titles, one button): every
    dock title, the Edit menu, the Actions dock's radios, and the Undo entry after a gesture,
    whose name comes from the gesture (not from a tr() call at the widget)."""
    from app.widgets.translation import install_translator

    app = QApplication.instance()
    assert install_translator(app, "de") is not None
    try:
        window = MainWindow()
        qtbot.addWidget(window)
        window.resize(1280, 800)
        window.show()
        qtbot.waitExposed(window)
        titles = {dock.objectName(): dock.windowTitle() for dock in window.all_docks()}
        assert titles | {
            "frontViewDock": "Vorderansicht", "sideViewDock": "Seitenansicht",
            "topViewDock": "Draufsicht", "skeletonDock": "Skelett",
            "linkOptionsDock": "Gelenkoptionen", "actionsDock": "Aktionen",
            "dataGloveDock": "Datenhandschuh", "connectionMatrixDock": "Verbindungsmatrix",
            "skinSimulationDock": "Hautsimulation", "expressionsDock": "Ausdrücke",
        } == titles
        edit_menu = window.menuBar().actions()[1]
        assert edit_menu.text() == "&Bearbeiten"
        assert [a.text() for a in edit_menu.menu().actions()] == ["&Rückgängig",
                                                                  "&Wiederherstellen"]
        assert [button(window, n).text() for n in ("newElementButton", "showCutButton",
                                                   "cutButton", "linkRangeButton")] == \
            ["Neu", "Schnitt zeigen", "Schneiden", "Gelenkbereich"]
        radios = window.docks["actionsDock"].mode_radios
        assert [radios[m].text() for m in EditMode] == \
            ["Rig bearbeiten", "Animationsmodus", "Kinematische Animation"]

        assert window.open_file(PUPPETS / "sheet.obj")
        front = front_view(qtbot, window)
        qtbot.mouseClick(button(window, "newElementButton"), LEFT)
        drag(qtbot, front, px(front, [-0.5, Y, 0.0]), px(front, [0.0, Y, 0.0]))
        assert window.session.undo_stack.count() == 1
        assert window.undo_action.text() == "&Rückgängig Neuer Knochen"
        window.session.undo_stack.cleanChanged.disconnect()
    finally:
        install_translator(app, "en")
    english = MainWindow()
    qtbot.addWidget(english)
    assert english.docks["skeletonDock"].cut_button.text() == "Cut"
    assert english.editor_docks[0].windowTitle() == "Front View"


def test_a_closed_editing_view_stays_closed_after_a_restart_and_the_view_menu_reopens_it(
        qtbot):
    """The other docks' layout surviving a restart is tests/test_studio_window.py's
    test_the_dock_layout_survives_a_restart; this one closes an editing viewport with the
    close button on its title bar, as a user does."""
    first = MainWindow()
    qtbot.addWidget(first)
    first.resize(1280, 800)
    first.show()
    qtbot.waitExposed(first)
    top = first.findChild(QDockWidget, "topViewDock")
    close = next(b for b in top.findChildren(QAbstractButton)
                 if b.objectName() == "qt_dockwidget_closebutton")
    qtbot.mouseClick(close, LEFT)
    assert not top.isVisible()
    first.close()

    second = MainWindow()
    qtbot.addWidget(second)
    second.resize(1280, 800)
    second.show()
    qtbot.waitExposed(second)
    top = second.findChild(QDockWidget, "topViewDock")
    assert not top.isVisible()
    assert second.findChild(QDockWidget, "frontViewDock").isVisible()
    view_menu = second.menuBar().actions()[2].menu()
    toggle = next(a for a in view_menu.actions() if a.text() == "Top View")
    assert not toggle.isChecked()
    toggle.trigger()
    assert top.isVisible()
    for window in (first, second):
        window.session.undo_stack.cleanChanged.disconnect()


def test_the_screenshot_shows_the_frog_in_all_four_views_and_the_docks(qtbot, tmp_path,
                                                                      monkeypatch):
    """``python -m app --screenshot shot.png``: the frog in the main view and in each editing
    view, and the docks drawn. Where each widget is in the picture is read off the window
    the run made."""
    import app.widgets.studio as studio

    regions: dict[str, QRect] = {}
    take = studio._take_screenshot

    def spy(app, window, path):
        window.show()
        qtbot.waitExposed(window)
        for widget in (window.main_view, *window.editor_docks, *window.docks.values()):
            if widget.isVisible():
                target = widget.widget() if isinstance(widget, QDockWidget) else widget
                regions[widget.objectName()] = QRect(target.mapTo(window, QPoint(0, 0)),
                                                     target.size())
        return take(app, window, path)

    monkeypatch.setattr(studio, "_take_screenshot", spy)
    shot = tmp_path / "shot.png"
    assert studio.run_studio(PUPPETS / "frog.xml", shot) == 0
    image = pixels(QImage(str(shot)))
    assert image.shape[:2] == (1000, 1600)  # the screenshot default size

    def part(name: str) -> np.ndarray:
        r = regions[name]
        return image[r.top():r.bottom() + 1, r.left():r.right() + 1]

    for name in ("mainViewPanel", "frontViewDock", "sideViewDock", "topViewDock"):
        view = part(name)
        r, g, b = view[..., 0], view[..., 1], view[..., 2]
        green = ((g > r + 25) & (g > b + 25)).mean()
        assert green > 0.03, f"{name}: the frog's green covers only {green:.1%}"
    # the screenshot opens in the Rig workspace: its docks, not the Perform ones
    for name in ("skeletonDock", "linkOptionsDock", "skinSimulationDock"):
        dock = part(name)
        colours = len(np.unique(dock.reshape(-1, 3), axis=0))
        edges = (np.abs(np.diff(dock.sum(axis=-1), axis=1)) > 60).mean()
        assert colours > 20 and edges > 0.005, f"{name} looks empty"
    assert set(regions) >= {"mainViewPanel", "frontViewDock", "sideViewDock", "topViewDock",
                            "skeletonDock", "linkOptionsDock", "actionsDock",
                            "skinSimulationDock"}
    assert not {"dataGloveDock", "timelineDock"} & set(regions)
