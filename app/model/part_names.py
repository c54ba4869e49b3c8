"""Unique, file-safe names for the rig's elements: the joint names of the glTF and BVH
exports and the part names of the VMC/OSC stream (one naming, so a receiver and an export of
the same puppet agree)."""

from __future__ import annotations

import re
from collections.abc import Sequence

from app.model.rig import Rig


def element_names(rig: Rig, ids: Sequence[int]) -> list[str]:
    names: list[str] = []
    for eid in ids:
        element = rig.element(int(eid))
        base = element.name.strip() or f"{'bone' if eid in rig.bones else 'box'}_{eid}"
        name, n = base, 2
        while name in names:  # joint names must be unique for BVH and most importers
            name, n = f"{base}_{n}", n + 1
        names.append(name)
    return names


def bvh_names(names: list[str]) -> list[str]:
    """BVH names are single tokens: spaces and punctuation become ``_``, kept unique."""
    out: list[str] = ["puppet"]
    for name in names:
        base = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "joint"
        token, n = base, 2
        while token in out:
            token, n = f"{base}_{n}", n + 1
        out.append(token)
    return out[1:]
