"""The command line as a user meets it: exit codes, one-line errors, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from conftest import PUPPETS, REPO

from app import __version__
from app.cli import main


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "app", *args], cwd=REPO, capture_output=True,
                          text=True, timeout=300)


def test_validate_accepts_every_sample_puppet(sample_puppets: list[Path]) -> None:
    result = run_cli("validate", *map(str, sample_puppets))
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


def test_validate_names_file_and_line_of_a_truncated_puppet(tmp_path: Path) -> None:
    text = (PUPPETS / "frog.xml").read_text(encoding="utf-8")
    cut = tmp_path / "frog.xml"
    cut.write_text(text[: len(text) // 2], encoding="utf-8")
    result = run_cli("validate", str(PUPPETS / "egg.xml"), str(cut))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    path, line, message = lines[0].split(":", 2)
    assert path == str(cut) and int(line) > 1 and message.strip()
    assert "Traceback" not in result.stderr


def test_info_json_counts_the_frog(capsys) -> None:
    assert main(["info", str(PUPPETS / "frog.xml"), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    for key in ("hull_vertices", "inner_points", "bones", "boxes", "connections", "links",
                "fingers"):
        assert isinstance(summary[key], int), key
    assert summary["hull_vertices"] > summary["inner_points"] > 10
    assert summary["bones"] >= 4 and summary["connections"] >= 2
    assert summary["fingers"] == 5


def test_info_on_a_bad_mesh_prints_one_line_and_exits_2(tmp_path: Path, capsys) -> None:
    junk = tmp_path / "broken.obj"
    junk.write_bytes(b"\x00\xff not a mesh \x00" * 20)
    assert main(["info", str(junk)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(str(junk))


def test_info_on_a_missing_file_exits_2(tmp_path: Path, capsys) -> None:
    assert main(["info", str(tmp_path / "nowhere.xml")]) == 2
    assert str(tmp_path / "nowhere.xml") in capsys.readouterr().err


def test_version_prints_the_package_version() -> None:
    result = run_cli("--version")
    assert result.returncode == 0 and __version__ in result.stdout
