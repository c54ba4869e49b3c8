"""The rig: substitute structures (bones, boxes), the links between them and the connections
(chains / trees of links) that kinematics drives (THESIS §3, §4).

Everything here is plain data: numpy vectors in puppet space, angles in radians. Element ids
are unique across bones and boxes, so a link can join any two elements.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from app.model.geometry import (
    Vec3,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_identity,
    quat_to_matrix,
    vec3,
)
from app.model.ranges import INT64_MAX, Range, ranged

PLANES = ("XY", "XZ", "YZ")
# Joint angles relative to rest (link RANGE and TWIST bounds, magnet stoppers): one turn.
ANGLE = Range(-math.pi, math.pi, label="angle")
# Ids of bones, boxes, links and connections are int64 (numpy arrays hold them); -1 = none.
ID = Range(0, INT64_MAX, label="id")
REFERENCE = Range(-1, INT64_MAX, label="id")
# Below this a bone has no direction: its frame, its influence region and a link's twist axis
# are undefined (``bone_frame`` falls back to +z there).
MIN_BONE_LENGTH = 1e-12


@dataclass(eq=False)
class Superquadric:
    """A bone's influence region (eq. 3.1, Barr's form): radii a1..a3 along the bone's local
    x (across), y (across) and z (along the bone) axes, shape exponents e and n
    (e = n = 1 is a plain ellipsoid), and an extra orientation relative to the bone frame."""

    radii: Vec3 = field(default_factory=lambda: vec3(1.0, 1.0, 1.0))  # each in SIZE
    # Barr's exponents: below 0.1 the powers 2/e of eq. 3.1 overflow for ordinary points;
    # above 4 the region is a spiky star that contains almost nothing.
    e: float = ranged(1.0, 0.1, 4.0)
    n: float = ranged(1.0, 0.1, 4.0)
    orientation: np.ndarray = field(default_factory=quat_identity)  # (w, x, y, z)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Superquadric)
            and np.array_equal(self.radii, other.radii)
            and self.e == other.e
            and self.n == other.n
            and np.array_equal(self.orientation, other.orientation)
        )


@dataclass(eq=False)
class Magnet:
    """The two motion stoppers of a hand-driven element (THESIS §6, fig. 6.12): the element's
    rotation about the hand's rotation point is bounded by ``lower``..``upper`` (radians,
    relative to rest); within ``reach`` of a stopper a repulsive push of ``strength`` opposes
    further motion, like equal magnetic poles."""

    lower: float = ranged(-math.radians(5.0), -math.pi, math.pi)
    upper: float = ranged(math.radians(45.0), -math.pi, math.pi)
    strength: float = ranged(0.5, 0.0, 100.0)
    reach: float = ranged(math.radians(10.0), 0.0, math.pi)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Magnet) and (
            self.lower,
            self.upper,
            self.strength,
            self.reach,
        ) == (other.lower, other.upper, other.strength, other.reach)


@dataclass(eq=False)
class Bone:
    """A skeleton bone: tail node and end node (THESIS §3.1.2), its influence superquadric
    centred at the bone's midpoint, the inner-layer points bound to it by "Cut"."""

    id: int
    tail: Vec3
    end: Vec3
    name: str = ""
    influence: Superquadric = field(default_factory=Superquadric)
    magnet: Magnet | None = None
    cutmark: bool = False
    related_link: int = -1
    bound_points: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.tail))

    @property
    def midpoint(self) -> Vec3:
        return (self.tail + self.end) * 0.5

    def frame(self) -> np.ndarray:
        """3x3 rotation whose columns are the bone's local x, y, z axes (z along the bone)
        composed with the influence region's own orientation."""
        return bone_frame(self.tail, self.end) @ quat_to_matrix(self.influence.orientation)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Bone)
            and self.id == other.id
            and self.name == other.name
            and np.array_equal(self.tail, other.tail)
            and np.array_equal(self.end, other.end)
            and self.influence == other.influence
            and self.magnet == other.magnet
            and self.cutmark == other.cutmark
            and self.related_link == other.related_link
            and np.array_equal(self.bound_points, other.bound_points)
        )


@dataclass(eq=False)
class Box:
    """An oriented bounding box over part of the hull (THESIS §3.1.1)."""

    id: int
    center: Vec3
    half_extents: Vec3
    name: str = ""
    orientation: np.ndarray = field(default_factory=quat_identity)  # (w, x, y, z)
    magnet: Magnet | None = None
    cutmark: bool = False
    related_link: int = -1
    bound_points: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Box)
            and self.id == other.id
            and self.name == other.name
            and np.array_equal(self.center, other.center)
            and np.array_equal(self.half_extents, other.half_extents)
            and np.array_equal(self.orientation, other.orientation)
            and self.magnet == other.magnet
            and self.cutmark == other.cutmark
            and self.related_link == other.related_link
            and np.array_equal(self.bound_points, other.bound_points)
        )


class LinkType(enum.Enum):
    ROTATION = "rotation"
    TRANSLATION = "translation"
    LOCK = "lock"


@dataclass(eq=False)
class Link:
    """A joint between two elements (THESIS §4, Link Options fig. 8.5).

    ``axes`` says which rotation axes (x, y, z) of the link's own frame are free (1-3 DOF);
    ``axis_orientation`` (a unit quaternion w, x, y, z) turns that frame away from the parent
    element's frame, so a hinge or ball joint may rotate about any direction the user chooses
    (identity: the parent's axes, as the thesis's files have them). ``ranges`` holds the
    valid angle interval per plane XY, XZ, YZ (the three fan-shaped bands) about those axes;
    a cone (axis in the link's frame + half angle) may replace the bands; ``stiffness`` is the
    CCD joint weight eps_i of eq. 5.21 (1 = moves freely, 0 = stiff); ``max_step`` bounds the
    change per solver step. ``keep_direction``: when the child is dragged as an effector (or
    held as a chain's fixed end) it keeps its direction as well as its node — an orientation
    goal (eqs. 5.6, 5.18-5.20).
    """

    id: int
    parent: int
    child: int
    pivot: Vec3
    kind: LinkType = LinkType.ROTATION
    axes: tuple[bool, bool, bool] = (True, True, True)
    ranges: dict[str, tuple[float, float]] = field(
        default_factory=lambda: {p: (-math.pi, math.pi) for p in PLANES}
    )
    cone_axis: Vec3 | None = None
    cone_half_angle: float = ranged(math.pi, 0.0, math.pi)
    twist_range: tuple[float, float] = (-math.pi, math.pi)  # each in ANGLE
    translation_range: tuple[float, float] = (0.0, 0.0)  # each in COORDINATE
    stiffness: float = ranged(1.0, 0.0, 1.0)
    end_effector: bool = False
    # a step of 0 never moves, a negative one walks CCD past the joint limits
    max_step: float = ranged(math.pi, 0.0, math.pi, low_open=True)
    link_matrix_id: int = ranged(-1, -1, INT64_MAX)
    # any rotation (a unit quaternion; the file may give any non-zero length, read normalised)
    axis_orientation: np.ndarray = field(default_factory=quat_identity)  # (w, x, y, z)
    keep_direction: bool = False

    @property
    def dof(self) -> int:
        if self.kind is LinkType.LOCK:
            return 0
        if self.kind is LinkType.TRANSLATION:
            return 1
        return sum(1 for a, p in zip(self.axes, ("YZ", "XZ", "XY"), strict=True)
                   if a and self.ranges[p][1] > self.ranges[p][0])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Link):
            return False
        same_cone = (self.cone_axis is None and other.cone_axis is None) or (
            self.cone_axis is not None
            and other.cone_axis is not None
            and np.array_equal(self.cone_axis, other.cone_axis)
        )
        return (
            same_cone
            and np.array_equal(self.pivot, other.pivot)
            and np.array_equal(self.axis_orientation, other.axis_orientation)
            and (self.id, self.parent, self.child, self.kind, self.axes, self.ranges,
                 self.cone_half_angle, self.twist_range, self.translation_range,
                 self.stiffness, self.end_effector, self.max_step, self.link_matrix_id,
                 self.keep_direction)
            == (other.id, other.parent, other.child, other.kind, other.axes, other.ranges,
                other.cone_half_angle, other.twist_range, other.translation_range,
                other.stiffness, other.end_effector, other.max_step, other.link_matrix_id,
                other.keep_direction)
        )


@dataclass
class Connection:
    """A chain or tree of links (THESIS §3.1.2): the root's children are links, elements are
    the leaves. ``root`` is the element the tree hangs from; ``fixed_ends`` lists the end
    elements that stay put while the rest moves; ``extern_control`` marks a connection driven
    from outside (glove / hand model)."""

    id: int
    links: list[int] = field(default_factory=list)
    root: int = -1
    name: str = ""
    fixed_ends: list[int] = field(default_factory=list)
    extern_control: bool = False
    conn_matrix_id: int = ranged(0, -1, INT64_MAX)


@dataclass
class Rig:
    """All substitute structures and connections of one puppet."""

    bones: dict[int, Bone] = field(default_factory=dict)
    boxes: dict[int, Box] = field(default_factory=dict)
    links: dict[int, Link] = field(default_factory=dict)
    connections: dict[int, Connection] = field(default_factory=dict)

    def element(self, element_id: int) -> Bone | Box:
        if element_id in self.bones:
            return self.bones[element_id]
        if element_id in self.boxes:
            return self.boxes[element_id]
        raise KeyError(f"no bone or box with id {element_id}")

    def has_element(self, element_id: int) -> bool:
        return element_id in self.bones or element_id in self.boxes

    def next_element_id(self) -> int:
        return max([*self.bones, *self.boxes], default=-1) + 1

    def next_link_id(self) -> int:
        return max(self.links, default=0) + 1

    def next_connection_id(self) -> int:
        return max(self.connections, default=0) + 1

    def connection_elements(self, connection_id: int) -> list[int]:
        """Element ids of a connection in tree order (root first, then breadth first)."""
        conn = self.connections[connection_id]
        children: dict[int, list[int]] = {}
        for link_id in conn.links:
            link = self.links[link_id]
            children.setdefault(link.parent, []).append(link.child)
        order, queue = [], [conn.root]
        while queue:
            element = queue.pop(0)
            if element in order:
                continue
            order.append(element)
            queue.extend(children.get(element, []))
        return order

    def connection_ends(self, connection_id: int) -> list[int]:
        """The root and every leaf element of a connection's tree."""
        conn = self.connections[connection_id]
        parents = {self.links[i].parent for i in conn.links}
        leaves = [self.links[i].child for i in conn.links if self.links[i].child not in parents]
        return [conn.root, *leaves]

    def validate(self) -> list[str]:
        """Human sentences for every dangling reference or broken tree; empty when sound.
        Each sentence starts with the subject it is about (``link N``, ``connection N`` or
        ``element N``), so a reader can point at the element's line."""
        problems = self._reference_problems()
        problems += self._link_problems()
        for conn in self.connections.values():
            problems += self._tree_problems(conn)
        problems += self._parent_problems()
        for bone in self.bones.values():
            if bone.length <= MIN_BONE_LENGTH:
                problems.append(f"element {bone.id} is a bone of zero length (its tail and "
                                "end nodes coincide), so it has no direction to turn about")
        return problems

    def _reference_problems(self) -> list[str]:
        problems: list[str] = []
        for link in self.links.values():
            for role, element in (("parent", link.parent), ("child", link.child)):
                if not self.has_element(element):
                    problems.append(f"link {link.id} names {role} element {element}, "
                                    "which does not exist")
        for conn in self.connections.values():
            for link_id in conn.links:
                if link_id not in self.links:
                    problems.append(f"connection {conn.id} names link {link_id}, "
                                    "which does not exist")
            if conn.links and not self.has_element(conn.root):
                problems.append(f"connection {conn.id} has root element {conn.root}, "
                                "which does not exist")
            for end in conn.fixed_ends:
                if not self.has_element(end):
                    problems.append(f"connection {conn.id} fixes element {end}, "
                                    "which does not exist")
        for element in [*self.bones.values(), *self.boxes.values()]:
            if element.related_link != -1 and element.related_link not in self.links:
                problems.append(f"element {element.id} names related link "
                                f"{element.related_link}, which does not exist")
        return problems

    def _link_problems(self) -> list[str]:
        problems: list[str] = []
        for link in self.links.values():
            if link.parent == link.child:
                problems.append(f"link {link.id} links element {link.child} to itself")
            for plane, (lo, hi) in link.ranges.items():
                if lo > hi:
                    problems.append(f"link {link.id} has an inverted {plane} range "
                                    f"{lo!r}..{hi!r} (its minimum is above its maximum)")
            for what, (lo, hi) in (("twist", link.twist_range),
                                   ("translation", link.translation_range)):
                if lo > hi:
                    problems.append(f"link {link.id} has an inverted {what} range "
                                    f"{lo!r}..{hi!r} (its minimum is above its maximum)")
            q = np.asarray(link.axis_orientation, dtype=np.float64)
            if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) < 1e-9:
                problems.append(f"link {link.id} has an axis orientation that is no rotation")
        return problems

    def _tree_problems(self, conn: Connection) -> list[str]:
        """A connection is a tree hanging from its root: every link must be reachable from
        the root through the connection's own links (kinematics walks it from there and
        silently leaves out whatever it cannot reach), and no element may be reached twice
        (a cycle)."""
        links = [self.links[i] for i in conn.links if i in self.links]
        if not links or not self.has_element(conn.root):
            return []
        problems: list[str] = []
        seen_ids: set[int] = set()
        for link in links:
            if link.id in seen_ids:
                problems.append(f"connection {conn.id} lists link {link.id} twice")
            seen_ids.add(link.id)
        children: dict[int, list[Link]] = {}
        for link in links:
            children.setdefault(link.parent, []).append(link)
        reached, used, queue = {conn.root}, set(), [conn.root]
        while queue:
            element = queue.pop(0)
            for link in children.get(element, []):
                used.add(link.id)
                if link.child == link.parent:
                    continue  # a link to itself is said by _link_problems
                if link.child in reached:
                    problems.append(f"connection {conn.id} has a cycle: link {link.id} leads "
                                    f"back to element {link.child}, which the chain already "
                                    "holds")
                    continue
                reached.add(link.child)
                queue.append(link.child)
        for link in links:
            if link.id not in used and link.id in seen_ids and link.parent != link.child:
                problems.append(f"connection {conn.id} cannot reach link {link.id} from its "
                                f"root element {conn.root}: the link's parent element "
                                f"{link.parent} is not in the chain")
                seen_ids.discard(link.id)
        return problems

    def _parent_problems(self) -> list[str]:
        """An element hangs from one parent: two links with the same child make a graph the
        solvers cannot pose."""
        parent_link: dict[int, int] = {}
        problems: list[str] = []
        for link_id in sorted(self.links):
            link = self.links[link_id]
            if link.parent == link.child:
                continue
            first = parent_link.setdefault(link.child, link_id)
            if first != link_id and self.links[first].parent != link.parent:
                problems.append(f"link {link_id} gives element {link.child} a second parent "
                                f"(element {link.parent}; link {first} already hangs it from "
                                f"element {self.links[first].parent}); an element hangs from "
                                "one parent only")
        return problems


def element_frame(rig: Rig, element_id: int) -> np.ndarray:
    """Rest frame (3x3, columns x, y, z) of a bone (``bone_frame``) or a box (its
    orientation): the frame a link hanging from it starts from."""
    if element_id in rig.boxes:
        return quat_to_matrix(rig.boxes[element_id].orientation)
    bone = rig.bones[element_id]
    return bone_frame(bone.tail, bone.end)


def link_frame(rig: Rig, link: Link) -> np.ndarray:
    """The link's own rest frame in puppet space: the parent element's frame turned by
    ``axis_orientation``. Its columns are the link's rotation axes x, y, z; the ranges and
    the cone axis are measured in it."""
    return element_frame(rig, link.parent) @ quat_to_matrix(link.axis_orientation)


def aimed_axis_orientation(rig: Rig, link: Link, axis: int, direction: Vec3) -> np.ndarray:
    """The ``axis_orientation`` that points the link's rotation axis ``axis`` (0 = x, 1 = y,
    2 = z) along ``direction`` (puppet space) by the smallest turn of its current frame (the
    other two axes turn along with it)."""
    frame = link_frame(rig, link)
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    turned = shortest_turn(frame[:, axis], d) @ frame
    return quat_from_matrix(element_frame(rig, link.parent).T @ turned)


def shortest_turn(a: Vec3, b: Vec3) -> np.ndarray:
    """3x3 rotation by the smallest angle taking unit vector a onto unit vector b."""
    axis = np.cross(a, b)
    s, c = float(np.linalg.norm(axis)), float(np.clip(a @ b, -1.0, 1.0))
    if s < 1e-12:
        if c > 0.0:
            return np.eye(3)
        p = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        return quat_to_matrix(quat_from_axis_angle(p, math.pi))
    return quat_to_matrix(quat_from_axis_angle(axis / s, math.atan2(s, c)))


def bone_frame(tail: Vec3, end: Vec3) -> np.ndarray:
    """Right-handed 3x3 frame with z along tail→end; x and y chosen stably across the bone."""
    z = end - tail
    length = float(np.linalg.norm(z))
    z = np.array([0.0, 0.0, 1.0]) if length < 1e-12 else z / length
    helper = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])
