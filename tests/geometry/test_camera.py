"""Camera model: round trips, known geometry, homography, bird's-eye grid."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import BirdsEyeGrid, Camera, CameraConfig


@pytest.fixture(
    params=[
        CameraConfig(),
        CameraConfig(pitch_deg=20, roll_deg=3, yaw_deg=-4, height_m=0.4, hfov_deg=70),
    ]
)
def camera(request) -> Camera:
    return Camera(request.param)


def test_pixel_ground_pixel_round_trip_below_half_a_pixel(camera: Camera) -> None:
    rng = np.random.default_rng(0)
    u = rng.uniform(0, camera.width - 1, 2000)
    v = rng.uniform(0, camera.height - 1, 2000)
    g = camera.pixel_to_ground(u, v)
    ok = np.all(np.isfinite(g), axis=1)
    assert ok.mean() > 0.4  # the lower part of the image sees the ground
    back = camera.ground_to_pixel(g[ok])
    err = np.hypot(back[:, 0] - u[ok], back[:, 1] - v[ok])
    assert err.max() < 0.5


def test_pixels_above_the_horizon_give_nan(camera: Camera) -> None:
    g = camera.pixel_to_ground([camera.width / 2], [0.0])
    assert np.all(np.isnan(g))
    assert camera.horizon_mask[0].all() and not camera.horizon_mask[-1].any()


def test_level_centre_ray_hits_ground_at_height_over_tan_pitch() -> None:
    cam = Camera(CameraConfig(pitch_deg=15.0, height_m=0.3, forward_m=0.2))
    cx, cy = cam.K[0, 2], cam.K[1, 2]
    x, y = cam.pixel_to_ground(cx, cy)[0]
    assert x == pytest.approx(0.2 + 0.3 / math.tan(math.radians(15.0)), rel=1e-9)
    assert y == pytest.approx(0.0, abs=1e-9)
    # A point to the left of the car appears left of the image centre.
    assert cam.ground_to_pixel(np.array([[3.0, 1.0]]))[0, 0] < cx
    # The horizon of a camera pitched down lies above the centre row by f tan(pitch).
    assert cam.horizon_row() == pytest.approx(
        cy - cam.K[0, 0] * math.tan(math.radians(15.0)), abs=1e-6
    )


def test_homography_equals_projection(camera: Camera) -> None:
    pts = np.array([[1.0, 0.0], [4.0, 1.5], [9.0, -3.0], [2.5, 0.7]])
    H = camera.ground_homography()
    hom = np.column_stack([pts, np.ones(len(pts))]) @ H.T
    np.testing.assert_allclose(hom[:, :2] / hom[:, 2:], camera.ground_to_pixel(pts), atol=1e-9)


def test_birds_eye_grid_places_a_pixel_region_where_the_camera_sees_it() -> None:
    cam = Camera()
    grid = BirdsEyeGrid(cam, x_range=(0.0, 12.0), y_range=(-5.0, 5.0), resolution=0.1)
    assert grid.shape == (100, 120) and grid.centres.shape == (100, 120, 2)
    # Class 1 = pixels whose ground point lies 3..5 m ahead and left of the centre line.
    vv, uu = np.mgrid[0 : cam.height, 0 : cam.width]
    g = cam.pixel_to_ground(uu.ravel(), vv.ravel()).reshape(cam.height, cam.width, 2)
    inside = (g[..., 0] > 3) & (g[..., 0] < 5) & (g[..., 1] > 0)
    scores = np.stack([~inside, inside]).astype(np.float32)
    out = grid.project(scores)
    assert out.shape == (2, 100, 120)
    cx, cy = grid.centres[..., 0], grid.centres[..., 1]
    core = grid.visible & (cx > 3.3) & (cx < 4.3) & (cy > 0.3) & (cy < 2.0)
    away = grid.visible & ((cx < 2.5) | (cx > 6.0) | (cy < -0.3))
    assert out[1][core].min() > 0.99
    assert out[1][away].max() < 0.01
    np.testing.assert_allclose(out.sum(axis=0)[grid.visible], 1.0, atol=1e-5)
    assert not grid.visible[:, 0].any()  # just ahead of the rear axle is below the image
    assert grid.visible[50, 60]


def test_scores_on_a_coarser_grid_project_where_their_cells_lie() -> None:
    """A segmenter's 80x60 output grid covers the 320x240 frame: each cell centre of the
    bird's-eye grid samples it where its pixel falls, as if the scores were upsampled."""
    cam = Camera()
    grid = BirdsEyeGrid(cam, x_range=(0.0, 12.0), y_range=(-5.0, 5.0), resolution=0.1)
    rows, cols = np.mgrid[0:60, 0:80]
    centre = cam.pixel_to_ground((cols.ravel() + 0.5) * 4 - 0.5, (rows.ravel() + 0.5) * 4 - 0.5)
    g = centre.reshape(60, 80, 2)
    inside = (g[..., 0] > 3) & (g[..., 0] < 5) & (g[..., 1] > 0)
    coarse = np.stack([~inside, inside]).astype(np.float32)
    out = grid.project(coarse)
    from adverbnav.perception.segmenter import frame_scores

    fine = grid.project(frame_scores(coarse, cam.height, cam.width))  # upsampled, then sampled
    cx, cy = grid.centres[..., 0], grid.centres[..., 1]
    core = grid.visible & (cx > 3.4) & (cx < 4.3) & (cy > 0.4) & (cy < 2.0)
    assert out[1][core].mean() > 0.95 and fine[1][core].mean() > 0.95
    assert np.mean(np.abs(out - fine)[:, grid.visible]) < 0.01


def test_bad_settings_raise_config_errors() -> None:
    with pytest.raises(ConfigError, match="hfov_deg"):
        CameraConfig(hfov_deg=200)
    with pytest.raises(ConfigError, match="height_m"):
        CameraConfig(height_m=0.0)
    with pytest.raises(ConfigError, match="resolution"):
        BirdsEyeGrid(Camera(), resolution=0.0)
    with pytest.raises(ConfigError, match="shape"):
        BirdsEyeGrid(Camera()).project(np.zeros((2, 10, 10)))
    with pytest.raises(ConfigError, match="shape"):
        BirdsEyeGrid(Camera()).project(np.zeros((10, 10)))
