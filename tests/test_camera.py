"""The orbit camera's maths (Qt-free): what the artist sees when framing, orbiting, zooming."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from app.widgets.camera import PITCH_LIMIT, OrbitCamera


def _to_ndc(camera: OrbitCamera, aspect: float, points: np.ndarray) -> np.ndarray:
    homogeneous = np.c_[points, np.ones(len(points))]
    clip = (camera.projection_matrix(aspect) @ camera.view_matrix() @ homogeneous.T).T
    assert np.all(clip[:, 3] > 0), "a point is behind the camera"
    return clip[:, :3] / clip[:, 3:4]


def _corners(bounds: np.ndarray) -> np.ndarray:
    return np.array([[bounds[i][0], bounds[j][1], bounds[k][2]]
                     for i, j, k in itertools.product((0, 1), repeat=3)])


@pytest.mark.parametrize("aspect", [0.5, 1.0, 16 / 9, 3.0])
@pytest.mark.parametrize("yaw,pitch", [(0.0, 0.0), (1.0, 0.6), (4.0, -1.2)])
def test_frame_puts_every_corner_of_the_bounds_inside_the_frustum(aspect, yaw, pitch):
    bounds = np.array([[10.0, -3.0, 100.0], [14.0, 9.0, 101.0]])  # off-centre, far from origin
    camera = OrbitCamera(yaw=yaw, pitch=pitch)
    camera.frame(bounds, aspect)
    ndc = _to_ndc(camera, aspect, _corners(bounds))
    assert np.all(np.abs(ndc) < 1.0), ndc
    # ... and the object fills the view sensibly: not a speck in the middle
    assert np.abs(ndc[:, :2]).max() > 0.25


def test_frame_centres_the_bounds():
    bounds = np.array([[-5.0, 2.0, 7.0], [-1.0, 4.0, 9.0]])
    camera = OrbitCamera()
    camera.frame(bounds, 1.5)
    centre = _to_ndc(camera, 1.5, bounds.mean(axis=0, keepdims=True))[0]
    assert np.allclose(centre[:2], 0.0, atol=1e-9)


def test_frame_of_a_degenerate_box_still_gives_a_usable_camera():
    camera = OrbitCamera()
    camera.frame(np.zeros((2, 3)), 1.0)
    assert camera.distance > 0 and math.isfinite(camera.distance)
    near, far = camera.clip_planes()
    assert 0 < near < camera.distance < far


def test_orbit_keeps_the_distance_to_the_target():
    camera = OrbitCamera(target=np.array([1.0, 2.0, 3.0]), distance=4.0)
    for d_yaw, d_pitch in [(0.3, 0.2), (-2.0, 0.5), (5.0, -3.0)]:
        camera.orbit(d_yaw, d_pitch)
        assert np.linalg.norm(camera.eye() - camera.target) == pytest.approx(4.0)
    assert abs(camera.pitch) <= PITCH_LIMIT


def test_orbit_moves_the_eye_and_stops_short_of_the_pole():
    camera = OrbitCamera()
    before = camera.eye()
    camera.orbit(0.5, 0.0)
    assert not np.allclose(camera.eye(), before)
    camera.orbit(0.0, 10.0)  # far past straight-down
    assert camera.pitch == pytest.approx(PITCH_LIMIT)
    assert np.all(np.isfinite(camera.view_matrix()))


def test_zoom_clamps_to_the_scene_scaled_limits():
    camera = OrbitCamera()
    camera.frame(np.array([[0.0, 0.0, 0.0], [2.0, 2.0, 2.0]]), 1.0)
    for _ in range(200):
        camera.zoom(0.5)
    assert camera.distance == pytest.approx(camera.min_distance)
    for _ in range(200):
        camera.zoom(2.0)
    assert camera.distance == pytest.approx(camera.max_distance)
    camera.zoom(0.0)  # nonsense factors are ignored, not turned into a zero distance
    camera.zoom(float("nan"))
    assert camera.distance == pytest.approx(camera.max_distance)


def test_pan_keeps_the_view_direction_and_moves_the_target_sideways():
    camera = OrbitCamera(yaw=0.7, pitch=0.3, distance=5.0)
    forward = camera.forward()
    camera.pan(0.25, 0.0)
    assert np.allclose(camera.forward(), forward)
    moved = camera.target
    assert np.linalg.norm(moved) > 0
    assert abs(np.dot(moved, forward)) < 1e-9  # in the view plane
    # dragging right slides the scene right: the old target is now left of centre
    ndc = _to_ndc(camera, 1.0, np.zeros((1, 3)))[0]
    assert ndc[0] == pytest.approx(0.5)  # 0.25 of the height = half the NDC range (aspect 1)


def test_view_matrix_is_a_rigid_transform_putting_the_eye_at_the_origin():
    camera = OrbitCamera(target=np.array([3.0, -1.0, 2.0]), distance=7.0, yaw=2.0, pitch=-0.4)
    view = camera.view_matrix()
    assert np.allclose(view[:3, :3] @ view[:3, :3].T, np.identity(3))
    assert np.allclose((view @ np.r_[camera.eye(), 1.0])[:3], 0.0)
    # the target lies straight ahead, down -Z in eye space
    target_eye = (view @ np.r_[camera.target, 1.0])[:3]
    assert np.allclose(target_eye, [0.0, 0.0, -7.0])
