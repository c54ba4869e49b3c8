"""Options → Skin Simulation (THESIS §7, fig. 8.10): artist materials (Stiff foam, Soft foam,
Latex, Jelly), the blend width, FFD at joints and rigid small pieces up front; every
parameter of the thesis's window with its defaults, plus the XPBD solver we add (compliance,
sub-steps, rate), under a collapsible "Advanced"; extra fat / muscle layers under the skin.
A change is applied live — the performance rebuilds its skin on the "skin" topic — and is
one undo step; values the solver cannot use are refused with the reason. Every editor's
range is the model's declared range (what the solvers can take, issue 13)."""

from __future__ import annotations

import dataclasses
import enum

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSpinBox,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from app.model.edits import SetAttribute
from app.model.events import Topic
from app.model.ranges import range_of
from app.model.skin_parameters import (
    MAX_EXTRA_LAYERS,
    SKIN_PRESETS,
    ConstraintMethod,
    SkinLayer,
    SkinParameters,
    SkinSolver,
    matching_preset,
)
from app.solver.skin import SpringSystem, build_puppet_skin, explicit_plan
from app.widgets.docks.common import StudioDock, explain
from app.widgets.session import StudioSession


class SkinDock(StudioDock):
    def __init__(self, session: StudioSession, parent: QWidget | None = None) -> None:
        super().__init__("skinSimulationDock", self.tr("Skin Simulation"), session, parent)
        self.describe_toggle(self.tr("Show or hide the skin simulation parameters"))
        self.editors: dict[str, QWidget] = {}
        self.layer_editors: dict[str, QWidget] = {}  # SkinLayer field → editor
        self._layer_wanted: int | None = None  # the layer to show after the next refresh
        # the explicit solvers' spring system of the current hull, for the cost warning
        self._rate_key: tuple | None = None
        self._rate_system: SpringSystem | None = None
        self._build()
        session.puppet_replaced.connect(self.refresh)
        session.document_changed.connect(self._on_document_changed)
        self.refresh()

    # --- building -------------------------------------------------------------------------
    def _float(self, name: str, step: float, decimals: int) -> QWidget:
        """A spin box over the field's declared range (an open end one step inside)."""
        r = range_of(SkinParameters, name)
        low = r.low + 10.0 ** -decimals if r.low_open else r.low
        high = r.high - 10.0 ** -decimals if r.high_open else r.high
        spin = QDoubleSpinBox(self)
        spin.setRange(low, high)
        spin.setSingleStep(step)
        spin.setDecimals(decimals)
        spin.setKeyboardTracking(False)  # one edit per finished entry, not per keystroke
        spin.valueChanged.connect(lambda v, n=name: self.set_value(n, float(v)))
        return spin

    def _int(self, name: str) -> QWidget:
        r = range_of(SkinParameters, name)
        spin = QSpinBox(self)
        spin.setRange(int(r.low) + int(r.low_open), int(r.high) - int(r.high_open))
        spin.setKeyboardTracking(False)
        spin.valueChanged.connect(lambda v, n=name: self.set_value(n, int(v)))
        return spin

    def _bool(self, name: str, text: str) -> QWidget:
        check = QCheckBox(text, self)
        check.clicked.connect(lambda v, n=name: self.set_value(n, bool(v)))
        return check

    def _choice(self, name: str, options: list[tuple[enum.Enum, str]]) -> QWidget:
        combo = QComboBox(self)
        for member, text in options:
            combo.addItem(text, member)
        combo.activated.connect(lambda i, n=name, c=combo: self.set_value(n, c.itemData(i)))
        return combo

    def _add(self, form: QFormLayout, name: str, label: str, editor: QWidget, tip: str) -> None:
        editor.setObjectName(f"skin_{name}")
        explain(editor, tip)
        self.editors[name] = editor
        form.addRow(label, editor) if label else form.addRow(editor)

    def _build(self) -> None:
        self._build_material()
        self.advanced_button = explain(QToolButton(self), self.tr(
            "Show or hide every physics parameter of the skin (the thesis's window and the "
            "XPBD solver's)"))
        self.advanced_button.setObjectName("skinAdvancedButton")
        self.advanced_button.setText(self.tr("Advanced"))
        self.advanced_button.setCheckable(True)
        self.advanced_button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        self.advanced_button.setArrowType(Qt.ArrowType.RightArrow)
        self.advanced_button.toggled.connect(self.show_advanced)
        self.body_layout.addWidget(self.advanced_button)
        self.advanced = QWidget(self)
        self.advanced.setObjectName("skinAdvanced")
        outer_body = self.body_layout
        self.body_layout = QVBoxLayout(self.advanced)  # the groups below go in there
        self.body_layout.setContentsMargins(0, 0, 0, 0)
        self._build_physics()
        self.body_layout = outer_body
        self.body_layout.addWidget(self.advanced)
        self.advanced.setVisible(False)
        self.body_layout.addWidget(self._build_layers())

        self.warning_label = QLabel(self)
        self.warning_label.setObjectName("skinWarningLabel")
        self.warning_label.setWordWrap(True)
        self.warning_label.setStyleSheet("color: #b9770e;")
        self.body_layout.addWidget(self.warning_label)
        self.problem_label = QLabel(self)
        self.problem_label.setObjectName("skinProblemLabel")
        self.problem_label.setWordWrap(True)
        self.problem_label.setStyleSheet("color: #c0392b;")
        self.body_layout.addWidget(self.problem_label)
        self.defaults_button = explain(
            QPushButton(self.tr("Thesis Defaults"), self),
            self.tr("Reset every parameter to the thesis's defaults (one undo step)"))
        self.defaults_button.setObjectName("skinDefaultsButton")
        self.defaults_button.clicked.connect(self.reset_to_defaults)
        self.body_layout.addWidget(self.defaults_button)
        self.finish()

    def _build_material(self) -> None:
        box = QGroupBox(self.tr("Material"), self)
        explain(box, self.tr("What the skin is made of, and how the parts blend"))
        form = QFormLayout(box)
        self.preset_choice = explain(QComboBox(self), self.tr(
            "A ready-made skin material: Stiff foam barely moves off the rig, Jelly wobbles "
            "behind it (sets the XPBD solver, softness, damping and sub-steps; one undo "
            "step)"))
        self.preset_choice.setObjectName("skinPresetChoice")
        names = {"Stiff foam": self.tr("Stiff foam"), "Soft foam": self.tr("Soft foam"),
                 "Latex": self.tr("Latex"), "Jelly": self.tr("Jelly")}
        for preset in SKIN_PRESETS:
            self.preset_choice.addItem(names.get(preset.name, preset.name), preset.name)
        self.preset_choice.addItem(self.tr("Custom"), None)
        self.preset_choice.activated.connect(
            lambda i: self.apply_preset(self.preset_choice.itemData(i)))
        form.addRow(self.tr("Preset"), self.preset_choice)
        self._add(form, "blend_width", self.tr("Blend width"),
                  self._float("blend_width", 0.01, 2),
                  self.tr("How far the parts' movements blend into each other across their "
                          "borders, as a share of the puppet's size: small = crisp borders, "
                          "large = smooth ones"))
        self._add(form, "use_ffd", "", self._bool("use_ffd", self.tr("FFD at joints")),
                  self.tr("Free-form deformation lattices where two bones meet: the skin "
                          "stretches outside a bend and compresses inside instead of "
                          "creasing"))
        self._add(form, "rigid_pieces", "", self._bool("rigid_pieces",
                  self.tr("Keep small separate pieces rigid")),
                  self.tr("Separate small pieces of the mesh (eyes, buttons, teeth) move "
                          "rigidly with their part instead of as skin: they never bend, "
                          "wobble or sink"))
        self.body_layout.addWidget(box)

    def show_advanced(self, shown: bool) -> None:
        """Unfold or fold the physics parameters."""
        self.advanced.setVisible(shown)
        self.advanced_button.setArrowType(Qt.ArrowType.DownArrow if shown
                                          else Qt.ArrowType.RightArrow)
        if self.advanced_button.isChecked() != shown:
            self.advanced_button.setChecked(shown)

    def _build_physics(self) -> None:
        solver = QGroupBox(self.tr("Solver"), self)
        explain(solver, self.tr("How the skin's springs are integrated"))
        form = QFormLayout(solver)
        self._add(form, "solver", self.tr("Method"), self._choice("solver", [
            (SkinSolver.XPBD, self.tr("XPBD (stable)")),
            (SkinSolver.EULER, self.tr("Euler")),
            (SkinSolver.VERLET, self.tr("Verlet")),
        ]), self.tr("XPBD stays stable at any stiffness; Euler and Verlet are the thesis's"))
        self._add(form, "timestep", self.tr("Timestep"), self._float("timestep", 0.05, 3),
                  self.tr("Integration step of the Euler and Verlet solvers"))
        self._add(form, "spring_velocity_damping", self.tr("Spring velocity damping"),
                  self._float("spring_velocity_damping", 0.05, 2),
                  self.tr("0 = springs swing freely, 1 = every swing is damped at once"))
        self._add(form, "spring_constant", self.tr("Spring constant"),
                  self._float("spring_constant", 0.05, 2),
                  self.tr("Stiffness of the springs between the skin's masses"))
        self._add(form, "bone_spring_length", self.tr("Bone-spring length"),
                  self._float("bone_spring_length", 0.05, 2),
                  self.tr("Rest length of the springs that hang the skin on the inner layer"))
        self.body_layout.addWidget(solver)

        constraints = QGroupBox(self.tr("Constraints"), self)
        explain(constraints, self.tr("Keep every spring's length within a range"))
        form = QFormLayout(constraints)
        self._add(form, "use_constraints", "", self._bool("use_constraints",
                  self.tr("Use constraints")),
                  self.tr("Keep spring lengths between the minimum and maximum below"))
        self._add(form, "constraint_method", self.tr("Method"), self._choice(
            "constraint_method", [
                (ConstraintMethod.SPRINGS, self.tr("Use springs")),
                (ConstraintMethod.CIRCUMSTANCE, self.tr("Use circumstance")),
            ]), self.tr("Extra stiff springs push lengths back, or positions are projected"))
        self._add(form, "minimum_spring_length", self.tr("Minimum spring length"),
                  self._float("minimum_spring_length", 0.05, 2),
                  self.tr("Shortest allowed spring, relative to its rest length"))
        self._add(form, "maximum_spring_length", self.tr("Maximum spring length"),
                  self._float("maximum_spring_length", 0.05, 2),
                  self.tr("Longest allowed spring, relative to its rest length"))
        self._add(form, "constraint_loops", self.tr("Constraint loops"),
                  self._int("constraint_loops"),
                  self.tr("How often per step the lengths are corrected"))
        self.body_layout.addWidget(constraints)

        gravity = QGroupBox(self.tr("Gravity"), self)
        explain(gravity, self.tr("Let the skin sag under its weight"))
        form = QFormLayout(gravity)
        self._add(form, "apply_gravity", "", self._bool("apply_gravity",
                  self.tr("Apply gravity")), self.tr("Pull the skin's masses down"))
        self._add(form, "gravity", self.tr("Gravity"), self._float("gravity", 0.5, 2),
                  self.tr("Acceleration of gravity, units per second squared"))
        self.body_layout.addWidget(gravity)

        xpbd = QGroupBox(self.tr("XPBD"), self)
        explain(xpbd, self.tr("Parameters of the stable solver (beyond the thesis)"))
        form = QFormLayout(xpbd)
        self._add(form, "compliance", self.tr("Compliance"),
                  self._float("compliance", 1e-6, 7),
                  self.tr("Inverse stiffness: 0 = rigid springs, larger = softer skin"))
        self._add(form, "substeps", self.tr("Sub-steps"), self._int("substeps"),
                  self.tr("Solver steps per frame; more = stiffer and slower"))
        self._add(form, "simulation_rate_hz", self.tr("Simulation rate"),
                  self._float("simulation_rate_hz", 10, 0),
                  self.tr("Fixed rate of the physics, frames per second"))
        self.editors["simulation_rate_hz"].setSuffix(self.tr(" Hz"))  # type: ignore[attr-defined]
        self.body_layout.addWidget(xpbd)

    def _layer_float(self, name: str, low: float, high: float, step: float, suffix: str,
                     tip: str) -> QDoubleSpinBox:
        spin = QDoubleSpinBox(self)
        spin.setObjectName(f"skinLayer_{name}")
        spin.setRange(low, high)
        spin.setSingleStep(step)
        spin.setDecimals(2)
        spin.setSuffix(suffix)
        spin.setKeyboardTracking(False)
        spin.valueChanged.connect(lambda v, n=name: self.set_layer_value(n, float(v)))
        explain(spin, tip)
        self.layer_editors[name] = spin
        return spin

    def _build_layers(self) -> QGroupBox:
        box = QGroupBox(self.tr("Extra layers"), self)
        # a running performance keeps its particles: the main window only swaps parameters
        explain(box, self.tr("Fat or muscle shells of masses under the skin that lag behind a "
                             "fast move and make the skin wobble (beyond the thesis); used from "
                             "the next performance on"))
        form = QFormLayout(box)
        self.layer_choice = explain(QComboBox(self), self.tr(
            "The extra layer to edit; the first hangs on the skin, each next one on the one "
            "before"))
        self.layer_choice.setObjectName("skinLayerChoice")
        self.layer_choice.currentIndexChanged.connect(lambda _i: self._show_layer())
        form.addRow(self.tr("Layer"), self.layer_choice)
        buttons = QHBoxLayout()
        self.add_layer_button = explain(QPushButton(self.tr("Add Layer"), self), self.tr(
            "Add an extra layer of masses under the skin (one undo step)"))
        self.add_layer_button.setObjectName("skinAddLayerButton")
        self.add_layer_button.clicked.connect(self.add_layer)
        self.remove_layer_button = explain(QPushButton(self.tr("Remove Layer"), self),
                                           self.tr("Remove the chosen layer (one undo step)"))
        self.remove_layer_button.setObjectName("skinRemoveLayerButton")
        self.remove_layer_button.clicked.connect(lambda: self.remove_layer())
        buttons.addWidget(self.add_layer_button)
        buttons.addWidget(self.remove_layer_button)
        form.addRow(buttons)
        name = explain(QLineEdit(self), self.tr("A name for the layer, such as fat or muscle"))
        name.setObjectName("skinLayer_name")
        name.editingFinished.connect(lambda e=name: self.set_layer_value("name", e.text()))
        self.layer_editors["name"] = name
        form.addRow(self.tr("Name"), name)
        form.addRow(self.tr("Depth"), self._layer_float(
            "depth", -5, 5, 0.1, self.tr(" × offset"),
            self.tr("Where the layer's masses sit, in counterweight offsets from the skin; "
                    "negative = under the skin")))
        form.addRow(self.tr("Softness"), self._layer_float(
            "softness", 0.01, 100, 0.1, self.tr(" ×"),
            self.tr("How much softer the layer's springs are than the bone springs")))
        form.addRow(self.tr("Mass"), self._layer_float(
            "mass", 0.01, 100, 0.5, self.tr(" × skin mass"),
            self.tr("Weight of each of the layer's masses, in skin-vertex masses; heavier = "
                    "more wobble")))
        form.addRow(self.tr("Damping"), self._layer_float(
            "damping", 0, 1, 0.05, self.tr(" per 0.1 s"),
            self.tr("Share of the layer's velocity lost per 0.1 s: 0 = wobbles long, 1 = no "
                    "wobble")))
        return box

    # --- showing and editing --------------------------------------------------------------
    def _on_document_changed(self, topic: str) -> None:
        if topic == Topic.SKIN:
            self.refresh()

    def refresh(self) -> None:
        skin = self.session.puppet.skin
        for name, editor in self.editors.items():
            value = getattr(skin, name)
            editor.blockSignals(True)
            if isinstance(editor, QComboBox):
                editor.setCurrentIndex(editor.findData(value))
            elif isinstance(editor, QCheckBox):
                editor.setChecked(bool(value))
            else:
                editor.setValue(value)  # type: ignore[attr-defined]
            editor.blockSignals(False)
        self.editors["constraint_method"].setEnabled(skin.use_constraints)
        self.editors["gravity"].setEnabled(skin.apply_gravity)
        preset = matching_preset(skin)
        self.preset_choice.setCurrentIndex(self.preset_choice.findData(
            preset.name if preset is not None else None))
        self._refresh_warning()
        self._refresh_layers()

    def _refresh_warning(self) -> None:
        """Say so when the explicit solvers would need more steps a frame than they take
        (the skin then moves in slow motion)."""
        skin, puppet = self.session.puppet.skin, self.session.puppet
        self.warning_label.clear()
        if skin.solver is SkinSolver.XPBD or puppet.hull is None or puppet.inner_layer is None:
            return
        key = (id(puppet.hull), len(puppet.hull.vertices), id(puppet.inner_layer),
               skin.extra_layers)
        if key != self._rate_key:
            from app.solver.pipeline import spring_layers

            self._rate_system = build_puppet_skin(
                puppet.hull.vertices, puppet.hull.faces, puppet.inner_layer.outer_offsets,
                skin, spring_layers(skin)).system
            self._rate_key = key
        plan = explicit_plan(self._rate_system, skin)  # type: ignore[arg-type]
        if plan.capped:
            self.warning_label.setText(self.tr(
                "At these values a frame needs {0} steps; the skin takes {1} and moves at "
                "{2:.0f} % speed. Lower the spring constant or the timestep, or use XPBD.")
                .format(plan.wanted, plan.steps, 100.0 * plan.speed))

    def _refresh_layers(self) -> None:
        layers = self.session.puppet.skin.extra_layers
        index = self.layer_choice.currentIndex() if self._layer_wanted is None \
            else self._layer_wanted
        self._layer_wanted = None
        self.layer_choice.blockSignals(True)
        self.layer_choice.clear()
        for i, layer in enumerate(layers):
            self.layer_choice.addItem(f"{i + 1}: {layer.name}")
        self.layer_choice.setCurrentIndex(min(max(index, 0), len(layers) - 1))
        self.layer_choice.blockSignals(False)
        self.add_layer_button.setEnabled(len(layers) < MAX_EXTRA_LAYERS)
        self._show_layer()

    def _show_layer(self) -> None:
        """The chosen layer's values in the editors (disabled when there is no layer)."""
        layer = self.current_layer()
        shown = layer if layer is not None else SkinLayer()
        for name, editor in self.layer_editors.items():
            editor.blockSignals(True)
            if isinstance(editor, QLineEdit):
                editor.setText(shown.name)
            else:
                editor.setValue(getattr(shown, name))  # type: ignore[attr-defined]
            editor.setEnabled(layer is not None)
            editor.blockSignals(False)
        self.layer_choice.setEnabled(layer is not None)
        self.remove_layer_button.setEnabled(layer is not None)

    def current_layer(self) -> SkinLayer | None:
        layers, index = self.session.puppet.skin.extra_layers, self.layer_choice.currentIndex()
        return layers[index] if 0 <= index < len(layers) else None

    def _set_layers(self, layers: tuple[SkinLayer, ...], text: str, choose: int) -> bool:
        """The whole layer list as one undo step; refused with the reason when unusable."""
        skin = self.session.puppet.skin
        problems = dataclasses.replace(skin, extra_layers=layers).problems()
        if problems:
            self.problem_label.setText("\n".join(problems))
            self.refresh()
            return False
        self.problem_label.clear()
        self._layer_wanted = choose  # the rebuilt list shows the layer just edited
        self.session.push(SetAttribute(skin, "extra_layers", layers, topic=Topic.SKIN, text=text))
        return True

    def add_layer(self) -> bool:
        """A new layer after the last one: "fat" first, then "muscle", then numbered."""
        layers = self.session.puppet.skin.extra_layers
        taken = {layer.name for layer in layers}
        name = next(n for n in ("fat", "muscle", *(f"layer {i}" for i in range(1, 99)))
                    if n not in taken)
        return self._set_layers((*layers, SkinLayer(name=name)), "Add skin layer",
                                len(layers))

    def remove_layer(self, index: int | None = None) -> bool:
        layers = self.session.puppet.skin.extra_layers
        index = self.layer_choice.currentIndex() if index is None else index
        if not 0 <= index < len(layers):
            return False
        rest = layers[:index] + layers[index + 1:]
        return self._set_layers(rest, f"Remove skin layer {layers[index].name}",
                                min(index, len(rest) - 1))

    def set_layer_value(self, name: str, value: object) -> bool:
        """One value of the chosen layer as one undo step."""
        layer, index = self.current_layer(), self.layer_choice.currentIndex()
        if layer is None or getattr(layer, name) == value:
            return True
        layers = list(self.session.puppet.skin.extra_layers)
        layers[index] = dataclasses.replace(layer, **{name: value})
        return self._set_layers(tuple(layers), f"Set skin layer {name}", index)

    def set_value(self, name: str, value: object) -> bool:
        """Apply one parameter as one undo step; refused (and the editor reset) when the
        solver could not use it."""
        skin = self.session.puppet.skin
        if getattr(skin, name) == value:
            return True
        problems = dataclasses.replace(skin, **{name: value}).problems()
        if problems:
            self.problem_label.setText("\n".join(problems))
            self.refresh()
            return False
        self.problem_label.clear()
        label = name.replace("_", " ")
        self.session.push(SetAttribute(skin, name, value, topic=Topic.SKIN,
                                       text=f"Set skin {label}"))
        return True

    def apply_preset(self, name: str | None) -> bool:
        """The named material as one undo step ("Custom" / None: nothing changes)."""
        preset = next((p for p in SKIN_PRESETS if p.name == name), None)
        if preset is None:
            self.refresh()
            return False
        skin = self.session.puppet.skin
        new = preset.applied(skin)
        if new != skin:
            self.session.push(SetAttribute(self.session.puppet, "skin", new, topic=Topic.SKIN,
                                           text=f"Skin material {preset.name}"))
        return True

    def reset_to_defaults(self) -> None:
        if self.session.puppet.skin != SkinParameters():
            self.session.push(SetAttribute(self.session.puppet, "skin", SkinParameters(),
                                           topic=Topic.SKIN, text="Reset skin parameters"))
