"""Lighting of a rendered frame: the sky above the horizon and the photometric pass.

The sky is a vertical gradient from the horizon colour to the zenith colour with a cloud
texture over it; it depends only on the camera and the run's sky settings, so each sky is
drawn once and kept. The photometric pass (gain, gamma, white balance, motion blur, sensor
noise) touches the image only, never the labels.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import cv2
import numpy as np

from adverbnav.sim.textures import periodic_noise

__all__ = ["Lighting", "SkyPainter", "photometric"]


@dataclass(frozen=True)
class Lighting:
    """Per-frame photometric settings (image only; labels never change)."""

    gain: float = 1.0
    """Exposure gain (1 = nominal)."""
    gamma: float = 1.0
    """Gamma applied after the gain (1 = linear)."""
    white_balance: tuple[float, float, float] = (1.0, 1.0, 1.0)
    """Per-channel gains (R, G, B)."""
    noise_std: float = 0.0
    """Standard deviation of additive sensor noise (grey levels)."""
    blur_px: int = 0
    """Length of a horizontal motion-blur kernel (px, 0 = none)."""
    sky_horizon: tuple[int, int, int] = (200, 215, 230)
    """Sky colour at the horizon (RGB)."""
    sky_zenith: tuple[int, int, int] = (90, 140, 205)
    """Sky colour high up (RGB)."""
    clouds: float = 0.4
    """Cloud cover (0 = clear, 1 = overcast)."""
    cloud_offset: tuple[int, int] = (0, 0)
    """Offset into the cloud texture (px), so skies differ."""

    @classmethod
    def sample(
        cls,
        rng: np.random.Generator,
        strength: float = 1.0,
        noise_std: float = 2.0,
        blur_share: float = 0.0,
    ) -> Lighting:
        """Random lighting; ``strength`` scales how far it strays from nominal."""
        s = float(strength)
        overcast = rng.uniform(0.0, 1.0)
        zen = np.array([90, 140, 205]) * (1 - overcast) + np.array([165, 170, 178]) * overcast
        hor = np.array([200, 215, 230]) * (1 - overcast) + np.array([205, 205, 208]) * overcast
        return cls(
            gain=float(np.exp(np.clip(rng.normal(0.0, 0.13 * s), -0.4, 0.3))),
            gamma=float(np.exp(np.clip(rng.normal(0.0, 0.10 * s), -0.25, 0.25))),
            white_balance=tuple(float(v) for v in 1.0 + rng.normal(0.0, 0.04 * s, 3)),
            noise_std=float(abs(rng.normal(0.0, noise_std))) if noise_std > 0 else 0.0,
            blur_px=int(rng.integers(3, 9)) if rng.uniform() < blur_share else 0,
            sky_horizon=tuple(int(v) for v in np.clip(hor + rng.normal(0, 8, 3), 0, 255)),
            sky_zenith=tuple(int(v) for v in np.clip(zen + rng.normal(0, 10, 3), 0, 255)),
            clouds=float(np.clip(overcast + rng.normal(0, 0.2), 0, 1)),
            cloud_offset=(int(rng.integers(0, 512)), int(rng.integers(0, 512))),
        )

    @cached_property
    def lut(self) -> np.ndarray:
        """(1, 256, 3) uint8 lookup table: gain, white balance, gamma."""
        x = np.arange(256, dtype=np.float64) / 255.0
        chans = [
            np.clip(255.0 * np.clip(x * self.gain * wb, 0, 1) ** self.gamma, 0, 255)
            for wb in self.white_balance
        ]
        return np.stack(chans, axis=-1).astype(np.uint8)[None]


@lru_cache(maxsize=1)
def _clouds() -> np.ndarray:
    """Cloud texture (1024x1024, two periods in each direction so crops never wrap)."""
    out = np.tile(periodic_noise(np.random.default_rng(3), 512, 1.6), (2, 2))
    out.setflags(write=False)
    return out


@lru_cache(maxsize=8)
def _noise_pool(h: int, w: int) -> np.ndarray:
    """Unit Gaussian noise a little larger than a frame; each frame takes a random crop."""
    out = np.random.default_rng(5).standard_normal((h + 64, w + 64, 3)).astype(np.float32)
    out.setflags(write=False)
    return out


class SkyPainter:
    """The sky rows of one camera's frames: ``paint(img, light)`` fills the sky pixels.

    ``sky_t`` [rows, w, 1] is the gradient position (0 at the horizon, 1 high up) of each sky
    row pixel and ``mask3`` [rows, w, 3] marks the pixels that see the sky. A sky is drawn once
    per set of sky settings (at most ``keep`` are kept): a run's sky never changes.
    """

    def __init__(self, sky_t: np.ndarray, mask3: np.ndarray, keep: int = 8) -> None:
        self.sky_t = sky_t
        self.mask3 = mask3
        self.keep = keep
        self._drawn: dict[tuple, np.ndarray] = {}

    def paint(self, img: np.ndarray, light: Lighting) -> None:
        """Copy the sky of ``light`` into the sky pixels of ``img``."""
        key = (light.sky_horizon, light.sky_zenith, light.clouds, light.cloud_offset)
        sky = self._drawn.get(key)
        if sky is None:
            if len(self._drawn) >= self.keep:
                self._drawn.clear()
            sky = self._drawn[key] = self._draw(img.shape[1], light)
        np.copyto(img[: sky.shape[0]], sky, where=self.mask3)

    def _draw(self, w: int, light: Lighting) -> np.ndarray:
        n = self.sky_t.shape[0]
        hor = np.asarray(light.sky_horizon, np.float32)
        zen = np.asarray(light.sky_zenith, np.float32)
        sky = hor + self.sky_t * (zen - hor)
        if light.clouds > 0.02:
            clouds = _clouds()
            oy, ox = light.cloud_offset
            cl = clouds[oy : oy + n, ox : ox + w]
            if cl.shape != (n, w):  # a frame larger than the cloud texture: wrap it around
                tall, wide = clouds.shape[:2]
                cl = clouds[np.ix_((oy + np.arange(n)) % tall, (ox + np.arange(w)) % wide)]
            cover = np.clip((cl - (1.2 - 2.0 * light.clouds)) * 0.8, 0.0, 0.85)[..., None]
            sky = sky + cover * (np.float32(235.0) - sky)
        out = sky.astype(np.uint8)
        out.setflags(write=False)
        return out


def photometric(
    img: np.ndarray, light: Lighting, rng: np.random.Generator | None = None
) -> np.ndarray:
    """``img`` after the gain/gamma/white-balance table, motion blur and sensor noise
    (``rng`` picks the noise crop; without one the same crop every frame)."""
    if light.gain != 1.0 or light.gamma != 1.0 or light.white_balance != (1.0, 1.0, 1.0):
        img = cv2.LUT(img, light.lut)
    if light.blur_px > 1:
        k = np.zeros((light.blur_px, light.blur_px), np.float32)
        k[light.blur_px // 2, :] = 1.0 / light.blur_px
        img = cv2.filter2D(img, -1, k, borderType=cv2.BORDER_REPLICATE)
    if light.noise_std > 0:
        h, w = img.shape[:2]
        if rng is not None:
            oy, ox = int(rng.integers(0, 64)), int(rng.integers(0, 64))
        else:
            oy = ox = 0
        noise = _noise_pool(h, w)[oy : oy + h, ox : ox + w]
        noisy = cv2.scaleAdd(noise, light.noise_std, img.astype(np.float32))
        img = np.clip(noisy, 0, 255, out=noisy).astype(np.uint8)
    return img
