"""What the MuJoCo world takes and gives beyond the raster ``Sim``: its settings, IMU samples,
the observation that carries them, and a truth whose labels are rendered on first read."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from adverbnav.control.vehicle import NX
from adverbnav.sim.env import Observation, Truth
from adverbnav.sim.mujoco.car import CarConfig
from adverbnav.sim.mujoco.scene import RenderSettings

__all__ = ["ImuSample", "MujocoConfig", "MujocoObservation", "MujocoTruth", "PlantPose"]


@dataclass(frozen=True)
class MujocoConfig:
    """Settings of the MuJoCo world that the raster one does not have."""

    car: CarConfig = CarConfig()
    render: RenderSettings = RenderSettings()
    timestep_s: float = 0.002
    """Physics step (s); five of them make one 10 ms substep of the driver and sensors."""
    imu_rate_hz: float = 50.0
    imu_attitude_std_rad: float = 0.005
    """Noise of the IMU's roll and pitch (rad)."""
    imu_gyro_std: float = 0.01
    """Noise of the yaw rate (rad/s)."""
    imu_accel_std: float = 0.05
    """Noise of the accelerations (m/s^2)."""
    skid_slip_m_s: float = 0.25
    """Side slip speed of the rear axle above which the car counts as skidding (m/s)."""


@dataclass(frozen=True)
class ImuSample:
    """One IMU reading: attitude from the filter on board, rates and specific forces."""

    t: float
    roll: float
    """Rotation about the forward axis (rad, right side down positive)."""
    pitch: float
    """Rotation about the left axis (rad, nose down positive)."""
    yaw_rate: float
    """Turn rate about the body's up axis (rad/s)."""
    accel: tuple[float, float, float]
    """Specific force along the body's forward, left and up axes (m/s^2; 9.81 up at rest)."""


@dataclass
class MujocoObservation(Observation):
    imu: list[ImuSample] = field(default_factory=list)
    """IMU samples since the last step, oldest first."""


class MujocoTruth(Truth):
    """``Truth`` whose labels are rendered on first read, plus the attitude of the car."""

    def __init__(self, *args, roll: float = 0.0, pitch: float = 0.0, z: float = 0.0, render=None):
        self._render = render
        self._labels = None
        super().__init__(*args)
        self.roll, self.pitch, self.z = roll, pitch, z

    @property
    def labels(self) -> np.ndarray | None:
        if self._labels is None and self._render is not None:
            self._labels = self._render()
            self._render = None
        return self._labels

    @labels.setter
    def labels(self, value: np.ndarray | None) -> None:
        self._labels = value


class PlantPose:
    """What the inherited checks read of a plant: the state and the time."""

    def __init__(self) -> None:
        self.x = np.zeros(NX)
        self.k = 0
        self.substep_s = 0.01

    @property
    def t(self) -> float:
        return self.k * self.substep_s
