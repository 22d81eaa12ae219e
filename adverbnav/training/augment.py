"""Photometric randomisation of training images (``train-seg --augment heavy|mixed``).

Real cameras differ from our renderer in colour, exposure and optics far more than its own
lighting varies, so each image draws, independently: hue rotation, saturation, exposure
(gain and gamma), white balance, a cast shadow (a soft dark half-plane or blob), haze (a blend
toward a bright grey, strongest at the top), Gaussian blur, JPEG compression and sensor noise.
``heavy`` does so to every image with wide colour ranges; ``mixed`` to a share of the images
only, with narrow colour ranges (``MILD``), because the hue and brightness that tell asphalt
from concrete or orange from red are real information. Geometry is untouched, so the labels
stay valid. Seeded by the caller's generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

__all__ = ["HEAVY", "MILD", "MIXED_SHARE", "ColourRanges", "heavy_photometric", "mixed_photometric"]


@dataclass(frozen=True)
class ColourRanges:
    """How far one image's colour and exposure may be moved."""

    hue: int
    """Largest hue rotation, in OpenCV's units (180 to the full circle)."""
    saturation: tuple[float, float]
    """Range of the saturation factor."""
    gamma: tuple[float, float]
    """Range of the exposure curve's exponent."""
    gain: tuple[float, float]
    """Range of the exposure gain."""
    white_balance: float
    """Largest per-channel gain change (0.2: each channel times 0.8 to 1.2)."""


HEAVY = ColourRanges(hue=12, saturation=(0.4, 1.5), gamma=(0.6, 1.6), gain=(0.55, 1.5),
                     white_balance=0.2)  # fmt: skip
"""``--augment heavy``: every image, wide ranges."""
MILD = ColourRanges(hue=4, saturation=(0.7, 1.3), gamma=(0.8, 1.25), gain=(0.75, 1.3),
                    white_balance=0.08)  # fmt: skip
"""``--augment mixed``: narrow colour ranges (hue within 8 degrees), on a share of images."""
MIXED_SHARE = 0.4
"""Share of the images ``--augment mixed`` randomises."""


def _hue_saturation(
    image: np.ndarray, rng: np.random.Generator, ranges: ColourRanges
) -> np.ndarray:
    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV).astype(np.int16)
    hsv[..., 0] = (hsv[..., 0] + int(rng.integers(-ranges.hue, ranges.hue + 1))) % 180
    hsv[..., 1] = np.clip(hsv[..., 1] * rng.uniform(*ranges.saturation), 0, 255)
    return cv2.cvtColor(hsv.astype(np.uint8), cv2.COLOR_HSV2RGB)


def _shadow(height: int, width: int, rng: np.random.Generator) -> np.ndarray:
    """Multiplicative shading map in [depth, 1]: a soft half-plane or an ellipse."""
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float32)
    if rng.random() < 0.5:
        angle = rng.uniform(0, 2 * np.pi)
        offset = rng.uniform(-0.3, 0.3) * max(height, width)
        d = (xx - width / 2) * np.cos(angle) + (yy - height / 2) * np.sin(angle) - offset
        inside = d > 0
    else:
        cx, cy = rng.uniform(0, width), rng.uniform(height * 0.3, height)
        rx, ry = rng.uniform(0.1, 0.5) * width, rng.uniform(0.05, 0.3) * height
        inside = ((xx - cx) / rx) ** 2 + ((yy - cy) / ry) ** 2 < 1.0
    soft = cv2.GaussianBlur(inside.astype(np.float32), (0, 0), rng.uniform(1.0, 6.0))
    depth = rng.uniform(0.35, 0.8)
    return 1.0 - (1.0 - depth) * soft


def _one(image: np.ndarray, rng: np.random.Generator, ranges: ColourRanges) -> np.ndarray:
    if rng.random() < 0.8:
        image = _hue_saturation(image, rng, ranges)
    out = image.astype(np.float32) / 255.0
    out = out ** rng.uniform(*ranges.gamma) * rng.uniform(*ranges.gain)
    wb = ranges.white_balance
    out = out * rng.uniform(1.0 - wb, 1.0 + wb, 3).astype(np.float32)
    height, width = out.shape[:2]
    if rng.random() < 0.4:
        out = out * _shadow(height, width, rng)[..., None]
    if rng.random() < 0.3:
        ramp = np.linspace(1.0, 0.3, height, dtype=np.float32)[:, None, None]
        haze = rng.uniform(0.1, 0.5) * ramp
        out = out * (1.0 - haze) + haze * rng.uniform(0.7, 0.95)
    out = np.clip(out * 255.0, 0, 255).astype(np.uint8)
    if rng.random() < 0.3:
        out = cv2.GaussianBlur(out, (0, 0), rng.uniform(0.4, 1.5))
    if rng.random() < 0.4:
        quality = int(rng.integers(15, 80))
        ok, code = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, quality])
        if ok:
            out = cv2.imdecode(code, cv2.IMREAD_UNCHANGED)
    if rng.random() < 0.6:
        noise = rng.normal(0.0, rng.uniform(2.0, 12.0), out.shape)
        out = np.clip(out + noise, 0, 255).astype(np.uint8)
    return out


def heavy_photometric(images: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Randomised copies of uint8 RGB images [N, H, W, 3], every one with ``HEAVY`` ranges."""
    return np.stack([_one(np.ascontiguousarray(image), rng, HEAVY) for image in images])


def mixed_photometric(images: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Copies of uint8 RGB images [N, H, W, 3]: a ``MIXED_SHARE`` of them randomised with
    ``MILD`` ranges, the rest unchanged (the caller's light jitter still applies to all)."""
    chosen = rng.random(len(images)) < MIXED_SHARE
    return np.stack([
        _one(np.ascontiguousarray(image), rng, MILD) if pick else image
        for image, pick in zip(images, chosen, strict=True)
    ])  # fmt: skip
