"""A data set as samples: an image and its labels, in memory or as files loaded on demand."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adverbnav.errors import DatasetError
from adverbnav.eval.images import decode_colors, read_image, read_label_png, read_rgb_png

__all__ = ["Dataset", "Sample"]


@dataclass(frozen=True)
class Sample:
    """One image and its labels, either in memory (sim) or as files loaded on demand.

    ``key`` identifies the sample in results and names its prediction file (``file:``
    sources look for ``<key>.png`` and ``<stem>.png``).
    """

    key: str
    """Unique name: the path below the data set's image folder, without suffix."""
    image_path: Path | None = None
    """Image file (None for in-memory samples)."""
    mask_path: Path | None = None
    """Label file: class-id PNG, or colour PNG when ``colors`` is set."""
    colors: dict[int, int] | None = None
    """Packed colour 0xRRGGBB -> class id, for colour-coded masks (RUGD)."""
    image: np.ndarray | None = field(default=None, repr=False, compare=False)
    """RGB uint8 [H, W, 3] for in-memory samples."""
    labels: np.ndarray | None = field(default=None, repr=False, compare=False)
    """Class ids [H, W] for in-memory samples."""

    @property
    def stem(self) -> str:
        """The last part of the key (the file name without suffix)."""
        return self.key.rsplit("/", 1)[-1]

    def load(self) -> tuple[np.ndarray, np.ndarray]:
        """(RGB uint8 image [H, W, 3], class ids [H, W]); checks that the sizes agree."""
        if self.image is not None and self.labels is not None:
            return self.image, self.labels
        if self.image_path is None or self.mask_path is None:
            raise ValueError(f"sample {self.key} holds neither arrays nor file paths")
        image = read_image(self.image_path)
        if self.colors is not None:
            labels = decode_colors(read_rgb_png(self.mask_path), self.colors, self.mask_path)
        else:
            labels = read_label_png(self.mask_path)
        if labels.shape != image.shape[:2]:
            raise DatasetError(
                f"The mask {self.mask_path} is {labels.shape[1]}x{labels.shape[0]} but the image "
                f"{self.image_path} is {image.shape[1]}x{image.shape[0]}; they must be the same "
                "size."
            )
        return image, labels


@dataclass(frozen=True)
class Dataset:
    """A data set: its class table, its own groups, and its samples (listed or generated)."""

    spec: str
    """The spec it was opened from, as given."""
    kind: str
    """One of ``DATASET_KINDS``."""
    classes: dict[int, str]
    """Class id -> class name."""
    groups: dict[str, tuple[str, ...]]
    """Group name -> class names, as the data set itself defines them (may be empty)."""
    size: int
    """Number of samples."""
    _samples: tuple[Sample, ...] = field(default=(), repr=False)
    _sim: tuple[int, int, tuple[int, int], tuple[str, ...], str] | None = field(
        default=None, repr=False
    )
    """``sim`` frames: count, seed, size (width, height), texture families, camera views."""
    _world: str = field(default="raster", repr=False)
    """Which simulator renders ``sim`` frames: raster or mujoco."""

    def __len__(self) -> int:
        return self.size

    def __iter__(self) -> Iterator[Sample]:
        """Samples in a fixed order; sim frames are rendered as they are asked for."""
        if self._sim is None:
            yield from self._samples
            return
        n, seed, size, textures, views = self._sim
        if self._world == "mujoco":
            from adverbnav.sim.mujoco.dataset import generate_frames as mujoco_frames

            frames = mujoco_frames(n, seed=seed, size=size)
        else:
            from adverbnav.sim.dataset import DatasetConfig, generate_frames, view_preset

            config = DatasetConfig(textures=textures, **view_preset(views))
            frames = generate_frames(n, seed=seed, size=size, config=config)
        for index, frame in enumerate(frames):
            yield Sample(key=f"{index:06d}", image=frame.image, labels=frame.labels)
