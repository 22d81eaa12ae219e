"""A second, independent world on the MuJoCo physics engine, behind the same ``Sim`` API.

    scenario (YAML) --> World (materials, roads, objects) + elevation
        --> scene.py: heightfield + ground texture (terrain.py), solid objects (bodies.py),
            a wheeled car with steering joints, suspension and torques (car.py)
        --> env.py: MujocoSim.step -> Observation (image, GNSS / wheel odometry / IMU) + events
        --> labels.py: segmentation + depth renders -> per-pixel class labels

Rendering runs offscreen through EGL (``MUJOCO_GL=egl``, set here before MuJoCo is imported
unless the caller chose another backend).
"""

import importlib
import os
from typing import Any

from adverbnav.errors import AdverbnavError
from adverbnav.lazy import lazy_attributes

_EXPORTS = {
    "ImuSample": "adverbnav.sim.mujoco.types",
    "MujocoConfig": "adverbnav.sim.mujoco.types",
    "MujocoSim": "adverbnav.sim.mujoco.env",
    "RenderSettings": "adverbnav.sim.mujoco.scene",
}


class RendererUnavailable(AdverbnavError):
    """No offscreen OpenGL backend (EGL or OSMesa) could start for MuJoCo."""


def load_mujoco() -> Any:
    """The ``mujoco`` module, with the EGL backend chosen unless ``MUJOCO_GL`` says otherwise."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    if os.environ["MUJOCO_GL"] == "osmesa":
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    elif os.environ["MUJOCO_GL"] == "egl":
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    return importlib.import_module("mujoco")


__getattr__ = lazy_attributes(__name__, _EXPORTS)


__all__ = [
    "ImuSample",
    "MujocoConfig",
    "MujocoSim",
    "RenderSettings",
    "RendererUnavailable",
    "load_mujoco",
]
