"""Ground textures from a folder of photographs (the ``dir:PATH`` texture family).

Layout: one sub-folder per terrain material, named as the material (``_`` or ``-`` read as
spaces), holding any number of photographs (PNG, JPEG, BMP, TIFF, WebP; DDS through Pillow)::

    PATH/grass/lawn_01.png  PATH/grass/meadow.jpg  PATH/asphalt_road/tarmac.dds ...

Each world picks one photograph per material (seeded by the world), takes a random square
crop, scales it to half a texture period and mirrors it into a seamless 512x512 tile, keeping
the photograph's own colour with a small jitter. Materials without a sub-folder keep the
built-in ``train`` textures. This is for training only: nothing at run time reads it.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np

from adverbnav.errors import ConfigError
from adverbnav.sim.classes import TERRAIN_MATERIALS

__all__ = ["PHOTO_SUFFIXES", "PhotoLibrary", "photo_library"]

PHOTO_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".dds")
"""Image files a material folder may hold."""

_TILE = 512
"""Texture period (texels), as ``textures.TEXTURE_SIZE``."""


def _material(folder_name: str) -> str:
    return " ".join(folder_name.lower().replace("_", " ").replace("-", " ").split())


def _read(path: Path) -> np.ndarray:
    """RGB uint8 pixels of a photograph (Pillow for DDS, OpenCV otherwise)."""
    if path.suffix.lower() == ".dds":
        from PIL import Image

        try:
            with Image.open(path) as img:
                return np.asarray(img.convert("RGB"))
        except OSError as exc:
            raise ConfigError(f"The texture {path} cannot be read ({exc}); remove it.") from exc
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ConfigError(f"The texture {path} cannot be read as an image; remove it.")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


@lru_cache(maxsize=512)
def _photo(path: Path) -> np.ndarray:
    image = _read(path)
    if min(image.shape[:2]) < 32:
        raise ConfigError(f"The texture {path} is smaller than 32x32 pixels; use a larger photo.")
    return image


class PhotoLibrary:
    """Photographs per terrain material, found under ``root`` (see the module doc)."""

    def __init__(self, root: Path) -> None:
        self.root = root
        if not root.is_dir():
            raise ConfigError(f"The texture folder {root} does not exist; check the path.")
        self.photos: dict[str, tuple[Path, ...]] = {}
        unknown = []
        for folder in sorted(p for p in root.iterdir() if p.is_dir()):
            name = _material(folder.name)
            if name not in TERRAIN_MATERIALS:
                unknown.append(folder.name)
                continue
            files = tuple(
                sorted(p for p in folder.rglob("*") if p.suffix.lower() in PHOTO_SUFFIXES)
            )
            if files:
                self.photos[name] = self.photos.get(name, ()) + files
        if unknown:
            raise ConfigError(
                f"The texture folder {root} has sub-folders that name no terrain material "
                f"({', '.join(unknown)}); name them one of: {', '.join(TERRAIN_MATERIALS)}."
            )
        if not self.photos:
            raise ConfigError(
                f"The texture folder {root} holds no photographs in material sub-folders "
                "(e.g. grass/lawn.png); see the layout in adverbnav.sim.photo_textures."
            )

    def tile(self, path: Path, rng: np.random.Generator) -> np.ndarray:
        """A seamless 512x512 RGB tile from a random square crop of one photograph."""
        image = _photo(path)
        h, w = image.shape[:2]
        side = int(min(h, w) * rng.uniform(0.5, 1.0))
        r0 = int(rng.integers(0, h - side + 1))
        c0 = int(rng.integers(0, w - side + 1))
        half = _TILE // 2
        crop = cv2.resize(
            image[r0 : r0 + side, c0 : c0 + side], (half, half), interpolation=cv2.INTER_AREA
        )
        crop = np.ascontiguousarray(np.rot90(crop, int(rng.integers(0, 4))))
        top = np.concatenate([crop, crop[:, ::-1]], axis=1)
        return np.concatenate([top, top[::-1]], axis=0)

    def world_textures(
        self, rng: np.random.Generator, colour_jitter: float = 0.08
    ) -> dict[str, np.ndarray]:
        """One tile per material this library has, colour jittered (uint8 RGB)."""
        out = {}
        for name in TERRAIN_MATERIALS:
            files = self.photos.get(name)
            if not files:
                continue
            tile = self.tile(files[int(rng.integers(len(files)))], rng).astype(np.float32)
            gain = 1.0 + colour_jitter * rng.uniform(-1, 1, 3)
            out[name] = np.clip(tile * gain.astype(np.float32), 0, 255).astype(np.uint8)
        return out


@lru_cache(maxsize=8)
def photo_library(root: str) -> PhotoLibrary:
    """The library under ``root`` (read once per process)."""
    return PhotoLibrary(Path(root).expanduser())
