"""Labelled camera frames for perception: generated on the fly or exported to a folder.

``generate_frames(n, seed, size)`` yields :class:`Frame` objects from random worlds and
camera poses: on roads, at road edges looking across (mixed views), at junctions, off road,
and facing landmarks, with the camera's height, pitch, roll and field of view jittered and
random lighting, noise and motion blur. The same seed gives the same frames.

``export_dataset(out_dir, n, seed, size)`` writes::

    out_dir/images/000000.png   RGB
    out_dir/masks/000000.png    uint8 class ids (same stem)
    out_dir/classes.json        {"classes": [{"id", "name", "group"}], "groups": {"road": [...]}}
    out_dir/frames.jsonl        one line of metadata per frame

into a temporary folder beside ``out_dir`` and renames it into place when complete; a temp
folder left by a killed export is removed by the next export to the same name.
"""

from __future__ import annotations

import glob
import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path

import cv2
import numpy as np

from adverbnav.errors import DatasetError
from adverbnav.geometry.camera import Camera, CameraConfig
from adverbnav.lifeline import process_alive
from adverbnav.sim.classes import CLASS_IDS, CLASSES, GROUPS, LANDMARKS, MATERIALS, ROAD_MATERIALS
from adverbnav.sim.random_world import random_scenario
from adverbnav.sim.render import Frame, Lighting, RenderConfig, Renderer
from adverbnav.sim.world import World

__all__ = [
    "CLASSES",
    "GROUPS",
    "POSE_KINDS",
    "VARIED_VIEWS",
    "VIEWS",
    "DatasetConfig",
    "Frame",
    "classes_json",
    "export_dataset",
    "generate_frames",
    "pose_ok",
    "sample_pose",
    "view_preset",
]

POSE_KINDS = ("road", "mixed", "junction", "offroad", "landmark")


@dataclass(frozen=True)
class DatasetConfig:
    """How frames are drawn from random worlds."""

    frames_per_world: int = 48
    """Frames taken in one random world before the next is made."""
    pose_weights: tuple[float, float, float, float, float] = (0.25, 0.20, 0.12, 0.20, 0.23)
    """Shares of the pose kinds road, mixed (road edge, looking across), junction, offroad
    (half of them facing a pond, a mud hole or a cliff edge), landmark (or rock, barrier)."""
    world_size_m: tuple[float, float] = (70.0, 110.0)
    """Range of the side of the square random worlds (m)."""
    camera_variants: int = 24
    """Distinct jittered cameras per generator (each is reused; building one costs a few ms)."""
    height_m: tuple[float, float] = (0.18, 0.45)
    """Range of camera heights (m)."""
    pitch_deg: tuple[float, float] = (4.0, 20.0)
    """Range of camera pitch (deg, down positive)."""
    hfov_deg: tuple[float, float] = (78.0, 102.0)
    """Range of the horizontal field of view (deg)."""
    roll_std_deg: float = 2.0
    """Standard deviation of camera roll (deg)."""
    hood_share: float = 0.9
    """Share of cameras that see the car's hood."""
    blur_share: float = 0.1
    """Share of frames with motion blur."""
    noise_std: float = 3.0
    """Scale of the sensor noise (grey levels)."""
    textures: tuple[str, ...] = ("train",)
    """Texture families of the ground (``sim.textures``); each world takes one at random."""


VIEWS = ("default", "varied")
"""Camera and pose presets of simulator frames (``train-seg --views``, ``eval-seg``'s
``sim:N,views=...``)."""

VARIED_VIEWS: dict[str, object] = {
    "pose_weights": (0.14, 0.22, 0.10, 0.34, 0.20),
    "height_m": (0.15, 1.7),
    "pitch_deg": (-6.0, 30.0),
    "hfov_deg": (60.0, 110.0),
    "roll_std_deg": 8.0,
    "hood_share": 0.4,
    "blur_share": 0.2,
    "noise_std": 5.0,
}
"""``views=varied``: a third of the frames off road (ground below the horizon that is not
road at all), road seen across and at the sides, the horizon tilted (roll) and anywhere from
the top to below the middle of the frame (pitch), cameras from a small rover (15 cm) to a
car roof (1.7 m), fields of view 60-110 deg; so where a pixel lies says little of its class."""


def view_preset(views: str) -> dict[str, object]:
    """The :class:`DatasetConfig` fields of a camera preset of :data:`VIEWS` ({} for
    ``default``)."""
    if views not in VIEWS:
        raise DatasetError(f"Unknown views '{views}'; use one of: {', '.join(VIEWS)}.")
    return dict(VARIED_VIEWS) if views == "varied" else {}


def classes_json() -> dict:
    """The class table as written to ``classes.json``."""
    road = set(GROUPS["road"])
    return {
        "classes": [
            {"id": i, "name": n, "group": "road" if n in road else None} for i, n in CLASSES.items()
        ],
        "groups": {k: list(v) for k, v in GROUPS.items()},
    }


def _camera_pool(
    rng: np.random.Generator, cfg: DatasetConfig, size: tuple[int, int]
) -> list[tuple[Camera, RenderConfig]]:
    pool = []
    base = CameraConfig().resized(*size)
    colours = [
        (150, 28, 30),
        (30, 60, 150),
        (35, 35, 38),
        (210, 210, 205),
        (230, 150, 20),
        (40, 110, 50),
    ]
    for _ in range(cfg.camera_variants):
        cc = replace(
            base,
            height_m=float(rng.uniform(*cfg.height_m)),
            pitch_deg=float(rng.uniform(*cfg.pitch_deg)),
            hfov_deg=float(rng.uniform(*cfg.hfov_deg)),
            roll_deg=float(rng.normal(0.0, cfg.roll_std_deg)),
            yaw_deg=float(rng.normal(0.0, 1.0)),
        )
        rc = RenderConfig(
            hood=bool(rng.uniform() < cfg.hood_share),
            hood_height_frac=float(rng.uniform(0.06, 0.16)),
            hood_colour=colours[int(rng.integers(0, len(colours)))],
        )
        pool.append((Camera(cc), rc))
    return pool


def sample_pose(world: World, kind: str, rng: np.random.Generator) -> tuple[float, float, float]:
    """A random camera pose (x, y, heading) of the pose kind ``kind`` (``POSE_KINDS``) in ``world``."""
    roads = list(world.roads.values())
    x0, y0, x1, y1 = world.bounds
    if kind == "landmark":
        marks = [o for o in world.objects if o.kind in LANDMARKS or o.kind in ("rock", "barrier")]
        if marks:
            # Each kind equally often, and mostly near, so small landmarks get pixels too.
            kinds = sorted({o.kind for o in marks})
            pick = kinds[int(rng.integers(0, len(kinds)))]
            same = [o for o in marks if o.kind == pick]
            o = same[int(rng.integers(0, len(same)))]
            d = o.radius + 2.0 + 20.0 * rng.uniform() ** 2
            b = rng.uniform(-math.pi, math.pi)
            x, y = o.x + d * math.cos(b), o.y + d * math.sin(b)
            return x, y, b + math.pi + rng.normal(0.0, 0.3)
        kind = "road"
    if kind == "junction":
        branches = [
            r
            for r in world.scenario.roads
            if r.start is not None and not isinstance(r.start, tuple)
        ]
        if branches:
            spec = branches[int(rng.integers(0, len(branches)))]
            parent = world.roads[spec.start.road]
            s = spec.start.s_m - rng.uniform(2.0, 12.0)
            x, y, h = parent.place(s, rng.normal(0.0, 0.2 * parent.width_m))
            return x, y, h + rng.normal(0.0, 0.2)
        kind = "mixed"
    if kind in ("road", "mixed") and roads:
        road = roads[int(rng.integers(0, len(roads)))]
        s = rng.uniform(0.0, road.length)
        flip = math.pi if rng.uniform() < 0.25 else 0.0
        if kind == "road":
            x, y, h = road.place(s, rng.normal(0.0, 0.15 * road.width_m))
            return x, y, h + flip + rng.normal(0.0, 0.12)
        side = rng.choice([-1.0, 1.0])
        x, y, h = road.place(s, side * (road.width_m / 2 + rng.uniform(-0.5, 3.0)))
        return x, y, h + flip - side * rng.uniform(0.3, 1.2)
    areas = [a for a in world.scenario.areas if a.circle is not None or a.polygon is not None]
    if areas and rng.uniform() < 0.5:
        a = areas[int(rng.integers(0, len(areas)))]
        if a.circle is not None:
            (cx, cy), r = a.circle.center, a.circle.radius_m
        else:
            poly = np.asarray(a.polygon)
            (cx, cy), r = poly.mean(axis=0), 0.5 * float(np.ptp(poly, axis=0).min())
        d = r + rng.uniform(1.0, 12.0)
        b = rng.uniform(-math.pi, math.pi)
        return cx + d * math.cos(b), cy + d * math.sin(b), b + math.pi + rng.normal(0.0, 0.4)
    return rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-math.pi, math.pi)


def pose_ok(world: World, x: float, y: float) -> bool:
    """Whether a camera may stand at (x, y): inside the bounds, on traversable ground, clear of objects."""
    b = world.bounds
    if not (b[0] <= x <= b[2] and b[1] <= y <= b[3]):
        return False
    if not MATERIALS[world.material_at(x, y)].traversable:
        return False
    return all(math.hypot(o.x - x, o.y - y) > o.radius + 0.8 for o in world.objects_near(x, y, 2.0))


def generate_frames(
    n: int,
    seed: int,
    size: tuple[int, int] = (320, 240),
    config: DatasetConfig | None = None,
) -> Iterator[Frame]:
    """Yield ``n`` labelled frames (image RGB uint8 HxWx3, labels uint8 HxW, meta dict)."""
    cfg = config or DatasetConfig()
    if n < 0:
        raise DatasetError(f"The number of frames must be >= 0, got {n}.")
    width, height = int(size[0]), int(size[1])
    root = np.random.SeedSequence([int(seed), 31337])
    rng = np.random.default_rng(root)
    pool = _camera_pool(rng, cfg, (width, height))
    weights = np.asarray(cfg.pose_weights, float) / sum(cfg.pose_weights)
    made = 0
    while made < n:
        world_seed = int(rng.integers(0, 2**31 - 1))
        scenario = random_scenario(world_seed, float(rng.uniform(*cfg.world_size_m)))
        family = cfg.textures[0]
        if len(cfg.textures) > 1:
            family = cfg.textures[int(rng.integers(len(cfg.textures)))]
        world = World(scenario, max_tiles=400, textures=family)
        rend = Renderer(world, pool[0][0], RenderConfig(patch_tiles=3, patch_ahead_m=9.0))
        for _ in range(min(cfg.frames_per_world, n - made)):
            kind = str(rng.choice(POSE_KINDS, p=weights))
            for _attempt in range(20):
                x, y, h = sample_pose(world, kind, rng)
                if pose_ok(world, x, y):
                    break
            cam, rc = pool[int(rng.integers(0, len(pool)))]
            light = Lighting.sample(rng, 1.0, cfg.noise_std, cfg.blur_share)
            frame = rend.render(x, y, h, light, camera=cam, rng=rng, hood=rc)
            frame.meta.update(
                {
                    "index": made,
                    "world_seed": world_seed,
                    "textures": family,
                    "pose_kind": kind,
                    "camera": {
                        "height_m": cam.config.height_m,
                        "pitch_deg": cam.config.pitch_deg,
                        "roll_deg": cam.config.roll_deg,
                        "hfov_deg": cam.config.hfov_deg,
                    },
                    "road_share": float(np.isin(frame.labels, _ROAD_IDS).mean()),
                }
            )
            yield frame
            made += 1


_ROAD_IDS = np.array([CLASS_IDS[m] for m in ROAD_MATERIALS], np.uint8)


def _stale_temps(parent: Path, name: str) -> list[Path]:
    """Temp folders of earlier exports to ``name`` whose process is gone (killed)."""
    stale = []
    for tmp in parent.glob(f".{glob.escape(name)}.partial-*"):
        pid_text = tmp.name.rsplit("-", 2)[-2] if tmp.name.count("-") >= 2 else ""
        if pid_text.isdigit() and not process_alive(int(pid_text)):
            stale.append(tmp)
    return stale


def _write_image(path: Path, image: np.ndarray) -> None:
    if not cv2.imwrite(str(path), image):
        raise DatasetError(f"Could not write '{path}'; check the free space and permissions.")


def export_dataset(
    out_dir: str | Path, n: int, seed: int, size: tuple[int, int] = (320, 240)
) -> Path:
    """Write ``n`` frames to ``out_dir`` (see the module docstring); returns the folder.

    The frames go to ``.NAME.partial-PID-RANDOM`` beside ``out_dir`` first; a temp folder
    left by a killed export (its process gone) is removed by the next export to that name.
    The finished folder gets the modes the umask allows, like any folder the user makes.
    """
    out = Path(out_dir)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise DatasetError(
            f"Output folder '{out}' already exists and is not empty; choose a new folder."
        )
    parent = out.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    for stale in _stale_temps(parent, out.name):
        shutil.rmtree(stale, ignore_errors=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-{os.getpid()}-", dir=parent))
    try:
        (tmp / "images").mkdir()
        (tmp / "masks").mkdir()
        with open(tmp / "frames.jsonl", "w", encoding="utf-8") as meta:
            for i, frame in enumerate(generate_frames(n, seed, size)):
                stem = f"{i:06d}"
                _write_image(
                    tmp / "images" / f"{stem}.png", cv2.cvtColor(frame.image, cv2.COLOR_RGB2BGR)
                )
                _write_image(tmp / "masks" / f"{stem}.png", frame.labels)
                meta.write(json.dumps({"stem": stem, **frame.meta}) + "\n")
        (tmp / "classes.json").write_text(json.dumps(classes_json(), indent=1), encoding="utf-8")
        umask = os.umask(0)
        os.umask(umask)
        tmp.chmod(0o777 & ~umask)
        if out.exists():
            out.rmdir()
        os.replace(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out
