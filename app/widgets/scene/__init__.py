"""The viewports' scene: per-layer render items, Qt-free picking and layout, and the editing
gizmos (THESIS §8)."""
