"""The hull at a rig pose without the physics: the rigid blend of the element transforms over
the smooth binding weights (the skin's inner targets). Used while the user drags an effector
or rotates a link, so the hull follows the mouse at once; the worker's simulated frames take
over when it runs. Plain numpy, a few milliseconds on the frog."""

from __future__ import annotations

import numpy as np

from app.model.puppet import Puppet
from app.solver import kinematics
from app.solver.binding import VertexWeights, bound_sets, smooth_vertex_weights
from app.widgets.scene.layout import current_state


class PosePreview:
    """Blends one puppet's rest hull by its rig pose. :meth:`invalidate` after the binding or
    the rig changes (the weights are rebuilt lazily)."""

    def __init__(self, puppet: Puppet) -> None:
        self.puppet = puppet
        self._weights: VertexWeights | None = None

    def invalidate(self) -> None:
        self._weights = None

    def _ensure_weights(self) -> VertexWeights | None:
        puppet = self.puppet
        if puppet.hull is None or puppet.inner_layer is None:
            return None
        if self._weights is None:
            self._weights = smooth_vertex_weights(
                bound_sets(puppet.rig), puppet.hull.vertices, puppet.hull.faces,
                puppet.inner_layer.vertex_to_inner)
        return self._weights

    def vertices(self, pose: kinematics.JointState | None) -> np.ndarray | None:
        """(n, 3) hull vertices at ``pose`` (None: the rest hull)."""
        puppet = self.puppet
        if puppet.hull is None:
            return None
        rest = np.asarray(puppet.hull.vertices, dtype=np.float64)
        if pose is None or not puppet.rig.connections:
            return rest.copy()
        weights = self._ensure_weights()
        if weights is None:
            return rest.copy()
        state = current_state(puppet.rig, pose)
        ids, transforms = kinematics.element_transforms(puppet.rig, state)
        lookup = {int(e): m for e, m in zip(ids, transforms, strict=True)}
        mats = np.tile(np.eye(4), (len(weights.element_ids) + 1, 1, 1))
        for col, eid in enumerate(weights.element_ids):
            mats[col] = lookup.get(int(eid), np.eye(4))
        out = np.zeros_like(rest)
        for k in range(weights.columns.shape[1]):
            m = mats[weights.columns[:, k]]  # (n, 4, 4)
            moved = np.einsum("nij,nj->ni", m[:, :3, :3], rest) + m[:, :3, 3]
            out += weights.weights[:, k, None] * moved
        return out
