"""The Segmenter protocol and the registry that builds segmenters by name.

A segmenter takes an RGB image and free-text queries and returns scores of shape [Q, h, w]
(float32) that sum to 1 over the queries, on a grid that covers the image: the image's own
pixels (h, w = H, W) or a coarser grid of whole cells (``lseg-mini``: its 80x60 output).
Consumers work on that grid where they can (pooling, the bird's-eye grid) and call
:func:`frame_scores` where they need one score per pixel (evaluation against labels). Backends register a factory under a name;
``create("clipseg:/path/to/dir")`` passes the text after the colon to the factory.

Segmenters that can use ground truth (the ``oracle``) also implement ``provide_truth``; the
evaluation harness and the navigator's debug mode call it before ``segment`` when present.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

from adverbnav.errors import ConfigError

__all__ = ["Segmenter", "TruthAware", "available", "create", "frame_scores", "register"]


@runtime_checkable
class Segmenter(Protocol):
    """(image HxWx3 uint8 RGB, queries) -> float32 scores [Q, h, w] summing to 1 over Q, on a
    grid that covers the image."""

    name: str

    def segment(self, image: np.ndarray, queries: list[str]) -> np.ndarray: ...

    def close(self) -> None: ...


@runtime_checkable
class TruthAware(Protocol):
    """A segmenter that is handed the true label image of the next frame (the oracle)."""

    def provide_truth(
        self, labels: np.ndarray, class_names: dict[int, str], groups: dict[str, list[str]]
    ) -> None: ...


Factory = Callable[[str | None], Segmenter]
_FACTORIES: dict[str, Factory] = {}
_BUILTIN_MODULES = (
    "adverbnav.perception.oracle",
    "adverbnav.perception.prior",
    "adverbnav.perception.lseg_mini",
    "adverbnav.perception.adapters",
)


def frame_scores(scores: np.ndarray, height: int, width: int) -> np.ndarray:
    """Scores [Q, h, w] at the image's pixels [Q, height, width] (bilinear; still summing to 1
    over the queries, a convex combination). Scores already at that size come back as they are."""
    import cv2

    scores = np.asarray(scores, dtype=np.float32)
    if scores.shape[1:] == (height, width):
        return scores
    planes = np.ascontiguousarray(scores.transpose(1, 2, 0))
    parts = []
    for i in range(0, planes.shape[2], 512):  # OpenCV resizes at most 512 channels at once
        out = cv2.resize(planes[:, :, i : i + 512], (width, height), interpolation=cv2.INTER_LINEAR)
        parts.append(out if out.ndim == 3 else out[:, :, None])
    return np.ascontiguousarray(np.concatenate(parts, axis=2).transpose(2, 0, 1))


def register(name: str, factory: Factory) -> None:
    """Register ``factory(argument_or_None)`` under ``name`` (the part of a spec before ':')."""
    _FACTORIES[name] = factory


def _load_builtins() -> None:
    import importlib

    for module in _BUILTIN_MODULES:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise


def available() -> list[str]:
    """Names of the registered segmenters."""
    _load_builtins()
    return sorted(_FACTORIES)


def create(spec: str) -> Segmenter:
    """Build a segmenter from ``NAME`` or ``NAME:ARGUMENT`` (e.g. ``clipseg:/models/clipseg``)."""
    name, _, argument = spec.partition(":")
    _load_builtins()
    factory = _FACTORIES.get(name.strip())
    if factory is None:
        raise ConfigError(f"Unknown segmenter '{spec}'; choose one of: {', '.join(available())}.")
    return factory(argument or None)
