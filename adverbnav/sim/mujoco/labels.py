"""Per-pixel class labels of a MuJoCo frame from its segmentation and depth renders.

Objects and the car's own body take their class from the geom the segmentation render saw;
the sky is what no geom covers; a ground pixel takes the material of the point the depth
render puts it on, looked up in the scenario's material map (the same map the ground texture
was painted from).
"""

from __future__ import annotations

import numpy as np

from adverbnav.sim.classes import CLASS_IDS
from adverbnav.sim.mujoco.scene import GROUND_LABEL
from adverbnav.sim.mujoco.terrain import Ground

__all__ = ["ground_points", "label_image"]

_GEOM = 5
"""``mujoco.mjtObj.mjOBJ_GEOM``."""


def ground_points(
    depth: np.ndarray, cam_pos: np.ndarray, cam_mat: np.ndarray, fovy_deg: float
) -> np.ndarray:
    """World points (H, W, 3) seen by each pixel of a depth render (depth along the view axis, m)."""
    h, w = depth.shape
    f = (h / 2) / np.tan(np.radians(fovy_deg) / 2)
    u = (np.arange(w) - (w - 1) / 2) / f
    v = ((h - 1) / 2 - np.arange(h)) / f
    R = np.asarray(cam_mat).reshape(3, 3)
    rays = u[None, :, None] * R[:, 0] + v[:, None, None] * R[:, 1] - R[:, 2]
    return cam_pos + depth[..., None] * rays


def label_image(
    seg: np.ndarray,
    depth: np.ndarray,
    geom_class: np.ndarray,
    ground: Ground,
    cam_pos: np.ndarray,
    cam_mat: np.ndarray,
    fovy_deg: float,
) -> np.ndarray:
    """Class ids (H, W) uint8 of one frame."""
    ids, types = seg[..., 0], seg[..., 1]
    is_geom = (types == _GEOM) & (ids >= 0)
    lab = np.full(ids.shape, CLASS_IDS["sky"], np.uint8)
    lab[is_geom] = geom_class[ids[is_geom]]
    on_ground = lab == GROUND_LABEL
    if on_ground.any():
        pts = ground_points(depth, cam_pos, cam_mat, fovy_deg)[on_ground]
        lab[on_ground] = ground.material_at(pts[:, 0], pts[:, 1])
    return lab
