"""Smooth noise fields of a world (patch shapes, edge jitter, brightness)."""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["Lattice"]


class Lattice:
    """Smooth noise: Gaussian values on a square lattice, cubic-interpolated (zero mean, ~unit std)."""

    def __init__(
        self, rng: np.random.Generator, bounds: tuple[float, float, float, float], cell: float
    ):
        margin = 50.0 + 4 * cell
        self.x0, self.y0 = bounds[0] - margin, bounds[1] - margin
        self.cell = cell
        nx = int((bounds[2] - bounds[0] + 2 * margin) / cell) + 4
        ny = int((bounds[3] - bounds[1] + 2 * margin) / cell) + 4
        self.values = rng.standard_normal((ny, nx)).astype(np.float32) * 1.6

    def grid(self, x0: float, y0: float, res: float, nx: int, ny: int) -> np.ndarray:
        """Noise at the centres of an (ny, nx) grid of pixels of size ``res``.

        The field is smooth on the scale of a lattice cell, so it is evaluated on a grid up to
        8x coarser and resized, which is much faster and differs only at the 1e-3 level.
        """
        f = 1
        while f < 8 and res * f * 2 <= self.cell / 4 and nx % (f * 2) == 0 and ny % (f * 2) == 0:
            f *= 2
        cx, cy, cres = nx // f, ny // f, res * f
        mx = ((x0 + (np.arange(cx, dtype=np.float64) + 0.5) * cres - self.x0) / self.cell).astype(
            np.float32
        )
        my = ((y0 + (np.arange(cy, dtype=np.float64) + 0.5) * cres - self.y0) / self.cell).astype(
            np.float32
        )
        mapx = np.broadcast_to(mx[None, :], (cy, cx))
        mapy = np.broadcast_to(my[:, None], (cy, cx))
        out = cv2.remap(self.values, mapx, mapy, cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)
        if f > 1:
            out = cv2.resize(out, (nx, ny), interpolation=cv2.INTER_LINEAR)
        return out


# ----------------------------------------------------------------------------- world
