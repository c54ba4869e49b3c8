"""The studio's scene views (THESIS §8): the main view of the final animated puppet (a free
perspective camera) and the front / side / top editing viewports (orthographic, pan + zoom)
as docks. They draw every layer of Options → Puppet Visualization, pick by ray casting, and
route the mouse to the editing gestures of :mod:`editor_tools`.

API for the main window::

    panel = create_main_view(session)            # central widget (a ViewportPanel)
    docks = create_editor_docks(session, window)  # frontViewDock, sideViewDock, topViewDock
    panel.set_frame(hull_vertices, normals)       # worker frames, every view follows
    scene_tools(session).start_new_bone()         # the docks' "New" buttons

Responsiveness: the hub says *what* changed (``scene_changed(kinds)``, kinds from
:mod:`render_items`: "rig", "pose", "selection", ...) and each view rebuilds only the render
items that depend on it; a drag step re-uploads little more than the hull.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Iterable

import numpy as np
import shiboken6
from OpenGL import GL
from PySide6.QtCore import QEvent, QObject, QPointF, Qt, Signal
from PySide6.QtGui import QKeyEvent, QMouseEvent
from PySide6.QtWidgets import QDockWidget, QMainWindow, QWidget

from app.model.events import Topic
from app.widgets.camera import OrbitCamera, OrthoCamera
from app.widgets.gl_mesh import GLMesh, as_gl_floats, vertex_normals
from app.widgets.scene import picking
from app.widgets.scene.editor_tools import EditorTools, ViewInfo
from app.widgets.scene.layout import SceneLayout, axis_gizmo_link, build_layout
from app.widgets.scene.pose_preview import PosePreview
from app.widgets.scene.render_items import (
    ACTIVE_CONNECTION,
    ALL_CHANGES,
    HULL,
    LAYERS,
    PENDING,
    POSE,
    PREVIEW,
    SELECTION,
    Batch,
    RenderItem,
    SceneContext,
    default_items,
)
from app.widgets.session import EditMode, StudioSession
from app.widgets.viewport import KEY_LIGHT, PuppetViewport, ViewportPanel

log = logging.getLogger(__name__)

HUB_NAME = "sceneHub"
CLICK_PIXELS = 3.0


class SceneHub(QObject):
    """What all scene views of one session share: the gesture tools, the layout at the
    current pose, the hull as currently shown (rest, posed preview or the worker's frame)
    and the previews of gestures in progress."""

    scene_changed = Signal(object)  # frozenset of change kinds: these items must be rebuilt
    hull_changed = Signal()  # new hull vertex positions
    status_message = Signal(str)  # a hint for the status bar

    def __init__(self, session: StudioSession) -> None:
        super().__init__(session)
        self.setObjectName(HUB_NAME)
        self.session = session
        self.tools = EditorTools(session, self)
        self.preview_bone: tuple[np.ndarray, np.ndarray] | None = None
        self.preview_box: tuple[np.ndarray, np.ndarray] | None = None
        # where the nodes being placed lie along the view ray (entry, node, exit)
        self.preview_depth: list = []
        self._layout: SceneLayout | None = None
        self._pose_preview = PosePreview(session.puppet)
        self._vertices: np.ndarray | None = None  # None: the rest hull
        self._normals: np.ndarray | None = None
        session.puppet_replaced.connect(self._on_puppet_replaced)
        session.document_changed.connect(self._on_document_changed)
        session.pose_changed.connect(self._on_pose_changed)
        session.mode_changed.connect(self._on_mode_changed)
        session.selection_changed.connect(self._on_selection_changed)
        session.active_connection_changed.connect(self._on_active_connection_changed)
        session.layer_toggled.connect(self._on_layer_toggled)
        session.structure_mode_changed.connect(self._on_mode_changed)

    # --- state -------------------------------------------------------------------------
    def layout(self) -> SceneLayout:
        if self._layout is None:
            s = self.session
            self._layout = build_layout(
                s.puppet, s.pose, s.selected_element, s.active_connection,
                posed=s.mode is not EditMode.EDIT,
                axis_link=axis_gizmo_link(s.puppet.rig, s.selected_link, s.selected_element))
        return self._layout

    def hull_vertices(self) -> np.ndarray | None:
        hull = self.session.puppet.hull
        if hull is None:
            return None
        return self._vertices if self._vertices is not None else hull.vertices

    def hull_normals(self) -> np.ndarray | None:
        """Normals of :meth:`hull_vertices` (the frame's, else computed once for all views)."""
        if self._normals is None and self._vertices is not None:
            hull = self.session.puppet.hull
            if hull is not None and len(self._vertices) == len(hull.vertices):
                self._normals = vertex_normals(np.asarray(self._vertices, dtype=np.float64),
                                               hull.faces).astype(np.float32)
        return self._normals

    def scene_center(self) -> np.ndarray:
        hull = self.session.puppet.hull
        if hull is not None and len(hull.vertices):
            return hull.bounds.mean(axis=0)
        layout = self.layout()
        pts = [p for pair in layout.nodes.values() for p in pair]
        return np.mean(pts, axis=0) if pts else np.zeros(3)

    def set_frame(self, vertices: np.ndarray, normals: np.ndarray | None = None) -> None:
        """A frame from the worker: the simulated hull (same vertex count). Cheap: the views
        upload it on their next paint."""
        hull = self.session.puppet.hull
        if hull is None:
            return
        self._vertices = as_gl_floats(vertices, "hull vertices", len(hull.vertices))
        self._normals = None if normals is None else as_gl_floats(normals, "hull normals",
                                                                   len(hull.vertices))
        self.hull_changed.emit()

    def request_repaint(self, kinds: Iterable[str] = ALL_CHANGES) -> None:
        """Something the gizmos show changed (a gesture preview); ``kinds`` says what, so the
        views rebuild only the items that depend on it (nothing: only the status hint)."""
        self.notify(kinds)
        if self.tools.message:
            self.status_message.emit(self.tools.message)
            self.tools.message = ""

    def notify(self, kinds: Iterable[str]) -> None:
        """Tell the views that ``kinds`` of the scene changed."""
        kinds = frozenset(kinds)
        if not kinds:
            return
        if kinds - {PREVIEW, PENDING, HULL, LAYERS}:  # the layout shows none of these
            self._layout = None
        self.scene_changed.emit(kinds)

    # --- session events ----------------------------------------------------------------
    def _on_puppet_replaced(self) -> None:
        self.tools.cancel()
        self._pose_preview = PosePreview(self.session.puppet)
        self._vertices = self._normals = None
        self.notify(ALL_CHANGES)

    def _on_document_changed(self, topic: str) -> None:
        if topic != Topic.POSE:
            self._pose_preview.invalidate()  # the binding or the rig may have changed
        self._update_posed_hull()
        # undo / redo of a pose moves the rig only; any other edit may change anything
        self.notify({POSE} if topic == Topic.POSE else ALL_CHANGES)

    def _on_pose_changed(self) -> None:
        self._update_posed_hull()
        self.notify({POSE})

    def _on_mode_changed(self, *_args) -> None:
        """Edit mode draws the rest pose, the others the posed rig: everything moves."""
        self._update_posed_hull()
        self.notify(ALL_CHANGES)

    def _on_selection_changed(self) -> None:
        self.notify({SELECTION})

    def _on_active_connection_changed(self, *_args) -> None:
        self.notify({ACTIVE_CONNECTION})

    def _on_layer_toggled(self, *_args) -> None:
        self.notify({LAYERS})

    def _update_posed_hull(self) -> None:
        """The hull follows the rig pose (the rigid blend; the worker's simulated frames
        replace it when it runs). The rest hull in edit mode."""
        session = self.session
        if session.puppet.hull is None:
            return
        posed = session.mode is not EditMode.EDIT and session.pose is not None
        try:
            vertices = self._pose_preview.vertices(session.pose if posed else None)
        except (KeyError, ValueError, IndexError) as error:
            log.warning("the posed hull cannot be shown: %s", error)
            return
        if vertices is None:
            return
        self._vertices = vertices.astype(np.float32)
        self._normals = None
        self.hull_changed.emit()


def scene_hub(session: StudioSession) -> SceneHub:
    """The one hub of ``session`` (made on first use, owned by the session)."""
    hub = session.findChild(SceneHub, HUB_NAME)
    return hub if hub is not None else SceneHub(session)


def scene_tools(session: StudioSession) -> EditorTools:
    """The gesture tools (arm them from docks: ``start_new_bone()``, ``start_new_box()``,
    ``start_place_rotation_point()``, ``delete_selected()``, ``cancel()``)."""
    return scene_hub(session).tools


class SceneViewport(PuppetViewport):
    """One scene view: ``kind`` "main" (perspective, orbit) or "front" / "side" / "top"
    (orthographic editing view, no orbit)."""

    extra_programs = ("overlay",)

    def __init__(self, session: StudioSession, kind: str = "main",
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.kind = kind
        self.hub = scene_hub(session)
        self.setObjectName(f"{kind}SceneView")
        if kind == "main":
            self.camera = OrbitCamera()
            self.setToolTip(self.tr(
                "The final puppet: drag empty space to orbit, Shift+drag or middle-drag to pan, "
                "wheel to zoom; click to select; F frames all, Shift+F the selection"))
        else:
            self.camera = OrthoCamera(kind)
            self.set_floor_visible(False)  # seen edge-on the floor is only a stray line
            self.setToolTip(self.tr(
                "Editing view: drag gizmos, nodes and boxes to edit (Alt+drag a node to take "
                "it out of its joint), empty space to pan, wheel to zoom; Shift+click two "
                "nodes or boxes to link them; D: new nodes halfway into the mesh or on its "
                "inner layer; F frames all, Shift+F the selection, Delete removes the "
                "selection, Esc cancels"))
        self.setStatusTip(self.toolTip())
        self.items: list[RenderItem] = default_items()
        self._item_meshes: dict[int, list[tuple[Batch, GLMesh]]] = {}
        self._dirty_items: set[int] = set(range(len(self.items)))
        self._failed_items: set[str] = set()
        # how often each item (by name) was rebuilt: the responsiveness tests count these
        self.rebuild_counts: Counter[str] = Counter()
        self._tool_drag = False
        self._press_pos: QPointF | None = None
        self.hub.scene_changed.connect(self._on_scene_changed)
        self.hub.hull_changed.connect(self._on_hull_changed)
        session.puppet_replaced.connect(self._on_puppet_replaced)
        self.set_hull(session.puppet.hull)
        self._on_hull_changed()  # a view opened mid-session shows the hull as posed now

    # --- the API the studio uses -----------------------------------------------------------
    @property
    def tools(self) -> EditorTools:
        return self.hub.tools

    def set_frame(self, hull_vertices: np.ndarray, normals: np.ndarray | None = None) -> None:
        """Feed a worker frame (every view of the session follows)."""
        self.hub.set_frame(hull_vertices, normals)

    def start_new_bone(self, sticky: bool = False) -> None:
        self.tools.start_new_bone(sticky)

    def start_new_box(self, sticky: bool = False) -> None:
        self.tools.start_new_box(sticky)

    def start_place_rotation_point(self) -> None:
        self.tools.start_place_rotation_point()

    def view_info(self) -> ViewInfo:
        return ViewInfo(forward=self.camera.forward(), orthographic=self.kind != "main")

    def ray_at(self, x: float, y: float) -> picking.Ray:
        """The picking ray through widget position (x, y)."""
        return picking.ray_from_pixel(self.camera.view_matrix(),
                                      self.camera.projection_matrix(self._aspect()),
                                      x, y, self.width(), self.height())

    def pixel_of(self, point: np.ndarray) -> tuple[float, float]:
        """Widget position of a world point (tests and tooltips)."""
        m = self.camera.projection_matrix(self._aspect()) @ self.camera.view_matrix()
        p = m @ np.append(np.asarray(point, dtype=np.float64), 1.0)
        ndc = p[:3] / p[3]
        return (ndc[0] + 1.0) / 2.0 * self.width(), (1.0 - ndc[1]) / 2.0 * self.height()

    def hull_visible(self) -> bool:
        return bool(self.session.layers.get("hull", True))

    def frame_selection(self) -> None:
        """Aim at the selected element (its influence region included), else frame all."""
        layout = self.hub.layout()
        element = self.session.selected_element
        points = []
        if element in layout.nodes:
            tail, end = layout.nodes[element]
            reach = 0.5 * float(np.linalg.norm(end - tail)) + 0.02 * layout.scale
            rig = self.session.puppet.rig
            if element in rig.bones:
                reach = max(reach, float(np.max(rig.bones[element].influence.radii)))
            points = [tail - reach, tail + reach, end - reach, end + reach]
        elif element in layout.boxes:
            centre, _, half = layout.boxes[element]
            r = float(np.linalg.norm(half))
            points = [centre - r, centre + r]
        elif self.session.selected_link is not None:
            pivot = next((h.position for h in layout.handles_of("pivot")
                          if h.key == (self.session.selected_link,)), None)
            if pivot is not None:
                r = 0.08 * layout.scale
                points = [pivot - r, pivot + r]
        if not points:
            self.frame_all()
            return
        pts = np.asarray(points)
        self.camera.frame(np.array([pts.min(axis=0), pts.max(axis=0)]), self._aspect())
        self.camera_changed.emit()
        self.update()

    # --- session / hub events --------------------------------------------------------------
    def _on_puppet_replaced(self) -> None:
        self.set_hull(self.session.puppet.hull)
        self._on_scene_changed()

    def _on_scene_changed(self, kinds: Iterable[str] = ALL_CHANGES) -> None:
        """Mark the items that depend on ``kinds`` for rebuilding at the next paint."""
        self._mark_dirty(frozenset(kinds))
        self.update()

    def _mark_dirty(self, kinds: frozenset[str]) -> None:
        self._dirty_items |= {i for i, item in enumerate(self.items) if item.depends_on & kinds}

    def _on_hull_changed(self) -> None:
        vertices = self.hub.hull_vertices()
        if vertices is None or not self.has_hull or len(vertices) != len(self._vertices):
            return
        normals = self.hub.hull_normals()
        if normals is None:
            normals = vertex_normals(np.asarray(vertices, dtype=np.float64), self._faces)
        self.set_hull_vertices(vertices, normals)
        self._mark_dirty(frozenset({HULL}))

    # --- drawing the layers ----------------------------------------------------------------
    def _scene_context(self) -> SceneContext:
        return SceneContext(puppet=self.session.puppet, layout=self.hub.layout(),
                            hull_vertices=self.hub.hull_vertices(),
                            preview_bone=self.hub.preview_bone,
                            preview_box=self.hub.preview_box,
                            preview_depth=list(self.hub.preview_depth),
                            pending_node=self.hub.tools.pending_node,
                            selected_link=self.session.selected_link)

    def _item_shown(self, index: int) -> bool:
        return bool(self.session.layers.get(self.items[index].layer, True))

    def _rebuild_items(self) -> list[str]:
        """Rebuild and upload the dirty items of shown layers; the names of those rebuilt.
        A hidden item stays dirty (built when its layer is shown again), a clean one keeps
        its buffers whether shown or not."""
        dirty = [i for i in sorted(self._dirty_items) if self._item_shown(i)]
        if not dirty:
            return []
        ctx = self._scene_context()
        rebuilt = []
        for index in dirty:
            self._dirty_items.discard(index)
            for _, mesh in self._item_meshes.pop(index, []):
                mesh.delete()
            item = self.items[index]
            rebuilt.append(item.name)
            self.rebuild_counts[item.name] += 1
            try:
                built = [(b, self._upload_batch(b)) for b in item.batches(ctx)]
            except Exception:  # noqa: BLE001 (an item that fails must not kill the view)
                if item.name not in self._failed_items:
                    log.exception("the %s layer cannot be drawn; skipping it", item.name)
                    self._failed_items.add(item.name)
                continue
            self._failed_items.discard(item.name)
            self._item_meshes[index] = built
        return rebuilt

    @staticmethod
    def _upload_batch(batch: Batch) -> GLMesh:
        mode = {"lit": GL.GL_TRIANGLES, "triangles": GL.GL_TRIANGLES, "lines": GL.GL_LINES,
                "points": GL.GL_POINTS}[batch.kind]
        return GLMesh(batch.positions, batch.normals if batch.kind == "lit" else None,
                      batch.indices, mode=mode, colors=batch.colors)

    def _draw_extras(self, view: np.ndarray, projection: np.ndarray) -> None:
        if not self.rig_shown:
            return
        self._rebuild_items()
        # the rig is drawn over the hull (x-ray): bones live inside the puppet
        GL.glClear(GL.GL_DEPTH_BUFFER_BIT)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glEnable(GL.GL_PROGRAM_POINT_SIZE)
        drawn = [(i, b, m) for i, pairs in sorted(self._item_meshes.items())
                 if self._item_shown(i) for b, m in pairs]
        transforms = self.hub.layout().transforms
        opaque = [d for d in drawn if not d[1].translucent]
        translucent = [d for d in drawn if d[1].translucent]
        for index, batch, mesh in opaque:
            self._draw_batch(index, batch, mesh, self._model_view(view, batch, transforms),
                             projection)
        GL.glEnable(GL.GL_BLEND)
        GL.glBlendFunc(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA)
        GL.glDepthMask(GL.GL_FALSE)
        for index, batch, mesh in translucent:
            self._draw_batch(index, batch, mesh, self._model_view(view, batch, transforms),
                             projection)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glDisable(GL.GL_BLEND)
        GL.glDisable(GL.GL_PROGRAM_POINT_SIZE)

    @staticmethod
    def _model_view(view: np.ndarray, batch: Batch, transforms: dict[int, np.ndarray]
                    ) -> np.ndarray:
        """A rigid batch is built in its element's rest frame: the element's current
        transform is its model matrix (no rebuild when only the pose changed)."""
        if batch.element is None or batch.element not in transforms:
            return view
        return view @ transforms[batch.element]

    def _draw_batch(self, index: int, batch: Batch, mesh: GLMesh, view: np.ndarray,
                    projection: np.ndarray) -> None:
        """``view``: the model-view matrix (rigid, so its 3×3 is the normal matrix)."""
        try:
            if batch.kind == "lit":
                program = self._programs["hull"]
                program.use()
                program.set_matrix4("u_model_view", view)
                program.set_matrix4("u_projection", projection)
                program.set_matrix3("u_normal_matrix", view[:3, :3])
                program.set_vec3("u_key_direction", KEY_LIGHT)
            else:
                program = self._programs["overlay"]
                program.use()
                program.set_matrix4("u_model_view", view)
                program.set_matrix4("u_projection", projection)
                program.set_float("u_alpha", batch.alpha)
                program.set_float("u_point_size", batch.point_size * self.devicePixelRatioF())
                program.set_int("u_round_points", 1 if batch.kind == "points" else 0)
            mesh.draw()
        except GL.GLError:
            name = self.items[index].name
            if name not in self._failed_items:
                log.exception("drawing the %s layer failed; skipping it", name)
                self._failed_items.add(name)
            self._item_meshes.pop(index, None)

    def _delete_extra_gl_objects(self) -> None:
        for pairs in self._item_meshes.values():
            for _, mesh in pairs:
                mesh.delete()
        self._item_meshes = {}
        self._dirty_items = set(range(len(self.items)))

    # --- the mouse and the keyboard --------------------------------------------------------
    @property
    def rig_shown(self) -> bool:
        """Whether this view draws (and so lets the artist grab) the rig."""
        return self.kind != "main" or self.session.layers["rig_in_main_view"]

    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        mods = event.modifiers()
        if event.button() == Qt.MouseButton.LeftButton and self.rig_shown and \
                not mods & Qt.KeyboardModifier.ControlModifier:
            pos = event.position()
            shift = bool(mods & Qt.KeyboardModifier.ShiftModifier)
            alt = bool(mods & Qt.KeyboardModifier.AltModifier)
            if self.tools.press(self.ray_at(pos.x(), pos.y()), (pos.x(), pos.y()),
                                self.view_info(), shift=shift, alt=alt):
                self._tool_drag = True
                event.accept()
                return
            self._press_pos = pos
        super().mousePressEvent(event)
        if self.kind != "main" and event.button() == Qt.MouseButton.LeftButton:
            self._drag_pan = True  # editing views never orbit: empty-space drags pan

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        if self._tool_drag:
            pos = event.position()
            self.tools.move(self.ray_at(pos.x(), pos.y()), (pos.x(), pos.y()))
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        pos = event.position()
        if self._tool_drag and event.button() == Qt.MouseButton.LeftButton:
            self._tool_drag = False
            self.tools.release(self.ray_at(pos.x(), pos.y()), (pos.x(), pos.y()))
            event.accept()
            return
        if event.button() == Qt.MouseButton.LeftButton and self._press_pos is not None:
            moved = math.hypot(pos.x() - self._press_pos.x(), pos.y() - self._press_pos.y())
            self._press_pos = None
            if moved < CLICK_PIXELS:
                self.tools.click_empty()
        super().mouseReleaseEvent(event)

    OWN_KEYS = (Qt.Key.Key_F, Qt.Key.Key_D, Qt.Key.Key_Delete, Qt.Key.Key_Backspace,
                Qt.Key.Key_Escape)

    def event(self, event: QEvent) -> bool:
        """The window's Frame All shortcut (F) frames the main view; a key pressed in this
        view frames this view, in every mode: the view takes its own keys first."""
        if event.type() == QEvent.Type.ShortcutOverride and isinstance(event, QKeyEvent) \
                and event.key() in self.OWN_KEYS and not event.modifiers() & (
                    Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier):
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt override)
        key, mods = event.key(), event.modifiers()
        if key == Qt.Key.Key_D and not mods and self.rig_shown:
            self.tools.toggle_depth_mode()
        elif key == Qt.Key.Key_F and mods & Qt.KeyboardModifier.ShiftModifier:
            self.frame_selection()
        elif key == Qt.Key.Key_F and not mods:
            self.frame_all()
        elif key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            if self._tool_drag:
                return
            self.tools.delete_selected()
        elif key == Qt.Key.Key_Escape:
            self._tool_drag = False
            self.tools.cancel()
        else:
            super().keyPressEvent(event)
            return
        event.accept()


class SceneViewPanel(ViewportPanel):
    """A scene view, or the readable reason there is no 3D view."""

    def __init__(self, session: StudioSession, kind: str = "main",
                 parent: QWidget | None = None) -> None:
        view = SceneViewport(session, kind)
        super().__init__(parent, viewport=view)
        view.setParent(self)
        self.setObjectName(f"{kind}ViewPanel")

    @property
    def scene_view(self) -> SceneViewport:
        return self.viewport  # type: ignore[return-value]

    @property
    def tools(self) -> EditorTools:
        return self.scene_view.tools

    def set_frame(self, hull_vertices: np.ndarray, normals: np.ndarray | None = None) -> None:
        self.scene_view.set_frame(hull_vertices, normals)

    def frame_all(self) -> None:
        self.scene_view.frame_all()


def create_main_view(session: StudioSession, parent: QWidget | None = None) -> SceneViewPanel:
    """The central main view of the final animated puppet (perspective, free camera)."""
    return SceneViewPanel(session, "main", parent)


def create_editor_docks(session: StudioSession, parent: QWidget | None = None
                        ) -> list[QDockWidget]:
    """The front / side / top editing viewports as movable, closable, floatable docks
    (objectNames ``frontViewDock``, ``sideViewDock``, ``topViewDock``); add each one's
    ``toggleViewAction()`` to the View menu."""
    titles = {"front": QDockWidget.tr("Front View"), "side": QDockWidget.tr("Side View"),
              "top": QDockWidget.tr("Top View")}
    tips = {"front": QDockWidget.tr("Show or hide the front editing view (looking along -Z)"),
            "side": QDockWidget.tr("Show or hide the side editing view (looking along -X)"),
            "top": QDockWidget.tr("Show or hide the top editing view (looking down)")}
    if isinstance(parent, QMainWindow):
        # the gestures' hints (depth of a new node, what a Shift+click waits for, why a link
        # is refused) go to the window's status bar
        bar = parent.statusBar()

        def show(text: str) -> None:
            if shiboken6.isValid(bar):  # the window may go before the session
                bar.showMessage(text, 8000)

        scene_hub(session).status_message.connect(show)
    docks = []
    for kind in ("front", "side", "top"):
        dock = QDockWidget(titles[kind], parent)
        dock.setObjectName(f"{kind}ViewDock")
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetClosable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable)
        dock.setWidget(SceneViewPanel(session, kind, dock))
        dock.setToolTip(tips[kind])
        action = dock.toggleViewAction()
        action.setToolTip(tips[kind])
        action.setStatusTip(tips[kind])
        docks.append(dock)
    return docks
