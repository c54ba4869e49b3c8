"""The puppet file: one XML document holding everything of a :class:`Puppet` except its mesh,
which it names (THESIS §8, Save/Load, fig. 8.11).

Our versioned root ``<PUPPETSTUDIO VERSION="1">`` wraps the thesis layout (SKELETONBONES,
CONNECTIONS, FINGEROBJECTS, HANDOBJECT keep the thesis's names) and adds the mesh reference,
the stored inner layer, boxes, glove profile, skin parameters and expressions; the schema is
``resources/schema/puppet.xsd``. A file in the bare thesis layout (any other root, or several
top-level sections with no root) still loads, leniently: what is there is read, the rest
gets defaults, and ``TAINODE`` (the figure's typo) is read as ``TAILNODE``.

Round trips are exact: floats are written with ``repr()``, elements in a fixed order, ids
sorted, so load → save → load gives the same content and saving twice gives the same bytes.
Angles in the file are radians, like the model.

Loading never half-loads: the file is parsed safely (:mod:`xml_safe`), every value is
type-checked and every reference checked, with the offending element's line, before a fresh
:class:`Puppet` is returned. Saving is atomic with a ``.bak`` of the previous version
(:mod:`atomic`), and refuses to write a file that would not load again.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from lxml import etree

from app.model.errors import MeshVolumeError, PuppetFileError, cut_quoted, shown
from app.model.events import Topic
from app.model.expressions import BEND, ExpressionPreset
from app.model.geometry import COORDINATE, SIZE, quat_identity
from app.model.glove_profile import FingerCalibration, GloveProfile
from app.model.hand import (
    FINGER_MODES,
    FingerObject,
    HandControl,
    HandModel,
    default_finger_objects,
)
from app.model.io.atomic import atomic_write_bytes, check_target
from app.model.io.xml_safe import parse_xml_bytes, read_file_bytes, safe_parser
from app.model.puppet import Hull, InnerLayer, InnerLayerParameters, Puppet
from app.model.ranges import INT64_MAX, Range, range_of
from app.model.rig import (
    ANGLE,
    ID,
    PLANES,
    REFERENCE,
    Bone,
    Box,
    Connection,
    Link,
    LinkType,
    Magnet,
    Rig,
    Superquadric,
)
from app.model.skin_parameters import (
    LEGACY_SKIN_RANGES,
    MAX_EXTRA_LAYERS,
    SKIN_FIELD_NAMES,
    SkinLayer,
    SkinParameters,
)

Progress = Callable[[float, str], None]

FORMAT_VERSION = 1
ROOT_TAG = "PUPPETSTUDIO"
SCHEMA_PATH = Path(__file__).resolve().parents[3] / "resources" / "schema" / "puppet.xsd"
# Sections a file in the bare thesis layout may hold (the thesis's four, and ours).
SECTIONS = ("MESH", "INNERLAYER", "SKELETONBONES", "BOXES", "CONNECTIONS", "LINKS",
            "FINGEROBJECTS", "HANDOBJECT", "GLOVEPROFILE", "SKINSIMULATION", "EXPRESSIONS")
THESIS_SECTIONS = ("SKELETONBONES", "CONNECTIONS", "FINGEROBJECTS", "HANDOBJECT")

# HandControl field → its HANDOBJECT attribute (the hand's settings, beside the hand model)
HAND_CONTROL_ATTRIBUTES = {"yaw_gain": "YAWGAIN", "sigma": "SIGMA", "latex": "LATEX",
                           "bend_rate": "BENDRATE"}
_INDENT = "  "
_CHUNK_LINES = 1000  # a comment every 1000 lines of a long list keeps text nodes small
_INTS_PER_LINE = 16
_REQUIRED: Any = object()
_WHOLE = re.compile(r"\A[+-]?\d+\Z")
_REAL = re.compile(r"\A[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\Z")
_NON_FINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity",
               "-infinity"}
_TRUE, _FALSE = {"1", "true"}, {"0", "false"}
_RIG_SUBJECT = re.compile(r"\A(link|connection|element) (-?\d+)\b")
# A quaternion or cone axis is divided by its norm: below this it is "zero" (a norm that
# underflows would turn every rotation into NaN).
_MIN_NORM = 1e-9


# ============================================================================ public API


def load_puppet(path: str | Path, progress: Progress | None = None) -> Puppet:
    """Read a puppet file (and the mesh it names) into a fresh :class:`Puppet`.

    Raises :class:`PuppetFileError` naming the file, the line and the problem; nothing is
    returned half-loaded."""
    path = Path(path)
    _report(progress, 0.0, f"Reading {path.name}")
    return puppet_from_bytes(read_file_bytes(path), path, progress=progress)


def puppet_from_bytes(data: bytes, path: str | Path, progress: Progress | None = None
                      ) -> Puppet:
    """Like :func:`load_puppet` for bytes that live (or would live) at ``path``: messages
    name ``path`` and the mesh path is taken relative to its folder."""
    path = Path(path)
    problems = _Problems()
    puppet = _load(data, path, problems, progress)
    problems.raise_first()
    assert puppet is not None
    puppet.path = path
    puppet.load_warnings = list(problems.warnings)
    _report(progress, 1.0, f"Loaded {path.name}")
    return puppet


def validate_file(path: str | Path) -> list[PuppetFileError]:
    """Every problem :func:`load_puppet` would find in ``path`` (plus every schema
    violation), in file order as far as possible; an empty list when the puppet loads."""
    path = Path(path)
    problems = _Problems(collect=True)
    try:
        _load(read_file_bytes(path), path, problems, None)
    except PuppetFileError as error:
        problems.errors.append(error)
    return problems.errors


def puppet_to_bytes(puppet: Puppet, base_dir: str | Path) -> bytes:
    """The puppet file's bytes for a file in folder ``base_dir`` (the mesh path is written
    relative to it). Deterministic: the same puppet always gives the same bytes."""
    return _Writer().document(puppet, mesh_path_relative_to(puppet, Path(base_dir)))


def save_puppet(puppet: Puppet, path: str | Path) -> None:
    """Write ``puppet`` to ``path`` atomically, keeping the previous version as
    ``path + ".bak"``; the mesh path is written relative to the file's folder. Sets
    ``puppet.path`` (and ``puppet.mesh_path`` as written). A puppet that would not load again
    (dangling references...) is refused with :class:`PuppetFileError`, the old file kept."""
    path = Path(path)
    try:
        check_target(path)  # before anything is written, the companion mesh included
    except OSError as exc:
        raise PuppetFileError(path, f"could not be saved: {exc.strerror or exc}") from None
    if puppet.hull is not None and not puppet.mesh_path:
        _write_companion_mesh(puppet, path)
    mesh_path = mesh_path_relative_to(puppet, path.parent)
    data = _Writer().document(puppet, mesh_path)
    _check_before_saving(data, path, puppet)
    try:
        atomic_write_bytes(path, data)
    except OSError as exc:
        raise PuppetFileError(path, f"could not be saved: {exc.strerror or exc}") from None
    puppet.mesh_path = mesh_path
    puppet.path = path
    puppet.notify(Topic.PATH)
    puppet.events.saved.emit(str(path))


def mesh_path_relative_to(puppet: Puppet, base_dir: Path) -> str:
    """``puppet.mesh_path`` (relative to the puppet's current file, or absolute) re-expressed
    relative to ``base_dir``, with forward slashes; absolute when no relative path exists
    (another drive)."""
    if not puppet.mesh_path:
        return ""
    mesh = Path(puppet.mesh_path)
    if not mesh.is_absolute():
        if puppet.path is None:
            return mesh.as_posix()
        mesh = Path(puppet.path).parent / mesh
    absolute = os.path.abspath(mesh)
    try:
        return Path(os.path.relpath(absolute, os.path.abspath(base_dir))).as_posix()
    except ValueError:
        return Path(absolute).as_posix()


# ============================================================================ loading


class _Problems:
    """Reference problems found after parsing. Loading stops at the first; validating
    collects them all."""

    def __init__(self, collect: bool = False) -> None:
        self.collect = collect
        self.errors: list[PuppetFileError] = []
        # values the reader changed to load the file (an old skin value clamped into the
        # range the solvers take now), one ``path:line: what`` line each
        self.warnings: list[str] = []

    def add(self, error: PuppetFileError) -> None:
        self.errors.append(error)

    def raise_first(self) -> None:
        if self.errors:
            raise self.errors[0]

    def checkpoint(self) -> None:
        """When loading, stop before doing costly work on a file already known to be bad."""
        if not self.collect:
            self.raise_first()


def _load(data: bytes, path: Path, problems: _Problems, progress: Progress | None
          ) -> Puppet | None:
    parsed = _parse(data, path, problems)
    problems.checkpoint()
    if problems.errors:
        return None
    hull, inner = _load_layers(parsed, path, problems, progress)
    _check_bindings(parsed, inner, path, problems)
    if problems.errors:
        return None
    puppet = parsed.puppet
    puppet.hull, puppet.inner_layer = hull, inner
    return puppet


def _parse(data: bytes, path: Path, problems: _Problems) -> _Parsed:
    """Parse, type-check and reference-check the document (no mesh yet); schema-validate our
    own layout. Type errors raise at once; reference problems go to ``problems``."""
    document = parse_xml_bytes(data, path, allow_several_roots=True)
    if document.wrapped and document.root.find(ROOT_TAG) is not None:
        # Several roots are the bare thesis layout; beside our own root they are a mistake.
        ours = document.root.find(ROOT_TAG)
        extra = next(el for el in document.root.iterchildren(tag=etree.Element)
                     if el is not ours)
        raise PuppetFileError(path, f"has a <{shown(str(extra.tag))}> element outside {ROOT_TAG}; "
                                    f"everything must be inside the one {ROOT_TAG} element",
                              extra.sourceline)
    _refuse_namespace(document.root, path)
    reader = _Reader(path, problems, ours=document.root.tag == ROOT_TAG)
    try:
        # a value out of its range is noted, not refused at once, so validation can list
        # every problem; the checks that meet it afterwards must not warn about overflow
        with np.errstate(all="ignore"):
            parsed = reader.document(document.root, wrapped=document.wrapped)
    except (ValueError, TypeError, KeyError, IndexError, OverflowError) as exc:
        # A safety net: the reader checks what it reads, but a user never sees a traceback.
        raise PuppetFileError(path, f"could not be read: {exc}") from None
    if reader.ours:
        # the reader's own sentence about a line says it better than lxml's facet message
        told = {error.line for error in problems.errors}
        for error in _schema_errors(document.root, path):
            if error.line is None or error.line not in told:
                problems.add(error)
    problems.errors.sort(key=lambda e: e.line or 0)
    return parsed


def _refuse_namespace(root: etree._Element, path: Path) -> None:
    """Our root in an XML namespace would be read as a bare thesis file and skip the schema;
    a file of ours is never in one."""
    name = etree.QName(root)
    if name.namespace is not None and name.localname in (ROOT_TAG, *SECTIONS):
        raise PuppetFileError(path, f"its <{name.localname}> element is in the XML namespace "
                                    f"'{shown(name.namespace)}'; puppet files use no namespace "
                                    "(remove the xmlns attribute)", root.sourceline)


@dataclass
class _Parsed:
    """A parsed document before its mesh is loaded."""

    puppet: Puppet
    mesh_path: str | None = None
    mesh_line: int | None = None
    inner_parameters: InnerLayerParameters = field(default_factory=InnerLayerParameters)
    stored_inner: InnerLayer | None = None
    inner_line: int | None = None
    bindings: list[tuple[str, int, np.ndarray, int | None]] = field(default_factory=list)


def _load_layers(parsed: _Parsed, path: Path, problems: _Problems, progress: Progress | None
                 ) -> tuple[Hull | None, InnerLayer | None]:
    """The hull from the named mesh, and the stored inner layer (checked against it) or one
    built now. A puppet without MESH is a rig without hull."""
    if parsed.mesh_path is None:
        return None, parsed.stored_inner
    from app.model.io.mesh_io import load_mesh

    mesh_file = path.parent / parsed.mesh_path
    if not os.path.lexists(mesh_file) or not mesh_file.exists():
        problems.add(PuppetFileError(
            path, f"MESH PATH='{shown(parsed.mesh_path)}' names "
            f"{shown(str(mesh_file), 200)}, which does not exist (the mesh must stay where "
            "the puppet file expects it)",
            parsed.mesh_line))
        return None, None
    _report(progress, 0.2, f"Loading {mesh_file.name}")
    loading = None if progress is None else (lambda f, text: progress(0.2 + 0.2 * f, text))
    try:
        hull = load_mesh(mesh_file, unit_normalize=parsed.puppet.unit_normalize,
                         progress=loading)
    except PuppetFileError as error:
        # the user opened the puppet: name it and its MESH line, then the mesh's trouble
        problems.add(PuppetFileError(
            path, f"its mesh {shown(str(mesh_file), 200)} (MESH PATH) cannot be used: "
            f"{error.message}", parsed.mesh_line))
        return None, None
    if parsed.stored_inner is not None:
        _check_inner_layer(parsed, hull, mesh_file, path, problems)
        return hull, parsed.stored_inner
    return hull, _build_inner_layer(hull, parsed.inner_parameters, mesh_file, problems,
                                    progress, path, parsed.mesh_line)


def _build_inner_layer(hull: Hull, parameters: InnerLayerParameters, mesh_file: Path,
                       problems: _Problems, progress: Progress | None, path: Path,
                       line: int | None) -> InnerLayer | None:
    from app.model.inner_layer import build_inner_layer

    def scaled(fraction: float, text: str) -> None:
        _report(progress, 0.4 + 0.6 * fraction, text)

    _report(progress, 0.4, f"Building the inner layer of {mesh_file.name}")
    try:
        return build_inner_layer(hull, parameters, progress=scaled if progress else None)
    except MeshVolumeError as exc:
        problems.add(PuppetFileError(path, f"its mesh {mesh_file.name} has no volume, so no "
                                           f"inner layer can be built inside it: {exc}",
                                     line))
        return None


def _check_inner_layer(parsed: _Parsed, hull: Hull, mesh_file: Path, path: Path,
                       problems: _Problems) -> None:
    inner = parsed.stored_inner
    assert inner is not None
    n = len(hull.vertices)
    if len(inner.vertex_to_inner) != n:
        problems.add(PuppetFileError(
            path, f"the stored inner layer was made for a mesh with {len(inner.vertex_to_inner)}"
            f" vertices, but {mesh_file.name} has {n}: the mesh changed since the puppet was "
            "saved (delete the INNERLAYER element to rebuild the layer, then bind again)",
            parsed.inner_line))


def _check_bindings(parsed: _Parsed, inner: InnerLayer | None, path: Path,
                    problems: _Problems) -> None:
    """Bound points are inner-layer point indices: each must exist."""
    count = 0 if inner is None else len(inner.points)
    for kind, element_id, points, line in parsed.bindings:
        if not len(points):
            continue
        if inner is None:
            problems.add(PuppetFileError(
                path, f"{kind} {element_id} binds {len(points)} inner-layer points, but the "
                "puppet has no inner layer (no MESH)", line))
            continue
        bad = points[(points < 0) | (points >= count)]
        if len(bad):
            problems.add(PuppetFileError(
                path, f"{kind} {element_id} binds inner-layer point {int(bad[0])}, but the "
                f"inner layer has only {count} points (0..{count - 1})", line))


def _check_before_saving(data: bytes, path: Path, puppet: Puppet) -> None:
    """Re-read what we are about to write, with the checks loading makes, so a save never
    replaces a good file by one that will not open."""
    problems = _Problems(collect=True)
    try:
        parsed = _parse(data, path, problems)
        inner = parsed.stored_inner if parsed.stored_inner is not None else puppet.inner_layer
        if puppet.hull is not None and parsed.stored_inner is not None:
            _check_inner_layer(parsed, puppet.hull, Path(puppet.mesh_path), path, problems)
        if inner is not None or puppet.hull is None:
            _check_bindings(parsed, inner, path, problems)
    except PuppetFileError as error:
        problems.add(error)
    if problems.errors:
        raise PuppetFileError(path, "was not saved, because the puppet would not open again: "
                                    f"{problems.errors[0].message}")


@lru_cache(maxsize=1)
def _schema() -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMA_PATH), safe_parser()))


def _schema_errors(root: etree._Element, path: Path) -> list[PuppetFileError]:
    try:
        schema = _schema()
    except (OSError, etree.XMLSchemaParseError) as exc:
        return [PuppetFileError(path, f"cannot be checked: the puppet file schema "
                                      f"{SCHEMA_PATH} is missing or broken ({exc})")]
    if schema.validate(root):
        return []
    return [PuppetFileError(path, "does not follow the puppet file schema: "
                                  f"{cut_quoted(entry.message)}", entry.line or None)
            for entry in schema.error_log]


def _write_companion_mesh(puppet: Puppet, path: Path) -> None:
    """A puppet with a hull but no mesh file (built in code): write the hull as an OBJ next to
    the puppet file, under a name that is free, so the file can name it."""
    from app.model.io.mesh_io import save_mesh

    assert puppet.hull is not None
    candidate, number = path.with_suffix(".obj"), 1
    while candidate.exists():
        number += 1
        candidate = path.with_name(f"{path.stem}-{number}.obj")
    save_mesh(puppet.hull, candidate)
    puppet.mesh_path = str(candidate.resolve())


def _report(progress: Progress | None, fraction: float, text: str) -> None:
    if progress is not None:
        progress(fraction, text)


# ============================================================================ reader


class _Reader:
    """Reads the elements of one document into model objects. Every value is checked as it
    is read; a bad one raises :class:`PuppetFileError` with the element's line."""

    def __init__(self, path: Path, problems: _Problems, ours: bool) -> None:
        self.path = path
        self.problems = problems
        self.ours = ours
        self.element_lines: dict[int, tuple[str, int | None]] = {}
        self.link_lines: dict[int, int | None] = {}
        self.connection_lines: dict[int, int | None] = {}
        self.pivotless: list[Link] = []
        # links read without PARENT and/or CHILD: (element, parent missing, child missing)
        self.open_ends: dict[int, tuple[etree._Element, bool, bool]] = {}
        self.root_given: dict[int, bool] = {}

    # ---------------------------------------------------------------- errors and values

    def error(self, el: etree._Element, message: str) -> PuppetFileError:
        return PuppetFileError(self.path, message, el.sourceline)

    def problem(self, el: etree._Element | None, message: str) -> None:
        self.problems.add(PuppetFileError(self.path, message,
                                          None if el is None else el.sourceline))

    def raw(self, el: etree._Element, name: str, default: Any) -> str | None:
        value = el.get(name)
        if value is None and default is _REQUIRED:
            raise self.error(el, f"{el.tag} has no {name} attribute")
        return value

    def int_(self, el: etree._Element, name: str, default: Any = _REQUIRED,
             within: Range | None = None) -> int:
        """A whole number that fits int64 (numpy arrays hold ids and indices) and, when
        ``within`` is given, lies in that declared range (else a problem is noted)."""
        value = self.raw(el, name, default)
        if value is None:
            return default
        text = value.strip()
        if not _WHOLE.match(text):
            raise self.error(el, f"{el.tag} {name}='{shown(value)}' is not a whole number")
        number = _int64(text)
        if number is None:
            raise self.error(el, f"{el.tag} {name}='{shown(value)}' is too large: whole "
                                 f"numbers in a puppet file stay within ±{INT64_MAX}")
        self.check_range(el, name, number, within)
        return number

    def float_(self, el: etree._Element, name: str, default: Any = _REQUIRED,
               within: Range | None = None) -> float:
        """A finite number; with ``within``, one in that declared range (else a problem is
        noted and the value kept, so validation goes on to list every problem)."""
        value = self.raw(el, name, default)
        if value is None:
            return float(default)
        text = value.strip()
        if text.lower() in _NON_FINITE:
            raise self.error(el, f"{el.tag} {name}='{shown(value)}' is not a finite number")
        if not _REAL.match(text):
            raise self.error(el, f"{el.tag} {name}='{shown(value)}' is not a number")
        number = float(text)
        if not math.isfinite(number):
            raise self.error(el, f"{el.tag} {name}='{shown(value)}' is too large to be a "
                                 "number")
        self.check_range(el, name, number, within)
        return number

    def check_range(self, el: etree._Element, name: str, number: float,
                    within: Range | None) -> None:
        if within is not None and number not in within:
            self.problem(el, f"{el.tag} {name}='{shown(el.get(name, ''))}' must be "
                             f"{within.phrase()}")

    def bool_(self, el: etree._Element, name: str, default: Any = _REQUIRED) -> bool:
        value = self.raw(el, name, default)
        if value is None:
            return bool(default)
        if value.strip().lower() in _TRUE:
            return True
        if value.strip().lower() in _FALSE:
            return False
        raise self.error(el, f"{el.tag} {name}='{shown(value)}' is not 0 or 1")

    def str_(self, el: etree._Element, name: str, default: Any = _REQUIRED) -> str:
        value = self.raw(el, name, default)
        return default if value is None else value

    def choice(self, el: etree._Element, name: str, options: tuple[str, ...],
               default: Any = _REQUIRED) -> str:
        """One of ``options`` (compared without regard to case), returned as spelled there."""
        value = self.str_(el, name, default)
        for option in options:
            if value.strip().lower() == option.lower():
                return option
        raise self.error(el, f"{el.tag} {name}='{shown(value)}' is not one of "
                             f"{', '.join(options)}")

    def vec(self, el: etree._Element, names: tuple[str, ...] = ("X", "Y", "Z"),
            default: tuple[float, ...] | None = None, within: Range | None = COORDINATE
            ) -> np.ndarray:
        """Named components (a position by default: each within ±COORDINATE_LIMIT)."""
        defaults = default or (0.0,) * len(names)
        return np.array([self.float_(el, n, d, within)
                         for n, d in zip(names, defaults, strict=True)])

    def optional_vec(self, parent: etree._Element, tag: str, default: np.ndarray,
                     names: tuple[str, ...] = ("X", "Y", "Z")) -> np.ndarray:
        el = self.child(parent, tag)
        if el is None:
            return np.array(default, dtype=np.float64)
        return self.vec(el, names, tuple(float(v) for v in default))

    def declared(self, el: etree._Element, name: str, owner: Any, field_name: str) -> Any:
        """Attribute ``name`` for dataclass field ``owner.field_name``: its type, its default
        when absent, and its declared range (:mod:`app.model.ranges`)."""
        default = getattr(owner, field_name)
        within = range_of(owner, field_name)
        if isinstance(default, int) and not isinstance(default, bool):
            return self.int_(el, name, default, within)
        return self.float_(el, name, default, within)

    def clamped(self, el: etree._Element, name: str, owner: Any, field_name: str) -> Any:
        """Like :meth:`declared`, but a number the studio once allowed
        (:data:`LEGACY_SKIN_RANGES`) and no longer does is clamped into today's range with a
        warning instead of refused: the skin ranges were narrowed to what the solvers can
        take, and a puppet saved before must still open. The attribute is rewritten in the
        parsed tree, so the schema check sees the value that is used. A value that is no
        number, or beyond even the old range, stays an error."""
        default = getattr(owner, field_name)
        within = range_of(owner, field_name)
        legacy = LEGACY_SKIN_RANGES.get(field_name)
        whole = isinstance(default, int) and not isinstance(default, bool)
        number = self.int_(el, name, default) if whole else self.float_(el, name, default)
        if number in within or legacy is None or number not in legacy:
            self.check_range(el, name, number, within)
            return number
        fixed: float = min(max(number, within.low), within.high)
        fixed = int(fixed) if whole else float(fixed)
        old = el.get(name, "")
        el.set(name, str(fixed) if whole else repr(fixed))
        self.problems.warnings.append(str(PuppetFileError(
            self.path, f"{el.tag} {name}='{shown(old)}' is outside the range the solvers "
            f"take now ({within.phrase()}); clamped to {fixed!r}", el.sourceline)))
        return fixed

    def child(self, parent: etree._Element, *tags: str) -> etree._Element | None:
        for el in parent.iterchildren(*tags):
            return el
        return None

    def required_child(self, parent: etree._Element, tag: str, label: str,
                       *aliases: str) -> etree._Element:
        el = self.child(parent, tag, *aliases)
        if el is None:
            raise self.error(parent, f"{label} has no {tag} element")
        return el

    def numbers(self, el: etree._Element, dtype: type, per_item: int, what: str,
                within: Range | None = None) -> np.ndarray:
        """A whitespace-separated number list (comments inside are ignored), checked against
        its COUNT (and, with ``within``, a declared range); shape (COUNT, per_item), or
        (COUNT,) when per_item is 1."""
        tokens = " ".join(el.xpath("text()")).split()
        try:
            values = np.array(tokens, dtype=dtype) if tokens else np.zeros(0, dtype=dtype)
        except (ValueError, OverflowError):
            bad = next(t for t in tokens if not _token_ok(t, dtype))
            kind = "whole number" if dtype is np.int64 else "number"
            raise self.error(el, f"{el.tag} holds '{shown(bad)}', which is not a {kind}"
                             ) from None
        if dtype is np.float64 and not np.isfinite(values).all():
            position = int(np.flatnonzero(~np.isfinite(values))[0])
            raise self.error(el, f"{el.tag} holds a value that is not a finite number "
                                 f"({tokens[position]}, number {position + 1} of the list)")
        if len(values) % per_item:
            raise self.error(el, f"{el.tag} holds {len(values)} numbers, which is not a whole "
                                 f"number of {what}")
        items = len(values) // per_item
        count = self.int_(el, "COUNT", None)
        if count is not None and count != items:
            raise self.error(el, f"{el.tag} COUNT='{count}' but it holds {items} {what}")
        if within is not None and len(values):
            outside = ~((values >= within.low) & (values <= within.high))
            if outside.any():
                position = int(np.flatnonzero(outside)[0])
                raise self.error(el, f"{el.tag} holds {shown(tokens[position])} (number "
                                     f"{position + 1} of the list), but its values must be "
                                     f"{within.phrase()}")
        return values.reshape(-1, per_item) if per_item > 1 else values

    # ---------------------------------------------------------------- the document

    def document(self, root: etree._Element, wrapped: bool) -> _Parsed:
        sections = self.sections(root, wrapped)
        puppet = Puppet()
        if self.ours:
            self.version(root)
            puppet.name = self.str_(root, "NAME", "")
        else:
            puppet.name = root.get("NAME", self.path.stem)
        parsed = _Parsed(puppet)
        if "MESH" in sections:
            self.mesh(sections["MESH"], parsed)
        if "INNERLAYER" in sections:
            self.inner_layer(sections["INNERLAYER"], parsed)
        rig = puppet.rig
        if "SKELETONBONES" in sections:
            for el in sections["SKELETONBONES"].iterchildren("SKELETONBONE"):
                bone = self.bone(el, parsed)
                rig.bones[bone.id] = bone
        if "BOXES" in sections:
            for el in sections["BOXES"].iterchildren("BOX"):
                box = self.box(el, parsed)
                rig.boxes[box.id] = box
        if "CONNECTIONS" in sections:
            for el in sections["CONNECTIONS"].iterchildren("CONNECTION"):
                conn = self.connection(el, rig)
                rig.connections[conn.id] = conn
        if "LINKS" in sections:
            for el in sections["LINKS"].iterchildren("LINK"):
                self.link(el, rig)
        self.infer_link_ends(rig)
        self.default_roots(rig)
        self.default_pivots(rig)
        if "FINGEROBJECTS" in sections:
            puppet.fingers = self.fingers(sections["FINGEROBJECTS"])
        if "HANDOBJECT" in sections:
            puppet.hand = self.hand(sections["HANDOBJECT"])
            puppet.hand_control = self.hand_control(sections["HANDOBJECT"])
        if "GLOVEPROFILE" in sections:
            puppet.glove_profile = self.glove(sections["GLOVEPROFILE"])
        if "SKINSIMULATION" in sections:
            puppet.skin = self.skin(sections["SKINSIMULATION"])
        if "EXPRESSIONS" in sections:
            puppet.expressions = self.expressions(sections["EXPRESSIONS"])
        self.check_references(puppet, sections)
        return parsed

    def sections(self, root: etree._Element, wrapped: bool) -> dict[str, etree._Element]:
        """The top-level sections by tag (the first of each). In the bare layout the root
        may itself be a section, or any root holding them."""
        if not self.ours and not wrapped and root.tag in SECTIONS:
            candidates = [root]
        else:
            candidates = list(root.iterchildren(tag=etree.Element))
        sections: dict[str, etree._Element] = {}
        for el in candidates:
            if el.tag in SECTIONS and el.tag not in sections:
                sections[el.tag] = el
        if not self.ours and not sections:
            where = "its top-level elements hold" if wrapped else \
                f"its root <{shown(etree.QName(root).localname)}> holds"
            raise PuppetFileError(self.path, f"is not a puppet file: {where} none of "
                                  f"{', '.join(THESIS_SECTIONS)}", root.sourceline)
        return sections

    def version(self, root: etree._Element) -> None:
        version = self.int_(root, "VERSION")
        if version > FORMAT_VERSION:
            raise self.error(root, f"was written by a newer Puppet Studio (file format version "
                                   f"{version}); this version reads up to {FORMAT_VERSION}")
        if version < 1:
            raise self.error(root, f"{ROOT_TAG} VERSION='{version}' is not a format version")

    def mesh(self, el: etree._Element, parsed: _Parsed) -> None:
        mesh_path = self.str_(el, "PATH")
        if not mesh_path.strip():
            raise self.error(el, "MESH PATH is empty; it must name the puppet's mesh file")
        parsed.mesh_path, parsed.mesh_line = mesh_path, el.sourceline
        parsed.puppet.mesh_path = mesh_path
        parsed.puppet.unit_normalize = self.bool_(el, "UNITNORMALIZE", False)

    def inner_layer(self, el: etree._Element, parsed: _Parsed) -> None:
        defaults = InnerLayerParameters()
        parameters = InnerLayerParameters(
            target_count=self.declared(el, "TARGETCOUNT", defaults, "target_count"),
            inset=self.declared(el, "INSET", defaults, "inset"))
        parsed.inner_parameters, parsed.inner_line = parameters, el.sourceline
        lists = {tag: self.child(el, tag) for tag in ("POINTS", "VERTEXMAP", "OUTEROFFSETS")}
        if not any(v is not None for v in lists.values()):
            return  # parameters only: the loader builds the layer from the mesh
        for tag, found in lists.items():
            if found is None:
                raise self.error(el, f"INNERLAYER has no {tag}; it needs POINTS, VERTEXMAP and "
                                     "OUTEROFFSETS (or none of them, to rebuild the layer)")
        points = self.numbers(lists["POINTS"], np.float64, 3, "x y z points", COORDINATE)
        vertex_map_el = lists["VERTEXMAP"]
        vertex_map = self.numbers(vertex_map_el, np.int64, 1, "indices")
        offsets = self.numbers(lists["OUTEROFFSETS"], np.float64, 3, "x y z offsets",
                               COORDINATE)
        if len(offsets) != len(vertex_map):
            raise self.error(lists["OUTEROFFSETS"], f"OUTEROFFSETS holds {len(offsets)} offsets "
                             f"but VERTEXMAP maps {len(vertex_map)} vertices; they must match")
        bad = vertex_map[(vertex_map < 0) | (vertex_map >= len(points))]
        if len(bad):
            raise self.error(vertex_map_el, f"VERTEXMAP names inner point {int(bad[0])}, but "
                             f"POINTS holds only {len(points)} points")
        parsed.stored_inner = InnerLayer(points=points, vertex_to_inner=vertex_map,
                                         outer_offsets=offsets, parameters=parameters)

    def element_id(self, el: etree._Element) -> int:
        element_id = self.int_(el, "ID")
        if element_id < 0:
            raise self.error(el, f"{el.tag} ID='{element_id}' must not be negative")
        if element_id in self.element_lines:
            tag, line = self.element_lines[element_id]
            raise self.error(el, f"{el.tag} ID='{element_id}' is already used by the {tag} on "
                                 f"line {line}; ids must be unique across bones and boxes")
        self.element_lines[element_id] = (el.tag, el.sourceline)
        return element_id

    def bone(self, el: etree._Element, parsed: _Parsed) -> Bone:
        bone_id = self.element_id(el)
        label = f"SKELETONBONE {bone_id}"
        tail = self.vec(self.required_child(el, "TAILNODE", label, "TAINODE"))
        end = self.vec(self.required_child(el, "ENDNODE", label))
        bone = Bone(id=bone_id, tail=tail, end=end, name=self.str_(el, "NAME", ""),
                    cutmark=self.bool_(el, "CUTMARK", False),
                    related_link=self.int_(el, "RELATEDLINK", -1, REFERENCE))
        ellipsoid = self.child(el, "ELLIPSOID")
        if ellipsoid is not None:
            bone.influence = self.superquadric(ellipsoid)
        bone.magnet = self.magnet(el)
        bone.bound_points = self.binding(el, "bone", bone_id, parsed)
        return bone

    def superquadric(self, el: etree._Element) -> Superquadric:
        d = Superquadric()
        radii = self.vec(el, ("A1", "A2", "A3"), tuple(d.radii), None)
        if (radii <= 0).any():
            text = " ".join(map(repr, radii.tolist()))
            raise self.error(el, f"ELLIPSOID radii A1 A2 A3 must be positive, not {text}")
        for name, radius in zip(("A1", "A2", "A3"), radii.tolist(), strict=True):
            self.check_range(el, name, radius, SIZE)
        e, n = self.declared(el, "E", d, "e"), self.declared(el, "N", d, "n")
        orientation = self.quaternion(el, ("QW", "QX", "QY", "QZ"), d.orientation)
        return Superquadric(radii=radii, e=e, n=n, orientation=orientation)

    def quaternion(self, el: etree._Element, names: tuple[str, ...], default: np.ndarray
                   ) -> np.ndarray:
        """Four components, need not be normalised but must be far from zero: its norm is
        divided by (a norm that underflows to 0 would make every rotation NaN)."""
        q = self.vec(el, names, tuple(float(v) for v in default))
        if not np.linalg.norm(q) > _MIN_NORM:
            raise self.error(el, f"{el.tag} orientation is the zero quaternion, which is no "
                                 "rotation at all (the identity is W=1 X=0 Y=0 Z=0)")
        return q

    def magnet(self, parent: etree._Element) -> Magnet | None:
        el = self.child(parent, "MAGNET")
        if el is None:
            return None
        d = Magnet()
        magnet = Magnet(lower=self.declared(el, "LOWER", d, "lower"),
                        upper=self.declared(el, "UPPER", d, "upper"),
                        strength=self.declared(el, "STRENGTH", d, "strength"),
                        reach=self.declared(el, "REACH", d, "reach"))
        if magnet.lower > magnet.upper:
            self.problem(el, f"MAGNET LOWER='{magnet.lower!r}' is above UPPER="
                             f"'{magnet.upper!r}': the stoppers are swapped")
        return magnet

    def binding(self, parent: etree._Element, kind: str, element_id: int, parsed: _Parsed
                ) -> np.ndarray:
        el = self.child(parent, "BINDING")
        if el is None:
            return np.zeros(0, dtype=np.int64)
        points = self.numbers(el, np.int64, 1, "indices")
        parsed.bindings.append((kind, element_id, points, el.sourceline))
        return points

    def box(self, el: etree._Element, parsed: _Parsed) -> Box:
        box_id = self.element_id(el)
        label = f"BOX {box_id}"
        half = self.vec(self.required_child(el, "HALFEXTENTS", label))
        if (half < 0).any():
            raise self.error(el, f"BOX {box_id} has negative HALFEXTENTS")
        box = Box(id=box_id, center=self.vec(self.required_child(el, "CENTER", label)),
                  half_extents=half, name=self.str_(el, "NAME", ""),
                  cutmark=self.bool_(el, "CUTMARK", False),
                  related_link=self.int_(el, "RELATEDLINK", -1, REFERENCE))
        orientation = self.child(el, "ORIENTATION")
        if orientation is not None:
            box.orientation = self.quaternion(orientation, ("W", "X", "Y", "Z"),
                                              box.orientation)
        box.magnet = self.magnet(el)
        box.bound_points = self.binding(el, "box", box_id, parsed)
        return box

    def connection(self, el: etree._Element, rig: Rig) -> Connection:
        conn_id = self.int_(el, "ID", within=ID)
        if conn_id in self.connection_lines:
            raise self.error(el, f"CONNECTION ID='{conn_id}' is already used by the CONNECTION "
                                 f"on line {self.connection_lines[conn_id]}")
        self.connection_lines[conn_id] = el.sourceline
        d = Connection(id=conn_id)
        conn = Connection(id=conn_id, name=self.str_(el, "NAME", ""),
                          extern_control=self.bool_(el, "EXTERNCONTROL", False),
                          conn_matrix_id=self.declared(el, "CONNMATRIXID", d, "conn_matrix_id"))
        conn.fixed_ends = [self.int_(end, "ELEMENT", within=ID)
                           for end in el.iterchildren("FIXEDEND")]
        for child in el.iterchildren("LINK", "LINKREF"):
            if child.tag == "LINK":
                conn.links.append(self.link(child, rig).id)
            else:
                conn.links.append(self.int_(child, "ID", within=ID))
        conn.root = self.int_(el, "ROOT", -1, REFERENCE)
        self.root_given[conn_id] = el.get("ROOT") is not None
        return conn

    def link(self, el: etree._Element, rig: Rig) -> Link:
        link_id = self.int_(el, "ID", within=ID)
        if link_id in self.link_lines:
            raise self.error(el, f"LINK ID='{link_id}' is already used by the LINK on line "
                                 f"{self.link_lines[link_id]}")
        self.link_lines[link_id] = el.sourceline
        kinds = tuple(k.value for k in LinkType)
        d = Link(id=link_id, parent=-1, child=-1, pivot=np.zeros(3))
        # the thesis's own figure gives neither PARENT nor CHILD: inferred once all is read
        parent, child = self.int_(el, "PARENT", None, ID), self.int_(el, "CHILD", None, ID)
        if parent is None or child is None:
            self.open_ends[link_id] = (el, parent is None, child is None)
        link = Link(
            id=link_id, parent=-1 if parent is None else parent,
            child=-1 if child is None else child, pivot=np.zeros(3),
            kind=LinkType(self.choice(el, "TYPE", kinds, d.kind.value)),
            stiffness=self.declared(el, "STIFFNESS", d, "stiffness"),
            end_effector=self.bool_(el, "ENDEFFECTOR", d.end_effector),
            max_step=self.declared(el, "MAXSTEP", d, "max_step"),
            link_matrix_id=self.declared(el, "LINKMATRIXID", d, "link_matrix_id"),
            keep_direction=self.bool_(el, "KEEPDIRECTION", d.keep_direction),
        )
        pivot = self.child(el, "PIVOT")
        if pivot is None:
            self.pivotless.append(link)
        else:
            link.pivot = self.vec(pivot)
        axes = self.child(el, "AXES")
        if axes is not None:
            link.axes = (self.bool_(axes, "X", True), self.bool_(axes, "Y", True),
                         self.bool_(axes, "Z", True))
        turned = self.child(el, "AXISORIENTATION")
        if turned is not None:  # valid: any quaternion W X Y Z far from zero (kept normalised)
            q = self.quaternion(turned, ("W", "X", "Y", "Z"), d.axis_orientation)
            link.axis_orientation = q / np.linalg.norm(q)
        link.ranges = dict(d.ranges)
        seen: set[str] = set()
        for band in el.iterchildren("RANGE"):
            plane = self.choice(band, "PLANE", PLANES)
            if plane in seen:
                raise self.error(band, f"LINK {link_id} has two RANGE elements for plane {plane}")
            seen.add(plane)
            link.ranges[plane] = (self.float_(band, "MIN", within=ANGLE),
                                  self.float_(band, "MAX", within=ANGLE))
        self.cone(el, link)
        twist = self.child(el, "TWIST")
        if twist is not None:
            link.twist_range = (self.float_(twist, "MIN", within=ANGLE),
                                self.float_(twist, "MAX", within=ANGLE))
        translation = self.child(el, "TRANSLATION")
        if translation is not None:
            link.translation_range = (self.float_(translation, "MIN", within=COORDINATE),
                                      self.float_(translation, "MAX", within=COORDINATE))
        rig.links[link_id] = link
        return link

    def cone(self, el: etree._Element, link: Link) -> None:
        cone = self.child(el, "CONE")
        if cone is None:
            return
        link.cone_half_angle = self.declared(cone, "HALFANGLE", link, "cone_half_angle")
        given = [name for name in ("X", "Y", "Z") if cone.get(name) is not None]
        if given and len(given) < 3:
            raise self.error(cone, f"LINK {link.id} CONE gives only {' '.join(given)} of its "
                                   "axis; give X, Y and Z (or none for no cone)")
        if given:
            link.cone_axis = self.vec(cone)
            if not np.linalg.norm(link.cone_axis) > _MIN_NORM:
                raise self.error(cone, f"LINK {link.id} CONE axis is the zero vector")

    def infer_link_ends(self, rig: Rig) -> None:
        """The thesis's fig. 8.11 writes a LINK with only its ID: its child is the element
        that names the link as its RELATEDLINK (the link it hangs from), its parent the child
        of the link before it in the connection (the chain order) — or, for a connection's
        first link, its ROOT, else the one element no link hangs from (else the one whose node
        meets the child's tail node). What cannot be inferred is said, with the LINK's line."""
        for link_id, (el, _, need_child) in self.open_ends.items():
            if need_child:
                self.infer_child(rig, rig.links[link_id], el)
        for link_id, (el, need_parent, _) in self.open_ends.items():
            link = rig.links[link_id]
            if need_parent and link.child != -1:
                self.infer_parent(rig, link, el)

    def infer_child(self, rig: Rig, link: Link, el: etree._Element) -> None:
        named = sorted(e.id for e in (*rig.bones.values(), *rig.boxes.values())
                       if e.related_link == link.id)
        if len(named) == 1:
            link.child = named[0]
        elif not named:
            self.problem(el, f"LINK {link.id} has no CHILD, and no SKELETONBONE or BOX names "
                             f"it as its RELATEDLINK, so its child cannot be inferred; give "
                             "the link a CHILD attribute")
        else:
            self.problem(el, f"LINK {link.id} has no CHILD, and elements "
                             f"{', '.join(map(str, named))} all name it as their RELATEDLINK; "
                             "give the link a CHILD attribute to say which one hangs from it")

    def infer_parent(self, rig: Rig, link: Link, el: etree._Element) -> None:
        holder = next((c for c in rig.connections.values() if link.id in c.links), None)
        if holder is None:
            self.problem(el, f"LINK {link.id} has no PARENT and belongs to no CONNECTION, so "
                             "its parent cannot be inferred; give the link a PARENT attribute")
            return
        at = holder.links.index(link.id)
        if at > 0:
            before = rig.links.get(holder.links[at - 1])
            if before is not None and before.child != -1:
                link.parent = before.child
                return
        if self.root_given.get(holder.id):
            link.parent = holder.root
            return
        children = {other.child for other in rig.links.values()}
        free = [e for e in sorted([*rig.bones, *rig.boxes]) if e not in children]
        if len(free) > 1:  # several chains: the parent is the one the child was snapped to
            joints = _nodes(rig, link.child)
            free = [e for e in free if any(np.allclose(node, joint) for node in _nodes(rig, e)
                                           for joint in joints)]
        if len(free) == 1:
            link.parent = free[0]
            return
        self.problem(el, f"LINK {link.id} has no PARENT, and it cannot be inferred: it is the "
                         f"first link of CONNECTION {holder.id}, which has no ROOT, and "
                         f"{'no element' if not free else 'more than one element'} could be "
                         "its parent; give the link a PARENT attribute (or the connection a "
                         "ROOT)")

    def default_roots(self, rig: Rig) -> None:
        """A CONNECTION without ROOT hangs from the parent of its first link."""
        for conn in rig.connections.values():
            if not self.root_given.get(conn.id) and conn.links and conn.links[0] in rig.links:
                conn.root = rig.links[conn.links[0]].parent

    def default_pivots(self, rig: Rig) -> None:
        """Bare thesis files may give no PIVOT: the joint sits at the parent bone's end node
        (or the parent box's centre)."""
        for link in self.pivotless:
            if link.parent in rig.bones:
                link.pivot = rig.bones[link.parent].end.copy()
            elif link.parent in rig.boxes:
                link.pivot = rig.boxes[link.parent].center.copy()

    def fingers(self, el: etree._Element) -> list[FingerObject]:
        fingers = default_finger_objects()
        for finger in fingers:
            found = self.child(el, f"FINGER{finger.finger + 1:02d}")
            if found is not None:
                finger.related_link = self.int_(found, "RELATEDLINK", -1, REFERENCE)
                finger.related_conn = self.int_(found, "RELATEDCONN", -1, REFERENCE)
                finger.active = self.bool_(found, "ACTIVE", False)
                finger.gain = self.declared(found, "GAIN", finger, "gain")
                finger.invert = self.bool_(found, "INVERT", finger.invert)
                finger.mode = self.choice(found, "MODE", FINGER_MODES, finger.mode)
        return fingers

    def hand(self, el: etree._Element) -> HandModel:
        hand = HandModel()
        hand.rotation_point = self.optional_vec(el, "ROTATEPOINT", hand.rotation_point)
        hand.fingertips = np.array([self.optional_vec(el, f"F{i + 1:02d}", np.zeros(3))
                                    for i in range(5)])
        hand.curves = [np.zeros((0, 3)) for _ in range(5)]
        seen: set[int] = set()
        for curve in el.iterchildren("CURVE"):
            finger = self.int_(curve, "FINGER")
            if not 1 <= finger <= 5:
                raise self.error(curve, f"CURVE FINGER='{finger}' must be 1 (thumb) .. 5 (pinky)")
            if finger in seen:
                raise self.error(curve, f"finger {finger} has two CURVE elements")
            seen.add(finger)
            hand.curves[finger - 1] = self.numbers(curve, np.float64, 3, "x y z points",
                                                   COORDINATE)
        return hand

    def hand_control(self, el: etree._Element) -> HandControl:
        """HANDOBJECT's YAWGAIN, SIGMA, LATEX and BENDRATE (ours; a thesis file has none and
        gets the defaults)."""
        d = HandControl()
        return HandControl(**{name: self.declared(el, attribute, d, name)
                              for name, attribute in HAND_CONTROL_ATTRIBUTES.items()})

    def glove(self, el: etree._Element) -> GloveProfile:
        profile = GloveProfile(device=self.str_(el, "DEVICE", ""))
        seen: set[int] = set()
        for finger in el.iterchildren("FINGER"):
            index = self.int_(finger, "INDEX")
            if not 1 <= index <= 5:
                raise self.error(finger, f"FINGER INDEX='{index}' must be 1 (thumb) .. 5 (pinky)")
            if index in seen:
                raise self.error(finger, f"finger {index} is calibrated twice")
            seen.add(index)
            d = FingerCalibration()
            calibration = FingerCalibration(
                rest=self.declared(finger, "REST", d, "rest"),
                minimum=self.declared(finger, "MIN", d, "minimum"),
                maximum=self.declared(finger, "MAX", d, "maximum"),
                inverted=self.bool_(finger, "INVERT", d.inverted))
            if not calibration.minimum < calibration.maximum:
                self.problem(finger, f"GLOVEPROFILE FINGER {index} has MIN="
                                     f"'{calibration.minimum!r}' and MAX="
                                     f"'{calibration.maximum!r}': MIN must be below MAX (the "
                                     "range the finger bends through)")
            profile.fingers[index - 1] = calibration
        return profile

    def skin(self, el: etree._Element) -> SkinParameters:
        defaults = SkinParameters()
        values: dict[str, Any] = {}
        for name in SKIN_FIELD_NAMES:
            attr, default = skin_attribute(name), getattr(defaults, name)
            if isinstance(default, bool):
                values[name] = self.bool_(el, attr, default)
            elif isinstance(default, int | float):
                values[name] = self.clamped(el, attr, defaults, name)
            else:  # an enum
                options = tuple(m.value for m in type(default))
                values[name] = type(default)(self.choice(el, attr, options, default.value))
        # every number was checked against its declared range as it was read, with its line;
        # one beyond a closed end was clamped into it (with a warning)
        layers = [(self.skin_layer(child), child) for child in el.iterchildren("LAYER")]
        skin = SkinParameters(**values, extra_layers=tuple(layer for layer, _ in layers))
        if len(layers) > MAX_EXTRA_LAYERS:
            self.problem(layers[MAX_EXTRA_LAYERS][1], f"SKINSIMULATION holds {len(layers)} "
                         f"LAYER elements; at most {MAX_EXTRA_LAYERS} are allowed")
        return skin

    def skin_layer(self, el: etree._Element) -> SkinLayer:
        """One extra fat / muscle shell; a missing attribute keeps :class:`SkinLayer`'s
        default."""
        d = SkinLayer()
        return SkinLayer(name=self.str_(el, "NAME", d.name),
                         depth=self.declared(el, "DEPTH", d, "depth"),
                         softness=self.declared(el, "SOFTNESS", d, "softness"),
                         mass=self.declared(el, "MASS", d, "mass"),
                         damping=self.declared(el, "DAMPING", d, "damping"))

    def expressions(self, el: etree._Element) -> list[ExpressionPreset]:
        presets = []
        for preset in el.iterchildren("EXPRESSION"):
            text = self.str_(preset, "BENDS", "0 0 0 0 0").split()
            if len(text) != 5:
                raise self.error(preset, f"EXPRESSION BENDS holds {len(text)} numbers; it needs "
                                         "5 (thumb .. pinky)")
            bends = []
            for token in text:
                if token.lower() in _NON_FINITE or not _REAL.match(token) or \
                        not math.isfinite(float(token)):
                    raise self.error(preset, f"EXPRESSION BENDS='{shown(token)}' is not a "
                                             "finite number")
                bends.append(float(token))
            if not all(b in BEND for b in bends):
                self.problem(preset, f"EXPRESSION BENDS='{shown(preset.get('BENDS'))}': each "
                                     f"bend must be {BEND.phrase()} (straight .. fully bent)")
            presets.append(ExpressionPreset(self.str_(preset, "NAME", ""), tuple(bends)))
        return presets

    # ---------------------------------------------------------------- references

    def check_references(self, puppet: Puppet, sections: dict[str, etree._Element]) -> None:
        """Dangling ids, with the line of the element naming them: the rig's own checks
        (:meth:`Rig.validate`) plus the fingers'."""
        lines = {"link": self.link_lines, "connection": self.connection_lines,
                 "element": {i: line for i, (_, line) in self.element_lines.items()}}
        for sentence in puppet.rig.validate():
            subject = _RIG_SUBJECT.match(sentence)
            if subject and self.follows_from_inference(puppet.rig, subject, sentence):
                continue
            line = lines[subject.group(1)].get(int(subject.group(2))) if subject else None
            self.problems.add(PuppetFileError(self.path, sentence, line))
        rig, holder = puppet.rig, sections.get("FINGEROBJECTS")
        for finger in puppet.fingers:
            if not finger.active:
                continue  # an idle finger may keep a stale reference (the thesis writes 0)
            tag = f"FINGER{finger.finger + 1:02d}"
            el = None if holder is None else self.child(holder, tag)
            if finger.related_link != -1 and finger.related_link not in rig.links:
                self.problem(el, f"{tag} drives link {finger.related_link}, which does not "
                                 "exist")
            if finger.related_conn != -1 and finger.related_conn not in rig.connections:
                self.problem(el, f"{tag} drives connection {finger.related_conn}, which does "
                                 "not exist")


    def follows_from_inference(self, rig: Rig, subject: re.Match[str], sentence: str) -> bool:
        """A link end that was missing and could not be inferred is already reported (with
        what is missing); the "element -1" sentences it causes would only repeat it."""
        unresolved = {i for i in self.open_ends if -1 in (rig.links[i].parent,
                                                           rig.links[i].child)}
        if not unresolved:
            return False
        kind, number = subject.group(1), int(subject.group(2))
        if kind == "link":
            return number in unresolved
        if kind == "connection" and number in rig.connections:
            conn = rig.connections[number]
            derived_root = not self.root_given.get(number) and conn.root == -1
            return (derived_root and "root element -1" in sentence) or any(
                f"link {i} " in sentence for i in unresolved)
        return False


def _nodes(rig: Rig, element_id: int) -> tuple[np.ndarray, ...]:
    """Where an element can be joined: a bone's tail and end nodes, a box's centre."""
    if element_id in rig.bones:
        return rig.bones[element_id].tail, rig.bones[element_id].end
    if element_id in rig.boxes:
        return (rig.boxes[element_id].center,)
    return ()


def _int64(text: str) -> int | None:
    """A whole-number text (already matched by ``_WHOLE``) as an int, or None when it does
    not fit int64; the digits are counted first, so 5,000 of them cost nothing (and never
    hit Python's int-conversion limit)."""
    digits = text.lstrip("+-").lstrip("0") or "0"
    if len(digits) > 19:
        return None
    number = -int(digits) if text.startswith("-") else int(digits)
    return number if -INT64_MAX - 1 <= number <= INT64_MAX else None


def _token_ok(token: str, dtype: type) -> bool:
    try:
        dtype(token)
    except (ValueError, OverflowError):
        return False
    return True


def skin_attribute(field_name: str) -> str:
    """SKINSIMULATION attribute of a SkinParameters field: ``spring_constant`` →
    ``SPRINGCONSTANT``."""
    return field_name.replace("_", "").upper()


# ============================================================================ writer


def _num(value: float) -> str:
    return repr(float(value))


def _int(value: int) -> str:
    return str(int(value))


def _bool(value: bool) -> str:
    return "1" if value else "0"


def _finger_drive(finger: FingerObject) -> dict[str, str]:
    """GAIN / INVERT / MODE of a finger object, each only when not the default, so files that
    never set them (and the thesis's own) are written exactly as before."""
    default = FingerObject(finger.finger)
    out = {}
    if finger.gain != default.gain:
        out["GAIN"] = _num(finger.gain)
    if finger.invert != default.invert:
        out["INVERT"] = _bool(finger.invert)
    if finger.mode != default.mode:
        out["MODE"] = finger.mode
    return out


class _Writer:
    """Builds the element tree in a fixed order; number lists are filled in after indenting so
    they get one item per line under their element."""

    def __init__(self) -> None:
        self.lists: list[tuple[etree._Element, list[str], int, int]] = []

    def document(self, puppet: Puppet, mesh_path: str) -> bytes:
        root = etree.Element(ROOT_TAG, {"VERSION": str(FORMAT_VERSION), "NAME": puppet.name})
        if mesh_path:
            self.add(root, "MESH", PATH=mesh_path, UNITNORMALIZE=_bool(puppet.unit_normalize))
        if puppet.inner_layer is not None:
            self.inner_layer(root, puppet.inner_layer)
        rig = puppet.rig
        bones = self.add(root, "SKELETONBONES")
        for bone_id in sorted(rig.bones):
            self.bone(bones, rig.bones[bone_id])
        boxes = self.add(root, "BOXES")
        for box_id in sorted(rig.boxes):
            self.box(boxes, rig.boxes[box_id])
        self.connections(root, rig)
        self.fingers(root, puppet.fingers)
        self.hand(root, puppet.hand, puppet.hand_control)
        self.glove(root, puppet.glove_profile)
        self.skin(root, puppet.skin)
        expressions = self.add(root, "EXPRESSIONS")
        for preset in puppet.expressions:
            self.add(expressions, "EXPRESSION", NAME=preset.name,
                     BENDS=" ".join(_num(b) for b in preset.bends))
        etree.indent(root, space=_INDENT)
        for el, tokens, per_line, per_item in self.lists:
            _fill_list(el, tokens, per_line, per_item)
        body = etree.tostring(root, encoding="UTF-8", xml_declaration=False)
        return b'<?xml version="1.0" encoding="UTF-8"?>\n' + body + b"\n"

    def add(self, parent: etree._Element, tag: str, **attributes: str) -> etree._Element:
        return etree.SubElement(parent, tag, attributes)

    def vec(self, parent: etree._Element, tag: str, v: np.ndarray,
            names: tuple[str, ...] = ("X", "Y", "Z")) -> etree._Element:
        return self.add(parent, tag, **{n: _num(x) for n, x in zip(names, v, strict=True)})

    def floats(self, parent: etree._Element, tag: str, values: np.ndarray, per_item: int,
               **attributes: str) -> None:
        values = np.asarray(values, dtype=np.float64)
        items = len(values)
        el = self.add(parent, tag, **attributes, COUNT=str(items))
        tokens = list(map(repr, values.ravel().tolist()))
        self.lists.append((el, tokens, per_item, per_item))

    def ints(self, parent: etree._Element, tag: str, values: np.ndarray) -> None:
        values = np.asarray(values, dtype=np.int64)
        el = self.add(parent, tag, COUNT=str(len(values)))
        self.lists.append((el, list(map(str, values.tolist())), _INTS_PER_LINE, 1))

    def inner_layer(self, root: etree._Element, inner: InnerLayer) -> None:
        el = self.add(root, "INNERLAYER", TARGETCOUNT=_int(inner.parameters.target_count),
                      INSET=_num(inner.parameters.inset))
        self.floats(el, "POINTS", inner.points, 3)
        self.ints(el, "VERTEXMAP", inner.vertex_to_inner)
        self.floats(el, "OUTEROFFSETS", inner.outer_offsets, 3)

    def element_attributes(self, element: Bone | Box) -> dict[str, str]:
        return {"ID": _int(element.id), "NAME": element.name,
                "CUTMARK": _bool(element.cutmark), "RELATEDLINK": _int(element.related_link)}

    def bone(self, parent: etree._Element, bone: Bone) -> None:
        el = self.add(parent, "SKELETONBONE", **self.element_attributes(bone))
        self.vec(el, "TAILNODE", bone.tail)
        self.vec(el, "ENDNODE", bone.end)
        q = bone.influence
        self.add(el, "ELLIPSOID", A1=_num(q.radii[0]), A2=_num(q.radii[1]), A3=_num(q.radii[2]),
                 E=_num(q.e), N=_num(q.n), **{k: _num(v) for k, v in
                                              zip(("QW", "QX", "QY", "QZ"), q.orientation,
                                                  strict=True)})
        self.magnet(el, bone.magnet)
        self.ints(el, "BINDING", bone.bound_points)

    def box(self, parent: etree._Element, box: Box) -> None:
        el = self.add(parent, "BOX", **self.element_attributes(box))
        self.vec(el, "CENTER", box.center)
        self.vec(el, "HALFEXTENTS", box.half_extents)
        self.vec(el, "ORIENTATION", box.orientation, ("W", "X", "Y", "Z"))
        self.magnet(el, box.magnet)
        self.ints(el, "BINDING", box.bound_points)

    def magnet(self, parent: etree._Element, magnet: Magnet | None) -> None:
        if magnet is not None:
            self.add(parent, "MAGNET", LOWER=_num(magnet.lower), UPPER=_num(magnet.upper),
                     STRENGTH=_num(magnet.strength), REACH=_num(magnet.reach))

    def connections(self, root: etree._Element, rig: Rig) -> None:
        """Each link is written inside the first connection listing it; a later listing is a
        LINKREF. Links no connection lists go to LINKS."""
        holder = self.add(root, "CONNECTIONS")
        written: set[int] = set()
        for conn_id in sorted(rig.connections):
            conn = rig.connections[conn_id]
            el = self.add(holder, "CONNECTION", ID=_int(conn.id), NAME=conn.name,
                          ROOT=_int(conn.root), EXTERNCONTROL=_bool(conn.extern_control),
                          CONNMATRIXID=_int(conn.conn_matrix_id))
            for end in conn.fixed_ends:
                self.add(el, "FIXEDEND", ELEMENT=_int(end))
            for link_id in conn.links:
                if link_id in rig.links and link_id not in written:
                    self.link(el, rig.links[link_id])
                    written.add(link_id)
                else:
                    self.add(el, "LINKREF", ID=_int(link_id))
        loose = sorted(set(rig.links) - written)
        if loose:
            links = self.add(root, "LINKS")
            for link_id in loose:
                self.link(links, rig.links[link_id])

    def link(self, parent: etree._Element, link: Link) -> None:
        el = self.add(parent, "LINK", ID=_int(link.id), LINKMATRIXID=_int(link.link_matrix_id),
                      TYPE=link.kind.value, PARENT=_int(link.parent), CHILD=_int(link.child),
                      STIFFNESS=_num(link.stiffness), ENDEFFECTOR=_bool(link.end_effector),
                      MAXSTEP=_num(link.max_step))
        if link.keep_direction:  # written only when set: older files stay byte for byte
            el.set("KEEPDIRECTION", _bool(True))
        self.vec(el, "PIVOT", link.pivot)
        self.add(el, "AXES", **{n: _bool(a) for n, a in zip("XYZ", link.axes, strict=True)})
        if not np.array_equal(link.axis_orientation, quat_identity()):
            self.vec(el, "AXISORIENTATION", link.axis_orientation, ("W", "X", "Y", "Z"))
        for plane in PLANES:
            if plane in link.ranges:
                lo, hi = link.ranges[plane]
                self.add(el, "RANGE", PLANE=plane, MIN=_num(lo), MAX=_num(hi))
        cone = {} if link.cone_axis is None else {
            n: _num(v) for n, v in zip("XYZ", link.cone_axis, strict=True)}
        self.add(el, "CONE", **cone, HALFANGLE=_num(link.cone_half_angle))
        self.add(el, "TWIST", MIN=_num(link.twist_range[0]), MAX=_num(link.twist_range[1]))
        self.add(el, "TRANSLATION", MIN=_num(link.translation_range[0]),
                 MAX=_num(link.translation_range[1]))

    def fingers(self, root: etree._Element, fingers: list[FingerObject]) -> None:
        el = self.add(root, "FINGEROBJECTS")
        for finger in sorted(fingers, key=lambda f: f.finger):
            self.add(el, f"FINGER{finger.finger + 1:02d}", RELATEDLINK=_int(finger.related_link),
                     RELATEDCONN=_int(finger.related_conn), ACTIVE=_bool(finger.active),
                     **_finger_drive(finger))

    def hand(self, root: etree._Element, hand: HandModel,
             control: HandControl | None = None) -> None:
        # the hand's settings only where they differ from the defaults an absent attribute
        # means, so a puppet that keeps them is written as before
        control = control if control is not None else HandControl()
        default = HandControl()
        el = self.add(root, "HANDOBJECT", **{
            attribute: _num(getattr(control, name))
            for name, attribute in HAND_CONTROL_ATTRIBUTES.items()
            if getattr(control, name) != getattr(default, name)})
        self.vec(el, "ROTATEPOINT", hand.rotation_point)
        for i, tip in enumerate(hand.fingertips):
            self.vec(el, f"F{i + 1:02d}", tip)
        for i, curve in enumerate(hand.curves):
            curve = np.asarray(curve, dtype=np.float64).reshape(-1, 3)
            if len(curve):
                self.floats(el, "CURVE", curve, 3, FINGER=str(i + 1))

    def glove(self, root: etree._Element, profile: GloveProfile) -> None:
        el = self.add(root, "GLOVEPROFILE", DEVICE=profile.device)
        for i, finger in enumerate(profile.fingers):
            self.add(el, "FINGER", INDEX=str(i + 1), REST=_num(finger.rest),
                     MIN=_num(finger.minimum), MAX=_num(finger.maximum),
                     INVERT=_bool(finger.inverted))

    def skin(self, root: etree._Element, skin: SkinParameters) -> None:
        attributes = {}
        for name in SKIN_FIELD_NAMES:
            value = getattr(skin, name)
            if isinstance(value, bool):
                text = _bool(value)
            elif isinstance(value, int):
                text = _int(value)
            elif isinstance(value, float):
                text = _num(value)
            else:
                text = value.value
            attributes[skin_attribute(name)] = text
        el = self.add(root, "SKINSIMULATION", **attributes)
        for layer in skin.extra_layers:  # none: the element stays empty, as before layers
            self.add(el, "LAYER", NAME=layer.name, DEPTH=_num(layer.depth),
                     SOFTNESS=_num(layer.softness), MASS=_num(layer.mass),
                     DAMPING=_num(layer.damping))


def _fill_list(el: etree._Element, tokens: list[str], per_line: int, per_item: int) -> None:
    """One line of ``per_line`` numbers at a time, indented under ``el``; a comment naming the
    next item's index every :data:`_CHUNK_LINES` lines keeps each text node small (lxml's safe
    parser refuses text nodes over 10 MB) and helps a reader find item i."""
    if len(tokens) <= per_line:
        el.text = " ".join(tokens) or None
        return
    depth = sum(1 for _ in el.iterancestors())
    inner, outer = "\n" + _INDENT * (depth + 1), "\n" + _INDENT * depth
    lines = [" ".join(tokens[i:i + per_line]) for i in range(0, len(tokens), per_line)]
    chunks = [lines[i:i + _CHUNK_LINES] for i in range(0, len(lines), _CHUNK_LINES)]
    texts = [inner + inner.join(chunk) for chunk in chunks]
    el.text = texts[0] + (inner if len(texts) > 1 else outer)
    for number, text in enumerate(texts[1:], start=1):
        comment = etree.Comment(f" {number * _CHUNK_LINES * per_line // per_item} ")
        el.append(comment)
        comment.tail = text + (inner if number < len(texts) - 1 else outer)
