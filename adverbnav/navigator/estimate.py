"""The navigator's estimate of the car: its state and traction, and the ground it stands on.

Each step the measurements since the last frame are merged (the newest value of each field)
and given to the moving-horizon estimator. Where the MHE fails (or answers with a non-finite
state) the vehicle model carries the last estimate forward one step with the last command,
and the failure is reported, so a bad solve never stops the car by itself. The first
measurement with a position and heading starts the state (else the origin).

The IMU attitudes, where the measurements carry them, feed a low-passed estimate of the ground
plane, and the bird's-eye grid and the landmark sightings are re-aimed with the newest attitude
over it (the body pitches on its springs; the flat projection would take that for distance).
"""

from __future__ import annotations

import numpy as np

from adverbnav.control.mhe import Mhe
from adverbnav.control.vehicle import Vehicle
from adverbnav.geometry.attitude import AimedCamera, GroundPlane
from adverbnav.geometry.camera import BirdsEyeGrid, Camera
from adverbnav.messages import Measurement

__all__ = ["StateEstimate", "merge"]

THETA_RANGE = (0.2, 1.5)
"""The traction estimates the navigator accepts (the MHE's is clipped to this range)."""


class StateEstimate:
    """``update(measurements, u, t)`` -> the MHE's failure status, or None; then ``state``
    (x, y, yaw, speed, steering) and ``theta`` (traction) hold the estimate."""

    def __init__(self, vehicle: Vehicle, mhe: Mhe, dt: float, attitude: bool = True) -> None:
        self.vehicle = vehicle
        self.mhe = mhe
        self.dt = dt
        self.attitude = attitude
        self.reset()

    def reset(self, initial_state: np.ndarray | None = None) -> None:
        """Start again (from ``initial_state``, or from the first measurements)."""
        self.state = None if initial_state is None else np.asarray(initial_state, float).copy()
        self.theta = 1.0
        self._ground = GroundPlane("under")
        self.mhe.reset()

    def update(self, measurements: list[Measurement], u: np.ndarray, t: float) -> str | None:
        """Estimate the state at ``t`` from the measurements since the last step and the last
        command ``u``; the MHE's status where it failed (the model predicted instead)."""
        merged = merge(measurements, t)
        if self.state is None:
            if merged.x is None or merged.y is None or merged.yaw is None:
                self.state = np.zeros(5)
            else:
                self.state = np.array([merged.x, merged.y, merged.yaw, merged.speed or 0.0, 0.0])
        estimate = self.mhe.step(merged, u, self.dt)
        if estimate.ok and np.all(np.isfinite(estimate.state)):
            self.state = np.asarray(estimate.state, dtype=float)
            self.theta = float(np.clip(estimate.theta, *THETA_RANGE))
            return None
        self.state = self.vehicle.step(self.state, u, self.theta, self.dt)
        return estimate.status

    def aim(
        self, grid: BirdsEyeGrid, camera: Camera, measurements: list[Measurement]
    ) -> AimedCamera | None:
        """Feed the IMU attitudes to the ground-plane estimate, re-aim ``grid`` with the newest
        one and return ``camera`` aimed the same way, for the landmark sightings (None where
        the measurements carry no attitude, or ``attitude`` is off)."""
        if not self.attitude:
            return None
        yaw = float(self.state[2])
        latest = None
        for m in measurements:
            if m.roll is not None and m.pitch is not None:
                self._ground.update(m.t, m.roll, m.pitch, yaw)
                latest = m
        if latest is None:
            return None
        normal = self._ground.normal(yaw)
        grid.set_attitude(latest.roll, latest.pitch, normal)
        return AimedCamera(camera, latest.roll, latest.pitch, normal)


def merge(measurements: list[Measurement], t: float) -> Measurement:
    """The newest value of each field among the measurements since the last step."""
    fields = {"x": None, "y": None, "yaw": None, "speed": None}
    for m in measurements:
        for name in fields:
            value = getattr(m, name)
            if value is not None:
                fields[name] = value
    return Measurement(t=t, **fields)
