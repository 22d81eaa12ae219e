"""The ground of a MuJoCo world: a heightfield, its photographic texture and the material map.

All three come from the scenario's ``World`` (the same roads, areas and patches as the raster
simulator) and its ``elevation``. The texture and the material map share one grid, so the
terrain label under any ground point is the material the texture shows there; the heightfield
is coarser: 0.25 m per sample, or 1/320 of the world's side on worlds over 80 m (the
software GL draws every triangle of it), and just its corners on flat ground without a carve.

Where the scenario's ``elevation.drop_depth_m`` is set, the drop is carved into the
heightfield: every sample at least ``sqrt(2)`` spacings (and one material cell) inside the
drop material sinks that deep, so no heightfield cell that holds any other ground moves (a
road between drops keeps its whole width) and the cliff's edge stands within two spacings
beyond the drop's edge, where the raster world's check has already ended the run (the car's
centre in the drop); a car that gets past it falls. Unset, the drop is painted on the ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from adverbnav.sim.classes import CLASS_IDS, CLASSES
from adverbnav.sim.elevation import height_grid
from adverbnav.sim.textures import TEXTURE_SIZE
from adverbnav.sim.world import RESOLUTION, World

__all__ = ["Ground", "build_ground"]

MAX_TEXTURE = 4096
"""Largest side of the ground texture (px)."""
MAX_HFIELD = 320
"""Largest side of the heightfield (samples): llvmpipe draws every triangle of it."""
HFIELD_RES = 0.25
"""Finest heightfield spacing (m)."""


@dataclass(frozen=True)
class Ground:
    """Heights, texture and materials of a world, on grids anchored at the world's bounds."""

    x0: float
    y0: float
    size_x: float
    size_y: float
    heights: np.ndarray
    """(ny, nx) heights (m) at grid points spaced ``size / (n - 1)``; row 0 at y0."""
    materials: np.ndarray
    """(my, mx) material class ids; cell (r, c) covers x0 + c res .. , y0 + r res .. ."""
    res: float
    """Cell size of ``materials`` and ``rgb`` (m)."""
    rgb: np.ndarray
    """(my, mx, 3) uint8 ground colours, rows along +y."""

    @property
    def h_min(self) -> float:
        return float(self.heights.min())

    @property
    def h_range(self) -> float:
        return max(float(self.heights.max() - self.heights.min()), 1e-3)

    def height_at(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """Bilinear height (m) of the heightfield at world points (what the physics sees)."""
        ny, nx = self.heights.shape
        fx = np.clip((np.asarray(x, float) - self.x0) / self.size_x * (nx - 1), 0, nx - 1.001)
        fy = np.clip((np.asarray(y, float) - self.y0) / self.size_y * (ny - 1), 0, ny - 1.001)
        c, r = np.floor(fx).astype(int), np.floor(fy).astype(int)
        ax, ay = fx - c, fy - r
        h = self.heights
        return (
            h[r, c] * (1 - ax) * (1 - ay)
            + h[r, c + 1] * ax * (1 - ay)
            + h[r + 1, c] * (1 - ax) * ay
            + h[r + 1, c + 1] * ax * ay
        )

    def resting_quat(self, x: float, y: float, yaw: float, base: float = 0.3) -> np.ndarray:
        """Quaternion (w, x, y, z) of a body heading ``yaw`` whose up axis is the ground normal
        at (x, y), from heights ``base`` metres apart."""
        c, s = math.cos(yaw), math.sin(yaw)
        fwd = np.array([c, s, 0.0]) * base
        left = np.array([-s, c, 0.0]) * base
        fwd[2] = (
            float(self.height_at(x + fwd[0], y + fwd[1]) - self.height_at(x - fwd[0], y - fwd[1]))
            / 2
        )
        left[2] = (
            float(
                self.height_at(x + left[0], y + left[1]) - self.height_at(x - left[0], y - left[1])
            )
            / 2
        )
        bx = fwd / np.linalg.norm(fwd)
        bz = np.cross(bx, left)
        bz /= np.linalg.norm(bz)
        R = np.column_stack([bx, np.cross(bz, bx), bz])
        w = math.sqrt(max(1.0 + R[0, 0] + R[1, 1] + R[2, 2], 1e-12)) / 2
        return np.array(
            [
                w,
                (R[2, 1] - R[1, 2]) / (4 * w),
                (R[0, 2] - R[2, 0]) / (4 * w),
                (R[1, 0] - R[0, 1]) / (4 * w),
            ]
        )

    def material_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Material class ids at world points (nearest cell; outside: the nearest edge cell)."""
        my, mx = self.materials.shape
        c = np.clip(np.floor((np.asarray(x) - self.x0) / self.res).astype(int), 0, mx - 1)
        r = np.clip(np.floor((np.asarray(y) - self.y0) / self.res).astype(int), 0, my - 1)
        return self.materials[r, c]


def build_ground(world: World) -> Ground:
    """Rasterise the world's terrain and elevation for MuJoCo."""
    x0, y0, x1, y1 = world.bounds
    sx, sy = x1 - x0, y1 - y0
    res = max(RESOLUTION, max(sx, sy) / MAX_TEXTURE)
    mx, my = int(math.ceil(sx / res)), int(math.ceil(sy / res))
    materials = world.rasterize(x0, y0, res, mx, my)
    rgb = _texture(world, materials, x0, y0, res)
    depth = world.scenario.elevation.drop_depth_m
    drop = materials == CLASS_IDS["drop"]
    carve = depth > 0.0 and bool(drop.any())
    if world.scenario.elevation.flat and not carve:
        nx = ny = 2
    else:
        hres = max(HFIELD_RES, max(sx, sy) / MAX_HFIELD)
        nx, ny = int(math.ceil(sx / hres)) + 1, int(math.ceil(sy / hres)) + 1
    xs, ys = np.linspace(x0, x1, nx), np.linspace(y0, y1, ny)
    heights = height_grid(world, xs, ys).astype(np.float64)
    if carve:
        spacing = max(sx / (nx - 1), sy / (ny - 1))
        heights -= depth * _deep_in_drop(drop, xs - x0, ys - y0, res, spacing)
    return Ground(x0, y0, sx, sy, heights, materials, res, rgb)


def _deep_in_drop(
    drop: np.ndarray, xs: np.ndarray, ys: np.ndarray, res: float, spacing: float
) -> np.ndarray:
    """(ny, nx) bool: heightfield samples (offsets ``xs``, ``ys`` from the grid origin, m) at
    least ``sqrt(2) spacing`` from any ground that is not the drop (the map ``drop`` has
    ``res`` m cells), so that sinking them tilts only cells wholly inside the drop."""
    inside = cv2.distanceTransform(np.pad(drop, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    my, mx = drop.shape
    c = np.clip(np.floor(xs / res).astype(int), 0, mx - 1)
    r = np.clip(np.floor(ys / res).astype(int), 0, my - 1)
    return inside[np.ix_(r, c)] * res >= math.sqrt(2.0) * spacing + res


def _texture(world: World, mat: np.ndarray, x0: float, y0: float, res: float) -> np.ndarray:
    """Each material's photograph tiled at its true scale, then the world's brightness shading."""
    my, mx = mat.shape
    scale = RESOLUTION / res
    rgb = np.zeros((my, mx, 3), np.uint8)
    for cid in np.flatnonzero(np.bincount(mat.ravel(), minlength=256)):
        tex = world.textures[CLASSES[int(cid)]]
        side = max(8, int(round(TEXTURE_SIZE * scale)))
        tile = (
            cv2.resize(tex, (side, side), interpolation=cv2.INTER_AREA)
            if side != TEXTURE_SIZE
            else tex
        )
        reps = (int(math.ceil(my / side)), int(math.ceil(mx / side)), 1)
        full = np.tile(tile, reps)[:my, :mx]
        cv2.copyTo(full, (mat == cid).view(np.uint8), rgb)
    rgb = world.shade(rgb, x0, y0, res)
    _markings(world, rgb, x0, y0, res)
    return rgb


def _markings(world: World, rgb: np.ndarray, x0: float, y0: float, res: float) -> None:
    """Dashed centre lines (3 m paint, 3 m gap, 12 cm wide) on the roads that have them."""
    k = 1 << 3
    for road in world.roads.values():
        if not road.markings:
            continue
        q = np.round(((road.xy - (x0, y0)) / res - 0.5) * k).astype(np.int32)
        dash = (road.s % 6.0) < 3.0
        lines = [q[i : i + 2] for i in np.flatnonzero(dash[:-1])]
        width = max(1, int(round(0.12 / res)))
        cv2.polylines(rgb, lines, False, (205, 200, 170), width, cv2.LINE_AA, 3)
