"""The concrete pieces of a world: road centre lines and upright objects, and how a centre
line is drawn from a scenario (Catmull-Rom through points, or exact straights and arcs)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from adverbnav.sim.classes import CLASS_IDS, OBJECT_KINDS
from adverbnav.sim.scenario import Border, Segment

__all__ = ["Road", "WorldObject", "catmull_rom", "turtle_path"]


def catmull_rom(points: np.ndarray, closed: bool, step: float) -> np.ndarray:
    """A dense polyline through ``points`` about ``step`` apart (Catmull-Rom, open or closed)."""
    p = np.asarray(points, float)
    if closed:
        ext = np.vstack([p[-1], p, p[0], p[1]])
    else:
        ext = np.vstack([2 * p[0] - p[1], p, 2 * p[-1] - p[-2]])
    out = []
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1], ext[i], ext[i + 1], ext[i + 2]
        n = max(2, int(math.ceil(np.linalg.norm(p2 - p1) / step)))
        t = np.linspace(0.0, 1.0, n, endpoint=False)[:, None]
        out.append(
            0.5
            * (
                2 * p1
                + (-p0 + p2) * t
                + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2
                + (-p0 + 3 * p1 - 3 * p2 + p3) * t**3
            )
        )
    out.append((p[0] if closed else p[-1])[None, :])
    return np.vstack(out)


def turtle_path(
    x: float, y: float, heading: float, segments: list[Segment], step: float
) -> np.ndarray:
    """A dense polyline from (x, y, heading) along straights and arcs, about ``step`` apart."""
    pts = [(x, y)]
    for seg in segments:
        if seg.straight is not None:
            n = max(1, int(math.ceil(seg.straight / step)))
            for k in range(1, n + 1):
                d = seg.straight * k / n
                pts.append((x + d * math.cos(heading), y + d * math.sin(heading)))
            x, y = pts[-1]
        else:
            assert seg.arc is not None
            r, ang = seg.arc.radius_m, math.radians(seg.arc.angle_deg)
            side = 1.0 if ang >= 0 else -1.0
            cx, cy = x - side * r * math.sin(heading), y + side * r * math.cos(heading)
            n = max(2, int(math.ceil(abs(ang) * r / step)))
            phi0 = heading - side * math.pi / 2
            for k in range(1, n + 1):
                phi = phi0 + ang * k / n
                pts.append((cx + r * math.cos(phi), cy + r * math.sin(phi)))
            x, y = pts[-1]
            heading += ang
    return np.asarray(pts)


@dataclass(frozen=True)
class Road:
    """A road's centre line (dense polyline), width and surface."""

    id: str
    material: str
    width_m: float
    xy: np.ndarray
    """Centre-line points (N, 2), about 0.2 m apart (m)."""
    closed: bool
    mu: float | None
    border: Border | None
    markings: bool

    @cached_property
    def s(self) -> np.ndarray:
        """Arc length at each centre-line point (m)."""
        return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.xy, axis=0), axis=1))])

    @property
    def length(self) -> float:
        return float(self.s[-1])

    @cached_property
    def bbox(self) -> tuple[float, float, float, float]:
        pad = self.width_m / 2 + (self.border.width_m if self.border else 0.0) + 1.0
        lo, hi = self.xy.min(axis=0) - pad, self.xy.max(axis=0) + pad
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length ``s`` (wrapped on a closed road)."""
        s = s % self.length if self.closed else float(np.clip(s, 0.0, self.length))
        i = int(np.clip(np.searchsorted(self.s, s) - 1, 0, len(self.s) - 2))
        a, b = self.xy[i], self.xy[i + 1]
        f = (s - self.s[i]) / max(self.s[i + 1] - self.s[i], 1e-9)
        p = a + f * (b - a)
        return float(p[0]), float(p[1]), math.atan2(b[1] - a[1], b[0] - a[0])

    def place(self, s: float, offset: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length ``s`` shifted ``offset`` to the left."""
        x, y, h = self.pose_at(s)
        return x - offset * math.sin(h), y + offset * math.cos(h), h

    def distance(self, x: float, y: float) -> float:
        """Distance from (x, y) to the centre line (m), to about the point spacing."""
        d = self.xy - (x, y)
        return float(np.sqrt(np.min(np.einsum("ij,ij->i", d, d))))

    def curvature(self) -> np.ndarray:
        """Signed curvature at the inner centre-line points (1/m)."""
        h = np.unwrap(np.arctan2(*np.diff(self.xy, axis=0).T[::-1]))
        ds = np.diff(self.s)
        return np.diff(h) / (0.5 * (ds[1:] + ds[:-1]))


@dataclass(frozen=True)
class WorldObject:
    """An upright object: a landmark or an obstacle, with its footprint."""

    kind: str
    x: float
    y: float
    heading: float
    scale: float
    variant: int

    @property
    def class_id(self) -> int:
        return CLASS_IDS[self.kind]

    @cached_property
    def size(self) -> tuple[float, float, float]:
        """(length along heading, width across, height) in metres."""
        k = OBJECT_KINDS[self.kind]
        return k.width_m * self.scale, k.depth_m * self.scale, k.height_m * self.scale

    @property
    def round(self) -> bool:
        return OBJECT_KINDS[self.kind].round

    @cached_property
    def radius(self) -> float:
        """Radius of a circle holding the footprint (m)."""
        a, b, _ = self.size
        return a / 2 if self.round else 0.5 * math.hypot(a, b)

    @cached_property
    def footprint(self) -> np.ndarray:
        """Footprint corners (4, 2) in world coordinates (m); a round one gives its bounding box."""
        a, b, _ = self.size
        c, s = math.cos(self.heading), math.sin(self.heading)
        local = np.array([[a, b], [-a, b], [-a, -b], [a, -b]]) / 2
        return local @ np.array([[c, s], [-s, c]]) + (self.x, self.y)


# ----------------------------------------------------------------------------- noise
