"""The mouth-puppet assistant: from two mouth corners (and, if wanted, the hinge) picked in the
front view to a complete hand-in-the-puppet rig (THESIS §6.2.2) as one undoable edit.

What it proposes, for any hull with a mouth:

* **The split.** The mouth plane holds the line through the two corners and the viewing
  direction; it is set at the middle of the widest gap between inner-layer points just above
  and just below the corners' height, so no lip point lands on the wrong jaw. Everything above
  it is the upper jaw (a hand puppet's head moves with the four fingers); below it, down to
  about a third of the mouth's width (or the chin, if that is nearer), the lower jaw; the rest
  (a sleeve, a body) stays where it is.
* **Jaw chains.** Three bones across each jaw (left, middle, right; the nodes at the corners
  and the thirds of the mouth), at the mesh's depth (the middle of a ray's entry and exit
  through the hull), hung as a tree from the middle bone by two rotation links that let the
  lip curl (about the forward axis) and bow (about the vertical), as the bundled frog's are.
* **Influence regions** (eq. 3.1). Each region is turned (its ``orientation``) so its local z
  is the vertical: with a small ``n`` the region is a sharp slab between the mouth plane and
  the jaw's far edge, and with ``e`` = 1 a generous ellipse across and along the mouth, so
  "Cut" binds exactly one jaw's points to each chain — also when the artist presses Cut
  again later.
* **Motion stoppers / magnets** (fig. 6.12): the upper jaw opens up to 40° and presses 3° past
  rest, the lower opens 30° and presses 3°, signed for the hand's knuckle line.
* **Finger connections**: four fingers (index..pinky from the puppet's left) across the upper
  lip, the thumb under the middle of the lower lip; both jaw connections glove-driven
  (EXTERNCONTROL); the fingertips inside the lips and the hand's rotation point (the wrist) at
  the hinge, with a curve per finger from the wrist to its tip.

:func:`propose_mouth` computes the proposal without touching the document;
:meth:`MouthProposal.edit` is the one :class:`~app.model.edits.CompoundEdit` that adds it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import trimesh

from app.model.edits import AddItem, CompoundEdit, Edit, SetAttribute
from app.model.events import Topic
from app.model.geometry import Vec3, quat_from_matrix
from app.model.hand import FingerObject, HandModel
from app.model.puppet import Puppet
from app.model.rig import Bone, Connection, Link, LinkType, Magnet, Rig, Superquadric, bone_frame
from app.model.skin_parameters import SKIN_PRESETS
from app.solver.cut import region_depths

# The hand's knuckle line: the jaws hinge about it (hand_in_puppet.LATERAL_AXIS; the model
# does not import the control layer, a test checks the two agree).
KNUCKLE_AXIS = (1.0, 0.0, 0.0)
FRONT = (0.0, 0.0, 1.0)  # the front view looks down -Z: +Z points at the viewer
# magnet stoppers: the frog's are 40° / 30°, but its small lip regions lose about a fifth of
# that in the skin; the assistant's jaws move whole, so 4/5 of the frog's stoppers open the
# re-rigged frog as wide as the hand-made one (and press 3° as it does)
UPPER_OPEN_DEG, LOWER_OPEN_DEG, PRESS_DEG = 32.0, 24.0, 3.0
MAGNET_STRENGTH = 0.5
UPPER_REACH_DEG, LOWER_REACH_DEG = 10.0, 8.0
LOWER_JAW_FRACTION = 0.3  # lower jaw depth below the mouth, as a fraction of its width
CHIN_FRACTION = 0.45  # ... unless the hull ends within this fraction: then down to the chin
FINGER_SPREAD = (0.31, 0.10, -0.10, -0.31)  # index..pinky across the upper lip (× width)
LIP_FRACTION = 0.15  # fingertips sit this far (× width) above / below the mouth plane ...
TIP_DEPTH_FRACTION = 0.12  # ... and this far (× width) inside the lip's front surface
HINGE_BACK, HINGE_DOWN = 0.7, 0.3  # default hinge: behind and below the mouth (× width)
SLAB_N = 0.1  # region exponent along the vertical: a sharp slab (2/n = 20)
SLAB_E = 1.0  # ... an ellipse across and along the mouth
GENEROUS = 1.6  # region radii across / along the mouth: this times the farthest jaw point
CURL_DEG, BOW_DEG = 25.0, 10.0  # lip links: about the forward axis, about the vertical
LIP_STIFFNESS = 0.6
LIP_MAX_STEP_DEG = 15.0
LOCKED = (0.0, 0.0)
# the skin material a mouth rig gets (see MouthProposal.edit)
STIFF_FOAM = next(preset for preset in SKIN_PRESETS if preset.name == "Stiff foam")
_AXIS_PLANE = ("YZ", "XZ", "XY")  # rotation about local x moves points in the YZ plane, ...


class MouthAssistantError(ValueError):
    """The picks cannot make a mouth; ``str()`` is one sentence for the status bar."""


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else v


@dataclass(eq=False)
class MouthProposal:
    """What the assistant would add: new bones (cut), links, connections, the hand model and
    the finger objects; ``upper_points`` / ``lower_points`` are the inner-layer points each
    jaw binds; ``notes`` are sentences worth showing (e.g. a tilted mouth)."""

    bones: list[Bone]
    links: list[Link]
    connections: list[Connection]
    hand: HandModel
    fingers: list[FingerObject]
    upper_points: np.ndarray
    lower_points: np.ndarray
    split_height: float  # the mouth plane, along ``up`` from the corners' midpoint
    frame: np.ndarray  # 3x3 columns: lateral, up, front
    mouth_center: Vec3
    hinge: Vec3
    notes: list[str] = field(default_factory=list)

    @property
    def upper_connection(self) -> Connection:
        return self.connections[0]

    @property
    def lower_connection(self) -> Connection:
        return self.connections[1]

    def summary(self) -> str:
        """One line for the status bar / the assistant's panel."""
        return (f"upper jaw: {len(self.upper_points)} points on 3 bones, lower jaw: "
                f"{len(self.lower_points)} points on 3 bones; four fingers on the upper lip, "
                "the thumb on the lower")

    def edit(self, puppet: Puppet) -> Edit:
        """The whole rig as one undo step."""
        edits: list[Edit] = [AddItem("bones", b) for b in self.bones]
        edits += [AddItem("links", link) for link in self.links]
        edits += [AddItem("connections", c) for c in self.connections]
        edits.append(SetAttribute(puppet, "hand", self.hand, topic=Topic.HAND,
                                  text="Place the hand model"))
        edits.append(SetAttribute(puppet, "fingers", self.fingers, topic=Topic.FINGERS,
                                  text="Connect the fingers"))
        # a hand-driven mouth on the softer default attachment lags its jaws, and the hull's
        # edge springs buckle at the creases into folds (Suzanne under talk: 95 crossing
        # triangle pairs against 86 at rest, 86 with Stiff foam; issue 13)
        skin = STIFF_FOAM.applied(puppet.skin)
        if skin != puppet.skin:
            edits.append(SetAttribute(puppet, "skin", skin, topic=Topic.SKIN,
                                      text="Skin material: Stiff foam"))
        return CompoundEdit(edits, text="Mouth puppet assistant")


def _hits_along(mesh: trimesh.Trimesh, origin: np.ndarray, direction: np.ndarray
                ) -> np.ndarray:
    """Distances along ``direction`` from ``origin`` of every hull crossing, sorted."""
    locations, _, _ = mesh.ray.intersects_location(origin[None], direction[None],
                                                    multiple_hits=True)
    if len(locations) == 0:
        return np.zeros(0)
    return np.sort((locations - origin) @ direction)


def _entry_exit(mesh: trimesh.Trimesh, point: np.ndarray, front: np.ndarray, far: float
                ) -> tuple[float, float] | None:
    """Where a ray from in front of ``point`` going back (-front) enters and leaves the hull,
    as front coordinates relative to ``point`` (entry > exit); None when it misses."""
    origin = point + front * far
    d = _hits_along(mesh, origin, -front)
    if len(d) == 0:
        return None
    entry = far - d[0]
    leave = far - d[1] if len(d) > 1 else entry
    return float(entry), float(leave)


def _split_height(heights: np.ndarray, near: np.ndarray, width: float) -> float:
    """The mouth plane's height: the middle of the widest gap between the heights of the inner
    points near the mouth, looked for within a sixth of the mouth's width of the corners."""
    window = width / 6.0
    h = np.sort(heights[near & (np.abs(heights) < window)])
    if len(h) < 2:
        return 0.0
    h = np.concatenate([[-window], h, [window]])
    gaps = np.diff(h)
    # prefer gaps near the corners' height: a gap counts less the farther it lies
    middle = 0.5 * (h[:-1] + h[1:])
    score = gaps / (1.0 + np.abs(middle) / window)
    best = int(np.argmax(score))
    return float(middle[best])


def _rotation_link(rig: Rig, link_id: int, parent: Bone, child: Bone,
                   limits: dict[tuple[float, float, float], tuple[float, float]]) -> Link:
    """A rotation link at the child's tail: free about the given world axes (degrees), every
    other plane locked; the axes are named in the parent's bone frame."""
    frame = bone_frame(parent.tail, parent.end)
    axes = [False, False, False]
    ranges = {plane: LOCKED for plane in _AXIS_PLANE}
    for world, (lo, hi) in limits.items():
        i = int(np.argmax(np.abs(frame.T @ np.asarray(world, dtype=np.float64))))
        axes[i] = True
        ranges[_AXIS_PLANE[i]] = (math.radians(lo), math.radians(hi))
    link = Link(id=link_id, parent=parent.id, child=child.id, pivot=child.tail.copy(),
                kind=LinkType.ROTATION, axes=tuple(axes), ranges=ranges,
                stiffness=LIP_STIFFNESS, max_step=math.radians(LIP_MAX_STEP_DEG))
    child.related_link = link_id
    return link


def propose_mouth(puppet: Puppet, left: Vec3, right: Vec3, hinge: Vec3 | None = None,
                  front: Vec3 = FRONT, knuckle_axis: Vec3 = KNUCKLE_AXIS) -> MouthProposal:
    """The rig for the mouth whose corners are ``left`` and ``right`` (3D points on the hull,
    as ray casts in the front view give them, either order), optionally hinged at ``hinge``
    (default: behind the mouth, half-way through the hull). ``front`` points from the puppet
    toward the front-view camera. Raises :class:`MouthAssistantError`."""
    if puppet.hull is None or puppet.inner_layer is None:
        raise MouthAssistantError("open a mesh first: the assistant rigs a hull and its inner "
                                  "layer")
    verts = np.asarray(puppet.hull.vertices, dtype=np.float64)
    points = np.asarray(puppet.inner_layer.points, dtype=np.float64)
    f = _unit(front)
    k = _unit(knuckle_axis)
    a_raw = np.asarray(right, np.float64) - np.asarray(left, np.float64)
    a_raw = a_raw - f * (a_raw @ f)
    width = float(np.linalg.norm(a_raw))
    size = float(np.linalg.norm(np.ptp(verts, axis=0)))
    if width < 1e-3 * size:
        raise MouthAssistantError("the two mouth corners are the same point: click the left "
                                  "and the right corner of the mouth")
    a = _unit(a_raw)
    if a @ k < 0:  # "left" is the puppet's left, on the knuckle line's positive side
        a = -a
    notes: list[str] = []
    tilt = math.degrees(math.acos(min(1.0, abs(float(a @ k)))))
    if tilt > 15.0:
        notes.append(f"the mouth is tilted {tilt:.0f}° from the hand's knuckle line: the jaws "
                     "still hinge about the knuckles, so they open a little askew")
    up = _unit(np.cross(f, a))
    frame = np.column_stack([a, up, f])
    centre = 0.5 * (np.asarray(left, np.float64) + np.asarray(right, np.float64))
    local_p = (points - centre) @ frame  # (lateral, height, front)
    local_v = (verts - centre) @ frame
    # the lips' front: the hull's foremost vertex around the mouth (a click on an open mouth
    # hits the back of the slit, so the corners' own depth says nothing)
    around = (np.abs(local_v[:, 0]) < 0.5 * width) & (np.abs(local_v[:, 1]) < width / 6.0)
    front_at = float(local_v[around, 2].max()) if around.any() else float(local_v[:, 2].max())
    # inner points of the lips: near the mouth across, and not deeper than half its width
    # (behind the mouth the head is whole and its points fill every height)
    near_mouth = (np.abs(local_p[:, 0]) < 0.5 * width) & (local_p[:, 2] > front_at - 0.5 * width)
    split = _split_height(local_p[:, 1], near_mouth, width)
    top = float(local_v[:, 1].max())
    bottom = float(local_v[:, 1].min())
    if top <= split or bottom >= split:
        raise MouthAssistantError("the corners are not on the mouth: the hull has no jaw above "
                                  "and below them")
    below = split - bottom
    lower_depth = below * 1.02 if below <= CHIN_FRACTION * width else LOWER_JAW_FRACTION * width
    upper_top = split + (top - split) * 1.02
    lower_bottom = split - lower_depth
    heights = local_p[:, 1]
    upper_mask = heights > split
    lower_mask = (heights < split) & (heights > lower_bottom)
    if not upper_mask.any() or not lower_mask.any():
        raise MouthAssistantError("no inner points on one side of the mouth: pick the corners "
                                  "where the lips meet")

    mesh = trimesh.Trimesh(vertices=verts, faces=np.asarray(puppet.hull.faces), process=False)
    far = 2.0 * size + float(np.abs(local_v[:, 2]).max())

    def depth_at(lateral: float, height: float, mask: np.ndarray) -> float:
        """The mesh's depth at a front-view position: the middle of entry and exit."""
        p = centre + a * lateral + up * height
        hit = _entry_exit(mesh, p, f, far)
        if hit is None:  # outside the silhouette: the nearest jaw point's depth
            d = np.hypot(local_p[mask, 0] - lateral, local_p[mask, 1] - height)
            return float(local_p[mask][int(np.argmin(d)), 2])
        return 0.5 * (hit[0] + hit[1])

    def to_world(lateral: float, height: float, depth: float) -> np.ndarray:
        return centre + a * lateral + up * height + f * depth

    rig = puppet.rig
    first = rig.next_element_id()
    first_link = rig.next_link_id()
    first_conn = rig.next_connection_id()
    taken = np.zeros(len(points), dtype=bool)
    for bone in rig.bones.values():
        taken[bone.bound_points] = True
    for box in rig.boxes.values():
        taken[box.bound_points] = True

    if hinge is None:
        # where the wrist of a hand inside would be (the thesis's rotation point): behind the
        # lips by most of the mouth's width and a little below them, as the frog's sits; a
        # lever that long keeps the fingertips' eq. 6.1 falloff wider than the lips are thick
        back_at = float(local_v[:, 2].min())
        depth = max(front_at - HINGE_BACK * width, 0.5 * (front_at + back_at))
        hinge_point = to_world(0.0, split - min(HINGE_DOWN * width, lower_depth), depth)
    else:
        hinge_point = np.asarray(hinge, dtype=np.float64).copy()
    # which sign of rotation about the knuckle line lifts the front of the mouth
    lever = to_world(0.0, split, front_at) - hinge_point  # hinge → the lips' front
    lifts = float(np.cross(k, lever) @ up)
    opens_up = 1.0 if lifts >= 0 else -1.0
    if abs(lifts) < 1e-9 * size:
        opens_up = -1.0 if f @ np.cross(k, up) < 0 else 1.0

    bones: list[Bone] = []
    links: list[Link] = []
    conns: list[Connection] = []
    thirds = (0.5 * width, width / 6.0, -width / 6.0, -0.5 * width)
    jaws = (("upper jaw", split, upper_top, upper_mask, opens_up, UPPER_OPEN_DEG,
             UPPER_REACH_DEG),
            ("lower jaw", lower_bottom, split, lower_mask, -opens_up, LOWER_OPEN_DEG,
             LOWER_REACH_DEG))
    bound_sets: list[np.ndarray] = []
    for j, (name, low, high, mask, sign, open_deg, reach_deg) in enumerate(jaws):
        mid_h = 0.5 * (low + high)
        half_h = 0.5 * (high - low)
        hinge_depth = float((hinge_point - centre) @ f)
        # the lower jaw ends at the hinge: a part of it behind the hinge would swing up into
        # the upper jaw's back as the mouth opens; its region reaches from the hinge to past
        # the lips' front, its bones a third of the way in from the front
        behind = j == 1 and hinge_depth < front_at
        if behind:
            span = front_at - hinge_depth
            nodes = [to_world(x, mid_h, front_at - span / 3.0) for x in thirds]
        else:
            nodes = [to_world(x, mid_h, depth_at(x, mid_h, mask)) for x in thirds]
        specs = [("left", nodes[1], nodes[0]), ("middle", nodes[1], nodes[2]),
                 ("right", nodes[2], nodes[3])]
        jaw_local = local_p[mask]
        ids = []
        for i, (side, tail, end) in enumerate(specs):
            bid = first + 3 * j + i
            mid = 0.5 * (tail + end)
            mid_local = (mid - centre) @ frame
            across = GENEROUS * float(np.abs(jaw_local[:, 0] - mid_local[0]).max())
            along = (2.0 * span / 3.0 if behind else
                     GENEROUS * float(np.abs(jaw_local[:, 2] - mid_local[2]).max()))
            # region axes: x across the mouth, y front-back, z vertical (the sharp slab)
            world_axes = np.column_stack([a, np.cross(up, a), up])
            orientation = quat_from_matrix(bone_frame(tail, end).T @ world_axes)
            magnet = (Magnet(lower=-math.radians(PRESS_DEG), upper=math.radians(open_deg),
                             strength=MAGNET_STRENGTH, reach=math.radians(reach_deg))
                      if sign > 0 else
                      Magnet(lower=-math.radians(open_deg), upper=math.radians(PRESS_DEG),
                             strength=MAGNET_STRENGTH, reach=math.radians(reach_deg)))
            bones.append(Bone(
                id=bid, tail=tail, end=end, name=f"{name} {side}",
                influence=Superquadric(radii=np.array([max(across, 1e-6), max(along, 1e-6),
                                                       half_h]),
                                       e=SLAB_E, n=SLAB_N, orientation=orientation),
                magnet=magnet))
            ids.append(bid)
        jaw = bones[-3:]
        limits = {tuple(f): (-CURL_DEG, CURL_DEG), tuple(up): (-BOW_DEG, BOW_DEG)}
        link_a = _rotation_link(rig, first_link + 2 * j, jaw[1], jaw[0], limits)
        link_b = _rotation_link(rig, first_link + 2 * j + 1, jaw[1], jaw[2], limits)
        links += [link_a, link_b]
        conns.append(Connection(id=first_conn + j, links=[link_a.id, link_b.id], root=jaw[1].id,
                                name=name, extern_control=True,
                                conn_matrix_id=len(rig.connections) + j))
        # "Cut" on these three bones: each point to the region it lies deepest in
        r = region_depths(points, jaw)  # exactly as Cut compares them
        deepest = np.argmin(r, axis=0)
        inside = (r.min(axis=0) < 1.0) & ~taken
        for row, b in enumerate(jaw):
            b.bound_points = np.flatnonzero(inside & (deepest == row)).astype(np.int64)
            b.cutmark = True
        bound_sets.append(np.flatnonzero(inside))
    clash = np.intersect1d(bound_sets[0], bound_sets[1])
    for b in bones[3:]:  # a point the slabs share (exactly on the plane) stays upper
        b.bound_points = np.setdiff1d(b.bound_points, clash)
    upper_points, lower_points = bound_sets[0], np.setdiff1d(bound_sets[1], clash)
    missed = int(np.count_nonzero(taken & (upper_mask | lower_mask)))
    if missed > 0:
        notes.append(f"{missed} jaw points are bound elsewhere already and stay with their "
                     "bones")

    # fingertips: the thumb under the lower lip's middle, index..pinky across the upper lip
    lip = LIP_FRACTION * width
    lower_lip = max(split - lip, split - 0.5 * lower_depth)
    tips = []
    for finger, lateral in enumerate((0.0, *FINGER_SPREAD)):
        height = lower_lip if finger == 0 else split + lip
        hit = _entry_exit(mesh, to_world(lateral * width, height, 0.0), f, far)
        if hit is None:
            depth = float(np.median(local_p[:, 2]))
        else:
            thickness = hit[0] - hit[1]
            depth = hit[0] - min(TIP_DEPTH_FRACTION * width, 0.4 * thickness)
        tips.append(to_world(lateral * width, height, depth))
    tips_arr = np.array(tips)
    curves = []
    hinge_local = (hinge_point - centre) @ frame
    for tip in tips_arr:  # from the wrist up through the knuckles, then forward to the tip
        t_local = (tip - centre) @ frame
        knuckle_local = hinge_local + np.array([0.6 * t_local[0],
                                                0.55 * (t_local[1] - hinge_local[1]),
                                                0.08 * width])
        knuckle = centre + frame @ knuckle_local
        curves.append(np.array([hinge_point, knuckle,
                                0.5 * (knuckle + tip) + up * (0.03 * width), tip]))
    hand = HandModel(rotation_point=hinge_point.copy(), fingertips=tips_arr, curves=curves)
    tip_bones = (bones[4], bones[0], bones[1], bones[1], bones[2])
    fingers = []
    for finger, bone in enumerate(tip_bones):
        conn = conns[1] if finger == 0 else conns[0]
        touching = [link for link in links if link.id in conn.links
                    and bone.id in (link.parent, link.child)]
        nearest = min(touching, key=lambda link: float(np.linalg.norm(link.pivot -
                                                                        tips_arr[finger])))
        fingers.append(FingerObject(finger=finger, related_link=nearest.id,
                                    related_conn=conn.id, active=True))
    return MouthProposal(bones=bones, links=links, connections=conns, hand=hand,
                         fingers=fingers, upper_points=upper_points, lower_points=lower_points,
                         split_height=split, frame=frame, mouth_center=centre,
                         hinge=hinge_point, notes=notes)
