"""Landmarks and obstacles drawn into a frame as upright billboards, far to near.

Each object in range and in the field of view becomes a sprite warped onto a vertical
rectangle through the near edge of its footprint, facing the camera, as wide as the object
looks from there. The sprite's alpha blends it into the image, and its opaque pixels take the
object's class in the labels.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from adverbnav.geometry.camera import Camera
from adverbnav.sim.sprites import sprite, visual_width
from adverbnav.sim.world import World

__all__ = ["draw_objects"]


def draw_objects(
    img: np.ndarray,
    lab: np.ndarray,
    world: World,
    cam: Camera,
    pose: tuple[float, float, float],
    range_m: float,
) -> None:
    """Draw ``world``'s objects within ``range_m`` (m) into ``img`` and ``lab`` (in place),
    seen by ``cam`` from the rear-axle ``pose`` (x, y, yaw)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    cpos = cam.position
    for dist, o, rx, ry in _visible(world, cam, x, y, c, s, range_m):
        px, py = -ry / dist, rx / dist  # left-pointing unit vector across the line of sight
        length, width, height = o.size
        if o.round:
            half = visual_width(o.kind, o.scale) / 2
        else:
            a = (o.heading - yaw) - math.atan2(py, px)
            half = 0.5 * (length * abs(math.cos(a)) + width * abs(math.sin(a)))
            half = max(half, 0.5 * visual_width(o.kind, o.scale) * 0.35)
        near = max(dist - 0.5 * min(length, width), 0.3)
        bx, by = cpos[0] + rx / dist * near, cpos[1] + ry / dist * near
        corners = np.array(
            [
                [bx + half * px, by + half * py, height],
                [bx - half * px, by - half * py, height],
                [bx - half * px, by - half * py, 0.0],
                [bx + half * px, by + half * py, 0.0],
            ]
        )
        _draw_sprite(img, lab, cam, corners, sprite(o.kind, o.variant), o.class_id)


def _visible(world: World, cam: Camera, x, y, c, s, range_m: float) -> list[tuple]:
    """(distance, object, x, y from the camera in the vehicle frame) of the objects in range
    and in the field of view, farthest first."""
    cpos = cam.position
    cam_yaw = math.radians(cam.config.yaw_deg)
    half_fov = math.radians(cam.config.hfov_deg) / 2 * 1.05
    vis = []
    for o in world.objects:
        dx, dy = o.x - x, o.y - y
        vx, vy = c * dx + s * dy, -s * dx + c * dy  # vehicle frame
        rx, ry = vx - cpos[0], vy - cpos[1]
        dist = math.hypot(rx, ry)
        if dist > range_m + o.radius or dist < 0.3:
            continue
        bearing = math.atan2(ry, rx) - cam_yaw
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        if abs(bearing) > half_fov + math.atan2(
            max(o.radius, 0.5 * visual_width(o.kind, o.scale)) * 1.5, dist
        ):
            continue
        vis.append((dist, o, rx, ry))
    vis.sort(key=lambda t: -t[0])
    return vis


def _draw_sprite(
    img: np.ndarray, lab: np.ndarray, cam: Camera, corners: np.ndarray, spr: np.ndarray, cls: int
) -> None:
    """Warp the RGBA sprite onto the billboard ``corners`` (vehicle frame, m) and blend it."""
    h, w = lab.shape
    pc = (corners - cam.position) @ cam.R_cv.T
    if np.any(pc[:, 2] < 0.15):
        return
    uv = (pc @ cam.K.T)[:, :2] / pc[:, 2:3]
    x0, y0 = np.floor(uv.min(axis=0)).astype(int)
    x1, y1 = np.ceil(uv.max(axis=0)).astype(int) + 1
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
    if x1 - x0 < 1 or y1 - y0 < 1:
        return
    sh, sw = spr.shape[:2]
    src = np.float32([[0, 0], [sw - 1, 0], [sw - 1, sh - 1], [0, sh - 1]])
    dst = (uv - (x0, y0)).astype(np.float32)
    M = cv2.getPerspectiveTransform(src, dst)
    warped = cv2.warpPerspective(
        spr, M, (x1 - x0, y1 - y0), flags=cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_CONSTANT, borderValue=0,
    )  # fmt: skip
    alpha = warped[..., 3]
    sel = alpha >= 128
    if not sel.any():
        return
    roi = img[y0:y1, x0:x1]
    af = alpha.astype(np.float32)[..., None] * (1.0 / 255.0)
    roi[:] = (roi * (1.0 - af) + warped[..., :3] * af).astype(np.uint8)
    lab[y0:y1, x0:x1][sel] = cls
