"""Ground textures: periodic 512x512 RGB tiles per terrain material.

Grass, gravel and brick are the real photographs scikit-image ships (``skimage.data``),
mirrored to be seamless, tinted per world and mixed with procedural noise; the rest are
procedural (spectrally shaped noise, periodic by construction). At 5 cm per texel one period
covers 25.6 m; a smooth brightness field over the world (see ``world.py``) hides the repeat.

Texture families (``world_textures(rng, family=...)``):

    train     the textures above (the shipped weights were trained on them)
    heldout   never used in training: other parts of the photographs, turned and rescaled,
              the Moon's surface for mud and dirt, noise of another seed and spectrum, and
              other base colours (dry grass, blue-black asphalt, red dirt ...); frames made
              with it measure how far a model carries to textures it has not seen
    dir:PATH  photographs in a folder, one sub-folder per material (``photo_textures.py``)
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np

from adverbnav.sim.classes import TERRAIN_MATERIALS

__all__ = [
    "TEXTURE_FAMILIES",
    "TEXTURE_SIZE",
    "base_textures",
    "check_family",
    "periodic_noise",
    "world_textures",
]

TEXTURE_SIZE = 512
"""Period of every ground texture (texels)."""

TEXTURE_FAMILIES = ("train", "heldout")
"""Built-in texture families; ``dir:PATH`` names a folder of photographs."""


def periodic_noise(
    rng: np.random.Generator, size: int, beta: float, low_cut: float = 1.0
) -> np.ndarray:
    """Seamless noise with a 1/f^beta spectrum, scaled to zero mean and unit std."""
    white = rng.standard_normal((size, size))
    fy = np.fft.fftfreq(size)[:, None] * size
    fx = np.fft.fftfreq(size)[None, :] * size
    f = np.sqrt(fx**2 + fy**2)
    f[0, 0] = 1.0
    amp = 1.0 / np.maximum(f, low_cut) ** beta
    amp[0, 0] = 0.0
    out = np.real(np.fft.ifft2(np.fft.fft2(white) * amp))
    return ((out - out.mean()) / (out.std() + 1e-12)).astype(np.float32)


def _wrap_blur(img: np.ndarray, ksize: tuple[int, int], sigma: float) -> np.ndarray:
    """Gaussian blur of a periodic image (wraps around its edges)."""
    p = max(ksize) if max(ksize) > 0 else int(4 * sigma) + 1
    big = np.pad(img, p, mode="wrap")
    out = cv2.GaussianBlur(big, ksize, sigma)
    return out[p:-p, p:-p]


def _photo(name: str, zoom: float, corner: int = 0, turns: int = 0) -> np.ndarray:
    """A scikit-image photograph as a seamless grey texture (unit std, zero mean): the
    quadrant-sized crop at ``corner`` (0 top left, 3 bottom right) of the photograph scaled
    by ``zoom``, turned ``turns`` quarter turns."""
    import skimage.data

    img = getattr(skimage.data, name)().astype(np.float32)
    half = TEXTURE_SIZE // 2
    if zoom != 1.0:
        img = cv2.resize(img, None, fx=zoom, fy=zoom, interpolation=cv2.INTER_AREA)
    img = np.ascontiguousarray(np.rot90(img, turns))
    if min(img.shape[:2]) < half:
        img = cv2.resize(img, (half, half))
    r0, c0 = (corner // 2) * (img.shape[0] - half), (corner % 2) * (img.shape[1] - half)
    crop = img[r0 : r0 + half, c0 : c0 + half]
    tile = np.block([[crop, crop[:, ::-1]], [crop[::-1, :], crop[::-1, ::-1]]])
    return (tile - tile.mean()) / (tile.std() + 1e-6)


# name: (base colour RGB, contrast, recipe)
_RECIPES: dict[str, tuple[tuple[int, int, int], float]] = {
    "asphalt road": ((78, 78, 80), 0.22),
    "concrete road": ((168, 165, 158), 0.14),
    "gravel road": ((148, 136, 118), 0.32),
    "dirt road": ((124, 94, 64), 0.22),
    "sandy road": ((206, 186, 142), 0.12),
    "grass": ((72, 112, 46), 0.35),
    "tall grass": ((112, 124, 58), 0.42),
    "mud": ((78, 60, 42), 0.30),
    "water": ((58, 92, 118), 0.16),
    "drop": ((108, 124, 142), 0.10),
}


_HELDOUT_RECIPES: dict[str, tuple[tuple[int, int, int], float]] = {
    "asphalt road": ((58, 62, 72), 0.26),
    "concrete road": ((188, 182, 170), 0.18),
    "gravel road": ((122, 118, 110), 0.36),
    "dirt road": ((140, 92, 58), 0.26),
    "sandy road": ((222, 204, 160), 0.16),
    "grass": ((96, 122, 50), 0.40),
    "tall grass": ((142, 138, 72), 0.46),
    "mud": ((62, 50, 38), 0.34),
    "water": ((46, 80, 96), 0.20),
    "drop": ((96, 112, 132), 0.12),
}


def check_family(family: str) -> str:
    """``family`` if it names a texture family, else a ConfigError saying which exist."""
    from adverbnav.errors import ConfigError

    if family in TEXTURE_FAMILIES:
        return family
    if family.startswith("dir:") and family[4:].strip():
        from adverbnav.sim.photo_textures import photo_library

        photo_library(family[4:].strip())
        return family
    raise ConfigError(
        f"Unknown texture family '{family}'; use one of {', '.join(TEXTURE_FAMILIES)} or "
        "dir:PATH (a folder of photographs, one sub-folder per material)."
    )


@lru_cache(maxsize=2)
def base_textures(family: str = "train") -> dict[str, np.ndarray]:
    """Grey-level detail per material (float32, zero mean, about unit std), built once."""
    if family == "heldout":
        return _heldout_base()
    rng = np.random.default_rng(20240611)
    n = TEXTURE_SIZE
    fine = periodic_noise(rng, n, 0.6)
    blotch = periodic_noise(rng, n, 2.0)
    mid = periodic_noise(rng, n, 1.3)
    grass = _photo("grass", 1.0)
    gravel = _photo("gravel", 1.0)
    gravel_fine = _photo("gravel", 0.5)
    brick = _photo("brick", 1.0)
    yy, xx = np.mgrid[0:n, 0:n].astype(np.float32)
    ripples = np.sin(2 * np.pi * (xx * 3 + yy * 5) / n + 2.5 * mid).astype(np.float32)
    streaks = _wrap_blur(periodic_noise(rng, n, 0.3), (1, 15), 0)
    seams = np.zeros((n, n), np.float32)
    seams[::128, :] = -3.0
    seams[:, ::128] = -3.0
    seams = _wrap_blur(seams, (3, 3), 0)
    tex = {
        "asphalt road": 1.0 * gravel_fine + 0.5 * fine + 0.3 * blotch,
        "concrete road": 0.6 * gravel_fine + 0.5 * fine + 0.3 * blotch + seams + 0.2 * brick,
        "gravel road": 1.0 * gravel + 0.3 * fine + 0.2 * blotch,
        "dirt road": 0.7 * fine + 0.4 * blotch + 0.4 * mid + 0.5 * gravel_fine,
        "sandy road": 0.5 * ripples + 0.8 * fine + 0.3 * blotch,
        "grass": 1.0 * grass + 0.3 * blotch + 0.3 * fine,
        "tall grass": 1.1 * _photo("grass", 2.0) + 0.8 * streaks + 0.3 * blotch,
        "mud": 1.1 * blotch + 0.5 * mid + 0.3 * fine + 0.6 * np.maximum(mid - 1.2, 0) * 4,
        "water": 0.7 * ripples + 0.5 * mid + 0.2 * fine,
        "drop": 1.0 * blotch + 0.4 * mid + 0.3 * fine,
    }
    return _normalised(tex, grass_low_sigma=20)


def _heldout_base() -> dict[str, np.ndarray]:
    """The held-out family: the same materials from parts and scales of the photographs that
    ``train`` does not use, the Moon for mud and dirt, noise of another seed and spectrum."""
    rng = np.random.default_rng(777001)
    n = TEXTURE_SIZE
    fine = periodic_noise(rng, n, 0.8)
    blotch = periodic_noise(rng, n, 1.7)
    mid = periodic_noise(rng, n, 1.1)
    grass = _photo("grass", 1.0, corner=3, turns=1)
    gravel = _photo("gravel", 1.5, corner=3, turns=3)
    moon = _photo("moon", 1.0, corner=1)
    moon_fine = _photo("moon", 2.0, corner=2, turns=1)
    brick = _photo("brick", 0.7, corner=3, turns=1)
    yy, xx = np.mgrid[0:n, 0:n].astype(np.float32)
    ripples = np.sin(2 * np.pi * (xx * 7 - yy * 2) / n + 1.8 * mid).astype(np.float32)
    streaks = _wrap_blur(periodic_noise(rng, n, 0.4), (13, 1), 0)
    seams = np.zeros((n, n), np.float32)
    seams[::64, :] = -3.0
    seams = _wrap_blur(seams, (3, 3), 0)
    tex = {
        "asphalt road": 0.8 * moon_fine + 0.7 * fine + 0.4 * blotch,
        "concrete road": 0.4 * moon_fine + 0.6 * fine + 0.3 * blotch + seams + 0.3 * brick,
        "gravel road": 1.0 * gravel + 0.4 * fine + 0.2 * blotch,
        "dirt road": 0.9 * moon + 0.4 * blotch + 0.3 * fine,
        "sandy road": 0.4 * ripples + 0.5 * moon_fine + 0.6 * fine,
        "grass": 1.0 * grass + 0.4 * blotch + 0.3 * fine,
        "tall grass": 1.0 * _photo("grass", 2.5, corner=3, turns=2) + 0.9 * streaks + 0.3 * mid,
        "mud": 0.8 * moon + 0.8 * blotch + 0.6 * np.maximum(mid - 1.0, 0) * 4,
        "water": 0.5 * ripples + 0.7 * mid + 0.3 * fine,
        "drop": 0.8 * blotch + 0.5 * moon + 0.3 * fine,
    }
    return _normalised(tex, grass_low_sigma=28)


def _normalised(tex: dict[str, np.ndarray], grass_low_sigma: float) -> dict[str, np.ndarray]:
    """Each texture scaled to about unit std, plus ``grass low``: the grass blurred by
    ``grass_low_sigma`` pixels (the far-field look of grass), scaled the same way."""
    out = {k: (v / (v.std() + 1e-6)).astype(np.float32) for k, v in tex.items()}
    low = _wrap_blur(out["grass"], (0, 0), grass_low_sigma)
    out["grass low"] = (low / (low.std() + 1e-6)).astype(np.float32)
    return out


def world_textures(
    rng: np.random.Generator, colour_jitter: float = 0.08, family: str = "train"
) -> dict[str, np.ndarray]:
    """Tinted uint8 RGB textures for one world: each material's colour is jittered a little.

    ``family`` picks the textures (see the module doc); a ``dir:PATH`` family that lacks a
    material takes that material from ``train``."""
    out: dict[str, np.ndarray] = {}
    if family.startswith("dir:"):
        from adverbnav.sim.photo_textures import photo_library

        out = photo_library(family[4:].strip()).world_textures(rng, colour_jitter)
        family = "train"
    base = base_textures(family)
    recipes = _HELDOUT_RECIPES if family == "heldout" else _RECIPES
    for name in TERRAIN_MATERIALS:
        if name in out:
            continue
        colour, contrast = recipes[name]
        tint = np.asarray(colour, np.float32) * (1.0 + colour_jitter * rng.uniform(-1, 1, 3))
        tint *= 1.0 + 0.5 * colour_jitter * rng.uniform(-1, 1)
        c = contrast * (1.0 + 0.3 * rng.uniform(-1, 1))
        gain = np.maximum(1.0 + c * base[name], 0.0)
        chans = [gain * t for t in tint]
        if name == "grass":
            # Dry and lush patches: a hue shift driven by the low-frequency part.
            low = base["grass low"]
            chans = [
                ch + t * k * low for ch, t, k in zip(chans, tint, (0.10, 0.02, -0.05), strict=True)
            ]
        out[name] = cv2.merge([cv2.convertScaleAbs(np.maximum(ch, 0.0)) for ch in chans])
    return out
