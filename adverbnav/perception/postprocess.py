"""Multi-scale average pooling of segmentation scores (the reference's post-processing step).

The score maps are averaged over square cells of several sizes, largest first. A cell whose
top query wins by a clear margin of mean score, and in which no other query is the per-pixel
winner of a sizeable share of pixels, is decided at that scale: every pixel of it takes the
winner. Other cells are refined at the next smaller size; at the smallest size every cell takes
its top query, and cells whose margin is still small are marked uncertain. So large uniform
regions come out whole, scattered speckle is voted away (at the latest by the smallest cells),
a concentrated small object (a distant landmark) survives because its pixels force refinement,
and genuinely mixed regions are flagged.

The scores may lie on a grid coarser than the frame (``lseg-mini`` answers on its 80x60 output
grid): given the frame's shape, the cell sizes (pixels of the frame) are divided by the pixels
per score cell, and the result lies on the scores' grid. Pooling there costs a sixteenth of
pooling the same scores upsampled to the frame, and decides the same cells.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import cv2
import numpy as np

from adverbnav.errors import ConfigError

__all__ = ["PoolSettings", "PooledResult", "block_means", "pool"]


@dataclass(frozen=True)
class PoolSettings:
    """How the scores are pooled."""

    kernels: tuple[int, ...] = (32, 16, 8, 4)
    """Cell sizes in pixels, largest first, each a multiple of the smallest."""
    margin: float = 0.3
    """Top-1 minus top-2 mean score (0..1) a cell needs to be decided at a scale."""
    minority: float = 0.03
    """Share of a cell's pixels (0..1) whose own winner is one other query that forces
    refinement, so a small object is not absorbed by a large cell."""

    def __post_init__(self) -> None:
        if not self.kernels or any(int(k) < 1 for k in self.kernels):
            raise ConfigError(f"Pooling kernels {self.kernels} must be positive pixel sizes.")
        if list(self.kernels) != sorted(self.kernels, reverse=True):
            raise ConfigError(f"Pooling kernels {self.kernels} must be given largest first.")
        if any(int(k) % int(self.kernels[-1]) for k in self.kernels):
            raise ConfigError(
                f"Pooling kernels {self.kernels} must each be a multiple of the smallest one."
            )
        if not 0.0 <= self.margin <= 1.0 or not 0.0 < self.minority <= 1.0:
            raise ConfigError(
                f"Pooling margin={self.margin} and minority={self.minority} must lie in [0, 1]."
            )


@dataclass(frozen=True)
class PooledResult:
    """The post-processed segmentation of one frame."""

    class_map: np.ndarray
    """int16 [H, W]: index of the winning query per pixel."""
    confidence: np.ndarray
    """float32 [H, W]: mean score of the winner over the cell that decided the pixel."""
    uncertain: np.ndarray
    """bool [H, W]: pixels still ambiguous at the smallest cell size."""
    kernel: np.ndarray
    """int16 [H, W]: the cell size (in cells of the scores' grid) that decided each cell."""


def block_means(scores: np.ndarray, k: int) -> np.ndarray:
    """Mean of ``scores`` [Q, H, W] over k x k cells -> [Q, ceil(H/k), ceil(W/k)].

    Border cells that stick out of the image average only the pixels they cover.
    """
    q, h, w = scores.shape
    ny, nx = -(-h // k), -(-w // k)
    if (h, w) != (ny * k, nx * k):
        padded = np.zeros((q, ny * k, nx * k), dtype=np.float32)
        padded[:, :h, :w] = scores
        counts = np.zeros((ny * k, nx * k), dtype=np.float32)
        counts[:h, :w] = 1.0
        n = counts.reshape(ny, k, nx, k).sum(axis=(1, 3))
    else:
        padded = scores
        n = np.float32(k * k)
    sums = padded.reshape(q, ny, k, nx, k).sum(axis=(2, 4), dtype=np.float32)
    return sums / n


def _aggregate(cells: np.ndarray, f: int) -> np.ndarray:
    """Sum [..., gh, gw] over f x f blocks -> [..., ceil(gh/f), ceil(gw/f)] (zero padding)."""
    gh, gw = cells.shape[-2:]
    ny, nx = -(-gh // f), -(-gw // f)
    if (gh, gw) != (ny * f, nx * f):
        padded = np.zeros((*cells.shape[:-2], ny * f, nx * f), dtype=cells.dtype)
        padded[..., :gh, :gw] = cells
        cells = padded
    return cells.reshape(*cells.shape[:-2], ny, f, nx, f).sum(axis=(-3, -1))


def _cell_sums(scores: np.ndarray, k: int) -> np.ndarray:
    """``_aggregate(scores, k)`` for [Q, H, W] float32 scores, with OpenCV's area resampling
    where k divides the image (several times faster than numpy's strided sums, and the same
    numbers: a test compares them)."""
    _, h, w = scores.shape
    if k == 1 or h % k or w % k:
        return _aggregate(scores, k)
    size = (w // k, h // k)
    area = np.float32(k * k)
    return (
        np.stack([cv2.resize(plane, size, interpolation=cv2.INTER_AREA) for plane in scores]) * area
    )


def _on_grid(
    settings: PoolSettings, grid: tuple[int, int], frame: tuple[int, int] | None
) -> PoolSettings:
    """``settings`` with its cell sizes in score cells of ``grid`` covering ``frame``."""
    if frame is None or tuple(frame) == tuple(grid):
        return settings
    step = frame[1] / grid[1]
    if step < 1 or abs(frame[0] / grid[0] - step) > 0.05 * step:
        raise ConfigError(f"Scores of shape {grid} do not cover a {frame[0]}x{frame[1]} frame.")
    smallest = max(1, int(settings.kernels[-1] // step))
    kernels = [max(smallest, int(k // step) // smallest * smallest) for k in settings.kernels]
    kernels = tuple(sorted(set(kernels), reverse=True))
    return replace(settings, kernels=kernels)


def _expand(cells: np.ndarray, f: int, shape: tuple[int, int]) -> np.ndarray:
    """Repeat each cell f x f times and crop to ``shape``."""
    return np.repeat(np.repeat(cells, f, axis=-2), f, axis=-1)[..., : shape[0], : shape[1]]


def pool(
    scores: np.ndarray,
    settings: PoolSettings | None = None,
    frame_shape: tuple[int, int] | None = None,
) -> PooledResult:
    """Class map, confidence and uncertain mask of scores ``[Q, h, w]`` (on the scores' grid).

    ``frame_shape`` (height, width of the frame the scores cover; default: the scores' own)
    converts the cell sizes from frame pixels to score cells. Everything is computed on the
    grid of the smallest cells (sums and per-cell winner votes aggregated upwards), then
    expanded to the scores' grid once.
    """
    settings = settings or PoolSettings()
    s = np.asarray(scores, dtype=np.float32)
    if s.ndim != 3 or s.shape[0] < 1:
        raise ConfigError(f"pool needs scores of shape [Q, H, W] with Q >= 1, got {list(s.shape)}.")
    q, h, w = s.shape
    settings = _on_grid(settings, (h, w), frame_shape)
    kmin = int(settings.kernels[-1])
    if q == 1:
        return PooledResult(
            np.zeros((h, w), np.int16),
            np.ones((h, w), np.float32),
            np.zeros((h, w), bool),
            np.full((h, w), settings.kernels[0], np.int16),
        )
    gh, gw = -(-h // kmin), -(-w // kmin)
    sums = _cell_sums(np.ascontiguousarray(s), kmin)
    counts = _aggregate(np.ones((h, w), np.float32), kmin)
    rows = np.arange(h) // kmin
    cols = np.arange(w) // kmin
    cell = (rows[:, None] * gw + cols[None, :]).ravel()
    winner = s.argmax(axis=0).ravel()
    votes = np.bincount(winner * (gh * gw) + cell, minlength=q * gh * gw)
    votes = votes.reshape(q, gh, gw).astype(np.float32)
    grid = (gh, gw)
    decided = np.zeros(grid, dtype=bool)
    class_grid = np.zeros(grid, dtype=np.int16)
    conf_grid = np.zeros(grid, dtype=np.float32)
    kernel_grid = np.zeros(grid, dtype=np.int16)
    uncertain_grid = np.zeros(grid, dtype=bool)
    last = len(settings.kernels) - 1
    for level, k in enumerate(settings.kernels):
        f = int(k) // kmin
        n = _aggregate(counts, f)
        means = _aggregate(sums, f) / n
        shares = _aggregate(votes, f) / n
        order = np.argsort(means, axis=0)
        top1 = np.take_along_axis(means, order[-1:], axis=0)[0]
        top2 = np.take_along_axis(means, order[-2:-1], axis=0)[0]
        np.put_along_axis(shares, order[-1:], 0.0, axis=0)
        clear = (top1 - top2 >= settings.margin) & (shares.max(axis=0) < settings.minority)
        take = np.ones_like(clear) if level == last else clear
        fresh = _expand(take, f, grid) & ~decided
        class_grid[fresh] = _expand(order[-1].astype(np.int16), f, grid)[fresh]
        conf_grid[fresh] = _expand(top1, f, grid)[fresh]
        kernel_grid[fresh] = k
        if level == last:
            uncertain_grid[fresh] = _expand(top1 - top2 < settings.margin, f, grid)[fresh]
        decided |= fresh
        if decided.all():
            break
    return PooledResult(
        _expand(class_grid, kmin, (h, w)),
        _expand(conf_grid, kmin, (h, w)),
        _expand(uncertain_grid, kmin, (h, w)),
        _expand(kernel_grid, kmin, (h, w)),
    )
