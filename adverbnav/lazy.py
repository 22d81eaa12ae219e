"""Package attributes imported on first use, so that importing a package stays cheap.

A package lists where each public name lives and takes its module ``__getattr__`` from
:func:`lazy_attributes`; ``adverbnav sim ...`` then registers its commands without loading
OpenCV or MuJoCo.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_attributes"]


def lazy_attributes(package: str, homes: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package``: ``homes[name]`` is the module that defines
    ``name``, imported when the name is first read; any other name is an AttributeError."""

    def __getattr__(name: str) -> Any:
        module = homes.get(name)
        if module is None:
            raise AttributeError(f"module '{package}' has no attribute '{name}'")
        return getattr(importlib.import_module(module), name)

    return __getattr__
