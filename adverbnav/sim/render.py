"""Front-camera frames with pixel-exact ground-truth labels.

The ground is a top-down terrain patch warped into the image by the camera's ground
homography (``Camera.ground_homography``, the model perception uses too): a coarse overview
of the whole world first (far field), then a fine 5 cm patch around the view. Sky fills the
rays that never reach the ground; landmarks and obstacles are upright billboards drawn far to
near; the car's own hood covers the bottom of the frame (class ``vehicle``). Labels come from
the same warps with nearest-neighbour sampling, so every pixel's label is what that pixel
shows. Lighting (gain, gamma, white balance), sensor noise and motion blur touch the image only.
The sky and the photometric pass live in ``lighting.py``, the billboards in ``billboards.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from adverbnav.geometry.camera import Camera
from adverbnav.sim.billboards import draw_objects
from adverbnav.sim.classes import CLASS_IDS
from adverbnav.sim.lighting import Lighting, SkyPainter, photometric
from adverbnav.sim.world import TILE, World

__all__ = ["Frame", "Lighting", "RenderConfig", "Renderer"]

_SKY = CLASS_IDS["sky"]
_VEHICLE = CLASS_IDS["vehicle"]


@dataclass(frozen=True)
class RenderConfig:
    """What the renderer draws."""

    hood: bool = True
    """Draw the car's hood at the bottom of the frame."""
    hood_height_frac: float = 0.12
    """Height of the hood at the image centre, as a share of the image height."""
    hood_colour: tuple[int, int, int] = (150, 28, 30)
    """Body colour of the hood (RGB)."""
    object_range_m: float = 90.0
    """Objects farther than this are not drawn (m)."""
    patch_tiles: int = 5
    """Side of the fine ground patch in tiles (one tile = 12.8 m)."""
    patch_ahead_m: float = 14.0
    """The fine patch is centred this far ahead of the camera (m)."""
    overview_res_m: float = 0.4
    """Resolution of the far-field overview (m per pixel)."""


@dataclass
class Frame:
    """One rendered camera frame."""

    image: np.ndarray
    """RGB uint8 (H, W, 3)."""
    labels: np.ndarray
    """Class ids uint8 (H, W), see ``adverbnav.sim.classes.CLASSES``."""
    meta: dict = field(default_factory=dict)
    """Pose, camera and lighting of the frame."""


@dataclass
class _Patch:
    ti0: int
    tj0: int
    rgb: np.ndarray
    labels: np.ndarray


class _CameraCache:
    """Per-camera arrays the renderer reuses every frame."""

    def __init__(self, camera: Camera, cfg: RenderConfig) -> None:
        self.camera = camera
        H = camera.ground_homography()
        self.H_inv = np.linalg.inv(H)
        h, w = camera.height, camera.width
        vv, uu = np.mgrid[0:h, 0:w]
        d = camera.rays(uu.ravel(), vv.ravel())
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        self.sky = camera.horizon_mask
        rows = np.flatnonzero(self.sky.any(axis=1))
        self.sky_rows = int(rows.max()) + 1 if rows.size else 0
        elev = np.arcsin(np.clip(d[:, 2], -1, 1)).reshape(h, w)[: self.sky_rows]
        t = np.clip(elev / 0.6, 0.0, 1.0) ** 0.6
        mask3 = np.repeat(self.sky[: self.sky_rows, :, None], 3, axis=2)
        self.sky_painter = SkyPainter(t.astype(np.float32)[..., None], mask3)
        ground_rows = np.flatnonzero((~self.sky).any(axis=1))
        self.ground_row0 = int(ground_rows.min()) if ground_rows.size else h
        # Probe pixels (every row; left, centre and right columns) to find patch coverage.
        self.probe_cols = 5
        us = np.linspace(0, w - 1, self.probe_cols)
        pu, pv = np.meshgrid(us, np.arange(h, dtype=float))
        self.probe = np.stack([pu.ravel(), pv.ravel(), np.ones(pu.size)])
        # Sign of the homogeneous coordinate for pixels that see the ground in front.
        self.front_sign = float(np.sign((self.H_inv @ np.array([(w - 1) / 2, h - 1.0, 1.0]))[2]))
        self.hood = np.zeros((h, w), bool)
        self.hood_rgb = np.zeros((h, w, 3), np.uint8)
        if cfg.hood and cfg.hood_height_frac > 0:
            self._make_hood(cfg)
        rows = np.flatnonzero(self.hood.any(axis=1))
        self.hood_row0 = int(rows.min()) if rows.size else h
        self.hood3 = np.repeat(self.hood[..., None], 3, axis=2)

    def _make_hood(self, cfg: RenderConfig) -> None:
        h, w = self.hood.shape
        a, b = 0.85 * w, 0.45 * h
        top = h - cfg.hood_height_frac * h
        cy = top + b
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        q = ((xx - (w - 1) / 2) / a) ** 2 + ((yy - cy) / b) ** 2
        self.hood = q <= 1.0
        shade = np.clip(0.55 + 0.6 * (1.0 - np.sqrt(np.clip(q, 0, 1))), 0.4, 1.15)
        highlight = np.exp(
            -(((yy - (top + 0.25 * cfg.hood_height_frac * h)) / (0.05 * h + 1)) ** 2)
        )
        highlight *= np.exp(-(((xx - 0.35 * w) / (0.2 * w)) ** 2))
        col = np.asarray(cfg.hood_colour, np.float32)
        rgb = col * shade[..., None] + 90.0 * highlight[..., None]
        self.hood_rgb = np.clip(rgb, 0, 255).astype(np.uint8)


_CAMERA_CACHES: dict[tuple[int, RenderConfig], _CameraCache] = {}
"""Per-camera arrays shared by all renderers (a camera is immutable once built)."""


_LINEAR = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
_NEAREST = cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP


def _warp_rows(
    src: np.ndarray, M: np.ndarray, dst: np.ndarray, r0: int, r1: int, flags: int, border: int
) -> None:
    """Warp into rows r0:r1 of ``dst`` with the inverse map ``M`` (dst pixel -> src pixel)."""
    if r1 <= r0:
        return
    shift = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, float(r0)], [0.0, 0.0, 1.0]])
    out = dst[r0:r1]
    cv2.warpPerspective(
        src, M @ shift, (dst.shape[1], r1 - r0), dst=out, flags=flags, borderMode=border
    )


class Renderer:
    """Renders a world through a camera; ``render(x, y, yaw)`` takes the rear-axle pose."""

    def __init__(self, world: World, camera: Camera, config: RenderConfig | None = None) -> None:
        self.world = world
        self.config = config or RenderConfig()
        self._patch: _Patch | None = None
        self.camera = camera

    def _cache(self, camera: Camera, config: RenderConfig) -> _CameraCache:
        key = (id(camera), config)
        c = _CAMERA_CACHES.get(key)
        if c is None or c.camera is not camera:
            if len(_CAMERA_CACHES) >= 32:
                _CAMERA_CACHES.clear()
            c = _CameraCache(camera, config)
            _CAMERA_CACHES[key] = c
        return c

    # -- ground
    def _ensure_patch(self, cx: float, cy: float) -> _Patch:
        w = self.world
        span = TILE * w.res
        n = self.config.patch_tiles
        ti = int(math.floor((cy - w.bounds[1]) / span)) - n // 2
        tj = int(math.floor((cx - w.bounds[0]) / span)) - n // 2
        p = self._patch
        if p is not None and p.ti0 == ti and p.tj0 == tj:
            return p
        rgb = np.empty((n * TILE, n * TILE, 3), np.uint8)
        lab = np.empty((n * TILE, n * TILE), np.uint8)
        old = p
        for a in range(n):
            for b in range(n):
                rs, cs = slice(a * TILE, (a + 1) * TILE), slice(b * TILE, (b + 1) * TILE)
                if old is not None and 0 <= ti + a - old.ti0 < n and 0 <= tj + b - old.tj0 < n:
                    oa, ob = ti + a - old.ti0, tj + b - old.tj0
                    ors, ocs = slice(oa * TILE, (oa + 1) * TILE), slice(ob * TILE, (ob + 1) * TILE)
                    rgb[rs, cs] = old.rgb[ors, ocs]
                    lab[rs, cs] = old.labels[ors, ocs]
                else:
                    rgb[rs, cs] = w.tile_rgb(ti + a, tj + b)
                    lab[rs, cs] = w.tile_labels(ti + a, tj + b)
        self._patch = _Patch(ti, tj, rgb, lab)
        return self._patch

    def render(
        self,
        x: float,
        y: float,
        yaw: float,
        lighting: Lighting | None = None,
        camera: Camera | None = None,
        rng: np.random.Generator | None = None,
        hood: RenderConfig | None = None,
    ) -> Frame:
        """Image and labels seen from the rear-axle pose (x, y, yaw) in world coordinates.

        ``camera`` and ``hood`` (a config whose hood settings apply) override the renderer's own
        for this frame; ``rng`` picks the noise pattern.
        """
        cam = camera or self.camera
        cc = self._cache(cam, hood or self.config)
        light = lighting or Lighting()
        h, w = cam.height, cam.width
        world = self.world
        c, s = math.cos(yaw), math.sin(yaw)
        T = np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])
        G = T @ cc.H_inv  # image pixel -> world ground point (homogeneous)
        img = np.empty((h, w, 3), np.uint8)
        lab = np.empty((h, w), np.uint8)
        # Near field: the fine patch around the view.
        cam_w = T @ np.array([cam.position[0], cam.position[1], 1.0])
        heading = yaw + math.radians(cam.config.yaw_deg)
        ahead = self.config.patch_ahead_m
        patch = self._ensure_patch(
            cam_w[0] + ahead * math.cos(heading), cam_w[1] + ahead * math.sin(heading)
        )
        span = TILE * world.res
        px0 = world.bounds[0] + patch.tj0 * span
        py0 = world.bounds[1] + patch.ti0 * span
        q = world.res
        A = np.array([[1 / q, 0, -px0 / q - 0.5], [0, 1 / q, -py0 / q - 0.5], [0, 0, 1]])
        M_fine = A @ G
        # Rows the fine patch does not cover completely need the far-field overview first.
        r_far = self._first_covered_row(M_fine, cc, patch.rgb.shape[0])
        r_top = cc.ground_row0
        if r_far > r_top:
            ov_lab, ov_rgb, ext = world.overview(self.config.overview_res_m)
            r = self.config.overview_res_m
            A = np.array([[1 / r, 0, -ext[0] / r - 0.5], [0, 1 / r, -ext[2] / r - 0.5], [0, 0, 1]])
            _warp_rows(ov_rgb, A @ G, img, r_top, r_far, _LINEAR, cv2.BORDER_REPLICATE)
            _warp_rows(ov_lab, A @ G, lab, r_top, r_far, _NEAREST, cv2.BORDER_REPLICATE)
        _warp_rows(patch.rgb, M_fine, img, r_top, h, _LINEAR, cv2.BORDER_TRANSPARENT)
        _warp_rows(patch.labels, M_fine, lab, r_top, h, _NEAREST, cv2.BORDER_TRANSPARENT)
        # Sky.
        if cc.sky_rows:
            cc.sky_painter.paint(img, light)
            np.copyto(lab[: cc.sky_rows], _SKY, where=cc.sky[: cc.sky_rows])
        # Billboards, far to near.
        draw_objects(img, lab, world, cam, (x, y, yaw), self.config.object_range_m)
        if cc.hood_row0 < h:
            r0 = cc.hood_row0
            np.copyto(img[r0:], cc.hood_rgb[r0:], where=cc.hood3[r0:])
            np.copyto(lab[r0:], _VEHICLE, where=cc.hood[r0:])
        img = photometric(img, light, rng)
        return Frame(img, lab, {"pose": (float(x), float(y), float(yaw))})

    @staticmethod
    def _first_covered_row(M: np.ndarray, cc: _CameraCache, size: int) -> int:
        """First row from which every pixel below maps inside the fine patch."""
        p = M @ cc.probe
        w = p[2] * cc.front_sign
        front = w > 1e-12
        q = p[:2] / np.where(front, p[2], 1.0)
        inside = front & np.all((q >= 0.0) & (q <= size - 1.0), axis=0)
        inside = inside.reshape(-1, cc.probe_cols)
        ok = inside.all(axis=1)
        bad = np.flatnonzero(~ok)
        return int(bad.max()) + 1 if bad.size else 0
