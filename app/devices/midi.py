"""A MIDI controller as a glove (DEVICES.md, "MIDI"): five controllers (faders/knobs, CC
0..127) act as the five fingers; notes act as buttons — including EXPRESSION_1..4 so pads can
trigger Normal/Happy/Sad/Funny. Parsing takes ``mido.Message`` objects, so it is tested
without a MIDI backend; the device opens a port through mido (python-rtmidi backend)."""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from app.devices.base import DeviceError, DeviceInfo, DeviceLost, GloveDevice
from app.devices.frame import Button, GloveFrame, Valid, normalise_raw

CC_MAX = 127
POLL_INTERVAL = 0.001


@dataclass
class MidiMapping:
    """Which controller drives which finger (thumb..pinky) and which note presses which
    button. ``channel`` None accepts every channel."""

    finger_cc: tuple[int, int, int, int, int] = (16, 17, 18, 19, 20)
    note_buttons: dict[int, int] = field(default_factory=lambda: {
        60: Button.A, 62: Button.B, 64: Button.C, 65: Button.D,
        36: Button.EXPRESSION_1, 37: Button.EXPRESSION_2, 38: Button.EXPRESSION_3,
        39: Button.EXPRESSION_4,
    })
    channel: int | None = None

    def __post_init__(self) -> None:
        if len(self.finger_cc) != 5 or not all(0 <= c <= 127 for c in self.finger_cc):
            raise DeviceError("MIDI: five controller numbers 0..127 are needed, thumb..pinky")


DEFAULT_CC = MidiMapping().finger_cc


def mapping_from_query(query: str) -> MidiMapping:
    """``cc=21,22,23,24,25`` (thumb..pinky) → a mapping; empty → the default one."""
    mapping = MidiMapping()
    for option in filter(None, query.split("&")):
        key, _, text = option.partition("=")
        if key != "cc":
            raise DeviceError(f"MIDI: unknown option {key!r} (cc=T,I,M,R,P)")
        try:
            numbers = tuple(int(v) for v in text.split(","))
        except ValueError:
            raise DeviceError(f"MIDI: cc needs five numbers, not {text!r}") from None
        if len(numbers) != 5:
            raise DeviceError(f"MIDI: cc needs five numbers (thumb..pinky), not {text!r}")
        mapping = MidiMapping(finger_cc=numbers)  # type: ignore[arg-type]
    return mapping


class MidiDecoder:
    def __init__(self, mapping: MidiMapping | None = None, source: str = "midi") -> None:
        self.mapping = mapping or MidiMapping()
        self.source = source
        self._bend = [0.0] * 5
        self._buttons = 0
        self._valid = Valid.BUTTONS  # buttons are known (all up) from the start
        self.ignored = 0
        # learn: the finger waiting for "move the control you want" (set from another thread,
        # read here on the device's; one attribute, so no lock is needed)
        self.learning: int | None = None
        self.learned: tuple[int, int] | None = None  # (finger, controller) learned last

    def learn(self, finger: int | None) -> None:
        """The next controller that moves drives ``finger`` (0 thumb .. 4 pinky); None
        cancels."""
        if finger is not None and not 0 <= finger < 5:
            raise ValueError("finger must be 0 (thumb) .. 4 (pinky)")
        self.learned = None
        self.learning = finger

    def feed(self, message: Any, t: float, seq: int = 0) -> GloveFrame | None:
        """One mido message; a frame when it changed a finger or a button."""
        if not self._apply(message):
            self.ignored += 1
            return None
        return self.frame(t, seq)

    def _apply(self, message: Any) -> bool:
        kind = getattr(message, "type", None)
        channel = getattr(message, "channel", None)
        if self.mapping.channel is not None and channel != self.mapping.channel:
            return False
        if kind == "control_change":
            learning = self.learning
            if learning is not None:
                self._learn(learning, int(message.control))
            if message.control not in self.mapping.finger_cc:
                return False
            finger = self.mapping.finger_cc.index(message.control)
            self._bend[finger] = float(message.value)
            self._valid |= Valid.finger(finger)
            return True
        if kind in ("note_on", "note_off"):
            bit = self.mapping.note_buttons.get(message.note)
            if bit is None:
                return False
            # note_on with velocity 0 is a note_off (running-status convention)
            if kind == "note_on" and message.velocity > 0:
                self._buttons |= int(bit)
            else:
                self._buttons &= ~int(bit)
            return True
        return False

    def _learn(self, finger: int, control: int) -> None:
        """Give ``control`` to ``finger``; a finger that had it takes the learner's old one,
        so no two fingers ever share a controller."""
        cc = list(self.mapping.finger_cc)
        if control in cc:
            other = cc.index(control)
            cc[other] = cc[finger]
            self._bend[other], self._bend[finger] = self._bend[finger], self._bend[other]
        cc[finger] = control
        self.mapping = MidiMapping(tuple(cc), dict(self.mapping.note_buttons),  # type: ignore[arg-type]
                                   self.mapping.channel)
        self.learning = None
        self.learned = (finger, control)

    def frame(self, t: float, seq: int = 0) -> GloveFrame:
        bend = tuple(self._bend)
        return GloveFrame(t=t, bend=bend, bend_norm=normalise_raw(bend, 0.0, CC_MAX),
                          bend_range=(0.0, float(CC_MAX)), buttons=self._buttons,
                          valid=self._valid, seq=seq, source=self.source)


def _mido():
    import mido

    return mido


ALSA_SEQUENCER = "/dev/snd/seq"
_ALSA_PREFIX = re.compile(r"^ALSA lib [^:]*:\d+:\([^)]*\)\s*")


@contextlib.contextmanager
def _c_stderr_captured(said: list[str]):
    """Collect what C libraries write to file descriptor 2 while the block runs: ALSA
    prints its own raw line (``ALSA lib seq_hw.c:466:(snd_seq_hw_open) open /dev/snd/seq
    failed``) before rtmidi raises, and the studio's one line must be the only one. The
    lines land in ``said``, ALSA's location prefix cut off."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable fd 2 (embedded): nothing to hide
        yield
        return
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            with contextlib.suppress(OSError, ValueError):
                sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            text = sink.read(8192).decode(errors="replace")
            said.extend(_ALSA_PREFIX.sub("", line).strip() for line in text.splitlines()
                        if line.strip())


def discover() -> list[DeviceInfo]:
    """MIDI inputs; none when no backend is installed or (Linux) there is no ALSA sequencer,
    whose absence ALSA would otherwise report on stderr at every scan."""
    if sys.platform.startswith("linux") and not os.path.exists(ALSA_SEQUENCER):
        return []
    try:
        with _c_stderr_captured([]):
            names = _mido().get_input_names()
    except Exception:  # no backend (python-rtmidi absent) or no MIDI subsystem
        return []
    return [DeviceInfo("midi", f"midi:{n}", f"MIDI {n}", f"midi:{n}") for n in names]


class MidiGlove(GloveDevice):
    """``port_factory(name)`` returns an object with ``poll()`` and ``close()`` (a mido input
    port by default)."""

    kind = "midi"

    def __init__(self, port_name: str | None = None, mapping: MidiMapping | None = None,
                 port_factory: Callable[[str | None], Any] | None = None) -> None:
        super().__init__()
        self.port_name = port_name
        self._factory = port_factory
        self.decoder = MidiDecoder(mapping, source=f"midi:{port_name or 'default'}")
        self._port: Any = None

    @property
    def info(self) -> DeviceInfo:
        name = self.port_name or "default"
        cc = self.decoder.mapping.finger_cc
        query = "" if cc == DEFAULT_CC else "?cc=" + ",".join(str(c) for c in cc)
        return DeviceInfo("midi", f"midi:{name}", f"MIDI {name}",
                          f"midi:{self.port_name or ''}{query}")

    def learn(self, finger: int | None) -> None:
        """Move the control you want: the next controller that moves drives ``finger``."""
        self.decoder.learn(finger)

    def _open(self) -> None:
        if self._factory is not None:
            self._port = self._factory(self.port_name)
            return
        said: list[str] = []
        try:
            with _c_stderr_captured(said):
                self._port = _mido().open_input(self.port_name)
        except (ImportError, ModuleNotFoundError) as error:
            raise DeviceError(f"MIDI: no backend ({error}); install python-rtmidi") from error
        except Exception as error:  # rtmidi's SystemError/OSError; ALSA's reason in `said`
            reason = said[-1] if said else str(error)
            raise DeviceLost(f"MIDI: cannot open {self.port_name or 'the default input'} "
                             f"({reason[:200]})") from error

    def _close(self) -> None:
        port, self._port = self._port, None
        if port is not None:
            with contextlib.suppress(Exception):
                port.close()

    def _read(self, timeout: float) -> GloveFrame | None:
        port = self._port
        if port is None:
            raise DeviceLost("MIDI: not open")
        deadline = time.monotonic() + max(0.0, timeout)
        while True:
            # mido's blocking receive() has no timeout: poll and nap briefly instead.
            message = port.poll()
            while message is not None:
                frame = self.decoder.feed(message, time.monotonic(), self._seq + 1)
                if frame is not None:
                    self._next_seq()
                    return frame
                message = port.poll()
            if time.monotonic() >= deadline:
                return None
            time.sleep(POLL_INTERVAL)
