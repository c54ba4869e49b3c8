"""File formats, all in one place: meshes (trimesh) and puppet XML (lxml)."""
