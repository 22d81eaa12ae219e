"""What crosses between the robot (or the simulator), the navigator and the world.

    robot / world --Observation(image, [Measurement], t)--> Navigator.step
    Navigator.step --NavStep(command: Command, status: Status, events: [NavEvent], ...)--> robot

These are plain data: no module that defines them imports the navigator, the controller or
the simulator, so a robot bus, the simulator and the navigator all speak the same types.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

__all__ = ["Command", "EventKind", "Measurement", "NavEvent", "NavStep", "Observation", "Status"]


@dataclass(frozen=True)
class Measurement:
    """One sample of what the robot senses (GNSS/odometry-like); a field is None when that
    sensor gave nothing at this time (sensors run at different rates)."""

    t: float
    """Time of the sample (s)."""
    x: float | None = None
    """Measured position east (m)."""
    y: float | None = None
    """Measured position north (m)."""
    yaw: float | None = None
    """Measured heading (rad, counter-clockwise from +x)."""
    speed: float | None = None
    """Measured forward speed (m/s)."""
    roll: float | None = None
    """IMU attitude against gravity: right side down positive (rad)."""
    pitch: float | None = None
    """IMU attitude against gravity: nose down positive (rad)."""


@dataclass
class Observation:
    """What the robot senses in one control period."""

    image: np.ndarray | None
    """Camera frame, RGB uint8 (H, W, 3); None when rendering is off."""
    measurements: list[Measurement]
    """Sensor samples since the last step, oldest first."""
    t: float
    """Time (s)."""


@dataclass(frozen=True)
class Command:
    """What the navigator asks of the car for one control period."""

    accel: float
    """Commanded acceleration (m/s^2; negative brakes)."""
    steer_rate: float
    """Commanded steering rate (rad/s, left positive)."""

    def array(self) -> np.ndarray:
        """``[accel, steer_rate]``, the action of the simulator and the MPC's input."""
        return np.array([self.accel, self.steer_rate], dtype=float)


class Status(StrEnum):
    """Where the navigator stands; ``FAILED`` comes with a reason (``NavStep.failure``)."""

    DRIVING = "driving"
    STOPPING = "stopping"
    STOPPED = "stopped"
    HELD = "held"
    """Braking or standing on a spoken stop, the plan kept; ``release`` drives on."""
    FAILED = "failed"


class EventKind(StrEnum):
    """What a :class:`NavEvent` reports."""

    LANDMARK = "landmark"
    LEG_SWITCH = "leg_switch"
    SKIP_AHEAD = "skip_ahead"
    FORK = "fork"
    STOP = "stop"
    STOPPED = "stopped"
    TERRAIN_LOST = "terrain_lost"
    TERRAIN_FOUND = "terrain_found"
    SOLVER_FAILURE = "solver_failure"
    ESTIMATOR_FAILURE = "estimator_failure"
    FAILURE = "failure"


@dataclass(frozen=True)
class NavEvent:
    """Something the navigator decided: a landmark seen, a leg switch, a stop, a failure."""

    t: float
    """Time of the step that decided it (s)."""
    kind: EventKind
    detail: str
    """One readable sentence or phrase."""
    leg: int
    """Index of the leg current when it happened."""
    distance_m: float | None = None
    """Ground distance of a sighted landmark (m)."""


@dataclass(frozen=True)
class NavStep:
    """What one navigator step produced: the command and everything worth logging."""

    command: Command
    leg: int
    """Index of the current leg."""
    speed_cap: float
    """Cap handed to the MPC (m/s)."""
    state: np.ndarray
    """Estimated state (x, y, yaw, v, steer)."""
    theta: float
    """Estimated traction."""
    goal_world: np.ndarray | None
    """Goal point in the world frame, None when stopping."""
    class_map: np.ndarray
    """Post-processed class map (index into ``queries``; -1 uncertain)."""
    queries: list[str]
    status: Status
    failure: str | None
    """Why the navigator failed (with ``Status.FAILED``), else None."""
    events: list[NavEvent]
    timings_ms: dict[str, float]

    @property
    def u(self) -> np.ndarray:
        """The command as ``[accel, steer_rate]``."""
        return self.command.array()
