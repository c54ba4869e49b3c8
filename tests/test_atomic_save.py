"""Saving is atomic: whatever moment the studio dies at, the puppet file holds the old or the
new version, never a partial one, and leftovers of a killed save are never taken for a puppet
(they are hidden ``.NAME.<pid>.<random>.tmp`` files, not ``*.xml``, and the next save of the
same path removes those whose process is gone)."""

from __future__ import annotations

import os
import random
import signal
import stat
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

from app.model.errors import PuppetFileError
from app.model.io import atomic
from app.model.io.atomic import atomic_write_bytes, temp_name_pattern
from app.model.io.puppet_xml import load_puppet, save_puppet
from app.model.puppet import InnerLayer, Puppet
from app.model.rig import Bone

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL is POSIX")

SAVER = textwrap.dedent("""
    import sys
    import numpy as np
    from app.model.io.puppet_xml import save_puppet
    from app.model.puppet import InnerLayer, Puppet
    from app.model.rig import Bone

    if len(sys.argv) > 2:  # a slow disk: the second save stalls in its fsync, half done
        import os
        import time
        real_fsync, calls = os.fsync, []

        def slow_fsync(fd):
            calls.append(fd)
            if len(calls) == 3:  # file + folder of save 1, then the file of save 2
                print("writing", flush=True)
                time.sleep(60)
            real_fsync(fd)

        os.fsync = slow_fsync

    rng = np.random.default_rng(0)
    n = 60_000
    puppet = Puppet(inner_layer=InnerLayer(points=rng.normal(size=(2000, 3)),
                                           vertex_to_inner=rng.integers(0, 2000, n),
                                           outer_offsets=rng.normal(size=(n, 3))))
    for i in range(200):
        puppet.rig.bones[i] = Bone(i, rng.normal(size=3), rng.normal(size=3))
    version = 0
    while True:
        version += 1
        puppet.name = f"version {version}"
        save_puppet(puppet, sys.argv[1])
        print(version, flush=True)
""")


def leftovers(folder: Path, target: Path) -> list[Path]:
    pattern = temp_name_pattern(target)
    return [p for p in folder.iterdir() if pattern.match(p.name)]


def test_a_save_killed_at_any_moment_leaves_a_puppet_that_opens(tmp_path: Path) -> None:
    path = tmp_path / "frog.xml"
    rng = random.Random(1234)
    names_seen: set[str] = set()
    for _ in range(5):
        saver = subprocess.Popen([sys.executable, "-c", SAVER, str(path)], cwd=REPO,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert saver.stdout is not None
            first = saver.stdout.readline()  # one complete save, so there is an old version
            assert first.strip(), saver.stderr.read() if saver.stderr else ""
            time.sleep(rng.uniform(0.0, 0.6))
            saver.send_signal(signal.SIGKILL)
        finally:
            saver.kill()
            saver.communicate(timeout=30)
        assert saver.returncode == -signal.SIGKILL

        loaded = load_puppet(path)  # old or new, never partial
        assert loaded.name.startswith("version ") and len(loaded.rig.bones) == 200
        assert len(loaded.inner_layer.vertex_to_inner) == 60_000
        names_seen.add(loaded.name)
        backup = Path(f"{path}.bak")
        if backup.exists():
            assert load_puppet(backup).name.startswith("version ")
        # nothing a user (or a *.xml filter) could take for a puppet
        assert sorted(p.name for p in tmp_path.glob("*.xml")) == ["frog.xml"]
        assert all(p.name.startswith(".") and p.suffix == ".tmp"
                   for p in tmp_path.iterdir() if p.name not in ("frog.xml", "frog.xml.bak"))
    assert names_seen  # the loop did save and load

    # the next save removes what the killed saves left behind
    puppet = load_puppet(path)
    save_puppet(puppet, path)
    assert leftovers(tmp_path, path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frog.xml", "frog.xml.bak"]


def test_a_failing_rename_keeps_the_old_file_and_leaves_no_temp(tmp_path: Path,
                                                                monkeypatch) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(Puppet(name="old"), path)
    before = path.read_bytes()

    def broken_replace(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", broken_replace)
    with pytest.raises(PuppetFileError) as caught:
        save_puppet(Puppet(name="new"), path)
    assert "could not be saved: No space left on device" in str(caught.value)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frog.xml"]


def test_a_live_saves_temp_file_is_not_removed_but_a_dead_ones_is(tmp_path: Path) -> None:
    target = tmp_path / "frog.xml"
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    mine = tmp_path / f".frog.xml.{os.getpid()}.0a1b2c3d.tmp"
    gone = tmp_path / f".frog.xml.{dead.pid}.0a1b2c3d.tmp"
    unrelated = tmp_path / ".toad.xml.1.0a1b2c3d.tmp"
    for leftover in (mine, gone, unrelated):
        leftover.write_bytes(b"<PUPPETSTUDIO")
    atomic_write_bytes(target, b"<x/>")
    assert mine.exists() and unrelated.exists() and not gone.exists()


def test_a_save_keeps_the_file_mode_and_follows_a_symlink(tmp_path: Path) -> None:
    real = tmp_path / "store" / "frog.xml"
    real.parent.mkdir()
    save_puppet(Puppet(name="one"), real)
    os.chmod(real, 0o640)
    link = tmp_path / "frog.xml"
    link.symlink_to(real)
    puppet = Puppet(name="two")
    puppet.rig.bones[0] = Bone(0, np.zeros(3), np.ones(3))
    save_puppet(puppet, link)
    assert link.is_symlink() and load_puppet(real).name == "two"
    assert stat.S_IMODE(real.stat().st_mode) == 0o640
    assert load_puppet(Path(f"{real}.bak")).name == "one"


def test_a_new_file_gets_the_usual_permissions(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    os.umask(umask)
    save_puppet(Puppet(inner_layer=InnerLayer(np.zeros((1, 3)), np.zeros(0, dtype=np.int64),
                                              np.zeros((0, 3)))), tmp_path / "p.xml")
    assert stat.S_IMODE((tmp_path / "p.xml").stat().st_mode) == 0o666 & ~umask


def test_a_save_killed_while_writing_keeps_the_old_version(tmp_path: Path) -> None:
    """Deterministically the worst moment: the new bytes are in the temporary file, not yet
    renamed, when the process dies."""
    path = tmp_path / "frog.xml"
    saver = subprocess.Popen([sys.executable, "-c", SAVER, str(path), "slow"], cwd=REPO,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert saver.stdout is not None
        assert saver.stdout.readline().strip() == "1"
        assert saver.stdout.readline().strip() == "writing"
        saver.send_signal(signal.SIGKILL)
    finally:
        saver.kill()
        saver.communicate(timeout=30)
    stranded = leftovers(tmp_path, path)
    assert len(stranded) == 1 and stranded[0].stat().st_size > 1_000_000
    assert load_puppet(path).name == "version 1"
    assert sorted(p.name for p in tmp_path.glob("*.xml")) == ["frog.xml"]
    save_puppet(load_puppet(path), path)
    assert leftovers(tmp_path, path) == []


def test_saving_over_a_read_only_file_is_refused_and_keeps_it(tmp_path: Path) -> None:
    path = tmp_path / "frog.xml"
    save_puppet(Puppet(name="kept"), path)
    os.chmod(path, 0o444)
    before = path.read_bytes()
    with pytest.raises(PuppetFileError) as caught:
        save_puppet(Puppet(name="new"), path)
    assert str(caught.value) == (f"{path}: could not be saved: the file is read-only, so it "
                                 "was not replaced (make it writable, or save under another "
                                 "name)")
    assert path.read_bytes() == before and not Path(f"{path}.bak").exists()
    assert not leftovers(tmp_path, path)


def test_a_missing_folder_is_named(tmp_path: Path) -> None:
    path = tmp_path / "missing" / "deeper" / "frog.xml"
    with pytest.raises(PuppetFileError) as caught:
        save_puppet(Puppet(name="x"), path)
    assert str(caught.value) == (f"{path}: could not be saved: the folder {tmp_path / 'missing'}"
                                 " does not exist")


def test_a_path_with_a_nul_byte_is_one_line_not_a_value_error(tmp_path: Path) -> None:
    with pytest.raises(PuppetFileError) as caught:
        save_puppet(Puppet(name="x"), str(tmp_path / "fr") + "\0og.xml")
    assert caught.value.message == "could not be saved: the path contains a NUL byte"
    assert "\0" not in str(caught.value)


def test_a_take_into_a_missing_folder_is_one_line(tmp_path: Path) -> None:
    from app.devices.frame import GloveFrame
    from app.devices.takes import write_take

    frame = GloveFrame(t=0.0, bend=(0.0,) * 5, bend_norm=(0.0,) * 5)
    with pytest.raises(PuppetFileError, match=f"the folder {tmp_path / 'nowhere'} does not"):
        write_take(tmp_path / "nowhere" / "x.take", [frame])
