"""Renderer: its ground geometry is the camera model's; labels match what the image shows."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.geometry.camera import Camera, CameraConfig
from adverbnav.sim.classes import CLASS_IDS
from adverbnav.sim.render import Lighting, RenderConfig, Renderer
from adverbnav.sim.world import World, load_scenario, parse_scenario

CHECKER = {
    "name": "checker",
    "bounds": [-20.0, -30.0, 60.0, 30.0],
    "background": {"material": "grass"},
    # Squares of alternating materials, so that any geometric error shows in the labels.
    "areas": [
        {
            "material": m,
            "polygon": [[x, y], [x + 2.0, y], [x + 2.0, y + 2.0], [x, y + 2.0]],
        }
        for i, x in enumerate(np.arange(0.0, 30.0, 2.0).tolist())
        for j, y in enumerate(np.arange(-10.0, 10.0, 2.0).tolist())
        for m in [("mud", "sandy road", "gravel road")[(i + 2 * j) % 3]]
    ],
    "roads": [],
    "start": {"at": [-1.0, 0.5], "heading_deg": 8.0},
}


@pytest.mark.parametrize(
    "cfg",
    [
        CameraConfig(),
        CameraConfig(pitch_deg=18.0, roll_deg=2.5, yaw_deg=-3.0, height_m=0.4, hfov_deg=75.0),
    ],
)
def test_renderer_ground_agrees_with_the_camera_model(cfg: CameraConfig) -> None:
    world = World(parse_scenario(CHECKER))
    cam = Camera(cfg)
    x, y, yaw = world.start_pose
    frame = Renderer(world, cam, RenderConfig(hood=False)).render(x, y, yaw)
    vv, uu = np.mgrid[0 : cam.height, 0 : cam.width]
    g = cam.pixel_to_ground(uu.ravel(), vv.ravel())
    ok = np.isfinite(g[:, 0]) & (np.hypot(g[:, 0], g[:, 1]) < 20.0)
    c, s = math.cos(yaw), math.sin(yaw)
    wx = x + c * g[ok, 0] - s * g[ok, 1]
    wy = y + s * g[ok, 0] + c * g[ok, 1]
    expected = np.array([world.material_id_at(a, b) for a, b in zip(wx, wy, strict=True)])
    got = frame.labels.ravel()[ok]
    assert ok.sum() > 20000
    # Only pixels within a texel (5 cm) of a square's edge may differ.
    assert (got == expected).mean() > 0.995
    assert np.all(frame.labels[cam.horizon_mask] == CLASS_IDS["sky"])


def test_labels_match_the_image_for_sky_hood_and_billboards() -> None:
    world = World(load_scenario("short_road"))
    cam = Camera()
    rend = Renderer(world, cam)
    frame = rend.render(8.0, 0.0, 0.0)
    lab, img = frame.labels, frame.image.astype(int)
    car = lab == CLASS_IDS["parked car"]
    hood = lab == CLASS_IDS["vehicle"]
    sky = lab == CLASS_IDS["sky"]
    assert car.sum() > 300  # the parked car, 12 m ahead and to the left
    cols = np.flatnonzero(car.any(axis=0))
    assert cols.mean() < cam.width / 2
    # The car's pixels look like a car, not like the asphalt or grass around it.
    around = (lab == CLASS_IDS["asphalt road"]) | (lab == CLASS_IDS["grass"])
    assert np.abs(img[car].mean(axis=0) - img[around].mean(axis=0)).sum() > 30
    assert hood[-1].all() and not hood[: int(0.8 * cam.height)].any()
    assert sky[0].all() and img[sky][:, 2].mean() > img[~sky & ~hood][:, 2].mean()
    # The same pose renders the same bytes; another pose does not.
    assert np.array_equal(rend.render(8.0, 0.0, 0.0).image, frame.image)
    assert not np.array_equal(rend.render(9.0, 0.0, 0.0).image, frame.image)


def test_lighting_and_noise_change_the_image_but_not_the_labels() -> None:
    world = World(load_scenario("short_road"))
    rend = Renderer(world, Camera())
    plain = rend.render(5.0, 0.0, 0.1)
    lit = rend.render(
        5.0,
        0.0,
        0.1,
        Lighting(gain=1.3, gamma=0.9, noise_std=4.0, blur_px=5),
        rng=np.random.default_rng(1),
    )
    assert np.array_equal(plain.labels, lit.labels)
    assert lit.image.mean() > plain.image.mean() + 10


def test_frame_size_follows_the_camera() -> None:
    world = World(load_scenario("short_road"))
    cam = Camera(CameraConfig().resized(160, 120))
    f = Renderer(world, cam).render(5.0, 0.0, 0.0)
    assert f.image.shape == (120, 160, 3) and f.labels.shape == (120, 160)


def test_a_frame_wider_than_the_cloud_texture_renders_under_clouds() -> None:
    world = World(load_scenario("short_road"))
    cam = Camera(CameraConfig().resized(1025, 219))
    f = Renderer(world, cam).render(5.0, 0.0, 0.0, Lighting(clouds=0.8))
    assert f.image.shape == (219, 1025, 3)


def test_far_field_comes_from_the_world_overview() -> None:
    far = {
        "name": "far",
        "bounds": [-20.0, -200.0, 400.0, 200.0],
        "background": {"material": "grass"},
        "areas": [
            {
                "material": "water",
                "polygon": [[60.0, -300.0], [500.0, -300.0], [500.0, 300.0], [60.0, 300.0]],
            }
        ],
        "roads": [],
        "start": {"at": [0.0, 0.0]},
    }
    world = World(parse_scenario(far))
    cam = Camera()
    for yaw in (0.0, 0.4):
        frame = Renderer(world, cam, RenderConfig(hood=False)).render(0.0, 0.0, yaw)
        vv, uu = np.mgrid[0 : cam.height, 0 : cam.width]
        g = cam.pixel_to_ground(uu.ravel(), vv.ravel())
        wx = math.cos(yaw) * g[:, 0] - math.sin(yaw) * g[:, 1]
        labels = frame.labels.ravel()
        near = np.isfinite(wx) & (wx < 55.0)
        beyond = np.isfinite(wx) & (wx > 70.0) & (np.abs(g[:, 1]) < 150.0)
        assert beyond.sum() > 50 and near.sum() > 10000
        assert (labels[beyond] == CLASS_IDS["water"]).mean() > 0.99
        assert (labels[near] == CLASS_IDS["grass"]).mean() > 0.99
