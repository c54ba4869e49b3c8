"""Declared ranges: which values a number of the puppet may take, said once next to the model
field it belongs to, so the file reader, the schema test and the docks agree — and the
solvers never meet a value they would crash, overflow or hang on.

A dataclass field declares its range with :func:`ranged`::

    spring_constant: float = ranged(0.7, 0.0, 100.0)

and :func:`range_of` reads it back (``range_of(SkinParameters, "spring_constant")``);
:func:`range_problems` lists every field of an object that is out of its range. Numbers that
are not one field (the angles of a link's ranges, coordinates, ids) use the module constants of
the model file that owns them, built from the same :class:`Range`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

from app.model.errors import shown

RANGE_KEY = "range"
INT64_MAX = 2**63 - 1


@dataclass(frozen=True)
class Range:
    """``low``..``high``, each end included unless ``low_open`` / ``high_open``; ``label`` is
    how a message names the value (default: the field name with spaces)."""

    low: float
    high: float
    low_open: bool = False
    high_open: bool = False
    label: str = ""

    def __contains__(self, value: object) -> bool:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return False
        if isinstance(value, float) and not math.isfinite(value):
            return False
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def phrase(self) -> str:
        """The range in words: "between 0 and 1", "positive and at most 100"."""
        low, high = _number(self.low), _number(self.high)
        if self.low_open and self.low == 0 and not self.high_open:
            return f"positive and at most {high}"
        if not self.low_open and not self.high_open:
            return f"between {low} and {high}"
        start = f"above {low}" if self.low_open else f"at least {low}"
        end = f"below {high}" if self.high_open else f"at most {high}"
        return f"{start} and {end}"

    def problem(self, label: str, value: object) -> str | None:
        """``"<label> must be <phrase>, not <value>"``, or None when ``value`` is in range."""
        if value in self:
            return None
        return f"{label} must be {self.phrase()}, not {shown(value)}"


def ranged(default: Any, low: float, high: float, *, low_open: bool = False,
           high_open: bool = False, label: str = "") -> Any:
    """A dataclass field with ``default`` whose values must lie in ``low``..``high``."""
    return field(default=default, metadata={RANGE_KEY: Range(low, high, low_open, high_open,
                                                             label)})


def range_of(owner: Any, name: str) -> Range:
    """The declared range of field ``name`` of a dataclass (class or instance)."""
    for f in fields(owner):
        if f.name == name and RANGE_KEY in f.metadata:
            return f.metadata[RANGE_KEY]
    raise KeyError(f"{getattr(owner, '__name__', type(owner).__name__)}.{name} declares no "
                   "range")


def declared_ranges(owner: Any) -> dict[str, Range]:
    """Every ranged field of a dataclass, in field order."""
    return {f.name: f.metadata[RANGE_KEY] for f in fields(owner) if RANGE_KEY in f.metadata}


def field_label(name: str, declared: Range) -> str:
    return declared.label or name.replace("_", " ")


def range_problems(obj: Any) -> list[str]:
    """A sentence for every ranged field of ``obj`` whose value is outside its range."""
    out = []
    for name, declared in declared_ranges(obj).items():
        sentence = declared.problem(field_label(name, declared), getattr(obj, name))
        if sentence:
            out.append(sentence)
    return out


def _number(value: float) -> str:
    if isinstance(value, int) or float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    if math.isclose(abs(value), math.pi):
        return "π" if value > 0 else "-π"
    return f"{value:g}"
