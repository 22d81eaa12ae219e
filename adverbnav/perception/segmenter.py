"""The Segmenter protocol and the registry that builds segmenters by name.

A segmenter takes an RGB image and free-text queries and returns per-pixel scores of shape
[Q, H, W] (float32) that sum to 1 over the queries. Backends register a factory under a name;
``create("clipseg:/path/to/dir")`` passes the text after the colon to the factory.

Segmenters that can use ground truth (the ``oracle``) also implement ``provide_truth``; the
evaluation harness and the navigator's debug mode call it before ``segment`` when present.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

from adverbnav.errors import ConfigError

__all__ = ["Segmenter", "TruthAware", "available", "create", "register"]


@runtime_checkable
class Segmenter(Protocol):
    """(image HxWx3 uint8 RGB, queries) -> float32 scores [Q, H, W] summing to 1 over Q."""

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
