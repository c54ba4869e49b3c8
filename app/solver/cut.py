""""Cut": bind the inner-layer points inside each bone's influence region to that bone
(THESIS §3, §8). The inside test itself is the solver's eq. 3.1 kernel; this module applies it
to the document's bones."""

from __future__ import annotations

import numpy as np

from app.model.rig import Bone, Rig
from app.solver.influence import superquadric_r


def bone_influence_r(points: np.ndarray, bone: Bone) -> np.ndarray:
    """Inside-outside value r of eq. 3.1 for every point against ``bone``'s influence
    superquadric (r < 1 inside), in the bone's local frame with origin at its midpoint."""
    local = (np.asarray(points, dtype=np.float64) - bone.midpoint) @ bone.frame()
    region = bone.influence
    return superquadric_r(local, region.radii, region.e, region.n)


def region_depths(inner_points: np.ndarray, bones: list[Bone]) -> np.ndarray:
    """(bones, points) eq. 3.1 depth of every point in every bone's region (< 1 inside).
    Rounded before anyone compares them: a point on the joint between two mirror-image regions
    is equally deep in both, and last-bit differences between CPUs must not pick the bone (the
    tie goes to the first bone on every machine)."""
    return np.round(np.stack([bone_influence_r(inner_points, bone) for bone in bones]), 9)


def cut_bones(rig: Rig, inner_points: np.ndarray) -> None:
    """Bind every bone's points and set its CUTMARK.

    Where two regions overlap (neighbouring bones of a chain) a point goes to the bone whose
    region it lies deepest in (smallest r), so no point is driven by two bones."""
    bones = sorted(rig.bones.values(), key=lambda b: b.id)
    if not bones:
        return
    r = region_depths(inner_points, bones)
    deepest = np.argmin(r, axis=0)
    for row, bone in enumerate(bones):
        bone.bound_points = np.flatnonzero((deepest == row) & (r[row] < 1.0)).astype(np.int64)
        bone.cutmark = True
