"""The one exception type for files the studio cannot use."""

from __future__ import annotations

import re
from pathlib import Path

ECHO_LIMIT = 60  # characters of a bad value a message repeats
_QUOTED = re.compile("'([^']{" + str(ECHO_LIMIT + 1) + ",})'")
_CONTROL = re.compile(r"[\x00-\x1f\x7f]+")


def shown(value: object, limit: int = ECHO_LIMIT) -> str:
    """A value as a message echoes it: cut to ``limit`` characters with an ellipsis, so a
    5,000-character attribute never floods the one line the user reads."""
    text = value if isinstance(value, str) else repr(value)
    text = _CONTROL.sub(" ", text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def cut_quoted(text: str) -> str:
    """Another library's message with every long quoted value in it cut (lxml repeats a bad
    attribute value in full)."""
    return _QUOTED.sub(lambda m: f"'{shown(m.group(1))}'", text)


class PuppetFileError(Exception):
    """A puppet or mesh file that cannot be used: names the file, the line (when known) and
    what is wrong in a sentence an artist can act on. ``str()`` gives ``path:line: message``,
    the one line the CLI prints."""

    def __init__(self, path: str | Path, message: str, line: int | None = None) -> None:
        self.path = str(path)
        self.message = _CONTROL.sub(" ", message).strip()  # always one line
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        path = _CONTROL.sub("\N{REPLACEMENT CHARACTER}", self.path)  # a NUL byte, a newline
        where = path if self.line is None else f"{path}:{self.line}"
        return f"{where}: {self.message}"


class MeshVolumeError(ValueError):
    """A mesh with no volume (flat or degenerate): no inner layer can be built inside it."""


class OperationCancelled(Exception):
    """The user stopped a long job (raised from its progress callback). The job leaves
    nothing behind: loaders build a fresh document and writers replace files atomically."""
