"""Scenario files: the validated YAML format of a world, and loading it.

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
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from adverbnav.errors import ScenarioError
from adverbnav.inputs import MAX_SEED, check_input_file, parse_reason
from adverbnav.sim.classes import OBJECT_KINDS, ROAD_MATERIALS, TERRAIN_MATERIALS
from adverbnav.sim.elevation import Elevation

__all__ = [
    "MAX_COORD_M",
    "MAX_ITEMS",
    "MAX_ROAD_M",
    "MAX_SCENARIO_BYTES",
    "SCENARIO_DIR",
    "Along",
    "Border",
    "ObjectSpec",
    "RoadSpec",
    "Scenario",
    "Segment",
    "list_scenarios",
    "load_scenario",
    "parse_scenario",
]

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


def _exactly_one(spec: Any, first: str, second: str) -> Any:
    """``spec``, which must set exactly one of the fields ``first`` and ``second``."""
    if (getattr(spec, first) is None) == (getattr(spec, second) is None):
        raise ValueError(f"give exactly one of '{first}' or '{second}'")
    return spec


def _one_place(first: str) -> Any:
    """A model validator: exactly one of the fields ``first`` and ``along`` is set."""
    return model_validator(mode="after")(lambda spec: _exactly_one(spec, first, "along"))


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
        _exactly_one(self, "polygon", "circle")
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

    _place = _one_place("at")


class StartSpec(_Spec):
    at: Point | None = None
    along: Along | None = None
    heading_deg: Angle = 0.0
    speed: float = Field(default=0.0, ge=0.0, le=50.0)

    _place = _one_place("at")


class GoalSpec(_Spec):
    center: Point | None = None
    along: Along | None = None
    radius_m: float = Field(default=3.0, gt=0, le=1000.0)

    _place = _one_place("center")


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
        return f"Scenario {source}: '{loc}' is not a known key; check its spelling against the format in adverbnav/sim/scenario.py."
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
    check_input_file(
        path, "Scenario file", MAX_SCENARIO_BYTES, ScenarioError,
        missing="give a YAML file or a shipped name", too_large="give a scenario YAML file",
    )  # fmt: skip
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
