"""Shared fixtures: paths of the repository, its sample puppets and the third-party meshes in
../shared/meshes (tests that need those skip when ../shared is absent)."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PUPPETS = REPO / "resources" / "puppets"
SHARED_MESHES = REPO.parent / "shared" / "meshes"


@pytest.fixture
def shared_meshes() -> Path:
    if not SHARED_MESHES.is_dir():
        pytest.skip("../shared/meshes is absent")
    return SHARED_MESHES


@pytest.fixture
def sample_puppets() -> list[Path]:
    found = sorted(PUPPETS.glob("*.xml"))
    assert found, f"no sample puppets in {PUPPETS}"
    return found


@pytest.fixture(autouse=True)
def private_user_dirs(tmp_path_factory: pytest.TempPathFactory,
                      monkeypatch: pytest.MonkeyPatch) -> None:
    """No test ever reads or writes the real user's settings or glove profiles, and every
    test sees the English UI whatever the machine's locale (tests that want German ask)."""
    home = tmp_path_factory.mktemp("user")
    monkeypatch.setenv("PUPPET_STUDIO_SETTINGS_DIR", str(home / "settings"))
    monkeypatch.setenv("PUPPET_STUDIO_CONFIG_DIR", str(home / "config"))
    monkeypatch.setenv("PUPPET_STUDIO_LANGUAGE", "en")
