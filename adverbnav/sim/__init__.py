"""The simulator: procedural off-road worlds, a front camera with ground truth, and the plant.

    scenario (YAML) --> World (terrain tiles, roads, objects) --> Renderer (image + labels)
                                       |
    action [accel, steer_rate] --> Plant (bicycle model + traction, skid, delay, noise)
                                       |
                         Sim.step -> Observation (image, measurements) + events

The navigator never imports this package; it sees only what
``adverbnav.messages.Observation`` holds.
"""

import importlib
from typing import Any

_EXPORTS = {
    "CLASSES": "adverbnav.sim.classes",
    "GROUPS": "adverbnav.sim.classes",
    "Event": "adverbnav.sim.env",
    "Sim": "adverbnav.sim.env",
    "SimConfig": "adverbnav.sim.env",
    "Truth": "adverbnav.sim.env",
    "Scenario": "adverbnav.sim.world",
    "World": "adverbnav.sim.world",
    "list_scenarios": "adverbnav.sim.world",
    "load_scenario": "adverbnav.sim.world",
}


def __getattr__(name: str) -> Any:
    """Import the heavy parts (OpenCV, scikit-image) only when they are used, so the CLI
    that registers `adverbnav sim ...` starts fast."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'adverbnav.sim' has no attribute '{name}'")
    return getattr(importlib.import_module(module), name)


__all__ = [
    "CLASSES",
    "GROUPS",
    "Event",
    "Scenario",
    "Sim",
    "SimConfig",
    "Truth",
    "World",
    "list_scenarios",
    "load_scenario",
]
