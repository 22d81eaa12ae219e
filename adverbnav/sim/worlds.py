"""Pick the simulator by name: ``raster`` (the fast 2.5-D default) or ``mujoco`` (3-D physics).

Both give the same ``Sim`` API (reset, step, truth, events, camera, world, scenario), so the
loop and the navigator do not know which one they drive in.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from adverbnav.errors import ConfigError

__all__ = ["WORLDS", "check_world", "make_sim"]

WORLDS = ("raster", "mujoco")
"""Names accepted by ``--world``."""


def check_world(name: str) -> str:
    """``name`` if it is a known world, else a ConfigError naming the choices."""
    if name not in WORLDS:
        raise ConfigError(f"Unknown world '{name}'; use one of: {', '.join(WORLDS)}.")
    return name


def make_sim(world: str, scenario: str | Path | Any, seed: int = 0, config: Any = None) -> Any:
    """A simulator of kind ``world`` for ``scenario`` (a name, a YAML path or a Scenario)."""
    check_world(world)
    if world == "mujoco":
        from adverbnav.sim.mujoco import MujocoSim

        return MujocoSim(scenario, seed=seed, config=config)
    from adverbnav.sim.env import Sim

    return Sim(scenario, seed=seed, config=config)
