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
from functools import lru_cache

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


def _padded(cells: np.ndarray, f: int) -> np.ndarray:
    """[..., gh, gw] zero-padded to whole f x f blocks (``cells`` itself where they fit)."""
    gh, gw = cells.shape[-2:]
    ny, nx = -(-gh // f), -(-gw // f)
    if (gh, gw) == (ny * f, nx * f):
        return cells
    padded = np.zeros((*cells.shape[:-2], ny * f, nx * f), dtype=cells.dtype)
    padded[..., :gh, :gw] = cells
    return padded


def _aggregate(cells: np.ndarray, f: int) -> np.ndarray:
    """Sum [..., gh, gw] over f x f blocks -> [..., ceil(gh/f), ceil(gw/f)] (zero padding)."""
    cells = _padded(cells, f)
    ny, nx = cells.shape[-2] // f, cells.shape[-1] // f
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


@lru_cache(maxsize=32)
def _cells_of(grid: tuple[int, int], f: int) -> np.ndarray:
    """Flat index [gh, gw] into the f x f cells' grid of the cell that holds each grid cell."""
    nx = -(-grid[1] // f)
    index = (np.arange(grid[0]) // f)[:, None] * nx + (np.arange(grid[1]) // f)[None, :]
    index.setflags(write=False)
    return index


def _argmax0(values: np.ndarray, peak: np.ndarray, last: bool) -> np.ndarray:
    """Index (int16) along axis 0 of ``peak`` (= ``values.max(axis=0)``): the first or the last
    one where ties are; numpy's argmax along a strided axis costs several times as much."""
    q = values.shape[0]
    at = np.equal(values, peak).view(np.int8)
    rank = np.arange(q, dtype=np.int8) if last else np.arange(q - 1, -1, -1, dtype=np.int8)
    best = np.multiply(at, rank[:, None, None]).max(axis=0).astype(np.int16)
    return best if last else (q - 1) - best


def _drop_max(values: np.ndarray, top: np.ndarray, fill: float) -> np.ndarray:
    """``values`` with each cell's entry ``top`` replaced by ``fill`` (a copy)."""
    out = values.copy()
    cells = top.size
    out.reshape(-1)[top.ravel().astype(np.intp) * cells + np.arange(cells)] = fill
    return out


def _block_sums(cells: np.ndarray, r: int) -> np.ndarray:
    """``_aggregate(cells, r)`` as r x r strided slices added up: numpy's sum over two
    strided axes of a small array costs ten times as much."""
    if r == 1:
        return cells
    cells = _padded(cells, r)
    out = cells[..., 0::r, 0::r].copy()
    for i in range(r):
        for j in range(r):
            if i or j:
                out += cells[..., i::r, j::r]
    return out


def _level_sums(planes: np.ndarray, factors: tuple[int, ...]) -> list[np.ndarray]:
    """Sums of ``planes`` over f x f cells for each factor (largest first), each coarser level
    built from the next finer one where its factor is a multiple of that one's."""
    out: list[np.ndarray] = []
    finer, f_finer = planes, 1
    for f in reversed(factors):
        nested = f % f_finer == 0
        finer = _block_sums(finer, f // f_finer) if nested else _block_sums(planes, f)
        f_finer = f
        out.append(finer)
    return out[::-1]


def pool(
    scores: np.ndarray,
    settings: PoolSettings | None = None,
    frame_shape: tuple[int, int] | None = None,
) -> PooledResult:
    """Class map, confidence and uncertain mask of scores ``[Q, h, w]`` (on the scores' grid).

    ``frame_shape`` (height, width of the frame the scores cover; default: the scores' own)
    converts the cell sizes from frame pixels to score cells. Everything is decided on the
    grid of the smallest cells: the scores, the per-pixel winner votes and the pixel counts are
    summed over those cells, each larger size from the next smaller one, and the result is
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
    winner = _argmax0(s, s.max(axis=0), last=False)
    planes = np.empty((2 * q + 1, gh, gw), dtype=np.float32)
    if kmin == 1:
        planes[:q] = s
        np.equal(winner, np.arange(q)[:, None, None], out=planes[q : 2 * q], casting="unsafe")
        planes[2 * q] = 1.0
    else:
        planes[:q] = _cell_sums(np.ascontiguousarray(s), kmin)
        cell = ((np.arange(h) // kmin)[:, None] * gw + (np.arange(w) // kmin)[None, :]).ravel()
        votes = np.bincount(
            winner.ravel().astype(np.intp) * (gh * gw) + cell, minlength=q * gh * gw
        )
        planes[q : 2 * q] = votes.reshape(q, gh, gw)
        planes[2 * q] = _aggregate(np.ones((h, w), np.float32), kmin)
    factors = tuple(int(k) // kmin for k in settings.kernels)
    grid = (gh, gw)
    decided = np.zeros(grid, dtype=bool)
    class_grid = np.zeros(grid, dtype=np.int16)
    conf_grid = np.zeros(grid, dtype=np.float32)
    kernel_grid = np.zeros(grid, dtype=np.int16)
    uncertain_grid = np.zeros(grid, dtype=bool)
    last = len(factors) - 1
    for level, (k, f, sums) in enumerate(
        zip(settings.kernels, factors, _level_sums(planes, factors), strict=True)
    ):
        n = sums[2 * q]
        means = sums[:q] / n
        top1 = means.max(axis=0)
        # the last of equal top scores wins, as the stable sort this replaced had it
        top = _argmax0(means, top1, last=True)
        margin = top1 - _drop_max(means, top, -np.inf).max(axis=0)
        if level == last:
            clear = np.ones(top.shape, dtype=bool)
        else:
            shares = _drop_max(sums[q : 2 * q], top, 0.0).max(axis=0) / n
            clear = (margin >= settings.margin) & (shares < settings.minority)
        cells = _cells_of(grid, f)
        fresh = clear.take(cells) & ~decided
        np.copyto(class_grid, top.take(cells), where=fresh)
        np.copyto(conf_grid, top1.take(cells), where=fresh)
        np.copyto(kernel_grid, k, where=fresh)
        if level == last:
            np.copyto(uncertain_grid, (margin < settings.margin).take(cells), where=fresh)
        decided |= fresh
        if decided.all():
            break
    if kmin == 1:
        return PooledResult(class_grid, conf_grid, uncertain_grid, kernel_grid)
    return PooledResult(
        _expand(class_grid, kmin, (h, w)),
        _expand(conf_grid, kmin, (h, w)),
        _expand(uncertain_grid, kmin, (h, w)),
        _expand(kernel_grid, kmin, (h, w)),
    )
