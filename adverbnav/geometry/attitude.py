"""Pixel -> ground with the car's attitude: the flat projection, corrected by the IMU.

``Camera.pixel_to_ground`` intersects a pixel's ray with the plane z = 0 of the car's own
frame: right while the ground ahead lies in the plane the wheels stand on. Two things break
that on real ground: the body pitches and rolls on its springs (braking, bumps), and the
slope ahead differs from the slope under the car. ``AttitudeProjector`` takes the IMU's roll
and pitch (attitude against gravity) and a ground-plane estimate (the roll and pitch of the
ground ahead, against gravity) and returns where the ray meets that plane, in horizontal
coordinates of the heading frame (x forward, y left, origin under the rear axle), which is
what a planar map and the GNSS frame measure. ``AimedCamera`` is the same projection behind
the ``Camera`` interface, for code that takes a camera (the landmark sightings).

Ground-plane estimates, from the same IMU stream (``GroundPlane``):
- ``level``: the ground ahead is level (right on flat worlds, wrong by the slope on hills);
- ``under``: the ground ahead continues the slope the car has been driving on: the IMU's
  attitude low-passed over ``tau_s``, so body pitch from braking is removed but a slope held
  for a few metres is kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from adverbnav.geometry.camera import Camera

__all__ = ["AimedCamera", "AttitudeProjector", "GroundPlane", "level_from_body"]


def level_from_body(roll: float, pitch: float) -> np.ndarray:
    """Rotation taking body-frame vectors into the heading-aligned level frame.

    ``roll``: right side down positive; ``pitch``: nose down positive (rad)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return ry @ rx


@dataclass
class GroundPlane:
    """The ground ahead's normal, estimated from the IMU (see the module docstring).

    The normal is low-passed in the world frame (north-east-up), not the heading frame, so
    turning on a slope does not smear it; ``normal(yaw)`` gives it in the heading frame."""

    mode: str = "under"
    """``level`` or ``under``."""
    tau_s: float = 1.5
    """Time constant of the low-pass that separates the slope from body motion (s)."""
    _n: np.ndarray | None = None
    _t: float | None = None

    def update(self, t: float, roll: float, pitch: float, yaw: float) -> None:
        """Feed one IMU attitude sample taken at time ``t`` (s) with the heading ``yaw`` (rad)."""
        if self.mode == "level":
            return
        n = _rot_z(yaw) @ level_from_body(roll, pitch)[:, 2]
        if self._n is None or self._t is None:
            self._n = n
        else:
            a = min(1.0, max(t - self._t, 0.0) / self.tau_s)
            self._n = self._n + a * (n - self._n)
        self._t = t

    def normal(self, yaw: float) -> np.ndarray:
        """Unit normal of the ground ahead in the heading frame of a car heading ``yaw``."""
        if self._n is None:
            return np.array([0.0, 0.0, 1.0])
        n = _rot_z(-yaw) @ self._n
        return n / np.linalg.norm(n)


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class AttitudeProjector:
    """Pixel -> horizontal ground point with the body attitude and a ground plane."""

    def __init__(self, camera: Camera) -> None:
        self.camera = camera

    def pixel_to_ground(
        self,
        u: np.ndarray | float,
        v: np.ndarray | float,
        roll: float,
        pitch: float,
        normal: np.ndarray | None = None,
    ) -> np.ndarray:
        """Horizontal points (N, 2) of the heading frame hit by the pixels' rays, for a body at
        ``roll``/``pitch`` and a ground plane through the rear axle's contact point with unit
        ``normal`` (heading frame; None: level). NaN where a ray does not meet it ahead."""
        R = level_from_body(roll, pitch)
        d = self.camera.rays(np.atleast_1d(u), np.atleast_1d(v)) @ R.T
        c = R @ self.camera.position
        n = np.array([0.0, 0.0, 1.0]) if normal is None else np.asarray(normal, float)
        den = d @ n
        out = np.full((d.shape[0], 2), np.nan)
        hits = den < -1e-9
        t = -(c @ n) / den[hits]
        ok = t > 0
        idx = np.flatnonzero(hits)[ok]
        out[idx] = c[:2] + t[ok, None] * d[idx, :2]
        return out

    def ground_to_pixel(
        self, points: np.ndarray, roll: float, pitch: float, normal: np.ndarray | None = None
    ) -> np.ndarray:
        """Pixels (N, 2) of horizontal heading-frame points (N, 2) lying on the ground plane
        (the inverse of ``pixel_to_ground``); NaN behind the camera."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        n = np.array([0.0, 0.0, 1.0]) if normal is None else np.asarray(normal, float)
        z = -(pts @ n[:2]) / n[2]
        body = np.column_stack([pts, z]) @ level_from_body(roll, pitch)
        cam = (body - self.camera.position) @ self.camera.R_cv.T
        out = np.full((len(pts), 2), np.nan)
        front = cam[:, 2] > 1e-9
        proj = cam[front] @ self.camera.K.T
        out[front] = proj[:, :2] / proj[:, 2:3]
        return out


class AimedCamera(Camera):
    """``camera`` as the IMU puts it: a body at ``roll``/``pitch`` over a ground plane with unit
    ``normal`` (heading frame; None: level), so that ``pixel_to_ground`` and ``ground_to_pixel``
    are ``AttitudeProjector``'s and ``rays``/``position`` are in the heading-aligned level
    frame (a landmark placed by its top edge then rises from level ground)."""

    def __init__(
        self, camera: Camera, roll: float, pitch: float, normal: np.ndarray | None = None
    ) -> None:
        super().__init__(camera.config)
        self.base = camera
        self.roll, self.pitch = float(roll), float(pitch)
        self.normal = None if normal is None else np.asarray(normal, dtype=float)
        R = level_from_body(self.roll, self.pitch)
        self.R_vc = R @ camera.R_vc
        self.R_cv = self.R_vc.T
        self.position = R @ camera.position

    def pixel_to_ground(self, u: np.ndarray | float, v: np.ndarray | float) -> np.ndarray:
        """Horizontal heading-frame points (N, 2) where the pixels' rays meet the ground plane."""
        return AttitudeProjector(self.base).pixel_to_ground(
            u, v, self.roll, self.pitch, self.normal
        )

    def ground_to_pixel(self, points: np.ndarray) -> np.ndarray:
        """Pixels (N, 2) of horizontal heading-frame points (N, 2) on the ground plane."""
        return AttitudeProjector(self.base).ground_to_pixel(
            points, self.roll, self.pitch, self.normal
        )
