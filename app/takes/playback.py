"""Playback: a clock the timeline binds to, and layering of several takes into one.

:class:`PlaybackClock` — play / pause / scrub / loop over a duration; the GUI advances it by
wall time (``advance``) and reads ``time`` / ``tick``. No Qt, no threads.

:class:`LayerStack` — takes stacked like tracks: each :class:`Layer` drives only the channels
in its mask (mouth from take 2 over the body from take 1), from its ``start`` on the timeline,
optionally only inside a punch-in range. :meth:`LayerStack.compose` merges them into one
:class:`PerformanceTake` of raw device frames — finger bends, pose and buttons each from the
topmost layer that owns them at that tick — which then re-simulates like any take.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from app.devices.frame import GloveFrame, Valid
from app.model.puppet import Puppet
from app.takes.take import NO_FRAME, Channel, PerformanceTake, channels_for


class PlaybackClock:
    """Time in seconds on the timeline, 0 .. duration."""

    def __init__(self, duration: float, rate: float = 120.0, loop: bool = False,
                 speed: float = 1.0) -> None:
        if rate <= 0:
            raise ValueError("the clock rate must be positive")
        self.rate = rate
        self.duration = max(0.0, float(duration))
        self.loop = loop
        self.speed = speed
        self.playing = False
        self._time = 0.0
        self.listeners: list = []  # callables(time) told of every change

    @property
    def time(self) -> float:
        return self._time

    @property
    def tick(self) -> int:
        """The tick shown now (the last one at or before ``time``)."""
        last = max(0, math.ceil(self.duration * self.rate) - 1)
        return min(last, int(math.floor(self._time * self.rate + 1e-9)))

    @property
    def at_end(self) -> bool:
        return self._time >= self.duration

    def play(self) -> None:
        if self.at_end and not self.loop:
            self._set(0.0)
        self.playing = True

    def pause(self) -> None:
        self.playing = False

    def toggle(self) -> None:
        self.pause() if self.playing else self.play()

    def seek(self, t: float) -> None:
        """Scrub: clamp into 0..duration (playing state unchanged)."""
        self._set(min(max(0.0, float(t)), self.duration))

    def seek_tick(self, tick: int) -> None:
        self.seek(tick / self.rate)

    def advance(self, wall_seconds: float) -> float:
        """Move on by ``wall_seconds`` × speed while playing; wraps when looping, stops at
        the end otherwise. Returns the new time."""
        if not self.playing or wall_seconds <= 0:
            return self._time
        t = self._time + wall_seconds * self.speed
        if t >= self.duration:
            if self.loop and self.duration > 0:
                t = math.fmod(t, self.duration)
            else:
                t = self.duration
                self.playing = False
        self._set(t)
        return t

    def _set(self, t: float) -> None:
        self._time = t
        for listener in list(self.listeners):
            listener(t)


@dataclass
class Layer:
    """``channels``: what this take drives (default: the channels it was armed with);
    ``start``: timeline second of its tick 0; ``punch``: (from, to) timeline seconds it is
    used in (None: its whole length)."""

    take: PerformanceTake
    channels: frozenset[str] | None = None
    start: float | None = None
    punch: tuple[float, float] | None = None
    muted: bool = False

    @property
    def mask(self) -> frozenset[str]:
        return self.take.armed if self.channels is None else self.channels

    @property
    def offset(self) -> float:
        return self.take.start if self.start is None else self.start

    def covers(self, t: float) -> bool:
        if self.muted or t < self.offset - 1e-12 or t >= self.offset + self.take.duration:
            return False
        return self.punch is None or self.punch[0] <= t < self.punch[1]


@dataclass
class LayerStack:
    """Bottom layer first. The stack's rate is the first layer's."""

    puppet: Puppet
    layers: list[Layer] = field(default_factory=list)
    matrix: object | None = None

    def add(self, take: PerformanceTake, channels=None, start=None, punch=None) -> Layer:
        layer = Layer(take, None if channels is None else frozenset(channels), start, punch)
        self.layers.append(layer)
        return layer

    @property
    def rate(self) -> float:
        if not self.layers:
            raise ValueError("there are no takes to play")
        return self.layers[0].take.rate

    @property
    def duration(self) -> float:
        return max((lay.offset + lay.take.duration for lay in self.layers), default=0.0)

    def owners(self, t: float) -> dict[str, Layer | None]:
        """Channel name → the layer driving it at timeline time t (topmost wins)."""
        out: dict[str, Layer | None] = {c.name: None for c in self._channels()}
        for layer in self.layers:
            if layer.covers(t):
                for name in layer.mask:
                    if name in out:
                        out[name] = layer
        return out

    def _channels(self) -> list[Channel]:
        return channels_for(self.puppet, self.matrix)

    def compose(self) -> PerformanceTake:
        """One take of raw frames; when a single layer owns everything it is that take."""
        rate = self.rate
        if len(self.layers) == 1:
            only = self.layers[0]
            if (not only.muted and only.punch is None and only.offset == 0
                    and only.mask >= {c.name for c in self._channels()}):
                return only.take  # nothing to merge: the take itself, bit for bit
        if any(abs(lay.take.rate - rate) > 1e-9 for lay in self.layers):
            raise ValueError("takes recorded at different rates cannot be layered")
        channels = self._channels()
        ticks = int(round(self.duration * rate))
        bottom = self.layers[0].take
        # the bottom take's pre-roll comes along, so the performance warms up (and takes its
        # rest pose) as it did when that take was recorded
        pre = bottom.schedule[: bottom.preroll]
        frames: list[GloveFrame] = [bottom.frames[int(i)] for i in pre if i != NO_FRAME]
        schedule = np.full(bottom.preroll + ticks, NO_FRAME, dtype=np.int64)
        n = 0
        for j, i in enumerate(pre):
            if i != NO_FRAME:
                schedule[j] = n
                n += 1
        lost = np.zeros(len(schedule))
        lost[: bottom.preroll] = bottom.lost_for[: bottom.preroll]
        first = bottom.last_frame_at(0)
        t0 = first.t if first is not None else 0.0
        previous: tuple | None = None
        for k in range(ticks):
            t = k / rate
            parts = []
            for channel in channels:
                layer, priority = self._owner(channel.name, t)
                frame = None
                if layer is not None:
                    local = min(layer.take.ticks - 1, int(round((t - layer.offset) * rate)))
                    frame = layer.take.last_frame_at(local)
                parts.append((channel, frame, priority))
            if all(f is None for _, f, _ in parts):
                continue  # nothing drives the puppet yet: hold (rest)
            key = tuple(None if f is None else id(f) for _, f, _ in parts)
            if key == previous:
                continue  # no channel got a new sample this tick: hold, as live would
            previous = key
            # the bottom take's own stamp while it plays (bit-exact outside punch-ins)
            stamp = next((f.t for _, f, p in parts if p == 0 and f is not None), t0 + t)
            frames.append(_merge(parts, stamp))
            schedule[bottom.preroll + k] = len(frames) - 1
        armed = frozenset(n for lay in self.layers for n in lay.mask)
        # the frames are the bottom take's clock, and go through what it was recorded through
        return PerformanceTake(rate, frames, schedule, lost, armed=armed, preroll=bottom.preroll,
                               name="+".join(lay.take.name or "take" for lay in self.layers),
                               puppet=self.puppet.name, filters=bottom.filters,
                               calibration=bottom.calibration)

    def _owner(self, channel: str, t: float) -> tuple[Layer | None, int]:
        for i in range(len(self.layers) - 1, -1, -1):
            layer = self.layers[i]
            if channel in layer.mask and layer.covers(t):
                return layer, i
        return None, -1


def _merge(parts: list[tuple[Channel, GloveFrame | None, int]], t: float) -> GloveFrame:
    """A raw frame made of each field's owner: a finger comes from the topmost layer owning
    any channel that holds it (``mouth`` and ``chain:ID`` overlap), the pose and buttons from
    their channel's owner. Stamped with the bottom take's clock, so the filters see one steady
    clock across layers. Unowned fingers keep the base frame's bends; an unowned pose is
    invalid (the puppet holds still)."""
    owned = [(p, f) for _, f, p in parts if f is not None]
    base = max(owned, key=lambda pf: pf[0])[1]
    bend, norm = list(base.bend), list(base.bend_norm)
    valid = Valid(int(base.valid) & ~int(Valid.POSITION | Valid.ORIENTATION | Valid.BUTTONS))
    position = orientation = None
    buttons = 0
    best = [-2] * 5
    for channel, frame, priority in parts:
        if frame is None:
            continue
        for i in channel.fingers:
            if priority > best[i]:
                best[i] = priority
                bend[i], norm[i] = frame.bend[i], frame.bend_norm[i]
                valid = (valid & ~Valid.finger(i)) | (frame.valid & Valid.finger(i))
        if channel.pose:
            position, orientation = frame.position, frame.orientation
            valid |= frame.valid & (Valid.POSITION | Valid.ORIENTATION)
        if channel.buttons:
            buttons = frame.buttons
            valid |= frame.valid & Valid.BUTTONS
    return replace(base, t=t, bend=tuple(bend), bend_norm=tuple(norm), position=position,
                   orientation=orientation, buttons=buttons, valid=valid)
