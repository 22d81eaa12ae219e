"""The simulator's stable class table, terrain materials (physics) and object kinds (sizes).

Class ids never change meaning: label images, datasets on disk and trained models rely on
them. New classes are appended at the end.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "CLASSES",
    "CLASS_IDS",
    "GROUPS",
    "LANDMARKS",
    "MATERIALS",
    "OBJECT_KINDS",
    "OBSTACLES",
    "PALETTE",
    "ROAD_MATERIALS",
    "TERRAIN_MATERIALS",
    "Material",
    "ObjectKind",
    "class_id",
    "colorize",
]

ROAD_MATERIALS = ("asphalt road", "concrete road", "gravel road", "dirt road", "sandy road")
TERRAIN_MATERIALS = (*ROAD_MATERIALS, "grass", "tall grass", "mud", "water", "drop")
LANDMARKS = (
    "parked car",
    "animal sculpture",
    "red barn",
    "water tower",
    "stop sign",
    "orange cone",
    "fallen tree",
    "blue tent",
)
OBSTACLES = ("rock", "barrier", "tree", "bush")

CLASSES: dict[int, str] = dict(
    enumerate(("sky", *TERRAIN_MATERIALS, "vehicle", *LANDMARKS, *OBSTACLES))
)
"""Class id -> name. 0 is sky; the car's own hood is ``vehicle``."""
CLASS_IDS: dict[str, int] = {name: i for i, name in CLASSES.items()}
"""Class name -> id."""
GROUPS: dict[str, list[str]] = {"road": list(ROAD_MATERIALS)}
"""Named groups of classes; ``road`` = the five road surfaces."""


def class_id(name: str) -> int:
    """Id of a class name (KeyError for names not in the table)."""
    return CLASS_IDS[name]


def _by_name(*items: Any) -> dict[str, Any]:
    """Items keyed by their ``name``, in the order given."""
    return {item.name: item for item in items}


@dataclass(frozen=True)
class Material:
    """Physics of one terrain material."""

    name: str
    """Class name of the material."""
    traction: float
    """Share of the commanded acceleration the ground delivers (the model's theta, 0..1)."""
    mu: float
    """Lateral friction coefficient: skid when v^2 |curvature| > mu g."""
    rolling: float
    """Rolling resistance (m/s^2 of deceleration while moving)."""
    traversable: bool = True
    """False where the car is lost (water, the drop beyond a cliff edge)."""


MATERIALS: dict[str, Material] = _by_name(
    Material("asphalt road", traction=1.00, mu=0.90, rolling=0.05),
    Material("concrete road", traction=1.00, mu=0.85, rolling=0.05),
    Material("gravel road", traction=0.80, mu=0.60, rolling=0.15),
    Material("dirt road", traction=0.85, mu=0.65, rolling=0.12),
    Material("sandy road", traction=0.65, mu=0.50, rolling=0.30),
    Material("grass", traction=0.75, mu=0.55, rolling=0.20),
    Material("tall grass", traction=0.60, mu=0.50, rolling=0.45),
    Material("mud", traction=0.40, mu=0.30, rolling=0.50),
    Material("water", traction=0.20, mu=0.10, rolling=1.50, traversable=False),
    Material("drop", traction=0.00, mu=0.00, rolling=0.00, traversable=False),
)
"""Terrain material name -> physics."""


@dataclass(frozen=True)
class ObjectKind:
    """Size of an upright object (landmark or obstacle); the footprint blocks the car."""

    name: str
    """Class name."""
    height_m: float
    """Height of the billboard (m)."""
    width_m: float
    """Footprint length along the object's heading (m)."""
    depth_m: float
    """Footprint width across the object's heading (m)."""
    round: bool = False
    """True for a circular footprint of diameter ``width_m``."""
    visual_width_m: float | None = None
    """Width of the billboard when wider than the footprint (a tree's crown), else None (m)."""


OBJECT_KINDS: dict[str, ObjectKind] = _by_name(
    ObjectKind("parked car", height_m=1.5, width_m=4.3, depth_m=1.8),
    ObjectKind("animal sculpture", height_m=2.6, width_m=2.4, depth_m=1.0),
    ObjectKind("red barn", height_m=6.5, width_m=9.0, depth_m=7.0),
    ObjectKind(
        "water tower", height_m=10.0, width_m=4.0, depth_m=4.0, round=True, visual_width_m=5.0
    ),
    ObjectKind("stop sign", height_m=2.3, width_m=0.8, depth_m=0.8, round=True),
    ObjectKind("orange cone", height_m=0.9, width_m=0.5, depth_m=0.5, round=True),
    ObjectKind("fallen tree", height_m=0.9, width_m=6.0, depth_m=0.8),
    ObjectKind("blue tent", height_m=1.8, width_m=3.0, depth_m=2.4),
    ObjectKind("rock", height_m=0.8, width_m=1.2, depth_m=1.2, round=True),
    ObjectKind("barrier", height_m=1.1, width_m=4.0, depth_m=0.4),
    ObjectKind("tree", height_m=6.0, width_m=0.8, depth_m=0.8, round=True, visual_width_m=4.0),
    ObjectKind("bush", height_m=1.2, width_m=1.6, depth_m=1.6, round=True),
)
"""Object class name -> size."""


_PALETTE = {
    "sky": (135, 190, 235),
    "asphalt road": (60, 60, 64),
    "concrete road": (170, 170, 165),
    "gravel road": (150, 120, 90),
    "dirt road": (130, 80, 40),
    "sandy road": (235, 205, 120),
    "grass": (60, 160, 50),
    "tall grass": (150, 190, 60),
    "mud": (90, 55, 30),
    "water": (30, 90, 200),
    "drop": (20, 20, 40),
    "vehicle": (255, 0, 255),
    "parked car": (0, 60, 255),
    "animal sculpture": (255, 140, 0),
    "red barn": (200, 0, 0),
    "water tower": (0, 220, 220),
    "stop sign": (255, 0, 90),
    "orange cone": (255, 190, 0),
    "fallen tree": (120, 70, 20),
    "blue tent": (60, 0, 200),
    "rock": (128, 128, 128),
    "barrier": (255, 255, 255),
    "tree": (0, 90, 0),
    "bush": (0, 130, 80),
}
PALETTE = np.zeros((256, 3), np.uint8)
"""Display colour (RGB) per class id, for label images and overlays."""
for _i, _n in CLASSES.items():
    PALETTE[_i] = _PALETTE[_n]


def colorize(labels: np.ndarray) -> np.ndarray:
    """RGB image (H, W, 3) of a label image, one colour per class."""
    return PALETTE[np.asarray(labels, np.uint8)]
