"""Mouth expression presets (THESIS fig. 3.10): a named finger pose, normalised bends
thumb..pinky, that the performer can call up."""

from __future__ import annotations

from dataclasses import dataclass

from app.model.ranges import Range

BEND = Range(0.0, 1.0, label="bend")  # each of a preset's bends: 0 straight .. 1 fully bent


@dataclass
class ExpressionPreset:
    name: str
    bends: tuple[float, float, float, float, float]


def default_expressions() -> list[ExpressionPreset]:
    return [
        ExpressionPreset("Normal", (0.0, 0.0, 0.0, 0.0, 0.0)),
        ExpressionPreset("Happy", (0.2, 0.6, 0.5, 0.5, 0.6)),
        ExpressionPreset("Sad", (0.6, 0.2, 0.3, 0.3, 0.2)),
        ExpressionPreset("Funny", (0.1, 0.8, 0.2, 0.8, 0.2)),
    ]
