"""Atomic file replacement: a save either leaves the old file or the complete new one at the
path, never a partial file, even when the process is killed mid-write.

The new bytes go to a hidden temporary file in the same folder (same file system, so the final
rename is atomic), are flushed and fsynced, the previous version is kept as ``NAME.bak`` (made
by hard link or copy, so the path itself is never missing), then ``os.replace`` swaps the new
file in and the folder is fsynced.

Temporary files are named ``.NAME.<pid>.<random>.tmp``: hidden, and not ending in the puppet's
suffix, so no ``*.xml`` filter or glob ever takes one for a puppet. A save killed before its
rename leaves one behind; the next save of the same path deletes those whose process is gone.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
import stat
import sys
import time
from pathlib import Path

TEMP_SUFFIX = ".tmp"
BACKUP_SUFFIX = ".bak"
_STALE_AGE_WITHOUT_PID_CHECK = 3600.0  # seconds; used where pids cannot be checked (Windows)


def temp_name_pattern(target: Path) -> re.Pattern[str]:
    """Names of the temporary files a save of ``target`` (or of its backup) creates."""
    return re.compile(
        r"\A\." + re.escape(target.name) + r"(?:" + re.escape(BACKUP_SUFFIX) + r")?"
        r"\.(\d+)\.[0-9a-f]+" + re.escape(TEMP_SUFFIX) + r"\Z"
    )


def atomic_write_bytes(path: str | Path, data: bytes, keep_backup: bool = True) -> Path:
    """Replace ``path`` by ``data`` atomically; with ``keep_backup`` the previous version (when
    there was one) becomes ``path + ".bak"``. Returns the path written (symlinks resolved, so a
    linked puppet file is updated, not replaced by a plain file). Raises OSError."""
    target = Path(os.path.realpath(check_target(path)))
    remove_stale_temp_files(target)
    old_mode = _existing_mode(target)
    temp = _write_temp(target, data, old_mode)
    try:
        if keep_backup and old_mode is not None:
            _keep_backup(target)
        os.replace(temp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    _fsync_folder(target.parent)
    return target


def check_target(path: str | Path) -> Path:
    """Refuse, before anything is written, a save that cannot or must not happen; each as an
    OSError whose ``strerror`` is the sentence the user reads: a path with a NUL byte, a
    folder that does not exist, a target that is a folder, a file that is read-only (a save
    by rename would replace it without a word, since only the folder's permission counts)."""
    text = os.fspath(path)
    if "\0" in str(text):
        raise OSError(errno.EINVAL, "the path contains a NUL byte")
    target = Path(os.path.realpath(text))
    folder = target.parent
    if not folder.exists():
        missing = folder
        while not missing.parent.exists() and missing.parent != missing:
            missing = missing.parent
        raise FileNotFoundError(errno.ENOENT, f"the folder {missing} does not exist")
    if not folder.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, f"{folder} is not a folder")
    try:
        info = os.stat(target)
    except FileNotFoundError:
        return Path(text)
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, "it is a folder")
    if not stat.S_IMODE(info.st_mode) & 0o222 or not os.access(target, os.W_OK):
        raise PermissionError(errno.EACCES, "the file is read-only, so it was not replaced "
                                            "(make it writable, or save under another name)")
    return Path(text)


def remove_stale_temp_files(target: Path) -> list[Path]:
    """Delete temporary files left by earlier saves of ``target`` that were killed before
    their rename (their process no longer runs). Returns what was removed."""
    pattern = temp_name_pattern(target)
    removed = []
    try:
        names = os.listdir(target.parent)
    except OSError:
        return removed
    for name in names:
        match = pattern.match(name)
        if not match:
            continue
        leftover = target.parent / name
        if _save_still_running(int(match.group(1)), leftover):
            continue
        with contextlib.suppress(OSError):
            leftover.unlink()
            removed.append(leftover)
    return removed


def _write_temp(target: Path, data: bytes, mode: int | None) -> Path:
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        temp = target.parent / _temp_name(target.name)
        try:
            # 0o666 minus the umask for a new file, like any editor; the old mode otherwise.
            fd = os.open(temp, flags, 0o666)
            break
        except FileExistsError:
            continue
    try:
        with os.fdopen(fd, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        if mode is not None:
            os.chmod(temp, mode)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise
    return temp


def _keep_backup(target: Path) -> None:
    """``target.bak`` := the current ``target``, itself replaced atomically; the target stays
    in place throughout (a hard link, or a copy where links are not supported)."""
    backup = target.with_name(target.name + BACKUP_SUFFIX)
    temp = target.parent / _temp_name(backup.name)
    try:
        try:
            os.link(target, temp)
        except OSError:
            shutil.copy2(target, temp)
        os.replace(temp, backup)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise


def _temp_name(name: str) -> str:
    return f".{name}.{os.getpid()}.{secrets.token_hex(4)}{TEMP_SUFFIX}"


def _existing_mode(target: Path) -> int | None:
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        return None


def _save_still_running(pid: int, leftover: Path) -> bool:
    if pid == os.getpid():
        return True  # another thread of ours may be writing it right now
    if sys.platform == "win32":
        try:
            return time.time() - leftover.stat().st_mtime < _STALE_AGE_WITHOUT_PID_CHECK
        except OSError:
            return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's live process
    return True


def _fsync_folder(folder: Path) -> None:
    """Make the rename itself durable (POSIX); not possible on Windows, where it is skipped."""
    if sys.platform == "win32":
        return
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
