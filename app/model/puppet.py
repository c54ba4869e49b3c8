"""The puppet document: the layered puppet (hull, inner layer, skin mapping, THESIS §2) plus
its rig, hand model, glove setup, skin parameters and expression presets, with change events.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from app.model.events import DocumentEvents, Topic
from app.model.expressions import ExpressionPreset, default_expressions
from app.model.glove_profile import GloveProfile
from app.model.hand import FingerObject, HandControl, HandModel, default_finger_objects
from app.model.ranges import ranged
from app.model.rig import Rig
from app.model.skin_parameters import SkinParameters


@dataclass(eq=False)
class Hull:
    """The triangulated surface the audience sees."""

    vertices: np.ndarray  # (n, 3) float64
    faces: np.ndarray  # (m, 3) int64
    normals: np.ndarray  # (n, 3) float64, unit vertex normals
    colors: np.ndarray | None = None  # (n, 3) uint8 sRGB vertex colours, None = uncoloured

    @property
    def bounds(self) -> np.ndarray:
        return np.array([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, Hull)
            and np.array_equal(self.vertices, other.vertices)
            and np.array_equal(self.faces, other.faces)
            and (self.colors is None) == (other.colors is None)
            and (self.colors is None or np.array_equal(self.colors, other.colors))
        )


@dataclass
class InnerLayerParameters:
    """How the inner layer was built: about ``target_count`` inner points, each pushed
    ``inset`` of the way from the hull toward the medial surface (0 = on the hull,
    1 = on the medial surface)."""

    # beyond 10,000 points k-means seeding alone takes minutes on a dense mesh, and the
    # reduced model is no longer reduced
    target_count: int = ranged(400, 1, 10_000)
    inset: float = ranged(0.7, 0.0, 1.0)


# The inner layer's size for a new puppet grows with the square root of the hull's vertex
# count (a reduced model: a 500-vertex hull keeps about a quarter of its vertices, a
# 60k-vertex sculpt gets about 1,500 points); a saved puppet keeps the count it was built with
DENSITY_PER_SQRT_VERTEX = 6.0
DEFAULT_COUNT_RANGE = (16, 2000)


def default_inner_parameters(vertex_count: int) -> InnerLayerParameters:
    """The inner-layer settings a new puppet from a mesh of ``vertex_count`` vertices gets."""
    low, high = DEFAULT_COUNT_RANGE
    count = round(DENSITY_PER_SQRT_VERTEX * float(np.sqrt(max(vertex_count, 0))))
    return InnerLayerParameters(target_count=int(min(high, max(low, count))))


@dataclass(eq=False)
class InnerLayer:
    """The reduced model (THESIS §2): rigid points inside the hull near its medial surface.

    ``vertex_to_inner[v]`` is the inner mass point hull vertex v hangs on; ``outer_offsets[v]``
    is the rest offset of v's outer counterweight from the hull vertex (along the normal)."""

    points: np.ndarray  # (k, 3) float64
    vertex_to_inner: np.ndarray  # (n,) int64
    outer_offsets: np.ndarray  # (n, 3) float64
    parameters: InnerLayerParameters = field(default_factory=InnerLayerParameters)

    def members(self, inner_index: int) -> np.ndarray:
        """Hull vertices that hang on one inner point."""
        return np.flatnonzero(self.vertex_to_inner == inner_index)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, InnerLayer)
            and np.array_equal(self.points, other.points)
            and np.array_equal(self.vertex_to_inner, other.vertex_to_inner)
            and np.array_equal(self.outer_offsets, other.outer_offsets)
            and self.parameters == other.parameters
        )


@dataclass(eq=False)
class Puppet:
    """One puppet document. Edits change it through :mod:`app.model.edits` so they can be
    undone; every change fires ``events.changed(topic)``."""

    hull: Hull | None = None
    inner_layer: InnerLayer | None = None
    rig: Rig = field(default_factory=Rig)
    hand: HandModel = field(default_factory=HandModel)
    fingers: list[FingerObject] = field(default_factory=default_finger_objects)
    glove_profile: GloveProfile = field(default_factory=GloveProfile)
    skin: SkinParameters = field(default_factory=SkinParameters)
    expressions: list[ExpressionPreset] = field(default_factory=default_expressions)
    # yaw gain, eq. 6.1's σ, latex resistance, bend rate (the hand in the puppet, §6.2.2)
    hand_control: HandControl = field(default_factory=HandControl)
    name: str = ""
    mesh_path: str = ""  # as written in the file: relative to the puppet file
    unit_normalize: bool = False
    path: Path | None = None  # where the document was loaded from / saved to
    events: DocumentEvents = field(default_factory=DocumentEvents, repr=False)
    # what the loader changed to open the file (``path:line: what`` lines): shown once by
    # the studio and the CLI, not part of the content
    load_warnings: list[str] = field(default_factory=list, repr=False)

    def same_content(self, other: Puppet) -> bool:
        """True when two documents hold the same puppet (the path and events aside)."""
        return (
            self.hull == other.hull
            and self.inner_layer == other.inner_layer
            and self.rig == other.rig
            and self.hand == other.hand
            and self.fingers == other.fingers
            and self.glove_profile == other.glove_profile
            and self.skin == other.skin
            and self.expressions == other.expressions
            and self.hand_control == other.hand_control
            and self.name == other.name
            and self.mesh_path == other.mesh_path
            and self.unit_normalize == other.unit_normalize
        )

    def notify(self, topic: Topic | str) -> None:
        """Tell the views what changed (ValueError for a topic that does not exist)."""
        self.events.changed.emit(Topic(topic))
