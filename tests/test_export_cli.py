"""``python -m app export``: one line and exit 2 on bad input; a GLB / BVH from a take."""

from __future__ import annotations

import pygltflib
import pytest
from takes_support import PUPPETS, recorded_take

from app.cli import main
from app.takes.take import TakeLibrary

FROG = PUPPETS / "frog.xml"


@pytest.fixture(scope="module")
def take_file(tmp_path_factory):
    from app.takes.take import write_performance_take

    take, _ = recorded_take(1.0)
    return write_performance_take(tmp_path_factory.mktemp("cli") / "t.pstake", take)


def test_export_glb_and_bvh(take_file, tmp_path, capsys):
    assert main(["export", str(FROG), "--take", str(take_file), "--out",
                 str(tmp_path / "f.glb"), "--fps", "15"]) == 0
    err = capsys.readouterr().err
    assert "simulating: 100%" in err and "15 frames at 15 fps" in err
    gltf = pygltflib.GLTF2().load(str(tmp_path / "f.glb"))
    times = gltf.accessors[gltf.animations[0].samplers[0].input]
    assert times.count == 15 and gltf.meshes[0].primitives[0].targets  # 15 keyframes
    assert main(["export", str(FROG), "--take", str(take_file), "--out",
                 str(tmp_path / "f.bvh")]) == 0
    assert "Frames: 30" in (tmp_path / "f.bvh").read_text()


def test_a_take_by_name_from_the_puppet_folder(take_file, tmp_path, capsys):
    import shutil

    puppet = tmp_path / "frog.xml"
    shutil.copy(FROG, puppet)
    shutil.copy(PUPPETS / "frog.obj", tmp_path / "frog.obj")
    library = TakeLibrary(puppet)
    library.folder.mkdir()
    shutil.copy(take_file, library.path("take-001"))
    assert main(["export", str(puppet), "--take", "take-001", "--out",
                 str(tmp_path / "x.bvh")]) == 0


@pytest.mark.parametrize("args, message", [
    (["--out", "OUT/x.obj"], "unknown export format .obj"),
    (["--out", "OUT/x.mp4", "--size", "641x360"], "even width and height"),
    (["--out", "OUT/x.mp4", "--size", "huge"], "should look like 640x360"),
    (["--out", "OUT/x.glb", "--fps", "0"], "--fps"),
    (["--out", "OUT/missing/x.glb"], "does not exist"),
])
def test_bad_options_are_one_line_and_exit_2(take_file, tmp_path, capsys, args, message):
    args = [a.replace("OUT", str(tmp_path)) for a in args]
    assert main(["export", str(FROG), "--take", str(take_file), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not [p for p in tmp_path.iterdir() if p.is_file()]


def test_a_missing_or_damaged_take_is_one_line(tmp_path, capsys):
    assert main(["export", str(FROG), "--take", str(tmp_path / "none.take"), "--out",
                 str(tmp_path / "x.glb")]) == 2
    assert "no such take file" in capsys.readouterr().err
    bad = tmp_path / "bad.pstake"
    bad.write_bytes(b"PSPERF\x01\x00garbage")
    assert main(["export", str(FROG), "--take", str(bad), "--out",
                 str(tmp_path / "x.glb")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.pstake" in err[0] and "not a usable take" in err[0]


@pytest.mark.gl
def test_a_video_from_the_cli_is_drawn_as_the_studio_starts_while_its_bake_streams_in(
        take_file, tmp_path, capsys):
    """The command line's video has the main view's start look (the camera the studio's view
    opens the puppet with, the floor), rendered frame by frame as the bake hands them over:
    the same pictures as that look drawn from the finished bake."""
    import imageio.v2 as imageio
    import numpy as np
    from takes_support import baked, frog

    from app.widgets.video_export import export_video, start_look

    out = tmp_path / "cli.png"
    assert main(["export", str(FROG), "--take", str(take_file), "--out", str(out),
                 "--size", "96x54"]) == 0
    err = capsys.readouterr().err
    assert "simulating: 100%" in err and "30 frames at 30 fps" in err
    studio = export_video(tmp_path / "studio.png", frog(), baked(1.0), (96, 54),
                          look=start_look(frog(), 96 / 54))
    a, b = sorted((tmp_path / "cli").glob("*.png")), sorted(studio.glob("*.png"))
    assert len(a) == len(b) == 30
    for x, y in zip(a[::7], b[::7], strict=True):
        np.testing.assert_array_equal(imageio.imread(x), imageio.imread(y))
