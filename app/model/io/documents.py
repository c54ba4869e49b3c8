"""Open any file the studio accepts as a puppet document: a puppet XML, or a bare mesh that
becomes a new, unrigged puppet with a freshly built inner layer."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from app.model.errors import MeshVolumeError, PuppetFileError
from app.model.puppet import InnerLayerParameters, Puppet, default_inner_parameters

Progress = Callable[[float, str], None]

PUPPET_SUFFIXES = (".xml",)


def accepted_suffixes() -> tuple[str, ...]:
    from app.model.io.mesh_io import MESH_SUFFIXES

    return PUPPET_SUFFIXES + tuple(MESH_SUFFIXES)


def open_document(path: str | Path, progress: Progress | None = None) -> Puppet:
    """Load ``path`` as a puppet; raises :class:`PuppetFileError` naming the file."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in PUPPET_SUFFIXES:
        from app.model.io.puppet_xml import load_puppet

        return load_puppet(path, progress=progress)
    if suffix in accepted_suffixes():
        return puppet_from_mesh(path, progress=progress)
    raise PuppetFileError(
        path, f"is not a file the studio can open (use one of {', '.join(accepted_suffixes())})"
    )


def puppet_from_mesh(
    path: str | Path,
    parameters: InnerLayerParameters | None = None,
    unit_normalize: bool = False,
    progress: Progress | None = None,
) -> Puppet:
    """A new puppet from a mesh file: the hull, its inner layer (``parameters``, default:
    :func:`default_inner_parameters` for the hull's size), an empty rig."""
    from app.model.inner_layer import build_inner_layer
    from app.model.io.mesh_io import load_mesh

    path = Path(path)
    loading = None if progress is None else (lambda f, text: progress(0.3 * f, text))
    building = None if progress is None else (lambda f, text: progress(0.3 + 0.7 * f, text))
    hull = load_mesh(path, unit_normalize=unit_normalize, progress=loading)
    try:
        if parameters is None:  # a new puppet: the default density scales with the hull
            parameters = default_inner_parameters(len(hull.vertices))
        inner = build_inner_layer(hull, parameters, progress=building)
    except MeshVolumeError as exc:
        raise PuppetFileError(path, str(exc)) from None
    return Puppet(
        hull=hull,
        inner_layer=inner,
        name=path.stem,
        mesh_path=str(path.resolve()),  # absolute until saved; the saver relativises it
        unit_normalize=unit_normalize,
        path=None,
    )


def validate_document(path: str | Path) -> list[PuppetFileError]:
    """Every problem found in ``path`` (empty when it opens cleanly). A puppet XML is checked
    against the schema and for sound references; a mesh must load and hold a volume."""
    path = Path(path)
    if path.suffix.lower() in PUPPET_SUFFIXES:
        from app.model.io.puppet_xml import validate_file

        return list(validate_file(path))
    try:
        open_document(path)
    except PuppetFileError as error:
        return [error]
    return []
