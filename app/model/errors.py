"""The one exception type for files the studio cannot use."""

from __future__ import annotations

from pathlib import Path


class PuppetFileError(Exception):
    """A puppet or mesh file that cannot be used: names the file, the line (when known) and
    what is wrong in a sentence an artist can act on. ``str()`` gives ``path:line: message``,
    the one line the CLI prints."""

    def __init__(self, path: str | Path, message: str, line: int | None = None) -> None:
        self.path = str(path)
        self.message = message
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.path if self.line is None else f"{self.path}:{self.line}"
        return f"{where}: {self.message}"


class MeshVolumeError(ValueError):
    """A mesh with no volume (flat or degenerate): no inner layer can be built inside it."""


class OperationCancelled(Exception):
    """The user stopped a long job (raised from its progress callback). The job leaves
    nothing behind: loaders build a fresh document and writers replace files atomically."""
