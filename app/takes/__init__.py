"""Takes: record, layer, play back and bake performances (Qt-free; see take.py, playback.py,
bake.py)."""
