"""BVH export of a baked take: the rig's chains as a Biovision hierarchy.

- ROOT ``puppet`` carries the whole-puppet motion (6 channels).
- Every bone and box is a JOINT named like the element; its parent follows the connection's
  links, and its OFFSET is the rig's real rest-pose bone vector: its head (a bone's tail, a
  box's centre; a link's child sits at the link's pivot) minus its parent's head — for the
  first joint of a chain, minus the puppet's origin. End Sites reach to a bone's end.
- A link's child has 3 rotation channels: its position follows from the parent exactly,
  because the child turns about that pivot. The first element of each connection, and a
  child on a translation link, also moves, so it has 6 channels; its position channels hold
  its whole position in the parent's frame (the common reading, Blender's and bvhio's: they
  replace the OFFSET, which they equal at rest, so a reader using only the root's
  positions still gets the rest skeleton).
- Rotations are ``Zrotation Xrotation Yrotation`` in degrees (R = Rz · Rx · Ry), rest
  orientation identity, units of the puppet file; ``Frame Time`` is 1 / fps.

Written atomically.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from app.model.io.atomic import atomic_write_bytes
from app.model.part_names import bvh_names, element_names
from app.model.puppet import Puppet
from app.model.rig import LinkType, Rig
from app.takes.bake import Bake, Progress, check_cancel
from app.takes.export_glb import element_parents, element_rest_frames

ROTATION_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")


@dataclass
class BvhJoint:
    name: str
    element: int  # element id; -1 for the puppet root
    parent: int  # index into the joint list, -1 for the root
    head: np.ndarray  # rest position in the puppet frame
    positions: bool  # 6 channels (True) or 3
    end: np.ndarray | None = None  # End Site (rest position) for leaves

    def rest_offset(self, joints: list[BvhJoint]) -> np.ndarray:
        """The OFFSET: the rest-pose vector from the parent's head to this joint's head."""
        if self.parent < 0:
            return np.zeros(3)
        return self.head - joints[self.parent].head


def bvh_joints(rig: Rig, ids: list[int]) -> list[BvhJoint]:
    """The joint list in depth-first (file) order."""
    rest = element_rest_frames(rig, ids)
    parent_of = element_parents(rig, ids)
    names = bvh_names(element_names(rig, ids))
    pivot: dict[int, tuple[np.ndarray, bool]] = {}
    for link in rig.links.values():
        if parent_of.get(link.child) == link.parent and link.child not in pivot:
            pivot[link.child] = (np.asarray(link.pivot, dtype=np.float64),
                                 link.kind is LinkType.TRANSLATION)
    joints = [BvhJoint("puppet", -1, -1, np.zeros(3), True)]

    def visit(e: int, parent: int) -> None:
        eid = ids[e]
        if eid in pivot:
            head, slides = pivot[eid]
        else:
            head, slides = rest[e, :3, 3], True
        end = None
        if eid in rig.bones:
            end = np.asarray(rig.bones[eid].end, dtype=np.float64)
        joints.append(BvhJoint(names[e], eid, parent, head, slides or eid not in pivot, end))
        me = len(joints) - 1
        for c, cid in enumerate(ids):
            if parent_of[cid] == eid:
                visit(c, me)

    for e, eid in enumerate(ids):
        if parent_of[eid] < 0:
            visit(e, 0)
    return joints


def bvh_motion(bake: Bake, joints: list[BvhJoint]) -> np.ndarray:
    """(F, channels) motion values in the order the hierarchy declares them."""
    index = {int(e): i for i, e in enumerate(bake.element_ids)}
    frames = bake.frame_count
    world_r = np.zeros((frames, len(joints), 3, 3))
    world_p = np.zeros((frames, len(joints), 3))
    world_r[:, 0], world_p[:, 0] = bake.model[:, :3, :3], bake.model[:, :3, 3]
    columns = []
    for j, joint in enumerate(joints):
        if j == 0:
            rot, pos = world_r[:, 0], world_p[:, 0]
        else:
            T = bake.transforms[:, index[joint.element]]
            # puppet-frame pose of the joint, then under the model transform
            r_local_puppet = T[:, :3, :3]
            p_puppet = np.einsum("fij,j->fi", r_local_puppet, joint.head) + T[:, :3, 3]
            world_r[:, j] = np.einsum("fij,fjk->fik", world_r[:, 0], r_local_puppet)
            world_p[:, j] = np.einsum("fij,fj->fi", world_r[:, 0], p_puppet) + world_p[:, 0]
            pr, pp = world_r[:, joint.parent], world_p[:, joint.parent]
            rot = np.einsum("fji,fjk->fik", pr, world_r[:, j])
            pos = np.einsum("fji,fj->fi", pr, world_p[:, j] - pp)
        if joint.positions:
            columns.append(pos)
        columns.append(Rotation.from_matrix(rot).as_euler("ZXY", degrees=True))
    return np.concatenate(columns, axis=1)


def _fmt(v: float) -> str:
    text = f"{v:.6f}"
    return "0.000000" if text == "-0.000000" else text


def bvh_text(bake: Bake, joints: list[BvhJoint], progress: Progress | None = None) -> str:
    lines: list[str] = ["HIERARCHY"]
    children: dict[int, list[int]] = {}
    for j, joint in enumerate(joints):
        children.setdefault(joint.parent, []).append(j)

    def write(j: int, depth: int) -> None:
        joint = joints[j]
        pad = "  " * depth
        offset = joint.rest_offset(joints)
        lines.append(f"{pad}{'ROOT' if j == 0 else 'JOINT'} {joint.name}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}  OFFSET {' '.join(_fmt(v) for v in offset)}")
        chans = (POSITION_CHANNELS if joint.positions else ()) + ROTATION_CHANNELS
        lines.append(f"{pad}  CHANNELS {len(chans)} {' '.join(chans)}")
        kids = children.get(j, [])
        for c in kids:
            write(c, depth + 1)
        if not kids:
            tip = joint.end - joint.head if joint.end is not None else np.array([0.0, 0.0, 0.01])
            lines.append(f"{pad}  End Site")
            lines.append(f"{pad}  {{")
            lines.append(f"{pad}    OFFSET {' '.join(_fmt(v) for v in tip)}")
            lines.append(f"{pad}  }}")
        lines.append(f"{pad}}}")

    write(0, 0)
    motion = bvh_motion(bake, joints)
    lines += ["MOTION", f"Frames: {bake.frame_count}", f"Frame Time: {1.0 / bake.fps:.8f}"]
    for f, row in enumerate(motion):
        lines.append(" ".join(_fmt(v) for v in row))
        if f % 64 == 0:
            check_cancel(progress, f + 1, len(motion))
    return "\n".join(lines) + "\n"


def export_bvh(path: str | Path, puppet: Puppet, bake: Bake,
               progress: Progress | None = None) -> Path:
    """Write the rig's motion in ``bake`` to ``path`` (.bvh). Raises ValueError when the rig
    has no bones or boxes; Cancelled when ``progress`` returns True (nothing written)."""
    ids = [int(e) for e in bake.element_ids]
    if not ids:
        raise ValueError("the puppet's rig has no bones or boxes to write as BVH joints")
    text = bvh_text(bake, bvh_joints(puppet.rig, ids), progress)
    check_cancel(progress, bake.frame_count, bake.frame_count)
    return atomic_write_bytes(path, text.encode("ascii", "replace"), keep_backup=False)
