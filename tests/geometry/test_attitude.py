"""Attitude-aware projection: it reduces to the flat one when the body sits on the plane,
and undoes a body pitch that the flat projection mistakes for distance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.geometry.attitude import AttitudeProjector, GroundPlane, level_from_body
from adverbnav.geometry.camera import Camera


def _pixels(cam: Camera) -> tuple[np.ndarray, np.ndarray]:
    u, v = np.meshgrid(np.arange(0, cam.width, 20.0), np.arange(cam.height * 0.6, cam.height, 10.0))
    return u.ravel(), v.ravel()


def test_level_body_on_level_ground_is_the_flat_projection() -> None:
    cam = Camera()
    u, v = _pixels(cam)
    np.testing.assert_allclose(
        AttitudeProjector(cam).pixel_to_ground(u, v, 0.0, 0.0), cam.pixel_to_ground(u, v), atol=1e-9
    )


def test_body_on_a_slope_with_the_slope_as_plane_is_the_flat_projection_levelled() -> None:
    cam = Camera()
    u, v = _pixels(cam)
    roll, pitch = 0.08, -0.12
    R = level_from_body(roll, pitch)
    got = AttitudeProjector(cam).pixel_to_ground(u, v, roll, pitch, R[:, 2])
    flat = cam.pixel_to_ground(u, v)
    want = (np.column_stack([flat, np.zeros(len(flat))]) @ R.T)[:, :2]
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_body_pitch_on_level_ground_is_undone() -> None:
    cam = Camera()
    point = np.array([[5.0, 0.5]])
    pitch = math.radians(2.0)  # nose down, as when braking
    R = level_from_body(0.0, pitch)
    # Where the point appears to a camera on a body pitched down by 2 degrees.
    c = R @ cam.position
    p_body = R.T @ (np.array([5.0, 0.5, 0.0]) - c) + cam.position
    u, v = (cam.K @ (cam.R_cv @ (p_body - cam.position)))[:2] / (
        cam.R_cv @ (p_body - cam.position)
    )[2]
    flat = cam.pixel_to_ground(u, v)
    fixed = AttitudeProjector(cam).pixel_to_ground(u, v, 0.0, pitch)
    assert np.hypot(*(flat - point)[0]) > 0.5
    np.testing.assert_allclose(fixed, point, atol=1e-6)


def test_ground_plane_low_pass_keeps_the_slope_across_a_turn() -> None:
    plane = GroundPlane("under", tau_s=1.0)
    slope = level_from_body(0.1, 0.0)[:, 2]  # rising to the right of heading 0
    for k in range(200):
        yaw = 0.02 * k
        # The same world slope seen from the turning car: rotate the world normal into its frame.
        c, s = math.cos(yaw), math.sin(yaw)
        n_h = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]]) @ slope
        roll, pitch = math.atan2(-n_h[1], n_h[2]), math.atan2(n_h[0], n_h[2])
        plane.update(0.02 * k, roll, pitch, yaw)
    n = plane.normal(yaw)
    assert n == pytest.approx(n_h, abs=1e-3)
    assert GroundPlane("level").normal(1.0) == pytest.approx([0.0, 0.0, 1.0])


def test_ground_to_pixel_inverts_pixel_to_ground_and_the_grid_can_be_re_aimed() -> None:
    from adverbnav.geometry.camera import BirdsEyeGrid

    cam = Camera()
    u, v = _pixels(cam)
    proj = AttitudeProjector(cam)
    normal = level_from_body(0.05, -0.08)[:, 2]
    pts = proj.pixel_to_ground(u, v, 0.03, 0.02, normal)
    back = proj.ground_to_pixel(pts, 0.03, 0.02, normal)
    np.testing.assert_allclose(back, np.column_stack([u, v]), atol=1e-6)
    grid = BirdsEyeGrid(cam)
    flat = (grid._mapx.copy(), grid._mapy.copy(), grid.visible.copy())
    grid.set_attitude(0.0, math.radians(2.0))
    assert np.abs(grid._mapy[grid.visible & flat[2]] - flat[1][grid.visible & flat[2]]).max() > 3
    grid.set_attitude(0.0, 0.0)
    np.testing.assert_allclose(grid._mapx, flat[0], atol=1e-3)
    np.testing.assert_allclose(grid._mapy, flat[1], atol=1e-3)
    np.testing.assert_array_equal(grid.visible, flat[2])


@pytest.mark.parametrize("pitch_deg", [3.0, -3.0])
def test_a_landmark_sighted_by_a_pitched_camera_is_placed_by_the_aimed_camera(pitch_deg) -> None:
    """A body pitched 3 deg nose down (braking) or up (accelerating) on level ground: the true
    camera (built independently from a re-mounted calibration) looks 3 deg lower or higher. The flat projection puts a
    landmark 8 m ahead beyond the horizon or at a third of its distance; the camera aimed by
    the IMU's pitch puts it where it stands."""
    from dataclasses import replace

    from adverbnav.geometry.attitude import AimedCamera
    from adverbnav.perception.landmarks import find_blob

    calibrated = Camera(Camera().config.resized(1280, 960))
    # the body turns about the rear axle: the optical centre moves with it
    forward, _, height = level_from_body(0.0, math.radians(pitch_deg)) @ calibrated.position
    true = Camera(
        replace(calibrated.config, pitch_deg=calibrated.config.pitch_deg + pitch_deg,
                forward_m=float(forward), height_m=float(height))
    )  # fmt: skip
    base = np.array([8.0, 1.0])  # the landmark's bottom edge, vehicle frame (m)
    u, v = true.ground_to_pixel(base)[0]
    class_map = np.zeros((960, 1280), np.uint8)
    bottom = int(round(v - 0.5))
    class_map[bottom - 80 : bottom + 1, int(u) - 30 : int(u) + 31] = 3
    aimed_camera = AimedCamera(calibrated, 0.0, math.radians(pitch_deg))
    flat = find_blob(class_map, 3, calibrated)
    aimed = find_blob(class_map, 3, aimed_camera)
    if pitch_deg > 0:
        assert flat.distance_m > 20.0  # nose down: the base looks farther (here: no ground)
    else:
        assert flat.distance_m < 4.0  # nose up: the base looks nearer
    assert np.hypot(*(np.array(aimed.ground) - base)) < 0.25
    assert aimed.distance_m == pytest.approx(np.hypot(*base), abs=0.25)


def test_the_aimed_camera_is_the_projector_behind_the_camera_interface() -> None:
    from adverbnav.geometry.attitude import AimedCamera

    cam = Camera()
    u, v = _pixels(cam)
    roll, pitch = 0.05, -0.1
    normal = level_from_body(0.02, -0.08)[:, 2]
    aimed = AimedCamera(cam, roll, pitch, normal)
    proj = AttitudeProjector(cam)
    got = aimed.pixel_to_ground(u, v)
    np.testing.assert_allclose(got, proj.pixel_to_ground(u, v, roll, pitch, normal))
    ok = np.isfinite(got[:, 0])
    np.testing.assert_allclose(
        aimed.ground_to_pixel(got[ok]), np.column_stack([u, v])[ok], atol=1e-6
    )
    # its rays are the body's rays levelled, from the levelled optical centre
    R = level_from_body(roll, pitch)
    np.testing.assert_allclose(aimed.rays(u, v), cam.rays(u, v) @ R.T, atol=1e-12)
    np.testing.assert_allclose(aimed.position, R @ cam.position)
    np.testing.assert_allclose(
        AimedCamera(cam, 0.0, 0.0).pixel_to_ground(u, v), cam.pixel_to_ground(u, v), atol=1e-9
    )
