"""Opening dense meshes: file → hull → inner layer, the way the studio opens a bare mesh.

Icospheres of 10k, 41k and 164k vertices, the shared cheburashka as it is and subdivided to
107k and 1.7M vertices (binary PLY files written to a temporary folder). Per mesh: seconds to
load, seconds to build the inner layer, and the longest wait between two progress reports
(how long a Cancel can take). The peer, side by side: the exact method (a ray and a ball for
every vertex) on the 10k sphere, which the bounded subset replaces above
``MAX_BALL_VERTICES``.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

SUMMARY = "open dense meshes (10k..1.7M vertices): load + inner layer seconds, progress gaps"
GOAL_164K_S = 20.0  # load + inner layer of the 164k sphere
GOAL_1M7_S = 60.0  # ... of the 1.7M-vertex cheburashka
GOAL_GAP_S = 10.0  # longest wait between two progress reports (Cancel answers within it)
SHARED = Path(__file__).resolve().parents[3] / "shared" / "meshes" / "cheburashka.obj"


def _meshes(folder: Path) -> list[tuple[str, Path]]:
    import trimesh

    out = []
    for label, level in (("icosphere 10k", 5), ("icosphere 41k", 6), ("icosphere 164k", 7)):
        path = folder / f"ico{level}.ply"
        trimesh.creation.icosphere(subdivisions=level).export(path)
        out.append((label, path))
    if SHARED.exists():
        out.append(("cheburashka (shared)", SHARED))
        mesh = trimesh.load(SHARED, process=False)
        for times, label in ((2, "cheburashka 107k"), (4, "cheburashka 1.7M")):
            dense = mesh
            for _ in range(times):
                dense = dense.subdivide()
            path = folder / f"cheburashka{times}.ply"
            dense.export(path)
            out.append((label, path))
    return out


def _open(path: Path) -> dict[str, float]:
    from app.model.inner_layer import build_inner_layer
    from app.model.io.mesh_io import load_mesh

    last, gap = [time.perf_counter()], [0.0]

    def progress(_fraction: float, _text: str) -> None:
        now = time.perf_counter()
        gap[0] = max(gap[0], now - last[0])
        last[0] = now

    start = time.perf_counter()
    hull = load_mesh(path, progress=progress)
    loaded = time.perf_counter()
    inner = build_inner_layer(hull, progress=progress)
    done = time.perf_counter()
    return {"vertices": len(hull.vertices), "load_s": loaded - start,
            "inner_s": done - loaded, "total_s": done - start, "longest_gap_s": gap[0],
            "inner_points": len(inner.points)}


def _exact(path: Path) -> float:
    """The exact method on the same mesh: every vertex measured (the subset switched off)."""
    from app.model import inner_layer
    from app.model.io.mesh_io import load_mesh

    hull = load_mesh(path)
    saved = inner_layer.MAX_BALL_VERTICES
    inner_layer.MAX_BALL_VERTICES = len(hull.vertices)
    try:
        start = time.perf_counter()
        inner_layer.build_inner_layer(hull)
        return time.perf_counter() - start
    finally:
        inner_layer.MAX_BALL_VERTICES = saved


def run(as_json: bool) -> int:
    results: dict[str, object] = {}
    with tempfile.TemporaryDirectory(prefix="puppet-bench-") as folder:
        meshes = _meshes(Path(folder))
        for label, path in meshes:
            results[label] = _open(path)
        results["exact method, icosphere 10k: inner s"] = _exact(meshes[0][1])
    ico = results["icosphere 164k"]["total_s"]  # type: ignore[index]
    dense = results.get("cheburashka 1.7M")
    gaps = [r["longest_gap_s"] for r in results.values() if isinstance(r, dict)]
    results["goal_164k_met"] = ico <= GOAL_164K_S
    results["goal_1m7_met"] = None if dense is None else dense["total_s"] <= GOAL_1M7_S
    results["goal_gap_met"] = max(gaps) <= GOAL_GAP_S
    if as_json:
        print(json.dumps(results, indent=2))
        return 0
    print(f"{'mesh':<22} {'vertices':>9} {'load s':>7} {'inner s':>8} {'total s':>8} "
          f"{'gap s':>6}")
    for label, r in results.items():
        if isinstance(r, dict):
            print(f"{label:<22} {r['vertices']:9d} {r['load_s']:7.2f} {r['inner_s']:8.2f} "
                  f"{r['total_s']:8.2f} {r['longest_gap_s']:6.2f}")
    subset = results["icosphere 10k"]["inner_s"]  # type: ignore[index]
    exact = results["exact method, icosphere 10k: inner s"]
    print(f"exact method on the 10k sphere: {exact:.2f} s ({exact / subset:.1f}x the subset)")
    if dense is None:
        print(f"the cheburashka rows need {SHARED} (not found)")
    print(f"goals: 164k opens in <= {GOAL_164K_S:g} s: {results['goal_164k_met']}; 1.7M in <= "
          f"{GOAL_1M7_S:g} s: {results['goal_1m7_met']}; progress every <= {GOAL_GAP_S:g} s: "
          f"{results['goal_gap_met']}")
    return 0
