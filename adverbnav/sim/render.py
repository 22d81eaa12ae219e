"""Front-camera frames with pixel-exact ground-truth labels.

The ground is a top-down terrain patch warped into the image by the camera's ground
homography (``Camera.ground_homography``, the model perception uses too): a coarse overview
of the whole world first (far field), then a fine 5 cm patch around the view. Sky fills the
rays that never reach the ground; landmarks and obstacles are upright billboards drawn far to
near; the car's own hood covers the bottom of the frame (class ``vehicle``). Labels come from
the same warps with nearest-neighbour sampling, so every pixel's label is what that pixel
shows. Lighting (gain, gamma, white balance), sensor noise and motion blur touch the image only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import cv2
import numpy as np

from adverbnav.geometry.camera import Camera
from adverbnav.sim.classes import CLASS_IDS
from adverbnav.sim.sprites import sprite, visual_width
from adverbnav.sim.textures import periodic_noise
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


@dataclass(frozen=True)
class Lighting:
    """Per-frame photometric settings (image only; labels never change)."""

    gain: float = 1.0
    """Exposure gain (1 = nominal)."""
    gamma: float = 1.0
    """Gamma applied after the gain (1 = linear)."""
    white_balance: tuple[float, float, float] = (1.0, 1.0, 1.0)
    """Per-channel gains (R, G, B)."""
    noise_std: float = 0.0
    """Standard deviation of additive sensor noise (grey levels)."""
    blur_px: int = 0
    """Length of a horizontal motion-blur kernel (px, 0 = none)."""
    sky_horizon: tuple[int, int, int] = (200, 215, 230)
    """Sky colour at the horizon (RGB)."""
    sky_zenith: tuple[int, int, int] = (90, 140, 205)
    """Sky colour high up (RGB)."""
    clouds: float = 0.4
    """Cloud cover (0 = clear, 1 = overcast)."""
    cloud_offset: tuple[int, int] = (0, 0)
    """Offset into the cloud texture (px), so skies differ."""

    @classmethod
    def sample(
        cls,
        rng: np.random.Generator,
        strength: float = 1.0,
        noise_std: float = 2.0,
        blur_share: float = 0.0,
    ) -> Lighting:
        """Random lighting; ``strength`` scales how far it strays from nominal."""
        s = float(strength)
        overcast = rng.uniform(0.0, 1.0)
        zen = np.array([90, 140, 205]) * (1 - overcast) + np.array([165, 170, 178]) * overcast
        hor = np.array([200, 215, 230]) * (1 - overcast) + np.array([205, 205, 208]) * overcast
        return cls(
            gain=float(np.exp(np.clip(rng.normal(0.0, 0.13 * s), -0.4, 0.3))),
            gamma=float(np.exp(np.clip(rng.normal(0.0, 0.10 * s), -0.25, 0.25))),
            white_balance=tuple(float(v) for v in 1.0 + rng.normal(0.0, 0.04 * s, 3)),
            noise_std=float(abs(rng.normal(0.0, noise_std))) if noise_std > 0 else 0.0,
            blur_px=int(rng.integers(3, 9)) if rng.uniform() < blur_share else 0,
            sky_horizon=tuple(int(v) for v in np.clip(hor + rng.normal(0, 8, 3), 0, 255)),
            sky_zenith=tuple(int(v) for v in np.clip(zen + rng.normal(0, 10, 3), 0, 255)),
            clouds=float(np.clip(overcast + rng.normal(0, 0.2), 0, 1)),
            cloud_offset=(int(rng.integers(0, 512)), int(rng.integers(0, 512))),
        )

    @cached_property
    def lut(self) -> np.ndarray:
        """(1, 256, 3) uint8 lookup table: gain, white balance, gamma."""
        x = np.arange(256, dtype=np.float64) / 255.0
        chans = [
            np.clip(255.0 * np.clip(x * self.gain * wb, 0, 1) ** self.gamma, 0, 255)
            for wb in self.white_balance
        ]
        return np.stack(chans, axis=-1).astype(np.uint8)[None]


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
        self.sky_t = t.astype(np.float32)[..., None]
        self.sky_mask3 = np.repeat(self.sky[: self.sky_rows, :, None], 3, axis=2)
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


@lru_cache(maxsize=1)
def _clouds() -> np.ndarray:
    """Cloud texture (1024x1024, two periods in each direction so crops never wrap)."""
    out = np.tile(periodic_noise(np.random.default_rng(3), 512, 1.6), (2, 2))
    out.setflags(write=False)
    return out


@lru_cache(maxsize=8)
def _noise_pool(h: int, w: int) -> np.ndarray:
    """Unit Gaussian noise a little larger than a frame; each frame takes a random crop."""
    out = np.random.default_rng(5).standard_normal((h + 64, w + 64, 3)).astype(np.float32)
    out.setflags(write=False)
    return out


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
        self._clouds = _clouds()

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
            self._sky(img, cc, light)
            np.copyto(lab[: cc.sky_rows], _SKY, where=cc.sky[: cc.sky_rows])
        # Billboards, far to near.
        self._objects(img, lab, cam, x, y, yaw, c, s)
        if cc.hood_row0 < h:
            r0 = cc.hood_row0
            np.copyto(img[r0:], cc.hood_rgb[r0:], where=cc.hood3[r0:])
            np.copyto(lab[r0:], _VEHICLE, where=cc.hood[r0:])
        img = self._photometric(img, light, rng)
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

    def _sky(self, img: np.ndarray, cc: _CameraCache, light: Lighting) -> None:
        n = cc.sky_rows
        w = img.shape[1]
        hor = np.asarray(light.sky_horizon, np.float32)
        zen = np.asarray(light.sky_zenith, np.float32)
        sky = hor + cc.sky_t * (zen - hor)
        if light.clouds > 0.02:
            oy, ox = light.cloud_offset
            cl = self._clouds[oy : oy + n, ox : ox + w]
            if cl.shape != (n, w):  # a frame larger than the cloud texture: wrap it around
                tall, wide = self._clouds.shape[:2]
                cl = self._clouds[np.ix_((oy + np.arange(n)) % tall, (ox + np.arange(w)) % wide)]
            cover = np.clip((cl - (1.2 - 2.0 * light.clouds)) * 0.8, 0.0, 0.85)[..., None]
            sky = sky + cover * (np.float32(235.0) - sky)
        np.copyto(img[:n], sky.astype(np.uint8), where=cc.sky_mask3)

    def _objects(self, img, lab, cam: Camera, x, y, yaw, c, s) -> None:
        h, w = lab.shape
        rng_m = self.config.object_range_m
        cpos = cam.position
        cam_yaw = math.radians(cam.config.yaw_deg)
        half_fov = math.radians(cam.config.hfov_deg) / 2 * 1.05
        vis = []
        for o in self.world.objects:
            dx, dy = o.x - x, o.y - y
            vx, vy = c * dx + s * dy, -s * dx + c * dy  # vehicle frame
            rx, ry = vx - cpos[0], vy - cpos[1]
            dist = math.hypot(rx, ry)
            if dist > rng_m + o.radius or dist < 0.3:
                continue
            bearing = math.atan2(ry, rx) - cam_yaw
            bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
            if abs(bearing) > half_fov + math.atan2(
                max(o.radius, 0.5 * visual_width(o.kind, o.scale)) * 1.5, dist
            ):
                continue
            vis.append((dist, o, rx, ry))
        vis.sort(key=lambda t: -t[0])
        for dist, o, rx, ry in vis:
            px, py = -ry / dist, rx / dist  # left-pointing unit vector across the line of sight
            length, width, height = o.size
            if o.round:
                half = visual_width(o.kind, o.scale) / 2
            else:
                a = (o.heading - yaw) - math.atan2(py, px)
                half = 0.5 * (length * abs(math.cos(a)) + width * abs(math.sin(a)))
                half = max(half, 0.5 * visual_width(o.kind, o.scale) * 0.35)
            # Billboard through the footprint's near edge, facing the camera.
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
            pc = (corners - cpos) @ cam.R_cv.T
            if np.any(pc[:, 2] < 0.15):
                continue
            uv = (pc @ cam.K.T)[:, :2] / pc[:, 2:3]
            x0, y0 = np.floor(uv.min(axis=0)).astype(int)
            x1, y1 = np.ceil(uv.max(axis=0)).astype(int) + 1
            x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)
            if x1 - x0 < 1 or y1 - y0 < 1:
                continue
            spr = sprite(o.kind, o.variant)
            sh, sw = spr.shape[:2]
            src = np.float32([[0, 0], [sw - 1, 0], [sw - 1, sh - 1], [0, sh - 1]])
            dst = (uv - (x0, y0)).astype(np.float32)
            M = cv2.getPerspectiveTransform(src, dst)
            warped = cv2.warpPerspective(
                spr,
                M,
                (x1 - x0, y1 - y0),
                flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT,
                borderValue=0,
            )
            alpha = warped[..., 3]
            sel = alpha >= 128
            if not sel.any():
                continue
            roi = img[y0:y1, x0:x1]
            af = alpha.astype(np.float32)[..., None] * (1.0 / 255.0)
            roi[:] = (roi * (1.0 - af) + warped[..., :3] * af).astype(np.uint8)
            lab[y0:y1, x0:x1][sel] = o.class_id

    def _photometric(
        self, img: np.ndarray, light: Lighting, rng: np.random.Generator | None
    ) -> np.ndarray:
        if light.gain != 1.0 or light.gamma != 1.0 or light.white_balance != (1.0, 1.0, 1.0):
            img = cv2.LUT(img, light.lut)
        if light.blur_px > 1:
            k = np.zeros((light.blur_px, light.blur_px), np.float32)
            k[light.blur_px // 2, :] = 1.0 / light.blur_px
            img = cv2.filter2D(img, -1, k, borderType=cv2.BORDER_REPLICATE)
        if light.noise_std > 0:
            h, w = img.shape[:2]
            if rng is not None:
                oy, ox = int(rng.integers(0, 64)), int(rng.integers(0, 64))
            else:
                oy = ox = 0
            noise = _noise_pool(h, w)[oy : oy + h, ox : ox + w]
            img = cv2.scaleAdd(noise, light.noise_std, img.astype(np.float32))
            img = np.clip(img, 0, 255).astype(np.uint8)
        return img
