"""What "Cut" will do, before and after it does it (issue 12): the inner points each element
will bind (where regions overlap, Cut gives a point to the region it lies deepest in, eq. 3.1),
and the points that would then be claimed twice: bound to an element being cut while an
element not being cut (cutting one bone leaves the others as they are) still holds them.
"Show Cut" highlights exactly :attr:`CutPlan.bound` of the elements being cut; "Cut" reports
:meth:`CutPlan.message` in the status bar.

The choice is :func:`app.solver.binding.cut`'s, computed here without touching the rig."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from app.model.rig import Rig
from app.solver.binding import element_r


@dataclass(frozen=True, eq=False)
class CutPlan:
    """``bound[e]``: the points Cut binds to element e (only the elements being cut);
    ``contested``: points Cut binds that another element (not being cut) still holds;
    ``names``: element id → the name shown to the artist."""

    bound: dict[int, np.ndarray]
    contested: np.ndarray
    names: dict[int, str] = field(default_factory=dict)

    @property
    def count(self) -> int:
        return int(sum(len(p) for p in self.bound.values()))

    @property
    def points(self) -> np.ndarray:
        """Every point Cut binds (sorted, each once)."""
        if not self.bound:
            return np.zeros(0, dtype=np.int64)
        return np.unique(np.concatenate(list(self.bound.values()))).astype(np.int64)

    @property
    def empty(self) -> list[int]:
        """Elements being cut whose region holds no point: Cut would bind nothing to them."""
        return [e for e, p in self.bound.items() if len(p) == 0]

    @property
    def warns(self) -> bool:
        return bool(self.empty) or len(self.contested) > 0 or not self.bound

    def message(self) -> str:
        """One line: "N points bound to BONE" (or to M elements), then the warnings."""
        if not self.bound:
            return "Nothing to cut: the rig has no bones or boxes"
        if len(self.bound) == 1:
            (eid, pts), = self.bound.items()
            text = f"{len(pts)} points bound to {self.names.get(eid, f'element {eid}')}"
        else:
            text = f"{self.count} points bound to {len(self.bound)} elements"
        empty = self.empty
        if empty:
            shown = ", ".join(self.names.get(e, f"element {e}") for e in empty[:3])
            more = f" and {len(empty) - 3} more" if len(empty) > 3 else ""
            text += (f"; warning: no point lies in the influence region of {shown}{more} — "
                     "widen it (Link Options or a side view) and cut again")
        if len(self.contested):
            text += (f"; warning: {len(self.contested)} of them are still bound to another "
                     "element as well — cut with nothing selected to bind every element anew")
        return text


def element_name(rig: Rig, element_id: int) -> str:
    element = rig.element(element_id)
    kind = "box" if element_id in rig.boxes else "bone"
    return element.name or f"{kind} {element_id}"


def plan_cut(rig: Rig, points: np.ndarray, element_ids: Iterable[int] | None = None) -> CutPlan:
    """What ``cut(rig, points, element_ids)`` would bind, and which points are contested."""
    elements = sorted([*rig.bones.values(), *rig.boxes.values()], key=lambda e: e.id)
    chosen = None if element_ids is None else set(element_ids)
    cut_ids = [e.id for e in elements if chosen is None or e.id in chosen]
    names = {eid: element_name(rig, eid) for eid in cut_ids}
    if not elements or not cut_ids:
        return CutPlan({}, np.zeros(0, dtype=np.int64), names)
    pts = np.asarray(points, dtype=np.float64)
    r = np.stack([element_r(pts, e) for e in elements])
    deepest = np.argmin(r, axis=0)
    inside = r < 1.0
    rows = [i for i, e in enumerate(elements) if e.id in set(cut_ids)]
    bound = {elements[i].id: np.flatnonzero((deepest == i) & inside[i]).astype(np.int64)
             for i in rows}
    held = [np.asarray(e.bound_points, dtype=np.int64) for e in elements
            if e.id not in set(cut_ids)]
    new = np.concatenate(list(bound.values()))
    contested = (np.intersect1d(new, np.concatenate(held)) if held
                 else np.zeros(0, dtype=np.int64))
    return CutPlan(bound, contested.astype(np.int64), names)
