"""Reading a file the user named, safely: only regular files are read (a FIFO named
``puppet.xml`` would block forever, ``/dev/zero`` never ends), the size is checked before a
byte is read, and every failure is one :class:`PuppetFileError` sentence naming the file."""

from __future__ import annotations

import contextlib
import errno
import os
import stat
from pathlib import Path

from app.model.errors import PuppetFileError

_KINDS = (
    (stat.S_ISDIR, "is a folder"),
    (stat.S_ISCHR, "is a device"),
    (stat.S_ISBLK, "is a device"),
    (stat.S_ISFIFO, "is a pipe (FIFO)"),
    (stat.S_ISSOCK, "is a socket"),
)


def not_a_file(mode: int) -> str | None:
    """What a non-regular file is ("is a folder", "is a device", ...), None for a file."""
    if stat.S_ISREG(mode):
        return None
    return next((text for test, text in _KINDS if test(mode)), "is not a regular file")


def read_regular_file(path: str | Path, max_bytes: int, what: str = "file") -> bytes:
    """The bytes of ``path``, a regular file of at most ``max_bytes``. ``what`` names the
    kind of file in messages ("a puppet file", "a mesh", "a take")."""
    path = Path(path)
    try:
        # O_NONBLOCK: opening a FIFO for reading must not wait for a writer; on a regular
        # file it changes nothing. The kind is checked on the open descriptor (no race).
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_BINARY", 0))
    except OSError as error:
        raise PuppetFileError(path, _open_failure(path, error)) from None
    except ValueError:  # "embedded null byte"
        raise PuppetFileError(path, "cannot be opened: the path contains a NUL byte"
                              ) from None
    try:
        info = os.fstat(fd)
        kind = not_a_file(info.st_mode)
        if kind:
            raise PuppetFileError(path, f"{kind}, not {what}")
        if info.st_size > max_bytes:
            raise PuppetFileError(
                path, f"is {info.st_size / 2**20:.1f} MiB, larger than the "
                f"{max_bytes / 2**20:.0f} MiB {what} may have; it was not read")
        with os.fdopen(fd, "rb", closefd=False) as stream:
            data = stream.read(max_bytes + 1)
    except OSError as error:
        raise PuppetFileError(path, f"cannot be read: {error.strerror or error}") from None
    finally:
        with contextlib.suppress(OSError):
            os.close(fd)
    if len(data) > max_bytes:  # grew while we looked
        raise PuppetFileError(path, f"is larger than the {max_bytes / 2**20:.0f} MiB {what} "
                                    "may have; it was not read")
    return data


def _open_failure(path: Path, error: OSError) -> str:
    if isinstance(error, FileNotFoundError):
        return "does not exist"
    if isinstance(error, IsADirectoryError):
        return "is a folder"
    if isinstance(error, PermissionError):
        return "cannot be read: permission denied"
    if error.errno == errno.ENOTDIR:
        return f"does not exist ({path.parent} is not a folder)"
    return f"cannot be read: {error.strerror or error}"
