"""Pinhole camera on the car: pixel <-> ground plane, and a bird's-eye grid of class scores.

Frames (all right-handed):
- vehicle: origin on the ground under the rear axle, x forward, y left, z up (m).
- camera (OpenCV): x right, y down, z along the optical axis.
- pixels: (u, v) = (column, row); integer values are pixel centres, as in OpenCV.

The camera sits ``forward_m`` ahead of the rear axle, ``lateral_m`` to the left and
``height_m`` above the ground, pitched down by ``pitch_deg``, turned left by ``yaw_deg`` and
rolled clockwise (as seen from behind) by ``roll_deg``. Pixel -> ground is ray-plane
intersection with z = 0; ground -> pixel is the projection ``K [R | t]``. The simulator's
renderer warps its ground texture with :meth:`Camera.ground_homography`, so perception and
rendering share this one model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import cv2
import numpy as np

from adverbnav.errors import ConfigError

__all__ = ["BirdsEyeGrid", "Camera", "CameraConfig"]


@dataclass(frozen=True)
class CameraConfig:
    """Intrinsics and mount of the front camera; defaults fit a 1/10 RC car."""

    width: int = 320
    """Image width (px)."""
    height: int = 240
    """Image height (px)."""
    hfov_deg: float = 90.0
    """Horizontal field of view (deg); square pixels, principal point at the image centre."""
    height_m: float = 0.28
    """Height of the optical centre above the ground (m)."""
    pitch_deg: float = 12.0
    """Downward tilt of the optical axis below the horizontal (deg, down positive)."""
    roll_deg: float = 0.0
    """Rotation about the optical axis (deg)."""
    yaw_deg: float = 0.0
    """Rotation of the optical axis to the left of the car's heading (deg)."""
    forward_m: float = 0.20
    """Mount position ahead of the rear axle (m)."""
    lateral_m: float = 0.0
    """Mount position to the left of the car's centre line (m)."""

    def __post_init__(self) -> None:
        if self.width < 8 or self.height < 8:
            raise ConfigError(
                f"Camera size {self.width}x{self.height} is too small; use at least 8x8 pixels."
            )
        if self.width > 4096 or self.height > 4096:
            raise ConfigError(
                f"Camera size {self.width}x{self.height} is too large; use at most 4096x4096 pixels."
            )
        if not 10.0 <= self.hfov_deg <= 170.0:
            raise ConfigError(
                f"Camera hfov_deg={self.hfov_deg} is outside 10..170 degrees; pick a real lens."
            )
        if self.height_m <= 0.0:
            raise ConfigError(f"Camera height_m={self.height_m} must be above the ground (> 0).")
        if not -80.0 < self.pitch_deg < 89.0:
            raise ConfigError(f"Camera pitch_deg={self.pitch_deg} must lie in (-80, 89) degrees.")

    def resized(self, width: int, height: int) -> CameraConfig:
        """The same lens and mount at another resolution (the horizontal FOV is kept)."""
        return replace(self, width=int(width), height=int(height))


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# Camera axes (x right, y down, z forward) expressed in the vehicle frame for a level camera.
_CAM_TO_VEH_LEVEL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


class Camera:
    """A calibrated pinhole camera mounted on the car (see the module docstring for frames)."""

    def __init__(self, config: CameraConfig | None = None) -> None:
        self.config = config or CameraConfig()
        cfg = self.config
        f = (cfg.width / 2.0) / math.tan(math.radians(cfg.hfov_deg) / 2.0)
        self.K = np.array(
            [[f, 0.0, (cfg.width - 1) / 2.0], [0.0, f, (cfg.height - 1) / 2.0], [0.0, 0.0, 1.0]]
        )
        """Intrinsic matrix (px)."""
        self.K_inv = np.linalg.inv(self.K)
        # Rotation camera -> vehicle: yaw about z, pitch down about y, then roll about the axis.
        self.R_vc = (
            _rot_z(math.radians(cfg.yaw_deg))
            @ _rot_y(math.radians(cfg.pitch_deg))
            @ _CAM_TO_VEH_LEVEL
            @ _rot_z(math.radians(cfg.roll_deg))
        )
        """Rotation taking camera-frame vectors into the vehicle frame."""
        self.R_cv = self.R_vc.T
        self.position = np.array([cfg.forward_m, cfg.lateral_m, cfg.height_m])
        """Optical centre in the vehicle frame (m)."""

    @property
    def width(self) -> int:
        return self.config.width

    @property
    def height(self) -> int:
        return self.config.height

    def rays(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Unit-free viewing directions of pixels in the vehicle frame, shape (N, 3)."""
        u = np.asarray(u, dtype=float).reshape(-1)
        v = np.asarray(v, dtype=float).reshape(-1)
        pix = np.stack([u, v, np.ones_like(u)])
        return (self.R_vc @ (self.K_inv @ pix)).T

    def pixel_to_ground(self, u: np.ndarray | float, v: np.ndarray | float) -> np.ndarray:
        """Ground points (N, 2) in the vehicle frame hit by the rays of pixels (u, v).

        Pixels on or above the horizon (rays that never reach the ground) give NaN.
        """
        d = self.rays(np.atleast_1d(u), np.atleast_1d(v))
        out = np.full((d.shape[0], 2), np.nan)
        hits = d[:, 2] < -1e-9
        t = -self.position[2] / d[hits, 2]
        out[hits] = self.position[:2] + t[:, None] * d[hits, :2]
        return out

    def ground_to_pixel(self, points: np.ndarray) -> np.ndarray:
        """Pixels (N, 2) of ground points (N, 2) in the vehicle frame; NaN behind the camera."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        p3 = np.column_stack([pts, np.zeros(len(pts))])
        cam = (p3 - self.position) @ self.R_cv.T
        out = np.full((len(pts), 2), np.nan)
        front = cam[:, 2] > 1e-9
        proj = cam[front] @ self.K.T
        out[front] = proj[:, :2] / proj[:, 2:3]
        return out

    def ground_homography(self) -> np.ndarray:
        """3x3 H mapping homogeneous vehicle-frame ground points (x, y, 1) to pixels (u, v, 1)."""
        t = -self.R_cv @ self.position
        H = self.K @ np.column_stack([self.R_cv[:, 0], self.R_cv[:, 1], t])
        return H / H[2, 2]

    @cached_property
    def horizon_mask(self) -> np.ndarray:
        """Bool (H, W): pixels whose ray does not reach the ground (sky and horizon)."""
        cfg = self.config
        vv, uu = np.mgrid[0 : cfg.height, 0 : cfg.width]
        d = self.rays(uu.ravel(), vv.ravel())
        return (d[:, 2] >= -1e-6).reshape(cfg.height, cfg.width)

    def horizon_row(self, u: float | None = None) -> float:
        """Row of the horizon at column ``u`` (centre column by default), as a float."""
        cfg = self.config
        u = (cfg.width - 1) / 2.0 if u is None else float(u)
        # Solve d_z(v) = 0; d_z is affine in v.
        d0 = self.rays(np.array([u]), np.array([0.0]))[0, 2]
        d1 = self.rays(np.array([u]), np.array([1.0]))[0, 2]
        return float(-d0 / (d1 - d0))


class BirdsEyeGrid:
    """A vehicle-frame grid of ground cells with a precomputed lookup into the image.

    ``project(scores)`` turns per-pixel class scores ``[Q, H, W]`` into per-cell scores
    ``[Q, ny, nx]`` by bilinear sampling at each cell centre's pixel (one ``cv2.remap`` per
    class with maps computed once); rows run along y (from
    ``y_range[0]``, right of the car, to ``y_range[1]``), columns along x (forward). Cells
    the camera does not see (behind the image border or beyond the horizon) are
    ``fill`` and ``visible`` is False there.
    """

    def __init__(
        self,
        camera: Camera,
        x_range: tuple[float, float] = (0.0, 12.0),
        y_range: tuple[float, float] = (-5.0, 5.0),
        resolution: float = 0.1,
        fill: float = 0.0,
    ) -> None:
        if resolution <= 0.0:
            raise ConfigError(f"BirdsEyeGrid resolution={resolution} must be > 0 metres.")
        if x_range[1] <= x_range[0] or y_range[1] <= y_range[0]:
            raise ConfigError(
                f"BirdsEyeGrid ranges x={x_range}, y={y_range} must each be (low, high)."
            )
        self.camera = camera
        self.resolution = float(resolution)
        self.fill = float(fill)
        nx = int(round((x_range[1] - x_range[0]) / resolution))
        ny = int(round((y_range[1] - y_range[0]) / resolution))
        self.xs = x_range[0] + (np.arange(nx) + 0.5) * resolution
        """Cell-centre x coordinates (m, forward), one per column."""
        self.ys = y_range[0] + (np.arange(ny) + 0.5) * resolution
        """Cell-centre y coordinates (m, left), one per row."""
        gx, gy = np.meshgrid(self.xs, self.ys)
        self.centres = np.stack([gx, gy], axis=-1)
        """Cell centres (ny, nx, 2) in the vehicle frame (m)."""
        self.shape = (ny, nx)
        self._set_pixel_maps(camera.ground_to_pixel(self.centres.reshape(-1, 2)))

    def _set_pixel_maps(self, pix: np.ndarray) -> None:
        """Where each cell centre falls in the image (``pix``: (ny*nx, 2) pixels)."""
        w, h = self.camera.width, self.camera.height
        u, v = pix[:, 0], pix[:, 1]
        ok = np.isfinite(u) & (u >= 0) & (u <= w - 1) & (v >= 0) & (v <= h - 1)
        self._mapx = np.where(ok, u, 0.0).astype(np.float32).reshape(self.shape)
        self._mapy = np.where(ok, v, 0.0).astype(np.float32).reshape(self.shape)
        self._hidden = ~ok.reshape(self.shape)
        self._grid_maps = {(h, w): (self._mapx, self._mapy)}
        self.visible = ok.reshape(self.shape)
        """Bool (ny, nx): cells that fall inside the image."""

    def set_attitude(self, roll: float, pitch: float, normal: np.ndarray | None = None) -> None:
        """Re-aim the cells for a body at ``roll``/``pitch`` (IMU, rad) over a ground plane with
        ``normal`` (heading frame; None: level): cell centres become horizontal positions in
        the heading frame (``geometry.attitude``). ``set_attitude(0, 0)`` restores the flat map."""
        from adverbnav.geometry.attitude import AttitudeProjector

        flat = self.centres.reshape(-1, 2)
        self._set_pixel_maps(
            AttitudeProjector(self.camera).ground_to_pixel(flat, roll, pitch, normal)
        )

    def project(self, scores: np.ndarray) -> np.ndarray:
        """Per-cell scores ``[Q, ny, nx]`` (float32) from scores ``[Q, h, w]`` on a grid that
        covers the image (the image's own pixels, or a coarser grid such as a segmenter's
        output: each cell centre is sampled there, no upsampling needed)."""
        s = np.asarray(scores, dtype=np.float32)
        if s.ndim != 3:
            raise ConfigError(
                f"BirdsEyeGrid.project needs scores of shape [Q, h, w], got {list(s.shape)}."
            )
        mapx, mapy = self._maps(s.shape[1:])
        out = np.empty((s.shape[0], *self.shape), np.float32)
        for q in range(s.shape[0]):
            cv2.remap(
                np.ascontiguousarray(s[q]), mapx, mapy, cv2.INTER_LINEAR,
                dst=out[q], borderMode=cv2.BORDER_REPLICATE,
            )  # fmt: skip
        np.copyto(out, np.float32(self.fill), where=self._hidden)
        return out

    def _maps(self, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
        """Sampling maps into a grid of ``shape`` (h, w) covering the image (kept per shape)."""
        shape = tuple(int(n) for n in shape)
        maps = self._grid_maps.get(shape)
        if maps is not None:
            return maps
        height, width = self.camera.height, self.camera.width
        if len(shape) != 2 or abs(shape[0] * width - shape[1] * height) > max(shape):
            raise ConfigError(
                f"BirdsEyeGrid.project needs scores covering the {width}x{height} image, got "
                f"shape {list(shape)}; use a grid built for this camera."
            )
        sx, sy = shape[1] / width, shape[0] / height
        maps = (
            ((self._mapx + 0.5) * sx - 0.5).astype(np.float32),
            ((self._mapy + 0.5) * sy - 0.5).astype(np.float32),
        )
        self._grid_maps[shape] = maps
        return maps
