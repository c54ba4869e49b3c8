"""Live out: the performance as VMC / OSC over UDP (python-osc), one bundle per frame, so other
tools (VSeeFace, Warudo, a VMC-capable game engine, TouchDesigner, Max) receive it.

Each bundle holds:

- VMC (the Virtual Motion Capture protocol, Unity's left-handed, Y-up frame: x is mirrored
  from the studio's right-handed frame, quaternions are x, y, z, w):
  ``/VMC/Ext/OK 1``, ``/VMC/Ext/T time``, ``/VMC/Ext/Root/Pos "root" p q`` (whole-puppet
  motion), ``/VMC/Ext/Bone/Pos NAME p q`` for every puppet part mapped to a humanoid bone
  (``humanoid`` = {part name: "Jaw", ...}; the names are Unity's HumanBodyBones, as VMC uses
  them: :data:`HUMANOID_BONES`), ``/VMC/Ext/Blend/Val NAME v`` per blend value then
  ``/VMC/Ext/Blend/Apply``. The mouth aperture goes out as the VRM blend shape "A".
  A bone's pose is local, as a humanoid receiver applies it: its rotation from rest relative
  to its parent part's (the puppet's for a chain's first part; the whole-puppet motion is
  Root/Pos), and its head's position in the parent's frame (the part's head when no rig
  geometry is given).
- the plain namespace for non-humanoid parts (studio frame, right-handed, w x y z):
  ``/puppet/part/NAME px py pz qw qx qy qz`` for every bone and box, ``/puppet/blend/NAME v``,
  ``/puppet/time t``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.udp_client import SimpleUDPClient
from scipy.spatial.transform import Rotation

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 39539  # the VMC performer port most receivers listen on
VRM_MOUTH = "A"
# Unity's HumanBodyBones (VMC's /VMC/Ext/Bone/Pos names), in Unity's order
HUMANOID_BONES = (
    "Hips", "LeftUpperLeg", "RightUpperLeg", "LeftLowerLeg", "RightLowerLeg", "LeftFoot",
    "RightFoot", "Spine", "Chest", "UpperChest", "Neck", "Head", "LeftShoulder",
    "RightShoulder", "LeftUpperArm", "RightUpperArm", "LeftLowerArm", "RightLowerArm",
    "LeftHand", "RightHand", "LeftToes", "RightToes", "LeftEye", "RightEye", "Jaw",
    *(f"{side}{finger}{joint}" for side in ("Left", "Right")
      for finger in ("Thumb", "Index", "Middle", "Ring", "Little")
      for joint in ("Proximal", "Intermediate", "Distal")))


def _message(address: str, *args) -> object:
    builder = OscMessageBuilder(address=address)
    for a in args:
        builder.add_arg(a)
    return builder.build()


def _pose(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position and (x, y, z, w) quaternion of a rigid 4x4."""
    m = np.asarray(matrix, dtype=np.float64)
    return m[:3, 3].copy(), Rotation.from_matrix(m[:3, :3]).as_quat()


def to_unity(position: np.ndarray, quat_xyzw: np.ndarray) -> tuple[list[float], list[float]]:
    """Right-handed Y-up → Unity's left-handed Y-up: mirror x (R' = S R S, S = diag(-1,1,1))."""
    x, y, z, w = (float(v) for v in quat_xyzw)
    return [-float(position[0]), float(position[1]), float(position[2])], [x, -y, -z, w]


def check_bone_map(humanoid: Mapping[str, str]) -> str | None:
    """None when ``humanoid`` (part name → bone) is usable, else the one-line problem: an
    unknown bone name, or one bone given to two parts."""
    seen: dict[str, str] = {}
    for part, bone in humanoid.items():
        if bone not in HUMANOID_BONES:
            return f"{bone!r} (for {part}) is not a humanoid bone name"
        if bone in seen:
            return f"{bone} is given to both {seen[bone]} and {part}"
        seen[bone] = part
    return None


def suggested_bone_map(part_names: Mapping[int, str] | list[str]) -> dict[str, str]:
    """A first map for a puppet nobody has mapped yet: the lower jaw — a part called jaw,
    else the lower lip's middle — drives "Jaw", a part called head drives "Head"."""
    names = list(part_names.values()) if isinstance(part_names, Mapping) else list(part_names)
    by_key = {n.lower().replace(" ", "_"): n for n in names}
    out: dict[str, str] = {}
    for bone, keys in (("Jaw", ("jaw", "lower_lip_middle")), ("Head", ("head",))):
        match = next((by_key[k] for k in keys if k in by_key), None)
        if match is not None:
            out[match] = bone
    return out


def rig_geometry(rig) -> tuple[dict[int, int], dict[int, np.ndarray]]:
    """(element → parent element, element → rest head) of ``rig``: the parent from the
    links (the first link naming a child wins, never closing a loop), the head a bone's tail
    or a box's centre."""
    parent: dict[int, int] = {}
    for link_id in sorted(rig.links):
        link = rig.links[link_id]
        if link.child in parent or link.parent == link.child:
            continue
        p = link.parent
        while p in parent and p != link.child:
            p = parent[p]
        if p != link.child:
            parent[int(link.child)] = int(link.parent)
    heads = {int(b): np.asarray(bone.tail, dtype=np.float64) for b, bone in rig.bones.items()}
    heads.update({int(b): np.asarray(box.center, dtype=np.float64)
                  for b, box in rig.boxes.items()})
    return parent, heads


class VmcSender:
    """``send_frame`` builds and sends one bundle; ``part_names`` maps element ids to names,
    ``parents`` / ``heads`` (:func:`rig_geometry`) make the humanoid bones' poses local."""

    def __init__(self, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT,
                 part_names: Mapping[int, str] | None = None,
                 humanoid: Mapping[str, str] | None = None, vmc: bool = True,
                 plain: bool = True, parents: Mapping[int, int] | None = None,
                 heads: Mapping[int, np.ndarray] | None = None) -> None:
        if not 0 < port < 65536:
            raise ValueError(f"port {port} is not a UDP port")
        problem = check_bone_map(humanoid or {})
        if problem is not None:
            raise ValueError(problem)
        self.client = SimpleUDPClient(host, port)
        self.part_names = dict(part_names or {})
        self.humanoid = dict(humanoid or {})
        self.parents = dict(parents or {})
        self.heads = dict(heads or {})
        self.vmc, self.plain = vmc, plain
        self.sent = 0

    def _bone_poses(self, element_ids: list[int], transforms: np.ndarray):
        """(bone, local position, local xyzw quaternion) of every mapped part."""
        index = {e: i for i, e in enumerate(element_ids)}

        def posed(e: int) -> tuple[np.ndarray, np.ndarray]:
            T = transforms[index[e]]
            head = self.heads.get(e, np.zeros(3))
            return T[:3, :3], T[:3, :3] @ head + T[:3, 3]

        out = []
        for e in element_ids:
            bone = self.humanoid.get(self.part_names.get(e, f"part{e}"))
            if not bone:
                continue
            rot, pos = posed(e)
            p = self.parents.get(e)
            if p is not None and p in index:
                p_rot, p_pos = posed(p)
                rot, pos = p_rot.T @ rot, p_rot.T @ (pos - p_pos)
            out.append((bone, pos, Rotation.from_matrix(rot).as_quat()))
        return out

    def bundle(self, t: float, element_ids: np.ndarray, transforms: np.ndarray,
               puppet_transform: np.ndarray, blends: Mapping[str, float]):
        """The OSC bundle of one frame (see the module docstring for its messages)."""
        b = OscBundleBuilder(IMMEDIATELY)
        world = np.asarray(puppet_transform, dtype=np.float64)
        parts = []
        for eid, T in zip(np.asarray(element_ids).tolist(), np.asarray(transforms), strict=True):
            name = self.part_names.get(int(eid), f"part{int(eid)}")
            parts.append((name, *_pose(world @ T)))
        if self.vmc:
            b.add_content(_message("/VMC/Ext/OK", 1))
            b.add_content(_message("/VMC/Ext/T", float(t)))
            p, q = to_unity(*_pose(world))
            b.add_content(_message("/VMC/Ext/Root/Pos", "root", *p, *q))
            ids = [int(e) for e in np.asarray(element_ids).tolist()]
            for bone, pos, quat in self._bone_poses(ids, np.asarray(transforms, np.float64)):
                p, q = to_unity(pos, quat)
                b.add_content(_message("/VMC/Ext/Bone/Pos", bone, *p, *q))
            for name, value in blends.items():
                key = VRM_MOUTH if name == "mouth" else name
                b.add_content(_message("/VMC/Ext/Blend/Val", key, float(value)))
            b.add_content(_message("/VMC/Ext/Blend/Apply"))
        if self.plain:
            b.add_content(_message("/puppet/time", float(t)))
            for name, pos, (x, y, z, w) in parts:
                b.add_content(_message(f"/puppet/part/{name}", *(float(v) for v in pos),
                                       float(w), float(x), float(y), float(z)))
            for name, value in blends.items():
                b.add_content(_message(f"/puppet/blend/{name}", float(value)))
        return b.build()

    def send_frame(self, t: float, element_ids: np.ndarray, transforms: np.ndarray,
                   puppet_transform: np.ndarray | None = None,
                   blends: Mapping[str, float] | None = None) -> None:
        world = np.eye(4) if puppet_transform is None else puppet_transform
        self.client.send(self.bundle(t, element_ids, transforms, world, blends or {}))
        self.sent += 1

    def send_snapshot(self, snap) -> None:
        """One Performance FrameSnapshot: parts, puppet motion, mouth and finger openness."""
        names = ("thumb", "index", "middle", "ring", "pinky")
        blends = {"mouth": min(1.0, max(0.0, snap.aperture))}
        blends.update({n: min(1.0, max(0.0, u)) for n, u in zip(names, snap.openness,
                                                                strict=True)})
        self.send_frame(snap.t, snap.element_ids, snap.element_transforms,
                        snap.puppet_transform, blends)

    def close(self) -> None:
        sock = getattr(self.client, "_sock", None)
        if sock is not None:
            sock.close()


def part_names_for(rig) -> dict[int, str]:
    """OSC-safe unique names for every bone and box (spaces become ``_``)."""
    from app.model.part_names import bvh_names, element_names

    ids = sorted([*rig.bones, *rig.boxes])
    return dict(zip(ids, bvh_names(element_names(rig, ids)), strict=True))
