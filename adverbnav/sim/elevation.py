"""Ground elevation of a scenario: hills, tilted planes, bumps, ramps, graded and banked roads,
and a road cut into a hillside.

The scenario key ``elevation`` (optional; flat when absent, so older scenarios load):

    elevation:
      hills:  [{center: [x, y], radius_m: 20, height_m: 3}]        # Gaussian; negative = hollow
      tilts:  [{heading_deg: 90, grade_deg: 4}]                     # whole world rises toward heading
      roads:  [{road: mountain, grade_deg: 3, bank_deg: 2,          # rise along, tilt across (left up)
                hillside: {side: left, slope_deg: 25, width_m: 30}}] # terrain beside it climbs / falls
      bumps:  [{along: {road: main, s_m: 30}, height_m: 0.08, length_m: 0.8}]       # cosine hump
      ramps:  [{along: {road: main, s_m: 50}, height_m: 0.3, length_m: 3, flat_m: 4}] # up, top, down
      drop_depth_m: 3                                               # MuJoCo: the drop as a cliff

Heights are metres above z = 0 at each world point; a road feature acts within its road's
width plus ``blend_m`` and fades out beyond it, and a hillside keeps the road bed itself level
across (the cut), so the car drives on a shelf with a wall on one side and a slope down on the
other. ``Elevation.height`` is vectorised and a pure function of the scenario.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

if TYPE_CHECKING:
    from adverbnav.sim.world import World

__all__ = ["Bump", "Elevation", "Hill", "Hillside", "RoadProfile", "Tilt", "height_grid"]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Hill(_Spec):
    center: tuple[float, float]
    radius_m: float = Field(gt=0)
    """Standard deviation of the Gaussian (m)."""
    height_m: float
    """Peak height (m); negative for a hollow."""


class Tilt(_Spec):
    heading_deg: float
    """Direction of steepest ascent (deg, counter-clockwise from +x)."""
    grade_deg: float = Field(ge=-30, le=30)
    origin: tuple[float, float] = (0.0, 0.0)
    """Where the tilted plane has height 0."""


class Hillside(_Spec):
    side: Literal["left", "right"]
    """Side of the road (seen along it) where the ground climbs; it falls on the other."""
    slope_deg: float = Field(gt=0, le=60)
    width_m: float = Field(default=30.0, gt=0)
    """How far from the road edge the slope runs before it levels (m)."""


class RoadProfile(_Spec):
    road: str
    grade_deg: float = Field(default=0.0, ge=-20, le=20)
    """Climb along the road (deg, positive uphill in the road's direction)."""
    bank_deg: float = Field(default=0.0, ge=-20, le=20)
    """Cross slope of the road bed (deg, positive: the left edge is higher)."""
    blend_m: float = Field(default=4.0, gt=0)
    """Distance beyond the road edge over which its profile fades into the terrain (m)."""
    hillside: Hillside | None = None


class _AlongRef(_Spec):
    road: str
    s_m: float = Field(ge=0.0)
    offset_m: float = 0.0


class Bump(_Spec):
    """A hump across a road (cosine profile, ``length_m`` long, as wide as the road)."""

    along: _AlongRef
    height_m: float = Field(gt=-1, le=2)
    length_m: float = Field(gt=0)
    flat_m: float = Field(default=0.0, ge=0)
    """Length of the level top (a ramp: up, ``flat_m`` level, down)."""


class Elevation(_Spec):
    """All elevation features of a scenario (empty = flat)."""

    hills: list[Hill] = []
    tilts: list[Tilt] = []
    roads: list[RoadProfile] = []
    bumps: list[Bump] = []
    ramps: list[Bump] = []
    drop_depth_m: float = Field(default=0.0, ge=0.0, le=50.0)
    """How deep the MuJoCo world carves the drop material into its heightfield (m; 0: the drop
    is painted on the ground, as the raster world shows it). Not a slope: ``flat`` ignores it."""

    @property
    def flat(self) -> bool:
        return not (self.hills or self.tilts or self.roads or self.bumps or self.ramps)

    def height(self, world: World, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Ground height (m) at world points (broadcast arrays of x and y)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        h = np.zeros(x.shape)
        for hill in self.hills:
            r2 = (x - hill.center[0]) ** 2 + (y - hill.center[1]) ** 2
            h += hill.height_m * np.exp(-0.5 * r2 / hill.radius_m**2)
        for t in self.tilts:
            a = math.radians(t.heading_deg)
            d = (x - t.origin[0]) * math.cos(a) + (y - t.origin[1]) * math.sin(a)
            h += math.tan(math.radians(t.grade_deg)) * d
        for prof in self.roads:
            h = _apply_road(world, prof, x, y, h)
        for b in [*self.bumps, *self.ramps]:
            h += _bump(world, b, x, y)
        return h


def _road_coords(world: World, road_id: str, x: np.ndarray, y: np.ndarray):
    """(arc length, signed offset to the left, distance) of points to a road's centre line."""
    from scipy.spatial import cKDTree

    road = world.roads[road_id]
    tree = cKDTree(road.xy)
    pts = np.column_stack([x.ravel(), y.ravel()])
    dist, idx = tree.query(pts)
    i = np.clip(idx, 0, len(road.xy) - 2)
    tang = road.xy[i + 1] - road.xy[i]
    tang /= np.linalg.norm(tang, axis=1, keepdims=True) + 1e-12
    rel = pts - road.xy[idx]
    along = np.einsum("ij,ij->i", rel, tang)
    off = tang[:, 0] * rel[:, 1] - tang[:, 1] * rel[:, 0]
    s = road.s[idx] + along
    shape = x.shape
    return s.reshape(shape), off.reshape(shape), dist.reshape(shape), road


def _apply_road(world: World, prof: RoadProfile, x, y, h: np.ndarray) -> np.ndarray:
    s, off, dist, road = _road_coords(world, prof.road, x, y)
    half = road.width_m / 2
    base_s = np.clip(s, 0.0, road.length)
    bed = base_s * math.tan(math.radians(prof.grade_deg))
    bed = bed + np.clip(off, -half, half) * math.tan(math.radians(prof.bank_deg))
    reach = half + prof.blend_m
    if prof.hillside is not None:
        hs = prof.hillside
        up = np.sign(off) == (1.0 if hs.side == "left" else -1.0)
        edge = np.clip(np.abs(off) - half, 0.0, hs.width_m)
        bed = bed + np.where(up, 1.0, -1.0) * edge * math.tan(math.radians(hs.slope_deg))
        reach += hs.width_m
    w = np.clip((reach - dist) / prof.blend_m, 0.0, 1.0)
    w = w * w * (3 - 2 * w)
    return (1 - w) * h + w * bed


def _bump(world: World, b: Bump, x, y) -> np.ndarray:
    road = world.roads[b.along.road]
    cx, cy, hd = road.place(b.along.s_m, b.along.offset_m)
    dx, dy = x - cx, y - cy
    lon = dx * math.cos(hd) + dy * math.sin(hd)
    lat = -dx * math.sin(hd) + dy * math.cos(hd)
    ramp = b.length_m / 2
    a = np.clip(np.abs(lon) - b.flat_m / 2, 0.0, None)
    prof = np.where(a < ramp, 0.5 * (1 + np.cos(np.pi * a / ramp)), 0.0)
    side = np.clip((road.width_m / 2 + 0.5 - np.abs(lat)) / 0.5, 0.0, 1.0)
    return b.height_m * prof * side


def height_grid(world: World, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Heights (len(ys), len(xs)) at the grid points (xs[c], ys[r]) (rows along +y)."""
    elev: Elevation = world.scenario.elevation
    if elev.flat:
        return np.zeros((len(ys), len(xs)))
    return elev.height(world, np.asarray(xs)[None, :], np.asarray(ys)[:, None])
