"""The bundled frog's lower jaw as the skin tests turn it: elements 3-5 about the hinge."""

from __future__ import annotations

from pathlib import Path

import numpy as np

FROG = Path(__file__).resolve().parents[1] / "resources" / "puppets" / "frog.xml"
JAW = np.array([3, 4, 5])
PIVOT = np.array([0.0, 0.95, -0.14])


def jaw_turned(angle: float) -> np.ndarray:
    """(3, 4, 4): the jaw's three elements turned by ``angle`` rad about the hinge's x axis."""
    c, s = np.cos(angle), np.sin(angle)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    t[:3, 3] = PIVOT - t[:3, :3] @ PIVOT
    return np.repeat(t[None], 3, axis=0)
