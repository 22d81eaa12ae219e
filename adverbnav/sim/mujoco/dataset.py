"""Labelled camera frames rendered in the MuJoCo world, for evaluating and training perception.

``generate_frames(n, seed, size)`` yields the same ``Frame`` objects as the raster
``adverbnav.sim.dataset.generate_frames``, from the same random worlds' generator and pose
kinds (road, mixed, junction, off road, facing landmarks), with random hills added to each
world so that the ground tilts: the car is dropped at the pose and settles on the terrain
before the frame is taken, so the camera rolls and pitches with the ground. The camera's
height, pitch and field of view are jittered per frame, lighting and noise as in the raster
data. Labels come from the segmentation and depth renders. The same seed gives the same frames.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from adverbnav.errors import DatasetError
from adverbnav.geometry.camera import CameraConfig
from adverbnav.sim import SimConfig
from adverbnav.sim.dataset import POSE_KINDS, DatasetConfig, pose_ok, sample_pose
from adverbnav.sim.elevation import Elevation, Hill
from adverbnav.sim.random_world import random_scenario
from adverbnav.sim.render import Frame, Lighting

__all__ = ["MujocoDatasetConfig", "generate_frames"]


@dataclass(frozen=True)
class MujocoDatasetConfig:
    """How MuJoCo frames are drawn (pose kinds and camera ranges from ``DatasetConfig``)."""

    base: DatasetConfig = DatasetConfig(frames_per_world=32, world_size_m=(60.0, 90.0))
    hills: tuple[int, int] = (0, 6)
    """Range of the number of random hills per world."""
    hill_height_m: tuple[float, float] = (-2.0, 3.5)
    hill_radius_m: tuple[float, float] = (4.0, 15.0)
    settle_s: float = 0.3
    """Physics time the dropped car gets to settle on the ground before the frame (s)."""


def _hilly(world_seed: int, size: float, rng: np.random.Generator, cfg: MujocoDatasetConfig):
    sc = random_scenario(world_seed, size)
    x0, y0, x1, y1 = sc.bounds
    hills = [
        Hill(
            center=(float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1))),
            radius_m=float(rng.uniform(*cfg.hill_radius_m)),
            height_m=float(rng.uniform(*cfg.hill_height_m)),
        )
        for _ in range(int(rng.integers(cfg.hills[0], cfg.hills[1] + 1)))
    ]
    return sc.model_copy(update={"elevation": Elevation(hills=hills)})


def generate_frames(
    n: int,
    seed: int,
    size: tuple[int, int] = (320, 240),
    config: MujocoDatasetConfig | None = None,
) -> Iterator[Frame]:
    """Yield ``n`` labelled MuJoCo frames (image RGB uint8 HxWx3, labels uint8 HxW, meta)."""
    from adverbnav.sim.mujoco.env import MujocoSim, photometric

    if n < 0:
        raise DatasetError(f"The number of frames must be >= 0, got {n}.")
    cfg = config or MujocoDatasetConfig()
    base = cfg.base
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 4711]))
    weights = np.asarray(base.pose_weights, float) / sum(base.pose_weights)
    camera = CameraConfig().resized(int(size[0]), int(size[1]))
    made = 0
    while made < n:
        world_seed = int(rng.integers(0, 2**31 - 1))
        sc = _hilly(world_seed, float(rng.uniform(*base.world_size_m)), rng, cfg)
        sim = MujocoSim(sc, seed=world_seed, config=SimConfig(camera=camera))
        sim.reset()
        m, ids = sim.model, sim.scene.ids
        cam = ids["camera"]
        pos0, quat0, fovy0 = m.cam_pos[cam].copy(), m.cam_quat[cam].copy(), float(m.cam_fovy[cam])
        try:
            for _ in range(min(base.frames_per_world, n - made)):
                kind = str(rng.choice(POSE_KINDS, p=weights))
                for _attempt in range(20):
                    x, y, h = sample_pose(sim.world, kind, rng)
                    if pose_ok(sim.world, x, y):
                        break
                height = float(rng.uniform(*base.height_m))
                pitch = math.radians(float(rng.uniform(*base.pitch_deg)))
                hfov = math.radians(float(rng.uniform(*base.hfov_deg)))
                f = (camera.width / 2) / math.tan(hfov / 2)
                m.cam_pos[cam] = pos0[0], pos0[1], height
                m.cam_quat[cam] = _camera_quat(pitch)
                m.cam_fovy[cam] = math.degrees(2 * math.atan((camera.height / 2) / f))
                sim.fovy_deg = float(m.cam_fovy[cam])
                rgb, labels = sim.view(x, y, h, cfg.settle_s)
                light = Lighting.sample(rng, 1.0, base.noise_std)
                image = photometric(rgb, light, rng)
                roll, pitch_g = sim._attitude()
                meta = {
                    "index": made, "world_seed": world_seed, "pose_kind": kind, "world": "mujoco",
                    "pose": [x, y, h], "ground_roll": roll, "ground_pitch": pitch_g,
                    "camera": {"height_m": height, "pitch_deg": math.degrees(pitch),
                               "hfov_deg": math.degrees(hfov)},
                }  # fmt: skip
                yield Frame(image, labels, meta)
                made += 1
        finally:
            m.cam_pos[cam], m.cam_quat[cam], m.cam_fovy[cam] = pos0, quat0, fovy0
            sim.close()


def _camera_quat(pitch: float) -> np.ndarray:
    """Quaternion of a camera looking forward (+x) and down by ``pitch`` (MuJoCo camera axes)."""
    x = np.array([0.0, -1.0, 0.0])
    y = np.array([math.sin(pitch), 0.0, math.cos(pitch)])
    z = np.cross(x, y)
    R = np.column_stack([x, y, z])
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(R).as_quat()
    return np.array([q[3], q[0], q[1], q[2]])
