"""What the navigator shows on the bus: the segmentation overlay and the occupancy grid."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["occupancy", "overlay"]

_PALETTE = np.array(
    [[40, 200, 60], [60, 120, 255], [255, 170, 0], [230, 40, 200], [0, 220, 220],
     [255, 255, 60], [120, 120, 120]],
    dtype=np.uint8,
)  # fmt: skip


def overlay(image: np.ndarray, class_map: np.ndarray, queries: list[str]) -> np.ndarray:
    """The camera frame beside it with the class colours blended in ('other' grey)."""
    colours = np.zeros_like(image)
    if class_map.shape == image.shape[:2]:
        for index, name in enumerate(queries):
            colour = _PALETTE[-1] if name == "other" else _PALETTE[index % (len(_PALETTE) - 1)]
            colours[class_map == index] = colour
    blended = (0.5 * image + 0.5 * colours).astype(np.uint8)
    return np.concatenate([image, blended], axis=1)


def occupancy(grid: Any, step: Any, n_preferred: int) -> np.ndarray:
    """int8 (ny, nx) in the vehicle frame: 0 where the class map says preferred terrain
    (the first ``n_preferred`` queries), 100 where it says anything else, -1 where the
    cell is unseen or the class uncertain."""
    class_map = step.class_map
    if class_map.shape != (grid.camera.height, grid.camera.width):
        return np.full(grid.shape, -1, np.int8)
    preferred = ((class_map >= 0) & (class_map < n_preferred)).astype(np.float32)
    known = (class_map >= 0).astype(np.float32)
    cells = grid.project(np.stack([preferred, known]))
    out = np.full(grid.shape, -1, np.int8)
    seen = grid.visible & (cells[1] > 0.5)
    out[seen] = np.where(cells[0][seen] > 0.5, 0, 100)
    return out
