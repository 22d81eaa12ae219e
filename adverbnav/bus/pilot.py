"""The navigator fed by ROS 2 messages: one core for ``drive`` (live) and ``replay`` (a bag).

``Pilot`` keeps the sensor samples that arrive between frames, drops any that are stale or
out of order (``FreshnessGate``), and on each camera frame steps the navigator with the
samples stamped up to the frame, returning the command as ROS 2 messages plus everything
worth publishing and recording. The first step waits until a position and a heading are
known (a robot cannot start from nowhere); a frame whose newest odometry is older than
``max_age_s`` is not acted on (``held``), its command is zero, and it is not taken as seen
(a lock-step robot sends it again). The camera model comes from ``CameraInfo`` and the
mount (height, pitch, offsets) from the settings.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.outputs import occupancy, overlay
from adverbnav.bus.safety import FreshnessGate
from adverbnav.bus.types import stamp_seconds
from adverbnav.control.vehicle import VehicleParams
from adverbnav.geometry.camera import Camera, CameraConfig
from adverbnav.messages import Measurement, Status
from adverbnav.navigator import Navigator, NavigatorSettings, NavStep
from adverbnav.plan import Plan

__all__ = ["Pilot", "PilotSettings", "PilotStep", "command_twist", "zero_ackermann", "zero_twist"]

MEASUREMENT_TYPES = ("sensor_msgs/msg/NavSatFix", "sensor_msgs/msg/Imu", "nav_msgs/msg/Odometry")
CAMERA_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")


@dataclass(frozen=True)
class PilotSettings:
    """How ROS 2 messages become navigator inputs and commands."""

    mount: CameraConfig = field(default_factory=CameraConfig)
    """Camera mounting (height_m, pitch_deg, roll/yaw, forward/lateral offsets); its
    intrinsics are replaced by those of ``CameraInfo``."""
    datum: convert.Datum | None = None
    """GNSS point of the local frame's origin; None takes the first fix."""
    odom_pose: bool = False
    """Take position and heading from ``Odometry`` too (a robot without GNSS)."""
    max_age_s: float = 0.5
    """A sample this much older than the newest one seen is stale and dropped (s)."""
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    """The car (wheelbase for cmd_vel's yaw rate, limits)."""
    navigator: NavigatorSettings = field(default_factory=NavigatorSettings)


@dataclass
class PilotStep:
    """One frame's outcome."""

    t: float
    step: NavStep
    twist: Any
    """``geometry_msgs/Twist`` commanded (zero once stopped or failed)."""
    image: np.ndarray
    """The camera frame, RGB."""
    navigator_ms: float


class Pilot:
    """Turns camera frames and sensor messages into commands (see the module docstring)."""

    def __init__(
        self,
        segmenter: Any,
        settings: PilotSettings | None = None,
        make_navigator: Callable[..., Navigator] = Navigator,
    ) -> None:
        self.settings = settings or PilotSettings()
        self.segmenter = segmenter
        self.gate = FreshnessGate(self.settings.max_age_s)
        self.navigator: Navigator | None = None
        self.camera: Camera | None = None
        self.plan: Plan | None = None
        self._make = make_navigator
        self._pending: list[Measurement] = []
        self._have_position = self._have_heading = False
        self.datum = self.settings.datum
        self.dropped: dict[str, int] = {}
        """Messages that could not be read, per stream (the gate counts stale ones)."""
        self._lock = threading.Lock()
        self.held: str | None = None
        """Why the last frame was not acted on although fresh (then the command is zero)."""
        self.last_state: np.ndarray | None = None
        """The estimate of the last step (a new plan starts from it)."""

    # -- inputs
    def camera_info(self, msg: Any) -> None:
        """Take the camera model (first CameraInfo; a changed one rebuilds the navigator)."""
        config = convert.camera_config_from_info(msg, self.settings.mount)
        if self.camera is not None and self.camera.config == config:
            return
        self.camera = Camera(config)
        if self.plan is not None:
            self._build()

    def set_plan(self, plan: Plan) -> None:
        """Follow ``plan`` from its first leg (keeps the current estimate)."""
        self.plan = plan
        if self.navigator is None:
            if self.camera is not None:
                self._build()
            return
        self.navigator.plan = plan
        self.navigator.reset(initial_state=self.last_state)

    def _build(self) -> None:
        nav = self._make(self.plan, self.camera, self.segmenter, self.settings.navigator,
                         vehicle=_vehicle(self.settings.vehicle))  # fmt: skip
        self.navigator = nav

    @property
    def ready(self) -> bool:
        return self.navigator is not None

    @property
    def has_position(self) -> bool:
        """Whether a position (GNSS, or odometry's pose with ``odom_pose``) has come."""
        return self._have_position

    @property
    def has_heading(self) -> bool:
        """Whether a heading (IMU, or odometry's pose with ``odom_pose``) has come."""
        return self._have_heading

    def measurement(self, msg: Any, stream: str) -> bool:
        """Queue one sensor message; False when it was dropped (stale, out of order, bad).
        Safe to call from a listener thread while ``frame`` steps."""
        with self._lock:
            return self._measurement(msg, stream)

    def _measurement(self, msg: Any, stream: str) -> bool:
        try:
            t = stamp_seconds(msg.header.stamp)
            if not self.gate.accept(stream, t):
                return False
            if msg.__msgtype__ == "sensor_msgs/msg/NavSatFix" and self.datum is None:
                self.datum = convert.Datum(msg.latitude, msg.longitude)
            m = convert.measurement_from_msg(
                msg, self.datum or convert.Datum(), self.settings.odom_pose
            )
        except ValueError:
            self.dropped[stream] = self.dropped.get(stream, 0) + 1
            return False
        self._have_position |= m.x is not None
        self._have_heading |= m.yaw is not None
        self._pending.append(m)
        return True

    def frame(self, msg: Any) -> PilotStep | None:
        """Step on one camera frame; None when it was dropped or the pilot cannot step yet."""
        t = stamp_seconds(msg.header.stamp)
        with self._lock:
            if not self.ready or not (self._have_position and self._have_heading):
                return None
            if self.gate.admits("camera", t):
                self.held = None
                if self.gate.last("odom") < t - self.settings.max_age_s:
                    # Not acted on (the caller commands zero) and not taken either: a
                    # lock-step robot sends this frame again, to be stepped once odometry came.
                    self.held = "odometry silent"
                    return None
            if not self.gate.accept("camera", t):
                return None
            now = sorted((m for m in self._pending if m.t <= t + 1e-9), key=lambda m: m.t)
            self._pending = [m for m in self._pending if m.t > t + 1e-9]
        try:
            image = convert.image_from_msg(msg)
        except ValueError:
            self.dropped["camera"] = self.dropped.get("camera", 0) + 1
            return None
        if image.shape[:2] != (self.camera.height, self.camera.width):
            self.dropped["camera"] = self.dropped.get("camera", 0) + 1
            return None
        started = time.perf_counter()
        step = self.navigator.step(image, now, t)
        nav_ms = (time.perf_counter() - started) * 1e3
        self.last_state = step.state
        twist = command_twist(step, self.settings.navigator.dt, self.settings.vehicle)
        return PilotStep(t, step, twist, image, nav_ms)

    # -- outputs
    def ackermann(self, out: PilotStep) -> Any:
        """The step's command as ``AckermannDriveStamped``; the stop command when its Twist is
        zero (stopped, failed, held)."""
        if not (out.twist.linear.x or out.twist.angular.z):
            return zero_ackermann(out.t, self.settings.vehicle, out.step.state)
        return convert.ackermann_from_command(
            out.step.u, out.step.state, self.settings.navigator.dt, self.settings.vehicle, out.t
        )

    def grid(self, out: PilotStep) -> Any:
        nav = self.navigator
        cells = occupancy(nav.grid, out.step, len(nav.leg.terrain) or 1)
        s = self.settings.navigator
        return convert.occupancy_grid(
            cells, s.goal.resolution_m, (s.goal.x_m[0], s.goal.y_m[0]), out.t
        )

    def overlay(self, out: PilotStep) -> Any:
        return convert.image_msg(overlay(out.image, out.step.class_map, out.step.queries), out.t)

    def estimate(self, out: PilotStep) -> Any:
        """The estimated pose and speed as ``nav_msgs/Odometry`` in ``world``."""
        x, y, yaw, v = (float(a) for a in out.step.state[:4])
        msg = convert.odometry(v, out.t, 0.0, pose=(x, y, yaw))
        msg.header.frame_id = "world"
        return msg

    def status(self, out: PilotStep) -> dict[str, Any]:
        step = out.step
        return {
            "t": round(out.t, 4), "leg": step.leg, "status": str(step.status), "failure": step.failure,
            "speed_cap": round(step.speed_cap, 4), "state": np.round(step.state, 4).tolist(),
            "theta": round(step.theta, 4), "u": np.round(step.u, 5).tolist(),
            "cmd_speed": round(out.twist.linear.x, 5), "cmd_yaw_rate": round(out.twist.angular.z, 5),
            "navigator_ms": round(out.navigator_ms, 2),
        }  # fmt: skip


def command_twist(step: NavStep, dt: float, params: VehicleParams) -> Any:
    """``cmd_vel`` for a navigator step: zero once stopped or failed, and while held by voice."""
    if step.status in (Status.STOPPED, Status.FAILED, Status.HELD):
        return zero_twist()
    return convert.twist_from_command(step.u, step.state, dt, params)


def zero_twist() -> Any:
    """The stop command."""
    from adverbnav.bus.types import message

    zero = message("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=0.0)
    return message("geometry_msgs/msg/Twist", linear=zero, angular=zero)


def zero_ackermann(t: float, params: VehicleParams, state: np.ndarray | None = None) -> Any:
    """The stop command as ``AckermannDriveStamped``: speed 0 reached at full braking
    (``acceleration`` is -max_brake, what a rate-following consumer like ``sim serve`` applies),
    the steering held where the estimate has it."""
    steer = 0.0 if state is None else float(state[4])
    return convert.ackermann_stop(t, params.max_brake, steer)


def _vehicle(params: VehicleParams) -> Any:
    from adverbnav.control.vehicle import Vehicle

    return Vehicle(params)
