"""Random worlds for training data and robustness runs: ``random_scenario(seed)``.

Each world has a curving main road, branches of other surfaces that meet it at junctions,
sometimes a crossing road or a cliff road bordered by ``drop``, ponds and mud, patches of tall
grass, and landmarks and obstacles beside and on the roads. The run starts on the main road and
its goal lies further along it. Everything follows from the seed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from adverbnav.sim.classes import LANDMARKS, OBJECT_KINDS, ROAD_MATERIALS
from adverbnav.sim.world import Scenario, parse_scenario

__all__ = ["random_scenario"]


def _curvy_line(rng: np.random.Generator, size: float, n: int) -> list[list[float]]:
    """Control points of a road crossing the square world with a wandering heading."""
    side = rng.integers(0, 4)
    t = rng.uniform(0.25, 0.75) * size
    starts = {0: (t, -5.0, 90), 1: (size + 5.0, t, 180), 2: (t, size + 5.0, 270), 3: (-5.0, t, 0)}
    x, y, hdeg = starts[int(side)]
    h = math.radians(hdeg + rng.uniform(-25, 25))
    step = (size + 10.0) / (n - 1)
    pts = [[x, y]]
    for _ in range(n - 1):
        h += rng.normal(0.0, 0.45)
        x, y = x + step * math.cos(h), y + step * math.sin(h)
        pts.append([x, y])
    return pts


def _clear_of_roads(
    objects: list[dict[str, Any]], roads: list[dict[str, Any]], size: float
) -> list[dict[str, Any]]:
    """Drop the objects beside the roads whose footprint would reach onto any road."""
    from adverbnav.sim.world import World

    probe = {
        "name": "probe",
        "bounds": [0.0, 0.0, size, size],
        "roads": roads,
        "objects": objects,
        "start": {"at": [0.0, 0.0]},
    }
    world = World(parse_scenario(probe, "random world"))
    keep = []
    for spec, obj in zip(objects, world.objects, strict=True):
        if all(
            r.distance(obj.x, obj.y) > r.width_m / 2 + obj.radius + 0.5
            for r in world.roads.values()
        ):
            keep.append(spec)
    return keep


def random_scenario(seed: int, size_m: float | None = None) -> Scenario:
    """A random world; the same seed always gives the same world."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 424242]))
    size = float(size_m if size_m is not None else rng.uniform(90.0, 140.0))
    bg = str(rng.choice(["grass", "grass", "tall grass", "mud"], p=[0.45, 0.2, 0.25, 0.1]))
    patches = []
    for mat in rng.choice(
        ["grass", "tall grass", "mud", "dirt road", "sandy road", "gravel road"],
        size=int(rng.integers(1, 4)),
        replace=False,
    ):
        if mat != bg:
            share = (
                float(rng.uniform(0.05, 0.35))
                if mat in ("grass", "tall grass")
                else float(rng.uniform(0.03, 0.12))
            )
            patches.append(
                {"material": str(mat), "share": share, "scale_m": float(rng.uniform(3.0, 12.0))}
            )
    areas: list[dict[str, Any]] = []
    for material, most, radius in (("water", 4, (3.0, 10.0)), ("mud", 5, (2.0, 7.0))):
        for _ in range(int(rng.integers(1, most))):
            center = [float(v) for v in rng.uniform(0, size, 2)]
            circle = {"center": center, "radius_m": float(rng.uniform(*radius))}
            areas.append({"material": material, "circle": circle})
    if rng.uniform() < 0.3:
        edge = float(rng.uniform(0.1, 0.25) * size)
        areas.append(
            {
                "material": "drop",
                "polygon": [
                    [-10.0, -10.0],
                    [size + 10, -10.0],
                    [size + 10, edge],
                    [-10.0, edge * rng.uniform(0.5, 1.5)],
                ],
            }
        )

    roads: list[dict[str, Any]] = []
    main_mat = str(rng.choice(ROAD_MATERIALS))
    main = {
        "id": "main",
        "material": main_mat,
        "width_m": float(rng.uniform(2.5, 5.0)),
        "points": _curvy_line(rng, size, 7),
        "markings": bool(main_mat == "asphalt road" and rng.uniform() < 0.5),
    }
    if rng.uniform() < 0.2:
        main["border"] = {"material": "drop", "width_m": float(rng.uniform(2.0, 6.0))}
    roads.append(main)
    main_len = 1.1 * (size + 10.0)
    for k in range(int(rng.integers(0, 4))):
        mat = str(rng.choice(ROAD_MATERIALS))
        segs = []
        for _ in range(int(rng.integers(1, 4))):
            if rng.uniform() < 0.5:
                segs.append({"straight": float(rng.uniform(8.0, 35.0))})
            else:
                segs.append(
                    {
                        "arc": {
                            "radius_m": float(rng.uniform(8.0, 40.0)),
                            "angle_deg": float(rng.uniform(-70, 70)),
                        }
                    }
                )
        turn = float(rng.choice([-1, 1]) * rng.uniform(25.0, 80.0))
        roads.append(
            {
                "id": f"branch{k}",
                "material": mat,
                "width_m": float(rng.uniform(2.0, 4.5)),
                "start": {
                    "road": "main",
                    "s_m": float(rng.uniform(0.2, 0.8) * main_len),
                    "turn_deg": turn,
                },
                "segments": segs,
            }
        )
    if rng.uniform() < 0.3:
        roads.append(
            {
                "id": "cross",
                "material": str(rng.choice(ROAD_MATERIALS)),
                "width_m": float(rng.uniform(2.5, 4.5)),
                "points": _curvy_line(rng, size, 5),
            }
        )

    objects: list[dict[str, Any]] = []
    road_ids = [r["id"] for r in roads]
    for _ in range(int(rng.integers(6, 15))):
        kind = str(rng.choice(LANDMARKS))
        rid = str(rng.choice(road_ids))
        scale = float(rng.uniform(0.85, 1.2))
        k = OBJECT_KINDS[kind]
        clear = 0.5 * math.hypot(k.width_m, k.depth_m) * scale + 2.5
        offset = float(rng.choice([-1, 1]) * rng.uniform(clear, clear + 6.0))
        objects.append(
            {
                "kind": kind,
                "along": {"road": rid, "s_m": float(rng.uniform(0.0, 60.0)), "offset_m": offset},
                "heading_deg": float(rng.uniform(-30, 30)),
                "variant": int(rng.integers(0, 5)),
                "scale": scale,
            }
        )
    for _ in range(int(rng.integers(4, 20))):
        kind = str(rng.choice(["tree", "tree", "bush", "rock", "bush"]))
        objects.append(
            {
                "kind": kind,
                "at": [float(v) for v in rng.uniform(0, size, 2)],
                "variant": int(rng.integers(0, 5)),
                "scale": float(rng.uniform(0.7, 1.4)),
            }
        )
    objects = _clear_of_roads(objects, roads, size)
    # On the roads: small obstacles on the main road leave room to pass; barriers and fallen
    # trees block only branches, so the main road always leads to the goal.
    branches = [r["id"] for r in roads if r["id"] != "main"]
    for _ in range(int(rng.integers(0, 4))):
        kind = str(rng.choice(["rock", "orange cone", "barrier", "fallen tree"]))
        blocking = kind in ("barrier", "fallen tree")
        if blocking and not branches:
            kind, blocking = "orange cone", False
        rid = str(rng.choice(branches)) if blocking else "main"
        offset = 0.0 if blocking else float(rng.choice([-1, 1]) * rng.uniform(0.9, 1.6))
        objects.append(
            {
                "kind": kind,
                "along": {
                    "road": rid,
                    "s_m": float(rng.uniform(10.0, 0.6 * size)),
                    "offset_m": offset,
                },
                "heading_deg": 90.0 if blocking else 0.0,
                "variant": int(rng.integers(0, 5)),
                "scale": 0.7 if kind == "rock" else 1.0,
            }
        )
    data = {
        "name": f"random:{seed}",
        "description": "a random world",
        "bounds": [0.0, 0.0, size, size],
        "seed": int(seed),
        "background": {"material": bg, "patches": patches},
        "areas": areas,
        "roads": roads,
        "objects": objects,
        "start": {"along": {"road": "main", "s_m": 12.0}},
        "goal": {"along": {"road": "main", "s_m": 0.75 * size}, "radius_m": 3.0},
        "time_limit_s": 300.0,
    }
    return parse_scenario(data, f"random:{seed}")
