"""Rebuilding the inner layer with new settings (density and inset, THESIS §2) as one undo
step: the new layer replaces the old one, and every element that had been cut is cut again
against the new points (bound points are indices into the layer, so the old ones would name
the wrong points)."""

from __future__ import annotations

import copy

import numpy as np

from app.model.edits import CompoundEdit, Edit, SetAttribute
from app.model.events import Topic
from app.model.inner_layer import ProgressCallback, build_inner_layer
from app.model.puppet import InnerLayerParameters, Puppet
from app.solver.binding import binding_edits, cut


def rebuild_inner_layer_edit(puppet: Puppet, parameters: InnerLayerParameters,
                             progress: ProgressCallback | None = None) -> Edit:
    """The edit that swaps in an inner layer built with ``parameters`` and re-cuts the
    elements that were cut. Raises ValueError (bad parameters, no hull) or MeshVolumeError."""
    if puppet.hull is None:
        raise ValueError("the puppet has no hull to build an inner layer in")
    layer = build_inner_layer(puppet.hull, parameters, progress=progress)
    trial = copy.deepcopy(puppet.rig)
    elements = [*trial.bones.values(), *trial.boxes.values()]
    was_cut = [e.id for e in elements if e.cutmark]
    for e in elements:  # the old indices mean nothing in the new layer
        e.bound_points = np.zeros(0, dtype=np.int64)
    if was_cut:
        cut(trial, layer.points, was_cut)
    edits: list[Edit] = [SetAttribute(puppet, "inner_layer", layer, topic=Topic.BINDING,
                                      text="Rebuild inner layer")]
    edits += binding_edits(puppet.rig, trial)
    return CompoundEdit(edits, text="Rebuild inner layer")
