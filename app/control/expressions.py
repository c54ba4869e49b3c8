"""Mouth expressions (THESIS fig. 3.10): Normal, Happy, Sad, Funny as stored finger poses,
blended to from buttons, keys or MIDI expression triggers.

A preset's five values (``app.model.expressions``) are read as finger poses in the control's
openness units, thumb..pinky: 0 = the calibrated rest pose, 1 = the finger fully opened from
it — so Normal (all 0) is the relaxed mouth, and Happy (corners 0.6, centre 0.5, thumb 0.2)
lifts the upper lip's corners. Blending is a cross-fade: output = (1 − w)·live + w·pose, with
w and the pose moving linearly over ``blend_time`` seconds, so switching from one expression
to another (or back to the live glove) never jumps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from app.devices.frame import Button
from app.model.expressions import ExpressionPreset, default_expressions

# MIDI pads / keys 1..4 → the presets in order (Normal, Happy, Sad, Funny)
DEFAULT_BUTTONS: tuple[tuple[int, int], ...] = (
    (int(Button.EXPRESSION_1), 0), (int(Button.EXPRESSION_2), 1),
    (int(Button.EXPRESSION_3), 2), (int(Button.EXPRESSION_4), 3),
)


@dataclass(frozen=True)
class ExpressionState:
    name: str | None  # the expression blended to (None: the live glove)
    weight: float  # 0 = live glove .. 1 = the stored pose


class ExpressionBlender:
    """``trigger(name)`` latches an expression (a key press in the studio); a held button
    (``update(dt, buttons)``) shows it while held and blends back to the live glove when
    released; ``release()`` blends back too."""

    def __init__(self, presets: Sequence[ExpressionPreset] | None = None,
                 blend_time: float = 0.25,
                 buttons: Sequence[tuple[int, int]] = DEFAULT_BUTTONS) -> None:
        self.presets = list(presets) if presets is not None else default_expressions()
        self.blend_time = blend_time
        self.buttons = list(buttons)
        self.reset()

    def reset(self) -> None:
        self._active: str | None = None
        self._weight = 0.0
        self._pose = [0.0] * 5
        self._held_by_button: str | None = None
        self._prev_buttons = 0

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.presets]

    def preset(self, name: str) -> ExpressionPreset:
        for p in self.presets:
            if p.name.lower() == name.lower():
                return p
        raise KeyError(f"no expression {name!r}; the puppet has {', '.join(self.names)}")

    def trigger(self, name: str) -> None:
        self._active = self.preset(name).name

    def release(self) -> None:
        self._active = None
        self._held_by_button = None

    @property
    def state(self) -> ExpressionState:
        return ExpressionState(self._active, self._weight)

    def update(self, dt: float, buttons: int = 0) -> ExpressionState:
        """Advance the blend by dt seconds; press/release edges of expression buttons."""
        pressed = buttons & ~self._prev_buttons
        released = self._prev_buttons & ~buttons
        self._prev_buttons = buttons
        for bit, index in self.buttons:
            if index >= len(self.presets):
                continue
            name = self.presets[index].name
            if pressed & bit:
                self._active = self._held_by_button = name
            elif released & bit and self._held_by_button == name:
                self.release()
        rate = dt / self.blend_time if self.blend_time > 0 else 1.0
        goal_w = 1.0 if self._active is not None else 0.0
        self._weight += max(-rate, min(rate, goal_w - self._weight))
        if self._active is not None:
            target = self.preset(self._active).bends
            if self._weight <= rate:  # starting from the live glove: take the pose at once
                self._pose = list(target)
            else:  # cross-fade from the previous expression's pose
                self._pose = [p + max(-rate, min(rate, t - p))
                              for p, t in zip(self._pose, target, strict=True)]
        return self.state

    def apply(self, live: Sequence[float]) -> tuple[float, ...]:
        """Five openness values after the blend."""
        w = self._weight
        if w <= 0.0:
            return tuple(float(v) for v in live)
        return tuple((1 - w) * float(v) + w * p for v, p in zip(live, self._pose, strict=True))
