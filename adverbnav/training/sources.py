"""Where training frames come from, behind one interface: ``open_source(spec).frames(n, seed)``.

    sim            frames of random simulator worlds (``adverbnav.sim.dataset``), rendered here;
                   ``textures`` picks their ground texture families, ``views`` their cameras
                   (``varied``: no positional shortcut, see ``sim.dataset.VARIED_VIEWS``)
    mujoco         frames of the same random worlds with hills, rendered in the MuJoCo world
                   (``adverbnav.sim.mujoco.dataset``); ``views`` applies, the ground texture
                   is the MuJoCo world's own (its ``train`` family)
    folder:DIR     a folder of images and label PNGs (``adverbnav.eval.datasets`` layout)
    rugd:DIR, rellis:DIR, goose:DIR
                   the real off-road data sets, read by the same readers as ``eval-seg``

Every source gives a :class:`FrameSet` at the network's input size (160x120): RGB images,
class-id labels, the class table and its groups, and named class sets the label sampler may
add as negatives (the simulator's terrains and landmarks).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import cv2
import numpy as np

from adverbnav import parallel
from adverbnav.errors import DatasetError
from adverbnav.perception.lseg_mini import INPUT_HEIGHT, INPUT_WIDTH

__all__ = [
    "SHARD_WORLDS",
    "SIM_WORLDS",
    "DatasetFrames",
    "FrameSet",
    "FrameSource",
    "SimFrames",
    "data_parts",
    "dataset_config",
    "open_source",
]

SHARD_WORLDS = 10
"""Worlds per shard when the simulator renders on several workers."""

SIM_WORLDS = ("sim", "mujoco")
"""Source specs that render frames here: the raster simulator and the MuJoCo world."""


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


def dataset_config(frames_per_world: int, textures: tuple[str, ...], views: str) -> object:
    """The simulator's ``DatasetConfig`` for these training options."""
    from adverbnav.sim.dataset import DatasetConfig, view_preset

    extra = view_preset(views)  # an unknown name is a DatasetError there
    return DatasetConfig(frames_per_world=frames_per_world, textures=tuple(textures), **extra)


def _frames(world: str, n: int, seed: int, size: tuple[int, int], config: object):
    """The frame generator of ``world`` (``sim``: raster, ``mujoco``) for one seed."""
    if world == "mujoco":
        from adverbnav.sim.mujoco.dataset import MujocoDatasetConfig
        from adverbnav.sim.mujoco.dataset import generate_frames as mujoco_frames

        sizes = MujocoDatasetConfig().base.world_size_m
        config = MujocoDatasetConfig(base=replace(config, world_size_m=sizes))
        return mujoco_frames(n, seed, size, config)
    from adverbnav.sim.dataset import generate_frames

    return generate_frames(n, seed, size, config)


def _render(job: tuple) -> tuple[np.ndarray, np.ndarray]:
    """``n`` simulator frames of one seed at the network input size (runs in a worker)."""
    n, seed, size, frames_per_world, textures, views, world = job
    images = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH, 3), dtype=np.uint8)
    labels = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH), dtype=np.uint8)
    count = 0
    config = dataset_config(frames_per_world, textures, views)
    for i, frame in enumerate(_frames(world, n, seed, size, config)):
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
    ``world`` is ``sim`` (the raster simulator) or ``mujoco`` (the MuJoCo world: the same
    worlds' generator with hills, solid objects and a sun; ``textures`` does not apply).
    """

    def __init__(
        self,
        size: tuple[int, int] = (320, 240),
        frames_per_world: int = 48,
        workers: int = 1,
        executor: str = "local",
        textures: tuple[str, ...] = ("train",),
        views: str = "default",
        world: str = "sim",
    ) -> None:
        if world not in SIM_WORLDS:
            raise DatasetError(f"Unknown simulator '{world}'; use one of: {', '.join(SIM_WORLDS)}.")
        self.world = world
        self.size = (int(size[0]), int(size[1]))
        self.frames_per_world = frames_per_world
        self.workers = workers
        self.executor = executor
        self.textures = tuple(textures)
        self.views = views
        dataset_config(frames_per_world, self.textures, views)

    def frames(self, n: int, seed: int, progress: Callable[[int], None] | None = None) -> FrameSet:
        from adverbnav.sim.classes import CLASSES, GROUPS, LANDMARKS, TERRAIN_MATERIALS

        look = (self.textures, self.views, self.world)
        if self.workers == 1:
            jobs = [(n, seed, self.size, self.frames_per_world, *look)]
        else:
            per_shard = SHARD_WORLDS * self.frames_per_world
            jobs = [
                (
                    min(per_shard, n - s),
                    _shard_seed(seed, k),
                    self.size,
                    self.frames_per_world,
                    *look,
                )
                for k, s in enumerate(range(0, n, per_shard))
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
    random choice of ``n`` of its images (all of them, in a seeded order, when it has fewer;
    with ``repeat``, seeded passes over them until there are ``n``).

    Class names are read through ``training.ontology``: a data set's ``asphalt`` is our
    ``asphalt road`` (and named by its synonyms), its ``void`` is not scored, and the groups
    of its ``eval-seg`` class map (RUGD's ``road``) are groups the label sets may name."""

    def __init__(self, spec: str, repeat: bool = False) -> None:
        from adverbnav.eval.classmap import default_class_map
        from adverbnav.eval.datasets import open_dataset

        self.spec = spec
        self.repeat = repeat
        self.dataset = open_dataset(spec)
        self.class_map = default_class_map(self.dataset.kind)

    def frames(self, n: int, seed: int, progress: Callable[[int], None] | None = None) -> FrameSet:
        samples = list(self.dataset)
        if not samples:
            raise DatasetError(f"The data set '{self.spec}' holds no labelled images.")
        if max(self.dataset.classes, default=0) > 255:
            raise DatasetError(
                f"The data set '{self.spec}' has class ids above 255; training needs fewer classes."
            )
        rng = np.random.default_rng(seed)
        passes = -(-n // len(samples)) if self.repeat else 1
        order = np.concatenate([rng.permutation(len(samples)) for _ in range(passes)])[:n]
        images = np.empty((len(order), INPUT_HEIGHT, INPUT_WIDTH, 3), dtype=np.uint8)
        labels = np.empty((len(order), INPUT_HEIGHT, INPUT_WIDTH), dtype=np.uint8)
        for i, index in enumerate(order):
            image, label = samples[int(index)].load()
            images[i], labels[i] = _shrink(image, label.astype(np.uint8))
            if progress is not None:
                progress(i + 1)
        from adverbnav.training.ontology import natural_classes

        groups = {g: list(members) for g, members in self.dataset.groups.items()}
        groups.update({g: list(m) for g, m in self.class_map.groups.items()})
        classes, groups = natural_classes(dict(self.dataset.classes), groups, self.class_map.ignore)
        return FrameSet(images, labels, classes, groups)


def open_source(spec: str = "sim", repeat: bool = False, **sim: Any) -> FrameSource:
    """The frame source ``spec`` names (see the module doc; counts are ``data_parts``'
    business); ``sim`` holds :class:`SimFrames`' keyword arguments (``size`` ... ``views``)
    for the simulators, ``repeat`` applies to data sets."""
    if spec in SIM_WORLDS:
        return SimFrames(**sim, world=spec)
    if spec.split(":", 1)[0] in SIM_WORLDS:
        kind = spec.split(":", 1)[0]
        raise DatasetError(f"Give '{spec}' to data_parts, which reads the count of {kind}:N.")
    return DatasetFrames(spec, repeat)


def data_parts(specs: str | tuple[str, ...], n_images: int) -> list[tuple[str, int | None]]:
    """(source spec, frame count) per ``--data`` entry: ``sim`` (or ``mujoco``) is ``n_images``
    frames, ``sim:N`` (``mujoco:N``) N frames, ``KIND:DIR`` every image of the data set (None), ``KIND:DIR@N`` N of
    its images (drawn again when it has fewer), so the entries set the shares of the mix."""
    parts: list[tuple[str, int | None]] = []
    for spec in (specs,) if isinstance(specs, str) else specs:
        spec = spec.strip()
        kind, colon, count = spec.partition(":")
        if spec in SIM_WORLDS:
            parts.append((spec, n_images))
        elif colon and kind in SIM_WORLDS:
            if not count.isdigit() or int(count) < 1:
                raise DatasetError(
                    f"'{spec}' needs a positive number of frames, e.g. {kind}:20000."
                )
            parts.append((kind, int(count)))
        else:
            base, at, count = spec.rpartition("@")
            if at and count.isdigit() and int(count) >= 1:
                parts.append((base, int(count)))
            else:
                parts.append((spec, None))
    if not parts:
        raise DatasetError("--data names no frame source; give e.g. --data sim:8000.")
    return parts
