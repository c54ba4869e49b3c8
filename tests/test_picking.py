"""Picking by ray casting, without Qt: the ray through a pixel finds what is drawn there."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from conftest import PUPPETS

from app.model.io.documents import open_document
from app.widgets.camera import OrbitCamera, OrthoCamera
from app.widgets.scene import picking
from app.widgets.scene.layout import build_layout

W, H = 400, 300


def pixel_of(camera, point) -> tuple[float, float]:
    m = camera.projection_matrix(W / H) @ camera.view_matrix()
    p = m @ np.append(point, 1.0)
    ndc = p[:3] / p[3]
    return (ndc[0] + 1) / 2 * W, (1 - ndc[1]) / 2 * H


def ray(camera, x, y, pixels=picking.PICK_PIXELS):
    return picking.ray_from_pixel(camera.view_matrix(), camera.projection_matrix(W / H), x, y,
                                  W, H, pixels)


@pytest.fixture(scope="module")
def frog():
    return open_document(PUPPETS / "frog.xml")


@pytest.mark.parametrize("camera", [OrbitCamera(target=np.array([0.1, 0.5, 0.0])),
                                    OrthoCamera("front"), OrthoCamera("side"),
                                    OrthoCamera("top")], ids=["persp", "front", "side", "top"])
def test_the_ray_through_a_points_pixel_passes_through_the_point(camera):
    point = np.array([0.3, 0.7, -0.2])
    r = ray(camera, *pixel_of(camera, point))
    t = (point - r.origin) @ r.direction
    assert t > 0
    assert np.linalg.norm(r.at(t) - point) < 1e-6
    # and a pixel 20 px away misses it at the default tolerance, one 4 px away hits
    x, y = pixel_of(camera, point)
    assert picking.nearest_point(ray(camera, x + 20, y), point[None]) is None
    assert picking.nearest_point(ray(camera, x + 4, y), point[None]) is not None


def test_the_nearest_of_two_points_on_the_ray_wins():
    cam = OrthoCamera("front")
    near, far = np.array([0.0, 0.0, 0.5]), np.array([0.0, 0.0, -0.5])
    r = ray(cam, *pixel_of(cam, near))
    index, _ = picking.nearest_point(r, np.array([far, near]))
    assert index == 1


def test_a_segment_is_hit_along_its_length_not_beyond_its_ends():
    cam = OrthoCamera("front")
    a, b = np.array([-0.5, 0.0, 0.0]), np.array([0.5, 0.0, 0.0])
    x, y = pixel_of(cam, np.array([0.2, 0.0, 0.0]))
    hit = picking.segment_hit(ray(cam, x, y + 3), a, b)
    assert hit is not None and abs(hit[1][0] - 0.2) < 0.02
    x, y = pixel_of(cam, np.array([0.9, 0.0, 0.0]))
    assert picking.segment_hit(ray(cam, x, y), a, b) is None


def test_hull_depth_is_inside_a_closed_mesh():
    box = trimesh.creation.box(extents=(1.0, 1.0, 2.0))
    cam = OrthoCamera("front")
    r = ray(cam, *pixel_of(cam, np.array([0.1, 0.2, 0.0])))
    ts = picking.ray_triangles(r, box.vertices, box.faces)
    assert len(ts) == 2
    inside = r.at(picking.hull_depth(r, box.vertices, box.faces))
    assert box.contains([inside])[0]
    assert abs(inside[2]) < 1e-6  # halfway between the z = +1 and z = -1 faces
    off = ray(cam, *pixel_of(cam, np.array([2.0, 2.0, 0.0])))
    assert picking.hull_depth(off, box.vertices, box.faces) is None


def test_closest_on_line_follows_the_cursor_along_an_axis():
    cam = OrthoCamera("front")
    r = ray(cam, *pixel_of(cam, np.array([0.37, 0.9, 0.0])))
    s = picking.closest_on_line(r, np.zeros(3), np.array([1.0, 0.0, 0.0]))
    assert s == pytest.approx(0.37, abs=1e-6)


def test_pick_on_the_frog_finds_nodes_bones_effectors_and_handles(frog):
    cam = OrthoCamera("front")
    cam.frame(frog.hull.bounds, W / H)
    layout = build_layout(frog, None, selected_element=0, active_connection=1, posed=False)
    mid = frog.rig.bones[4].midpoint
    hit = picking.pick(layout, ray(cam, *pixel_of(cam, mid)), kinds={"bone"})
    assert hit is not None and hit.kind == "bone" and hit.key == (4,)
    tail = frog.rig.bones[3].end
    hit = picking.pick(layout, ray(cam, *pixel_of(cam, tail)), kinds={"node"})
    assert hit is not None and hit.key == (3, 1)
    # the selected bone shows six influence handles; the +z (along the bone) one is grabbed
    handles = layout.handles_of("influence")
    assert len(handles) == 6
    hit = picking.pick(layout, ray(cam, *pixel_of(cam, handles[5].position)))
    assert hit is not None and hit.kind == "influence" and hit.key == (0, 5)
    # effectors sit on the chains' leaf ends
    assert {e.element_id for e in layout.effectors} == {0, 2, 3, 5}
    eff = next(e for e in layout.effectors if e.element_id == 5)
    hit = picking.pick(layout, ray(cam, *pixel_of(cam, eff.position)), kinds={"effector"})
    assert hit is not None and hit.key == (5,)
    # the rotation point and the magnets are grabbable
    rp = frog.hand.rotation_point
    hit = picking.pick(layout, ray(cam, *pixel_of(cam, rp)), kinds={"rotation_point"})
    assert hit is not None and hit.kind == "rotation_point"
    assert len(layout.handles_of("magnet")) == 2 * len(frog.rig.bones)
    # empty space picks nothing
    assert picking.pick(layout, ray(cam, 2.0, 2.0)) is None


def test_ortho_camera_frames_bounds_and_pans_under_the_cursor():
    cam = OrthoCamera("top")
    bounds = np.array([[-1.0, 0.0, -3.0], [1.0, 2.0, 3.0]])
    cam.frame(bounds, W / H)
    ys = []
    for corner in ([-1.0, 1.0, -3.0], [1.0, 1.0, 3.0]):
        x, y = pixel_of(cam, np.array(corner))
        assert 0 <= x <= W and 0 <= y <= H
        ys.append(y)
    assert abs(ys[1] - ys[0]) > 0.7 * H  # the long side (z, screen up) nearly fills the view
    before = pixel_of(cam, np.zeros(3))
    cam.pan(0.1, 0.0)
    after = pixel_of(cam, np.zeros(3))
    assert after[0] - before[0] == pytest.approx(0.1 * H, rel=1e-6)
    h0 = cam.half_height
    cam.zoom(0.5)
    assert cam.half_height == pytest.approx(0.5 * h0)
    with pytest.raises(ValueError):
        OrthoCamera("diagonal")
