"""The simulator: procedural off-road worlds, a front camera with ground truth, and the plant.

    scenario (YAML) --> World (terrain tiles, roads, objects) --> Renderer (image + labels)
                                       |
    action [accel, steer_rate] --> Plant (bicycle model + traction, skid, delay, noise)
                                       |
                         Sim.step -> Observation (image, measurements) + events

The navigator never imports this package; it sees only what
``adverbnav.messages.Observation`` holds.
"""

from adverbnav.lazy import lazy_attributes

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


__getattr__ = lazy_attributes(__name__, _EXPORTS)
"""The heavy parts (OpenCV, scikit-image) load only when used, so the CLI starts fast."""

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
