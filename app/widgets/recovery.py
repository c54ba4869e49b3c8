"""Autosave and crash recovery. While the document is modified, it is written every N seconds
to a recovery file beside the settings (never over the user's own file); a marker says which
file it stands for. A clean close or a save removes both. If the studio starts and finds them,
the last session ended without closing: the main window offers to recover.
"""

from __future__ import annotations

import contextlib
import copy
import json
import logging
import os
import weakref
from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import QObject, QTimer, Signal

from app.model.errors import PuppetFileError
from app.model.io.atomic import atomic_write_bytes
from app.model.puppet import Puppet
from app.widgets.session import StudioSession

log = logging.getLogger(__name__)

RECOVERY_FOLDER = "recovery"
RECOVERY_PUPPET = "recovery.xml"
RECOVERY_MESH = "recovery-hull.obj"
RECOVERY_MARKER = "recovery.json"

_LIVE: weakref.WeakSet[Recovery] = weakref.WeakSet()  # autosavers running in this process


@dataclass(frozen=True)
class PendingRecovery:
    """A recovery file left by a session that did not close."""

    puppet_file: Path
    source: Path | None  # the file the recovered document came from, if any
    name: str
    saved_at: float  # time.time() of the autosave
    pid: int


class Recovery(QObject):
    """Autosaves ``session``'s puppet into ``folder`` every ``interval_s`` seconds while it
    is modified."""

    autosaved = Signal(str)  # the recovery file
    failed = Signal(str)  # a readable reason (disk full...)

    def __init__(self, session: StudioSession, folder: Path, interval_s: float = 60.0,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.folder = Path(folder)
        self.source: Path | None = None  # the user's file the document stands for
        self._timer = QTimer(self)
        self._timer.setObjectName("autosaveTimer")
        self._timer.timeout.connect(self.autosave_if_modified)
        self.set_interval(interval_s)
        self._mesh_written_for: int | None = None  # id() of the hull last written
        _LIVE.add(self)

    # --- timing ---------------------------------------------------------------------------
    def set_interval(self, seconds: float) -> None:
        """0 turns autosave off."""
        if seconds <= 0:
            self._timer.stop()
            return
        self._timer.setInterval(int(seconds * 1000))
        self._timer.start()

    @property
    def active(self) -> bool:
        return self._timer.isActive()

    # --- writing --------------------------------------------------------------------------
    @property
    def puppet_file(self) -> Path:
        return self.folder / RECOVERY_PUPPET

    @property
    def marker_file(self) -> Path:
        return self.folder / RECOVERY_MARKER

    def autosave_if_modified(self) -> bool:
        if not self.session.is_modified:
            return False
        return self.autosave()

    def autosave(self) -> bool:
        """Write the recovery file now. A failure is reported, never raised: the user keeps
        working and saves by hand."""
        import time

        from app.model.io.puppet_xml import puppet_to_bytes

        puppet = self.session.puppet
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            data = puppet_to_bytes(self._writable(puppet), self.folder)
            atomic_write_bytes(self.puppet_file, data, keep_backup=False)
            marker = {"source": str(self.source or puppet.path or ""),
                      "name": puppet.name or (self.source.stem if self.source else ""),
                      "saved_at": time.time(), "pid": os.getpid()}
            atomic_write_bytes(self.marker_file, json.dumps(marker).encode(), keep_backup=False)
        except (OSError, PuppetFileError, ValueError) as error:
            log.warning("autosave failed: %s", error)
            self.failed.emit(str(error))
            return False
        self.autosaved.emit(str(self.puppet_file))
        return True

    def _writable(self, puppet: Puppet) -> Puppet:
        """The puppet as the recovery file can name it: a hull with no mesh file of its own
        (made from a mesh, not saved yet) is written once beside the recovery file."""
        if puppet.hull is None or puppet.mesh_path:
            return puppet
        from app.model.io.mesh_io import save_mesh

        mesh = self.folder / RECOVERY_MESH
        if self._mesh_written_for != id(puppet.hull) or not mesh.is_file():
            save_mesh(puppet.hull, mesh)
            self._mesh_written_for = id(puppet.hull)
        shallow = copy.copy(puppet)  # the document itself keeps its own (empty) mesh path
        shallow.mesh_path = str(mesh.resolve())
        return shallow

    def discard(self) -> None:
        """The document is safe (saved, or the user closed it on purpose)."""
        for path in (self.marker_file, self.puppet_file, self.folder / RECOVERY_MESH):
            with contextlib.suppress(FileNotFoundError):
                path.unlink()
        self._mesh_written_for = None

    def stop(self) -> None:
        """No more autosaves (the files stay until :meth:`discard`)."""
        self._timer.stop()
        _LIVE.discard(self)


def recovery_in_use(pending: PendingRecovery, excluding: Recovery | None = None) -> bool:
    """True when another window of this process is still autosaving there (its file is
    live work, not a crash's leftover)."""
    folder = pending.puppet_file.parent
    return any(r is not excluding and r.folder == folder for r in list(_LIVE))


def pending_recovery(folder: Path) -> PendingRecovery | None:
    """The recovery a previous session left in ``folder``, or None (also for a damaged one,
    which is removed: there is nothing to offer)."""
    folder = Path(folder)
    marker, puppet_file = folder / RECOVERY_MARKER, folder / RECOVERY_PUPPET
    if not marker.is_file() or not puppet_file.is_file():
        return None
    try:
        data = json.loads(marker.read_text(encoding="utf-8"))
        source = Path(data["source"]) if data.get("source") else None
        return PendingRecovery(puppet_file, source, str(data.get("name", "")),
                               float(data.get("saved_at", 0.0)), int(data.get("pid", 0)))
    except (OSError, ValueError, KeyError, TypeError):
        log.warning("ignoring a damaged recovery marker %s", marker)
        with contextlib.suppress(OSError):
            marker.unlink()
        return None


def load_recovered(pending: PendingRecovery) -> Puppet:
    """The recovered puppet, marked as not saved anywhere (it must be saved again by hand).
    Raises PuppetFileError when the recovery file cannot be read."""
    from app.model.io.puppet_xml import load_puppet

    puppet = load_puppet(pending.puppet_file)
    folder = pending.puppet_file.parent.resolve()
    if puppet.mesh_path:
        mesh = (folder / puppet.mesh_path).resolve()
        # the recovery folder is emptied after a save: a hull kept only there is written anew
        # beside the puppet when the user saves it (empty mesh path)
        puppet.mesh_path = "" if mesh.parent == folder else str(mesh)
    puppet.path = None
    return puppet
