"""Where training frames come from, behind one interface: ``open_source(spec).frames(n, seed)``.

    sim            frames of random simulator worlds (``adverbnav.sim.dataset``), rendered here
    folder:DIR     a folder of images and label PNGs (``adverbnav.eval.datasets`` layout)
    rugd:DIR, rellis:DIR, goose:DIR
                   the real off-road data sets, read by the same readers as ``eval-seg``

Every source gives a :class:`FrameSet` at the network's input size (160x120): RGB images,
class-id labels, the class table and its groups, and named class sets the label sampler may
add as negatives (the simulator's terrains and landmarks).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import cv2
import numpy as np

from adverbnav import parallel
from adverbnav.errors import DatasetError
from adverbnav.perception.lseg_mini import INPUT_HEIGHT, INPUT_WIDTH

__all__ = ["SHARD_WORLDS", "DatasetFrames", "FrameSet", "FrameSource", "SimFrames", "open_source"]

SHARD_WORLDS = 10
"""Worlds per shard when the simulator renders on several workers."""


@dataclass
class FrameSet:
    """Training frames at the network's input size."""

    images: np.ndarray
    """uint8 [N, 120, 160, 3] RGB."""
    labels: np.ndarray
    """uint8 [N, 120, 160] class ids."""
    class_names: dict[int, str]
    """Class id -> class name."""
    groups: dict[str, list[str]]
    """Group name -> member class names (e.g. ``road``)."""
    negatives: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Named class sets (``terrain``, ``landmark``) a label set may name as not shown."""


class FrameSource(Protocol):
    """Gives ``n`` labelled frames for a seed."""

    def frames(
        self, n: int, seed: int, progress: Callable[[int], None] | None = None
    ) -> FrameSet: ...


def _shrink(image: np.ndarray, label: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    size = (INPUT_WIDTH, INPUT_HEIGHT)
    return (
        cv2.resize(np.asarray(image), size, interpolation=cv2.INTER_AREA),
        cv2.resize(np.asarray(label), size, interpolation=cv2.INTER_NEAREST),
    )


def _render(job: tuple[int, int, tuple[int, int], int]) -> tuple[np.ndarray, np.ndarray]:
    """``n`` simulator frames of one seed at the network input size (runs in a worker)."""
    from adverbnav.sim.dataset import DatasetConfig, generate_frames

    n, seed, size, frames_per_world = job
    images = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH, 3), dtype=np.uint8)
    labels = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH), dtype=np.uint8)
    count = 0
    config = DatasetConfig(frames_per_world=frames_per_world)
    for i, frame in enumerate(generate_frames(n, seed, size, config)):
        images[i], labels[i] = _shrink(frame.image, frame.labels)
        count = i + 1
    if count != n:
        raise DatasetError(f"The simulator yielded {count} frames instead of {n}.")
    return images, labels


class SimFrames:
    """Frames of random simulator worlds, rendered at ``size`` and shrunk to the input size.

    On one worker the frames are one seeded stream (as the shipped weights were trained); on
    several (``workers`` > 1, local processes or Ray) they are shards of ``SHARD_WORLDS``
    worlds, each seeded from (seed, shard), so the frames do not depend on the worker count.
    """

    def __init__(
        self,
        size: tuple[int, int] = (320, 240),
        frames_per_world: int = 48,
        workers: int = 1,
        executor: str = "local",
    ) -> None:
        self.size = (int(size[0]), int(size[1]))
        self.frames_per_world = frames_per_world
        self.workers = workers
        self.executor = executor

    def frames(self, n: int, seed: int, progress: Callable[[int], None] | None = None) -> FrameSet:
        from adverbnav.sim.classes import CLASSES, GROUPS, LANDMARKS, TERRAIN_MATERIALS

        if self.workers == 1:
            jobs = [(n, seed, self.size, self.frames_per_world)]
        else:
            per_shard = SHARD_WORLDS * self.frames_per_world
            jobs = [
                (min(per_shard, n - start), _shard_seed(seed, k), self.size, self.frames_per_world)
                for k, start in enumerate(range(0, n, per_shard))
            ]
        done = [0]

        def count(job: tuple, _: object) -> None:
            done[0] += job[0]
            if progress is not None:
                progress(done[0])

        parts = parallel.run(
            _render, jobs, workers=self.workers, executor=self.executor, on_result=count
        )
        images = np.concatenate([p[0] for p in parts]) if parts else np.empty((0, 120, 160, 3))
        labels = np.concatenate([p[1] for p in parts]) if parts else np.empty((0, 120, 160))
        return FrameSet(
            images.astype(np.uint8, copy=False),
            labels.astype(np.uint8, copy=False),
            {int(k): str(v) for k, v in CLASSES.items()},
            {str(k): [str(m) for m in v] for k, v in GROUPS.items()},
            {"terrain": tuple(TERRAIN_MATERIALS), "landmark": tuple(LANDMARKS)},
        )


def _shard_seed(seed: int, shard: int) -> int:
    return int(np.random.SeedSequence([int(seed), int(shard)]).generate_state(1)[0] >> 1)


class DatasetFrames:
    """Frames of a labelled data set on disk (any ``eval-seg`` reader but ``sim``): a seeded
    random choice of ``n`` of its images (all of them, in a seeded order, when it has fewer)."""

    def __init__(self, spec: str) -> None:
        from adverbnav.eval.datasets import open_dataset

        self.spec = spec
        self.dataset = open_dataset(spec)

    def frames(self, n: int, seed: int, progress: Callable[[int], None] | None = None) -> FrameSet:
        samples = list(self.dataset)
        if not samples:
            raise DatasetError(f"The data set '{self.spec}' holds no labelled images.")
        if max(self.dataset.classes, default=0) > 255:
            raise DatasetError(
                f"The data set '{self.spec}' has class ids above 255; training needs fewer classes."
            )
        order = np.random.default_rng(seed).permutation(len(samples))[: min(n, len(samples))]
        images = np.empty((len(order), INPUT_HEIGHT, INPUT_WIDTH, 3), dtype=np.uint8)
        labels = np.empty((len(order), INPUT_HEIGHT, INPUT_WIDTH), dtype=np.uint8)
        for i, index in enumerate(order):
            image, label = samples[int(index)].load()
            images[i], labels[i] = _shrink(image, label.astype(np.uint8))
            if progress is not None:
                progress(i + 1)
        groups = {g: list(members) for g, members in self.dataset.groups.items()}
        return FrameSet(images, labels, dict(self.dataset.classes), groups)


def open_source(
    spec: str = "sim",
    size: tuple[int, int] = (320, 240),
    frames_per_world: int = 48,
    workers: int = 1,
    executor: str = "local",
) -> FrameSource:
    """The frame source ``spec`` names (see the module doc); ``size``, ``frames_per_world``,
    ``workers`` and ``executor`` apply to the simulator."""
    if spec == "sim":
        return SimFrames(size, frames_per_world, workers, executor)
    if spec.startswith("sim:"):
        raise DatasetError("Train on 'sim' (the frame count is --n-images), not 'sim:N'.")
    return DatasetFrames(spec)
