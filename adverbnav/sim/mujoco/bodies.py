"""Solid landmarks and obstacles as MJCF bodies built from primitives and small convex meshes.

Each object of the scenario becomes one static body at its place, standing on the terrain,
turned to its heading and sized by its kind (``classes.OBJECT_KINDS``) and scale, so it looks
right from every side. Geom names start with ``o<index>_`` so the segmentation render can be
mapped back to the object's class.
"""

from __future__ import annotations

import math

import numpy as np

from adverbnav.sim.classes import OBJECT_KINDS
from adverbnav.sim.world import WorldObject

__all__ = ["MESHES", "object_body"]


def _ring(r: float, z: float, n: int) -> list[tuple[float, float, float]]:
    return [
        (r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), z) for k in range(n)
    ]


def _verts(points: list[tuple[float, float, float]]) -> str:
    return " ".join(f"{v:.4f}" for p in points for v in p)


MESHES = {
    "cone": _verts([*_ring(0.5, 0.0, 16), (0.0, 0.0, 1.0)]),
    "octagon": _verts([*_ring(0.5, -0.5, 8), *_ring(0.5, 0.5, 8)]),
    "prism": _verts(
        [(-0.5, -0.5, 0), (0.5, -0.5, 0), (-0.5, 0.5, 0), (0.5, 0.5, 0), (-0.5, 0, 1), (0.5, 0, 1)]
    ),
}
"""Unit convex meshes (MuJoCo takes the hull of the vertices), scaled per use."""

_CAR_COLOURS = [(0.12, 0.3, 0.85), (0.7, 0.1, 0.1), (0.85, 0.85, 0.85), (0.1, 0.1, 0.12)]


def _rgba(c: tuple[float, float, float]) -> str:
    return f"{c[0]:.3f} {c[1]:.3f} {c[2]:.3f} 1"


class _Geoms:
    """Collects the geoms of one body; positions in the object's frame (x along its heading)."""

    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        self.lines: list[str] = []

    def add(self, kind: str, size, pos, rgb, quat=None, mesh: str | None = None) -> None:
        name = f"{self.prefix}{len(self.lines)}"
        attrs = [
            f'name="{name}"',
            f'type="{kind}"',
            f'pos="{_verts([pos])}"',
            f'rgba="{_rgba(rgb)}"',
        ]
        if mesh:
            attrs.append(f'mesh="{mesh}"')
        else:
            attrs.append(f'size="{" ".join(f"{s:.4f}" for s in size)}"')
        if quat is not None:
            attrs.append(f'quat="{" ".join(f"{q:.5f}" for q in quat)}"')
        self.lines.append(f"<geom {' '.join(attrs)}/>")


def _qy(angle: float) -> tuple[float, float, float, float]:
    return (math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)


def _qx(angle: float) -> tuple[float, float, float, float]:
    return (math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0)


def object_body(index: int, obj: WorldObject, ground_z: float, assets: list[str]) -> str:
    """MJCF of one object standing at ``ground_z``; mesh assets it needs go into ``assets``."""
    a, b, h = obj.size
    k = OBJECT_KINDS[obj.kind]
    vis = (k.visual_width_m or a) * obj.scale
    rng = np.random.default_rng([index, obj.variant, 97])
    g = _Geoms(f"o{index}_")
    kind = obj.kind

    def mesh(name: str, base: str, sx: float, sy: float, sz: float) -> str:
        full = f"{base}_{index}_{len(assets)}"
        assets.append(
            f'<mesh name="{full}" vertex="{MESHES[base]}" scale="{sx:.4f} {sy:.4f} {sz:.4f}"/>'
        )
        return full

    if kind == "parked car":
        col = _CAR_COLOURS[obj.variant % len(_CAR_COLOURS)]
        r = 0.2 * h
        g.add("box", (a / 2, b / 2, 0.22 * h), (0, 0, r + 0.2 * h), col)
        g.add("box", (0.27 * a, 0.46 * b, 0.17 * h), (-0.05 * a, 0, 0.78 * h), col)
        g.add("box", (0.2 * a, 0.47 * b, 0.12 * h), (-0.05 * a, 0, 0.8 * h), (0.55, 0.65, 0.75))
        g.add("box", (0.51 * a, 0.51 * b, 0.03 * h), (0, 0, 0.5 * h), (0.85, 0.85, 0.9))
        for sx in (0.32 * a, -0.32 * a):
            for sy in (b / 2, -b / 2):
                g.add("cylinder", (r, 0.08 * b), (sx, sy, r), (0.05, 0.05, 0.05), _qx(math.pi / 2))
    elif kind == "animal sculpture":
        tan, base = (0.68, 0.5, 0.3), 0.1 * h
        g.add("box", (0.48 * a, 0.5 * b, base / 2), (0, 0, base / 2), (0.55, 0.55, 0.53))
        g.add("ellipsoid", (0.33 * a, 0.3 * b, 0.13 * h), (0, 0, base + 0.42 * h), tan)
        for sx in (0.22 * a, -0.22 * a):
            for sy in (0.18 * b, -0.18 * b):
                g.add("capsule", (0.05 * a, 0.15 * h), (sx, sy, base + 0.17 * h), tan)
        g.add("capsule", (0.06 * a, 0.13 * h), (0.3 * a, 0, base + 0.63 * h), tan, _qy(0.35))
        g.add("ellipsoid", (0.12 * a, 0.12 * b, 0.06 * h), (0.38 * a, 0, base + 0.8 * h), tan)
        g.add("capsule", (0.03 * a, 0.1 * h), (-0.36 * a, 0, base + 0.4 * h), tan, _qy(-0.5))
    elif kind == "red barn":
        red = (0.62, 0.1, 0.08)
        wall = 0.62 * h
        g.add("box", (a / 2, b / 2, wall / 2), (0, 0, wall / 2), red)
        g.add(
            "mesh",
            None,
            (0, 0, wall),
            (0.3, 0.3, 0.32),
            mesh=mesh("roof", "prism", a * 1.04, b * 1.08, h - wall),
        )
        g.add("box", (0.01, 0.18 * b, 0.3 * wall), (a / 2 + 0.005, 0, 0.3 * wall), (0.9, 0.9, 0.88))
        g.add(
            "box", (0.01, 0.08 * b, 0.3 * wall), (-a / 2 - 0.005, 0, 0.3 * wall), (0.9, 0.9, 0.88)
        )
    elif kind == "water tower":
        steel = (0.75, 0.77, 0.8)
        leg = 0.58 * h
        for sx in (a / 2.6, -a / 2.6):
            for sy in (a / 2.6, -a / 2.6):
                g.add("cylinder", (0.06 * obj.scale, leg / 2), (sx, sy, leg / 2), steel)
        g.add("cylinder", (vis / 2, 0.14 * h), (0, 0, leg + 0.14 * h), steel)
        g.add(
            "mesh",
            None,
            (0, 0, leg + 0.28 * h),
            steel,
            mesh=mesh("top", "cone", vis, vis, 0.14 * h),
        )
    elif kind == "stop sign":
        g.add("cylinder", (0.03 * obj.scale, 0.37 * h), (0, 0, 0.37 * h), (0.6, 0.6, 0.6))
        for name, x, rgb, width, height, depth in (
            ("oct", 0.03, (0.85, 0.05, 0.05), 0.75 * a, 0.75 * a, 0.03),  # the red plate
            ("octw", 0.05, (0.95, 0.95, 0.95), 0.3 * a, 0.5 * a, 0.01),  # the white band on it
        ):
            plate = mesh(name, "octagon", width, height, depth)
            g.add("mesh", None, (x, 0, 0.78 * h), rgb, _qy(math.pi / 2), plate)
    elif kind == "orange cone":
        g.add("box", (a / 2, a / 2, 0.02 * h), (0, 0, 0.02 * h), (0.95, 0.4, 0.02))
        g.add(
            "mesh",
            None,
            (0, 0, 0.04 * h),
            (1.0, 0.45, 0.02),
            mesh=mesh("cone", "cone", 0.7 * a, 0.7 * a, 0.96 * h),
        )
        g.add("cylinder", (0.21 * a, 0.05 * h), (0, 0, 0.55 * h), (0.95, 0.95, 0.95))
    elif kind == "fallen tree":
        bark = (0.36, 0.24, 0.14)
        g.add("capsule", (b / 2, a / 2 - b / 2), (0, 0, b / 2), bark, _qy(math.pi / 2))
        for _ in range(3):
            x = (rng.uniform(-0.35, 0.35)) * a
            g.add(
                "capsule", (b / 6, 0.15 * a), (x, b * 0.6, b * 0.7), bark, (0.92, 0.22, 0.0, 0.32)
            )
        g.add("ellipsoid", (0.15 * a, b, b * 0.9), (a / 2, 0, b * 0.8), (0.25, 0.4, 0.15))
    elif kind == "blue tent":
        g.add("mesh", None, (0, 0, 0), (0.1, 0.3, 0.85), mesh=mesh("tent", "prism", a, b, h))
        g.add("box", (0.01, 0.12 * b, 0.3 * h), (a / 2 + 0.005, 0, 0.3 * h), (0.05, 0.1, 0.35))
    elif kind == "rock":
        s = rng.uniform(0.85, 1.15, 3)
        grey = tuple(float(v) for v in (0.45, 0.44, 0.42) + rng.uniform(-0.05, 0.05, 3))
        g.add("ellipsoid", (a / 2 * s[0], a / 2 * s[1], h / 2 * s[2]), (0, 0, 0.4 * h), grey)
    elif kind == "barrier":
        for sx in (a / 2 - 0.1, -a / 2 + 0.1):
            g.add("box", (0.05, b / 2, h / 2), (sx, 0, h / 2), (0.9, 0.9, 0.9))
        for z in (0.55 * h, 0.9 * h):
            g.add("box", (a / 2, 0.05, 0.09 * h), (0, 0, z), (0.85, 0.1, 0.1))
    elif kind == "tree":
        g.add("cylinder", (b / 2, 0.3 * h), (0, 0, 0.3 * h), (0.35, 0.25, 0.15))
        g.add("ellipsoid", (vis / 2, vis / 2, 0.38 * h), (0, 0, 0.62 * h), (0.13, 0.35, 0.12))
    elif kind == "bush":
        g.add("ellipsoid", (a / 2, a / 2 * 0.9, h / 2), (0, 0, 0.45 * h), (0.2, 0.42, 0.16))
        g.add("ellipsoid", (a / 3, a / 3, h / 3), (0.2 * a, 0.1 * a, 0.65 * h), (0.25, 0.48, 0.2))
    else:
        raise ValueError(f"no 3-D model for object kind '{kind}'")
    quat = (math.cos(obj.heading / 2), 0.0, 0.0, math.sin(obj.heading / 2))
    body = f'<body name="o{index}" pos="{obj.x:.4f} {obj.y:.4f} {ground_z:.4f}" quat="{_verts([quat[:3]])} {quat[3]:.5f}">'
    return body + "".join(g.lines) + "</body>"
