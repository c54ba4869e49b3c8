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
