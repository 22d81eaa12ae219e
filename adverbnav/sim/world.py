"""The simulated world: a scenario made concrete, with a lazily tiled terrain raster.

The scenario format and its loading live in ``sim/scenario.py``, roads and objects in
``sim/roads.py``; both are re-exported here. The terrain is rasterised at 5 cm per pixel in
12.8 m tiles made on demand and kept in a bounded cache, so a 400 m x 400 m world never sits
in memory whole; tiles are pure functions of the scenario, so any tile is the same whenever it
is made.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from functools import cached_property

import cv2
import numpy as np

from adverbnav.errors import ScenarioError
from adverbnav.sim.classes import CLASS_IDS, MATERIALS, ROAD_MATERIALS, Material
from adverbnav.sim.noise import Lattice
from adverbnav.sim.roads import Road, WorldObject, catmull_rom, turtle_path
from adverbnav.sim.scenario import (
    SCENARIO_DIR,
    Along,
    ObjectSpec,
    RoadSpec,
    Scenario,
    list_scenarios,
    load_scenario,
    parse_scenario,
)
from adverbnav.sim.textures import TEXTURE_SIZE, world_textures

__all__ = [
    "RESOLUTION",
    "SCENARIO_DIR",
    "TILE",
    "Road",
    "Scenario",
    "World",
    "WorldObject",
    "list_scenarios",
    "load_scenario",
    "parse_scenario",
]

RESOLUTION = 0.05
"""Terrain raster resolution (m per pixel)."""
TILE = 256
"""Tile side (pixels); one tile covers 12.8 m."""

_SHIFT = 3


class World:
    """A scenario made concrete: roads, objects, and the terrain on demand.

    ``material_at`` / ``physics_at`` answer for the plant, ``tile_rgb`` / ``tile_labels``
    for the renderer, ``top_view`` for plots.
    """

    def __init__(self, scenario: Scenario, max_tiles: int = 160, textures: str = "train") -> None:
        self.scenario = scenario
        self.texture_family = textures
        """Texture family of the ground (``sim.textures``): ``train``, ``heldout``, ``dir:PATH``."""
        self.bounds = scenario.bounds
        self.res = RESOLUTION
        self.max_tiles = int(max_tiles)
        rng = np.random.default_rng(np.random.SeedSequence([scenario.seed, 7]))
        self.roads: dict[str, Road] = {}
        for spec in scenario.roads:
            self.roads[spec.id] = self._build_road(spec)
        self.objects: list[WorldObject] = [self._build_object(o) for o in scenario.objects]
        self.start_pose = self._resolve_start()
        self.goal: tuple[float, float, float] | None = None
        if scenario.goal is not None:
            g = scenario.goal
            if g.center is not None:
                self.goal = (g.center[0], g.center[1], g.radius_m)
            else:
                assert g.along is not None
                gx, gy, _ = self._resolve_along(g.along)
                self.goal = (gx, gy, g.radius_m)
        self._patch_noise = []
        for p in scenario.background.patches:
            lat = Lattice(rng, self.bounds, p.scale_m)
            sample = lat.values[2:-2, 2:-2].ravel()
            thr = float(np.quantile(sample, 1.0 - p.share)) if p.share > 0 else np.inf
            self._patch_noise.append((CLASS_IDS[p.material], lat, thr))
        self._jitter = (Lattice(rng, self.bounds, 1.2), Lattice(rng, self.bounds, 1.2))
        self._bright = (Lattice(rng, self.bounds, 3.0), Lattice(rng, self.bounds, 14.0))
        self._tex_rng = np.random.default_rng(np.random.SeedSequence([scenario.seed, 11]))
        self._mat_tiles: OrderedDict[tuple[int, int], np.ndarray] = OrderedDict()
        self._rgb_tiles: OrderedDict[tuple[int, int], np.ndarray] = OrderedDict()
        self._mu_roads = [r for r in self.roads.values() if r.mu is not None]

    # -- construction
    def _resolve_along(self, a: Along) -> tuple[float, float, float]:
        road = self.roads.get(a.road)
        if road is None:
            raise ScenarioError(
                f"Scenario '{self.scenario.name}': unknown road '{a.road}' in 'along'."
            )
        x, y, h = road.place(a.s_m, a.offset_m)
        return x, y, h + math.radians(a.turn_deg)

    def _build_road(self, spec: RoadSpec) -> Road:
        step = 0.2
        if spec.points is not None:
            xy = catmull_rom(np.asarray(spec.points), spec.closed, step)
        else:
            assert spec.segments is not None and spec.start is not None
            if isinstance(spec.start, Along):
                x, y, h = self._resolve_along(spec.start)
            else:
                x, y, h = spec.start[0], spec.start[1], math.radians(spec.start[2])
            xy = turtle_path(x, y, h, spec.segments, step)
        return Road(
            spec.id,
            spec.material,
            spec.width_m,
            xy,
            spec.closed,
            spec.mu,
            spec.border,
            spec.markings,
        )

    def _build_object(self, spec: ObjectSpec) -> WorldObject:
        if spec.at is not None:
            x, y, h = spec.at[0], spec.at[1], math.radians(spec.heading_deg)
        else:
            assert spec.along is not None
            x, y, h = self._resolve_along(spec.along)
            h += math.radians(spec.heading_deg)
        return WorldObject(spec.kind, x, y, h, spec.scale, spec.variant)

    def _resolve_start(self) -> tuple[float, float, float]:
        st = self.scenario.start
        if st.at is not None:
            return st.at[0], st.at[1], math.radians(st.heading_deg)
        assert st.along is not None
        x, y, h = self._resolve_along(st.along)
        return x, y, h + math.radians(st.heading_deg)

    @cached_property
    def textures(self) -> dict[str, np.ndarray]:
        """Per-material RGB textures of this world (tinted from the shared photographs)."""
        return world_textures(self._tex_rng, family=self.texture_family)

    # -- rasterisation
    def rasterize(
        self, x0: float, y0: float, res: float, nx: int, ny: int, jitter: bool = True
    ) -> np.ndarray:
        """Material class ids (ny, nx) uint8 of the pixels whose lower-left corner grid starts at (x0, y0).

        Row r, column c covers x in [x0 + c res, x0 + (c+1) res), y in [y0 + r res, ...).
        """
        m = 8 if jitter else 0
        X0, Y0, NX, NY = x0 - m * res, y0 - m * res, nx + 2 * m, ny + 2 * m
        mat = np.full((NY, NX), CLASS_IDS[self.scenario.background.material], np.uint8)
        for cid, lat, thr in self._patch_noise:
            mat[lat.grid(X0, Y0, res, NX, NY) > thr] = cid
        k = 1 << _SHIFT

        def px(pts: np.ndarray) -> np.ndarray:
            q = (np.asarray(pts, float) - (X0, Y0)) / res - 0.5
            return np.round(q * k).astype(np.int32)

        xmax, ymax = X0 + NX * res, Y0 + NY * res

        def hits(b: tuple[float, float, float, float]) -> bool:
            return b[0] < xmax and b[2] > X0 and b[1] < ymax and b[3] > Y0

        for area in self.scenario.areas:
            cid = CLASS_IDS[area.material]
            if area.polygon is not None:
                poly = np.asarray(area.polygon)
                if hits((*poly.min(axis=0), *poly.max(axis=0))):
                    cv2.fillPoly(mat, [px(poly)], cid, cv2.LINE_8, _SHIFT)
            else:
                assert area.circle is not None
                c, r = area.circle.center, area.circle.radius_m
                if hits((c[0] - r, c[1] - r, c[0] + r, c[1] + r)):
                    cv2.circle(
                        mat,
                        tuple(px(np.asarray([c]))[0]),
                        int(round(r / res * k)),
                        cid,
                        -1,
                        cv2.LINE_8,
                        _SHIFT,
                    )
        for road in self.roads.values():
            if road.border is not None and hits(road.bbox):
                t = max(1, int(round((road.width_m + 2 * road.border.width_m) / res)))
                cv2.polylines(
                    mat,
                    [px(road.xy)],
                    road.closed,
                    CLASS_IDS[road.border.material],
                    t,
                    cv2.LINE_8,
                    _SHIFT,
                )
        for road in self.roads.values():
            if hits(road.bbox):
                t = max(1, int(round(road.width_m / res)))
                cv2.polylines(
                    mat, [px(road.xy)], road.closed, CLASS_IDS[road.material], t, cv2.LINE_8, _SHIFT
                )
        if not jitter:
            return mat
        amp = 0.12 / res
        dx = self._jitter[0].grid(x0, y0, res, nx, ny) * amp
        dy = self._jitter[1].grid(x0, y0, res, nx, ny) * amp
        gx = np.arange(nx, dtype=np.float32)[None, :] + m + dx
        gy = np.arange(ny, dtype=np.float32)[:, None] + m + dy
        return cv2.remap(mat, gx, gy, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)

    def _tile_origin(self, ti: int, tj: int) -> tuple[float, float]:
        span = TILE * self.res
        return self.bounds[0] + tj * span, self.bounds[1] + ti * span

    def tile_labels(self, ti: int, tj: int) -> np.ndarray:
        """Material ids of tile (row ti, column tj), uint8 (TILE, TILE); cached."""
        key = (ti, tj)
        tile = self._mat_tiles.get(key)
        if tile is None:
            x0, y0 = self._tile_origin(ti, tj)
            tile = self.rasterize(x0, y0, self.res, TILE, TILE)
            self._mat_tiles[key] = tile
            if len(self._mat_tiles) > self.max_tiles:
                self._mat_tiles.popitem(last=False)
        else:
            self._mat_tiles.move_to_end(key)
        return tile

    def tile_rgb(self, ti: int, tj: int) -> np.ndarray:
        """Top-down RGB of tile (ti, tj), uint8 (TILE, TILE, 3); cached."""
        key = (ti, tj)
        tile = self._rgb_tiles.get(key)
        if tile is not None:
            self._rgb_tiles.move_to_end(key)
            return tile
        mat = self.tile_labels(ti, tj)
        tex = self.textures
        r0 = (ti * TILE) % TEXTURE_SIZE
        c0 = (tj * TILE) % TEXTURE_SIZE
        rgb = np.empty((TILE, TILE, 3), np.uint8)
        present = np.flatnonzero(np.bincount(mat.ravel(), minlength=256))
        for cid in present:
            block = tex[_NAMES[cid]][r0 : r0 + TILE, c0 : c0 + TILE]
            if len(present) == 1:
                rgb[:] = block
            else:
                cv2.copyTo(block, (mat == cid).view(np.uint8), rgb)
        x0, y0 = self._tile_origin(ti, tj)
        rgb = self.shade(rgb, x0, y0, self.res)
        self._paint_markings(rgb, x0, y0)
        self._rgb_tiles[key] = rgb
        if len(self._rgb_tiles) > self.max_tiles:
            self._rgb_tiles.popitem(last=False)
        return rgb

    def shade(self, rgb: np.ndarray, x0: float, y0: float, res: float) -> np.ndarray:
        """``rgb`` (covering from (x0, y0) at ``res`` m per pixel) under this world's slow brightness field."""
        ny, nx = rgb.shape[:2]
        b = (
            1.0
            + 0.06 * self._bright[0].grid(x0, y0, res, nx, ny)
            + 0.05 * self._bright[1].grid(x0, y0, res, nx, ny)
        )
        return cv2.multiply(rgb, cv2.merge([b, b, b]), dtype=cv2.CV_8U, scale=1.0)

    def _paint_markings(self, rgb: np.ndarray, x0: float, y0: float) -> None:
        span = TILE * self.res
        for road in self.roads.values():
            if not road.markings:
                continue
            b = road.bbox
            if not (b[0] < x0 + span and b[2] > x0 and b[1] < y0 + span and b[3] > y0):
                continue
            dash = (road.s % 6.0) < 3.0
            k = 1 << _SHIFT
            q = np.round(((road.xy - (x0, y0)) / self.res - 0.5) * k).astype(np.int32)
            starts = np.flatnonzero(dash[:-1])
            lines = [q[i : i + 2] for i in starts]
            cv2.polylines(
                rgb,
                lines,
                False,
                (205, 200, 170),
                max(1, int(0.12 / self.res)),
                cv2.LINE_AA,
                _SHIFT,
            )

    # -- queries
    def material_id_at(self, x: float, y: float) -> int:
        """Material class id under the world point (x, y)."""
        span = TILE * self.res
        tj = int(math.floor((x - self.bounds[0]) / span))
        ti = int(math.floor((y - self.bounds[1]) / span))
        tile = self.tile_labels(ti, tj)
        c = int(math.floor((x - self.bounds[0]) / self.res)) - tj * TILE
        r = int(math.floor((y - self.bounds[1]) / self.res)) - ti * TILE
        return int(tile[min(max(r, 0), TILE - 1), min(max(c, 0), TILE - 1)])

    def material_at(self, x: float, y: float) -> str:
        """Material name under (x, y)."""
        return _NAMES[self.material_id_at(x, y)]

    def physics_at(self, x: float, y: float) -> Material:
        """Physics under (x, y), with a road's own friction where the scenario sets one."""
        mat = MATERIALS[self.material_at(x, y)]
        if mat.name in ROAD_MATERIALS:
            for road in self._mu_roads:
                if road.material == mat.name and road.distance(x, y) <= road.width_m / 2 + 0.3:
                    return Material(
                        mat.name, mat.traction, float(road.mu), mat.rolling, mat.traversable
                    )
        return mat

    def objects_near(self, x: float, y: float, radius: float) -> list[WorldObject]:
        """Objects whose footprint circle comes within ``radius`` of (x, y)."""
        return [o for o in self.objects if math.hypot(o.x - x, o.y - y) <= radius + o.radius]

    # -- overviews
    def overview(
        self, res: float = 0.4
    ) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float, float]]:
        """(material ids, RGB, extent) of the whole world at ``res`` m/px, rows along +y.

        ``extent`` = (xmin, xmax, ymin, ymax) of the raster's outer edges (m).
        """
        key = round(res, 4)
        cache = self.__dict__.setdefault("_overviews", {})
        if key not in cache:
            x0, y0, x1, y1 = self.bounds
            nx, ny = int(math.ceil((x1 - x0) / res)), int(math.ceil((y1 - y0) / res))
            mat = self.rasterize(x0, y0, res, nx, ny, jitter=False)
            lut = np.zeros((256, 3), np.uint8)
            for name, tex in self.textures.items():
                lut[CLASS_IDS[name]] = tex[::8, ::8].reshape(-1, 3).mean(axis=0).astype(np.uint8)
            rgb = self.shade(lut[mat], x0, y0, res)
            cache[key] = (mat, rgb, (x0, x0 + nx * res, y0, y0 + ny * res))
        return cache[key]

    def top_view(
        self, res: float = 0.2, draw_objects: bool = True
    ) -> tuple[np.ndarray, tuple[float, float, float, float]]:
        """North-up RGB map of the world for plots, and its extent (xmin, xmax, ymin, ymax)."""
        _, rgb, extent = self.overview(res)
        img = np.ascontiguousarray(rgb[::-1])
        if draw_objects:
            y1 = extent[3]

            def to_px(pts: np.ndarray) -> np.ndarray:
                return np.round(
                    np.column_stack([(pts[:, 0] - extent[0]) / res, (y1 - pts[:, 1]) / res])
                ).astype(np.int32)

            for o in self.objects:
                colour = _TOP_COLOURS.get(o.kind, (240, 240, 240))
                if o.round:
                    c = to_px(np.array([[o.x, o.y]]))[0]
                    cv2.circle(img, (int(c[0]), int(c[1])), max(2, int(o.radius / res)), colour, -1)
                else:
                    cv2.fillPoly(img, [to_px(o.footprint)], colour)
            if self.goal is not None:
                c = to_px(np.array([self.goal[:2]]))[0]
                cv2.circle(
                    img, (int(c[0]), int(c[1])), max(3, int(self.goal[2] / res)), (255, 215, 0), 2
                )
            sx, sy, sh = self.start_pose
            a = to_px(np.array([[sx, sy], [sx + 3 * math.cos(sh), sy + 3 * math.sin(sh)]]))
            cv2.arrowedLine(
                img, tuple(map(int, a[0])), tuple(map(int, a[1])), (255, 255, 255), 2, tipLength=0.4
            )
        return img, extent


_NAMES = {i: n for n, i in CLASS_IDS.items()}
_TOP_COLOURS = {
    "parked car": (40, 90, 200),
    "animal sculpture": (190, 150, 90),
    "red barn": (170, 30, 30),
    "water tower": (200, 200, 210),
    "stop sign": (230, 20, 20),
    "orange cone": (255, 130, 0),
    "fallen tree": (110, 70, 30),
    "blue tent": (30, 80, 230),
    "rock": (120, 120, 120),
    "barrier": (255, 40, 40),
    "tree": (20, 70, 20),
    "bush": (50, 110, 40),
}
