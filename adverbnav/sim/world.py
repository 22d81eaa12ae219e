"""The simulated world: scenario files, roads, areas, objects and a lazily tiled terrain raster.

A scenario (YAML, validated) describes a world in metres (x east, y north):

    name: example
    bounds: [xmin, ymin, xmax, ymax]
    background: {material: grass, patches: [{material: tall grass, share: 0.2, scale_m: 8}]}
    areas:   [{material: water, circle: {center: [x, y], radius_m: 6}}, {material: drop, polygon: [...]}]
    roads:   [{id: main, material: asphalt road, width_m: 3.5, points: [[x, y], ...]},
              {id: fork, material: sandy road, width_m: 3, start: {road: main, s_m: 90, turn_deg: 35},
               segments: [{straight: 10}, {arc: {radius_m: 12, angle_deg: -40}}]}]
    objects: [{kind: parked car, along: {road: main, s_m: 20, offset_m: 3}}, {kind: rock, at: [x, y]}]
    start:   {along: {road: main, s_m: 2}}          # or {at: [x, y], heading_deg: 0}
    goal:    {along: {road: fork, s_m: 60}, radius_m: 4}
    time_limit_s: 300

``along`` places a point ``s_m`` metres along a road (past its end means its end) and
``offset_m`` to its left; ``turn_deg`` turns the heading there. Roads are smooth centre lines
(Catmull-Rom through ``points``, or exact straights and arcs from ``start``), drawn in order over the areas, which are drawn over the background. The terrain
is rasterised at 5 cm per pixel in 12.8 m tiles made on demand and kept in a bounded cache,
so a 400 m x 400 m world never sits in memory whole; tiles are pure functions of the
scenario, so any tile is the same whenever it is made.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any

import cv2
import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from adverbnav.errors import ScenarioError
from adverbnav.inputs import MAX_SEED, parse_reason
from adverbnav.sim.classes import (
    CLASS_IDS,
    MATERIALS,
    OBJECT_KINDS,
    ROAD_MATERIALS,
    TERRAIN_MATERIALS,
    Material,
)
from adverbnav.sim.elevation import Elevation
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
SCENARIO_DIR = Path(__file__).parent / "scenarios"

MAX_COORD_M = 1e6
"""Largest absolute coordinate in a scenario (m)."""
MAX_ROAD_M = 20_000.0
"""Longest road, summed over its pieces (m): a road is sampled every 0.2 m."""
MAX_ITEMS = 5000
"""Most entries in any list of a scenario (roads, objects, points, segments)."""
MAX_SCENARIO_BYTES = 8 << 20
"""Largest scenario file (bytes)."""

Coord = Annotated[float, Field(ge=-MAX_COORD_M, le=MAX_COORD_M)]
Point = tuple[Coord, Coord]
Pos = Annotated[float, Field(gt=0, le=MAX_ROAD_M)]
Angle = Annotated[float, Field(ge=-3600.0, le=3600.0)]


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _check_material(value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"'{value}' is not one of: {', '.join(allowed)}")
    return value


class Patch(_Spec):
    """Blotches of another material scattered over the background."""

    material: str
    share: float = Field(ge=0.0, le=1.0)
    scale_m: float = Field(default=6.0, ge=2.0, le=1000.0)

    _m = field_validator("material")(lambda v: _check_material(v, TERRAIN_MATERIALS))


class Background(_Spec):
    material: str = "grass"
    patches: list[Patch] = Field(default=[], max_length=8)

    _m = field_validator("material")(lambda v: _check_material(v, TERRAIN_MATERIALS))


class Along(_Spec):
    """A place given by arc length along a road and a signed offset (left positive)."""

    road: str
    s_m: float = Field(ge=0.0, le=MAX_ROAD_M)
    offset_m: float = Field(default=0.0, ge=-1000.0, le=1000.0)
    turn_deg: Angle = 0.0


class Circle(_Spec):
    center: Point
    radius_m: float = Field(gt=0, le=2000.0)


class Area(_Spec):
    material: str
    polygon: Annotated[list[Point], Field(max_length=MAX_ITEMS)] | None = None
    circle: Circle | None = None

    _m = field_validator("material")(lambda v: _check_material(v, TERRAIN_MATERIALS))

    @model_validator(mode="after")
    def _one_shape(self) -> Area:
        if (self.polygon is None) == (self.circle is None):
            raise ValueError("give exactly one of 'polygon' or 'circle'")
        if self.polygon is not None and len(self.polygon) < 3:
            raise ValueError("a polygon needs at least 3 points")
        return self


class Arc(_Spec):
    radius_m: Pos
    angle_deg: Angle
    """Turn angle (deg, left positive)."""


class Segment(_Spec):
    straight: Pos | None = None
    arc: Arc | None = None

    @model_validator(mode="after")
    def _one(self) -> Segment:
        if (self.straight is None) == (self.arc is None):
            raise ValueError("each segment is either {straight: LENGTH} or {arc: {...}}")
        return self


class Border(_Spec):
    """A band of material along both sides of a road (a cliff edge: ``drop``)."""

    material: str
    width_m: float = Field(gt=0, le=100.0)

    _m = field_validator("material")(lambda v: _check_material(v, TERRAIN_MATERIALS))


class RoadSpec(_Spec):
    id: str
    material: str
    width_m: float = Field(gt=0, le=100.0)
    points: Annotated[list[Point], Field(max_length=MAX_ITEMS)] | None = None
    closed: bool = False
    start: Along | tuple[Coord, Coord, Angle] | None = None
    """Start pose for ``segments``: a place on another road, or [x, y, heading_deg]."""
    segments: Annotated[list[Segment], Field(max_length=MAX_ITEMS)] | None = None
    mu: float | None = Field(default=None, gt=0, le=10.0)
    """Lateral friction of this road's surface when it differs from its material's."""
    border: Border | None = None
    markings: bool = False
    """Paint a dashed centre line (appearance only)."""

    _m = field_validator("material")(lambda v: _check_material(v, ROAD_MATERIALS))

    @model_validator(mode="after")
    def _shape(self) -> RoadSpec:
        if self.points is not None:
            if self.segments is not None or self.start is not None:
                raise ValueError("give either 'points' or 'start' with 'segments', not both")
            if len(self.points) < 2:
                raise ValueError("'points' needs at least 2 points")
        elif self.segments is None or self.start is None or not self.segments:
            raise ValueError("give 'points', or 'start' with a non-empty 'segments' list")
        if self.length_m > MAX_ROAD_M:
            raise ValueError(
                f"the road is {self.length_m:.0f} m long; a road may be at most {MAX_ROAD_M:.0f} m"
            )
        return self

    @property
    def length_m(self) -> float:
        """Length of the centre line as given (m): the sum of its straights, arcs or chords."""
        if self.points is not None:
            p = np.asarray(self.points, float)
            if self.closed:
                p = np.vstack([p, p[:1]])
            return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
        total = 0.0
        for seg in self.segments or []:
            if seg.straight is not None:
                total += seg.straight
            elif seg.arc is not None:
                total += abs(math.radians(seg.arc.angle_deg)) * seg.arc.radius_m
        return total


class ObjectSpec(_Spec):
    kind: str
    at: Point | None = None
    along: Along | None = None
    heading_deg: Angle = 0.0
    """Heading of the footprint (deg); along a road it is relative to the road."""
    scale: float = Field(default=1.0, gt=0, le=20.0)
    variant: int = Field(default=0, ge=0, le=1000)

    @field_validator("kind")
    @classmethod
    def _kind(cls, v: str) -> str:
        return _check_material(v, tuple(OBJECT_KINDS))

    @model_validator(mode="after")
    def _place(self) -> ObjectSpec:
        if (self.at is None) == (self.along is None):
            raise ValueError("give exactly one of 'at' or 'along'")
        return self


class StartSpec(_Spec):
    at: Point | None = None
    along: Along | None = None
    heading_deg: Angle = 0.0
    speed: float = Field(default=0.0, ge=0.0, le=50.0)

    @model_validator(mode="after")
    def _place(self) -> StartSpec:
        if (self.at is None) == (self.along is None):
            raise ValueError("give exactly one of 'at' or 'along'")
        return self


class GoalSpec(_Spec):
    center: Point | None = None
    along: Along | None = None
    radius_m: float = Field(default=3.0, gt=0, le=1000.0)

    @model_validator(mode="after")
    def _place(self) -> GoalSpec:
        if (self.center is None) == (self.along is None):
            raise ValueError("give exactly one of 'center' or 'along'")
        return self


class Scenario(_Spec):
    """A validated scenario (see the module docstring for the format)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.:-]{0,99}$")
    """Letters, digits and ``_ . : -`` (it names output files), at most 100 characters."""
    description: str = ""
    bounds: tuple[Coord, Coord, Coord, Coord]
    seed: int = Field(default=0, ge=0, le=MAX_SEED)
    """Seed of the world's appearance (textures, patches, edge noise)."""
    background: Background = Background()
    areas: list[Area] = Field(default=[], max_length=MAX_ITEMS)
    roads: list[RoadSpec] = Field(default=[], max_length=200)
    objects: list[ObjectSpec] = Field(default=[], max_length=MAX_ITEMS)
    start: StartSpec
    goal: GoalSpec | None = None
    time_limit_s: float | None = Field(default=600.0, gt=0, le=86400.0)
    stuck_time_s: float = Field(default=10.0, gt=0, le=86400.0)
    """Failure 'stuck' when the car moved less than ``stuck_distance_m`` in this long (s)."""
    stuck_distance_m: float = Field(default=0.3, gt=0, le=1000.0)
    elevation: Elevation = Elevation()
    """Hills, slopes, bumps, ramps and road profiles (``sim/elevation.py``); flat when absent."""

    @field_validator("bounds")
    @classmethod
    def _bounds(cls, b: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        if b[2] <= b[0] or b[3] <= b[1]:
            raise ValueError("bounds are [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin")
        if b[2] - b[0] > 2000 or b[3] - b[1] > 2000:
            raise ValueError("a world may be at most 2 km on a side")
        return b

    @model_validator(mode="after")
    def _refs(self) -> Scenario:
        ids = [r.id for r in self.roads]
        if len(set(ids)) != len(ids):
            raise ValueError("road ids must be unique")
        known: set[str] = set()
        for r in self.roads:
            if isinstance(r.start, Along) and r.start.road not in known:
                raise ValueError(
                    f"road '{r.id}' starts on road '{r.start.road}', which is not defined before it"
                )
            known.add(r.id)
        x0, y0, x1, y1 = self.bounds
        for key, point in (
            ("start.at", self.start.at),
            ("goal.center", self.goal and self.goal.center),
        ):
            if point is not None and not (x0 <= point[0] <= x1 and y0 <= point[1] <= y1):
                raise ValueError(
                    f"'{key}' {list(point)} lies outside the bounds {list(self.bounds)}"
                )
        places = [o.along for o in self.objects] + [self.start.along]
        places += [self.goal.along] if self.goal else []
        places += [b.along for b in (*self.elevation.bumps, *self.elevation.ramps)]
        places += [p for p in self.elevation.roads]
        for p in places:
            if p is not None and p.road not in known:
                raise ValueError(f"'along' names road '{p.road}', which is not defined")
        return self


def _format_error(exc: ValidationError, source: str) -> str:
    err = exc.errors()[0]
    loc = ""
    for part in err["loc"]:
        if isinstance(part, int):
            loc += f"[{part}]"
        elif part not in ("function-after", "tagged-union") and not str(part).startswith(
            ("function-", "tuple[", "Along")
        ):
            loc += f".{part}" if loc else str(part)
    if err["type"] == "extra_forbidden":
        return f"Scenario {source}: '{loc}' is not a known key; check its spelling against the format in adverbnav/sim/world.py."
    if err["type"] == "missing":
        return f"Scenario {source}: the key '{loc}' is missing; add it."
    msg = err["msg"].removeprefix("Value error, ")
    value = err.get("input")
    got = "" if isinstance(value, dict | list) else f" (got {value!r})"
    where = f"'{loc}': " if loc else ""
    return f"Scenario {source}: {where}{msg}{got}; fix that value."


def list_scenarios() -> list[str]:
    """Names of the scenarios shipped in the package."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def load_scenario(name_or_path: str | Path) -> Scenario:
    """A scenario from a shipped name, a YAML path, or ``random`` / ``random:SEED``."""
    text = str(name_or_path)
    if text == "random" or text.startswith("random:"):
        from adverbnav.sim.random_world import random_scenario

        seed_text = text.partition(":")[2] or "0"
        if not (seed_text.isascii() and seed_text.isdigit()) or int(seed_text) > MAX_SEED:
            raise ScenarioError(
                f"Scenario '{text}': the seed after 'random:' must be a whole number "
                f"from 0 to {MAX_SEED}."
            )
        return random_scenario(int(seed_text))
    path = Path(text)
    if not path.suffix:
        shipped = SCENARIO_DIR / f"{text}.yaml"
        if shipped.exists():
            path = shipped
        elif not path.exists():
            raise ScenarioError(
                f"Scenario '{text}' is neither a shipped scenario ({', '.join(list_scenarios())}, "
                "random:SEED) nor a file; give one of those names or a YAML path."
            )
    if not path.is_file():
        raise ScenarioError(
            f"Scenario file '{path}' does not exist; give a YAML file or a shipped name."
        )
    if path.stat().st_size > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"Scenario file '{path}' is larger than {MAX_SCENARIO_BYTES >> 20} MiB; "
            "give a scenario YAML file."
        )
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ScenarioError(
            f"Scenario file '{path}' is not UTF-8 text; give a scenario YAML file."
        ) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(
            f"Scenario file '{path}' is not valid YAML ({parse_reason(exc)}); fix its syntax."
        ) from None
    if not isinstance(data, dict):
        raise ScenarioError(f"Scenario file '{path}' must hold a mapping of keys at the top level.")
    return parse_scenario(data, str(path))


def parse_scenario(data: dict[str, Any], source: str = "<dict>") -> Scenario:
    """Validate a scenario mapping; errors name the key and the source."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(_format_error(exc, source)) from None


# ----------------------------------------------------------------------------- geometry


def _catmull_rom(points: np.ndarray, closed: bool, step: float) -> np.ndarray:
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


def _turtle(x: float, y: float, heading: float, segments: list[Segment], step: float) -> np.ndarray:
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


class _Lattice:
    """Smooth noise: Gaussian values on a square lattice, cubic-interpolated (zero mean, ~unit std)."""

    def __init__(
        self, rng: np.random.Generator, bounds: tuple[float, float, float, float], cell: float
    ):
        margin = 50.0 + 4 * cell
        self.x0, self.y0 = bounds[0] - margin, bounds[1] - margin
        self.cell = cell
        nx = int((bounds[2] - bounds[0] + 2 * margin) / cell) + 4
        ny = int((bounds[3] - bounds[1] + 2 * margin) / cell) + 4
        self.values = rng.standard_normal((ny, nx)).astype(np.float32) * 1.6

    def grid(self, x0: float, y0: float, res: float, nx: int, ny: int) -> np.ndarray:
        """Noise at the centres of an (ny, nx) grid of pixels of size ``res``.

        The field is smooth on the scale of a lattice cell, so it is evaluated on a grid up to
        8x coarser and resized, which is much faster and differs only at the 1e-3 level.
        """
        f = 1
        while f < 8 and res * f * 2 <= self.cell / 4 and nx % (f * 2) == 0 and ny % (f * 2) == 0:
            f *= 2
        cx, cy, cres = nx // f, ny // f, res * f
        mx = ((x0 + (np.arange(cx, dtype=np.float64) + 0.5) * cres - self.x0) / self.cell).astype(
            np.float32
        )
        my = ((y0 + (np.arange(cy, dtype=np.float64) + 0.5) * cres - self.y0) / self.cell).astype(
            np.float32
        )
        mapx = np.broadcast_to(mx[None, :], (cy, cx))
        mapy = np.broadcast_to(my[:, None], (cy, cx))
        out = cv2.remap(self.values, mapx, mapy, cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)
        if f > 1:
            out = cv2.resize(out, (nx, ny), interpolation=cv2.INTER_LINEAR)
        return out


# ----------------------------------------------------------------------------- world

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
            lat = _Lattice(rng, self.bounds, p.scale_m)
            sample = lat.values[2:-2, 2:-2].ravel()
            thr = float(np.quantile(sample, 1.0 - p.share)) if p.share > 0 else np.inf
            self._patch_noise.append((CLASS_IDS[p.material], lat, thr))
        self._jitter = (_Lattice(rng, self.bounds, 1.2), _Lattice(rng, self.bounds, 1.2))
        self._bright = (_Lattice(rng, self.bounds, 3.0), _Lattice(rng, self.bounds, 14.0))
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
            xy = _catmull_rom(np.asarray(spec.points), spec.closed, step)
        else:
            assert spec.segments is not None and spec.start is not None
            if isinstance(spec.start, Along):
                x, y, h = self._resolve_along(spec.start)
            else:
                x, y, h = spec.start[0], spec.start[1], math.radians(spec.start[2])
            xy = _turtle(x, y, h, spec.segments, step)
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
        rgb = self._shade(rgb, x0, y0, self.res)
        self._paint_markings(rgb, x0, y0)
        self._rgb_tiles[key] = rgb
        if len(self._rgb_tiles) > self.max_tiles:
            self._rgb_tiles.popitem(last=False)
        return rgb

    def _shade(self, rgb: np.ndarray, x0: float, y0: float, res: float) -> np.ndarray:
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
            rgb = self._shade(lut[mat], x0, y0, res)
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
