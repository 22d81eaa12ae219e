"""Procedural billboards (RGBA sprites) for landmarks and obstacles.

Each kind is drawn with OpenCV primitives in its own shape and colours so that no two
landmarks look alike; ``variant`` changes colours and small details. The sprite's aspect
matches the object's visual width and height; its bottom row touches the ground.
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np

from adverbnav.sim.classes import OBJECT_KINDS

__all__ = ["SPRITE_HEIGHT", "sprite"]

SPRITE_HEIGHT = 160
"""Sprite height (px) before it is scaled into the frame."""


def _canvas(aspect: float) -> tuple[np.ndarray, np.ndarray, int, int]:
    h = SPRITE_HEIGHT
    w = max(16, int(round(h * aspect)))
    return np.zeros((h, w, 3), np.uint8), np.zeros((h, w), np.uint8), w, h


def _shade(rgb: np.ndarray, alpha: np.ndarray, rng: np.random.Generator) -> None:
    """Vertical light gradient and fine noise, so that no sprite is a flat colour."""
    h, w = alpha.shape
    grad = np.linspace(1.12, 0.82, h, dtype=np.float32)[:, None, None]
    noise = 1.0 + 0.06 * rng.standard_normal((h, w, 1)).astype(np.float32)
    rgb[:] = np.clip(rgb.astype(np.float32) * grad * noise, 0, 255).astype(np.uint8)


def _poly(
    img: np.ndarray, alpha: np.ndarray, pts: list[tuple[float, float]], colour: tuple[int, int, int]
) -> None:
    p = np.round(np.asarray(pts)).astype(np.int32)
    cv2.fillPoly(img, [p], colour, cv2.LINE_AA)
    cv2.fillPoly(alpha, [p], 255, cv2.LINE_AA)


def _ellipse(img, alpha, c, axes, colour, angle=0.0):
    c = (int(round(c[0])), int(round(c[1])))
    axes = (max(1, int(round(axes[0]))), max(1, int(round(axes[1]))))
    cv2.ellipse(img, c, axes, angle, 0, 360, colour, -1, cv2.LINE_AA)
    cv2.ellipse(alpha, c, axes, angle, 0, 360, 255, -1, cv2.LINE_AA)


def _rect(img, alpha, x0, y0, x1, y1, colour):
    _poly(img, alpha, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], colour)


def _lettering(img, text, origin, scale, colour):
    """Bold anti-aliased letters whose baseline starts at ``origin`` (pixels)."""
    org = (int(origin[0]), int(origin[1]))
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, colour, 2, cv2.LINE_AA)


def _parked_car(img, alpha, w, h, rng, variant):
    colours = [(30, 70, 170), (200, 200, 205), (150, 20, 25), (40, 40, 45), (20, 110, 60)]
    body = colours[variant % len(colours)]
    _poly(
        img,
        alpha,
        [
            (0.02 * w, 0.95 * h),
            (0.02 * w, 0.55 * h),
            (0.12 * w, 0.45 * h),
            (0.28 * w, 0.42 * h),
            (0.38 * w, 0.10 * h),
            (0.72 * w, 0.10 * h),
            (0.84 * w, 0.42 * h),
            (0.97 * w, 0.48 * h),
            (0.98 * w, 0.95 * h),
        ],
        body,
    )
    glass = (60, 80, 95)
    _poly(
        img,
        alpha,
        [(0.33 * w, 0.42 * h), (0.41 * w, 0.16 * h), (0.54 * w, 0.16 * h), (0.54 * w, 0.42 * h)],
        glass,
    )
    _poly(
        img,
        alpha,
        [(0.57 * w, 0.42 * h), (0.57 * w, 0.16 * h), (0.70 * w, 0.16 * h), (0.79 * w, 0.42 * h)],
        glass,
    )
    for cx in (0.2 * w, 0.8 * w):
        _ellipse(img, alpha, (cx, 0.86 * h), (0.09 * w, 0.14 * h), (20, 20, 20))
        _ellipse(img, alpha, (cx, 0.86 * h), (0.045 * w, 0.07 * h), (150, 150, 150))
    _rect(img, alpha, 0.9 * w, 0.5 * h, 0.97 * w, 0.58 * h, (240, 200, 80))


def _animal(img, alpha, w, h, rng, variant):
    colours = [(150, 110, 60), (225, 225, 215), (110, 120, 125)]
    c = colours[variant % len(colours)]
    _rect(img, alpha, 0.15 * w, 0.88 * h, 0.85 * w, h, (130, 128, 120))  # plinth
    _ellipse(img, alpha, (0.48 * w, 0.45 * h), (0.28 * w, 0.13 * h), c)  # body
    for lx in (0.27, 0.36, 0.60, 0.69):
        _rect(img, alpha, lx * w, 0.5 * h, (lx + 0.05) * w, 0.88 * h, c)
    _poly(
        img,
        alpha,
        [(0.66 * w, 0.40 * h), (0.76 * w, 0.12 * h), (0.84 * w, 0.14 * h), (0.78 * w, 0.45 * h)],
        c,
    )  # neck
    _ellipse(img, alpha, (0.84 * w, 0.13 * h), (0.09 * w, 0.05 * h), c, angle=20)  # head
    for ax in (0.78, 0.83):  # antlers
        cv2.line(
            img,
            (int(ax * w), int(0.09 * h)),
            (int((ax - 0.04) * w), int(0.0 * h)),
            c,
            3,
            cv2.LINE_AA,
        )
        cv2.line(
            alpha,
            (int(ax * w), int(0.09 * h)),
            (int((ax - 0.04) * w), int(0.0 * h)),
            255,
            3,
            cv2.LINE_AA,
        )
    _poly(
        img,
        alpha,
        [(0.2 * w, 0.40 * h), (0.12 * w, 0.55 * h), (0.16 * w, 0.56 * h), (0.23 * w, 0.45 * h)],
        c,
    )  # tail


def _barn(img, alpha, w, h, rng, variant):
    red = (150 + 20 * (variant % 3), 30, 28)
    _poly(
        img,
        alpha,
        [
            (0.05 * w, h),
            (0.05 * w, 0.45 * h),
            (0.5 * w, 0.05 * h),
            (0.95 * w, 0.45 * h),
            (0.95 * w, h),
        ],
        red,
    )
    _poly(
        img,
        alpha,
        [
            (0.0, 0.47 * h),
            (0.5 * w, 0.02 * h),
            (w, 0.47 * h),
            (0.95 * w, 0.5 * h),
            (0.5 * w, 0.1 * h),
            (0.05 * w, 0.5 * h),
        ],
        (70, 60, 60),
    )
    _rect(img, alpha, 0.35 * w, 0.55 * h, 0.65 * w, h, (235, 235, 230))
    _rect(img, alpha, 0.38 * w, 0.58 * h, 0.62 * w, h, red)
    for a, b in (((0.38, 0.58), (0.62, 1.0)), ((0.62, 0.58), (0.38, 1.0))):
        cv2.line(
            img,
            (int(a[0] * w), int(a[1] * h)),
            (int(b[0] * w), int(b[1] * h)),
            (235, 235, 230),
            3,
            cv2.LINE_AA,
        )
    _rect(img, alpha, 0.44 * w, 0.28 * h, 0.56 * w, 0.4 * h, (235, 235, 230))
    for x in np.arange(0.08, 0.93, 0.06):
        if not 0.33 < x < 0.67:
            cv2.line(img, (int(x * w), int(0.5 * h)), (int(x * w), h), (120, 25, 22), 1)


def _water_tower(img, alpha, w, h, rng, variant):
    metal = [(185, 190, 195), (120, 160, 190), (200, 190, 160)][variant % 3]
    for x0, x1 in ((0.2, 0.32), (0.8, 0.68)):
        cv2.line(
            img, (int(x0 * w), h - 1), (int(x1 * w), int(0.5 * h)), (90, 90, 95), 4, cv2.LINE_AA
        )
        cv2.line(alpha, (int(x0 * w), h - 1), (int(x1 * w), int(0.5 * h)), 255, 4, cv2.LINE_AA)
    for y in (0.65, 0.8):
        cv2.line(img, (int(0.25 * w), int(y * h)), (int(0.75 * w), int(y * h)), (90, 90, 95), 2)
        cv2.line(alpha, (int(0.25 * w), int(y * h)), (int(0.75 * w), int(y * h)), 255, 2)
    _rect(img, alpha, 0.12 * w, 0.15 * h, 0.88 * w, 0.5 * h, metal)
    _poly(
        img, alpha, [(0.1 * w, 0.16 * h), (0.5 * w, 0.02 * h), (0.9 * w, 0.16 * h)], (110, 110, 115)
    )
    _lettering(img, "H2O", (0.25 * w, 0.4 * h), w / 90, (60, 60, 70))


def _stop_sign(img, alpha, w, h, rng, variant):
    _rect(img, alpha, 0.45 * w, 0.3 * h, 0.55 * w, h, (150, 150, 155))
    cx, cy, r = 0.5 * w, 0.22 * h, 0.48 * w
    ang = np.pi / 8 + np.arange(8) * np.pi / 4
    _poly(
        img,
        alpha,
        list(zip(cx + r * np.cos(ang), cy + r * np.sin(ang), strict=True)),
        (240, 240, 240),
    )
    _poly(
        img,
        alpha,
        list(zip(cx + 0.88 * r * np.cos(ang), cy + 0.88 * r * np.sin(ang), strict=True)),
        (200, 20, 25),
    )
    _lettering(img, "STOP", (0.1 * w, 0.26 * h), w / 150, (245, 245, 245))


def _cone(img, alpha, w, h, rng, variant):
    _rect(img, alpha, 0.0, 0.9 * h, w, h, (230, 100, 10))
    _poly(
        img,
        alpha,
        [(0.12 * w, 0.9 * h), (0.43 * w, 0.02 * h), (0.57 * w, 0.02 * h), (0.88 * w, 0.9 * h)],
        (250, 115, 15),
    )
    for y0, y1 in ((0.3, 0.42), (0.58, 0.7)):
        x = lambda y, s: 0.5 * w + s * (0.07 + (0.38 - 0.07) * y / 0.9) * w  # noqa: E731
        _poly(
            img,
            alpha,
            [(x(y0, -1), y0 * h), (x(y0, 1), y0 * h), (x(y1, 1), y1 * h), (x(y1, -1), y1 * h)],
            (245, 245, 240),
        )


def _fallen_tree(img, alpha, w, h, rng, variant):
    bark = (100 + 10 * (variant % 3), 70, 40)
    _poly(
        img,
        alpha,
        [(0.0, 0.45 * h), (0.9 * w, 0.5 * h), (w, 0.62 * h), (0.92 * w, 0.95 * h), (0.0, 0.92 * h)],
        bark,
    )
    _ellipse(img, alpha, (0.02 * w, 0.69 * h), (0.03 * w, 0.24 * h), (190, 150, 100))
    for _ in range(5):
        x = rng.uniform(0.2, 0.85) * w
        p = [(x, 0.55 * h), (x + rng.uniform(0.03, 0.08) * w, rng.uniform(0.0, 0.2) * h)]
        cv2.line(img, tuple(map(int, p[0])), tuple(map(int, p[1])), bark, 4, cv2.LINE_AA)
        cv2.line(alpha, tuple(map(int, p[0])), tuple(map(int, p[1])), 255, 4, cv2.LINE_AA)
        _ellipse(img, alpha, p[1], (0.05 * w, 0.1 * h), (80, 95, 40))
    for _ in range(30):
        x0 = rng.uniform(0.05, 0.9) * w
        y0 = rng.uniform(0.55, 0.9) * h
        cv2.line(img, (int(x0), int(y0)), (int(x0 + 0.05 * w), int(y0)), (60, 40, 25), 1)


def _tent(img, alpha, w, h, rng, variant):
    blue = [(30, 80, 220), (20, 60, 170), (60, 120, 230)][variant % 3]
    _poly(img, alpha, [(0.0, h), (0.5 * w, 0.0), (w, h)], blue)
    _poly(img, alpha, [(0.38 * w, h), (0.5 * w, 0.35 * h), (0.62 * w, h)], (20, 30, 60))
    cv2.line(img, (int(0.5 * w), 0), (int(0.5 * w), int(0.35 * h)), (200, 200, 220), 2)


def _rock(img, alpha, w, h, rng, variant):
    grey = int(rng.uniform(100, 150))
    n = 11
    ang = np.linspace(np.pi, 2 * np.pi, n)
    rad = rng.uniform(0.8, 1.0, n)
    pts = [
        (0.5 * w + 0.49 * w * r * np.cos(a), h + 0.98 * h * r * np.sin(a))
        for a, r in zip(ang, rad, strict=True)
    ]
    _poly(img, alpha, pts, (grey, grey - 4, grey - 10))
    for _ in range(6):
        c = (rng.uniform(0.2, 0.8) * w, rng.uniform(0.4, 0.95) * h)
        g = grey + int(rng.uniform(-35, 25))
        cv2.ellipse(
            img,
            (int(c[0]), int(c[1])),
            (int(0.12 * w), int(0.06 * h)),
            rng.uniform(0, 180),
            0,
            360,
            (g, g, g - 6),
            -1,
            cv2.LINE_AA,
        )
    img[alpha == 0] = 0


def _barrier(img, alpha, w, h, rng, variant):
    for x in (0.08, 0.88):
        _rect(img, alpha, x * w, 0.3 * h, (x + 0.04) * w, h, (90, 90, 90))
    _rect(img, alpha, 0.0, 0.15 * h, w, 0.55 * h, (240, 240, 240))
    stripe = max(8, int(0.08 * w))
    for x in range(-stripe, w, 2 * stripe):
        pts = np.array(
            [
                [x, int(0.55 * h)],
                [x + stripe, int(0.55 * h)],
                [x + 2 * stripe, int(0.15 * h)],
                [x + stripe, int(0.15 * h)],
            ],
            np.int32,
        )
        cv2.fillPoly(img, [pts], (215, 25, 25), cv2.LINE_AA)
    img[alpha == 0] = 0


def _tree(img, alpha, w, h, rng, variant):
    _rect(img, alpha, 0.45 * w, 0.5 * h, 0.55 * w, h, (90, 62, 38))
    green = (40 + 15 * (variant % 3), 85 + 10 * (variant % 2), 35)
    for _ in range(14):
        c = (rng.uniform(0.2, 0.8) * w, rng.uniform(0.1, 0.55) * h)
        g = tuple(int(v * rng.uniform(0.8, 1.2)) for v in green)
        _ellipse(img, alpha, c, (rng.uniform(0.12, 0.22) * w, rng.uniform(0.08, 0.14) * h), g)


def _bush(img, alpha, w, h, rng, variant):
    green = (55 + 10 * (variant % 3), 100, 40)
    for _ in range(10):
        c = (rng.uniform(0.2, 0.8) * w, rng.uniform(0.35, 0.8) * h)
        g = tuple(int(v * rng.uniform(0.8, 1.15)) for v in green)
        _ellipse(img, alpha, c, (rng.uniform(0.15, 0.3) * w, rng.uniform(0.2, 0.3) * h), g)


_DRAW = {
    "parked car": _parked_car,
    "animal sculpture": _animal,
    "red barn": _barn,
    "water tower": _water_tower,
    "stop sign": _stop_sign,
    "orange cone": _cone,
    "fallen tree": _fallen_tree,
    "blue tent": _tent,
    "rock": _rock,
    "barrier": _barrier,
    "tree": _tree,
    "bush": _bush,
}


def visual_width(kind: str, scale: float = 1.0) -> float:
    """Width of the kind's billboard seen broadside (m)."""
    k = OBJECT_KINDS[kind]
    return (k.visual_width_m or k.width_m) * scale


@lru_cache(maxsize=256)
def sprite(kind: str, variant: int = 0) -> np.ndarray:
    """RGBA uint8 sprite (SPRITE_HEIGHT, W, 4) of an object kind; W/H is the broadside aspect."""
    k = OBJECT_KINDS[kind]
    img, alpha, w, h = _canvas(visual_width(kind) / k.height_m)
    rng = np.random.default_rng([variant, len(kind), sum(map(ord, kind))])
    _DRAW[kind](img, alpha, w, h, rng, variant)
    _shade(img, alpha, rng)
    out = np.dstack([img, alpha])
    out.setflags(write=False)
    return out
