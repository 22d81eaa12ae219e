"""A wheeled 1/10 RC car in MuJoCo: chassis, sprung wheels, steering joints, drive and brakes.

The car's body frame has its origin on the ground under the rear axle (x forward, y left,
z up), as the navigator's vehicle frame. Each wheel hangs on a vertical slide joint with a
spring and a damper (the suspension); the front wheels turn on steering hinges driven by
position servos (Ackermann angles); all four wheels spin freely on hinges. The driver turns
the controller's [accel, steer_rate] into what a real car has: a steering servo target and
wheel torques (drive on the rear wheels, brakes on all four). Nothing here knows the ground:
traction, slip and sliding come from the contacts, whose friction is set per wheel from the
material under it.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from adverbnav.control.vehicle import VehicleParams
from adverbnav.geometry.camera import CameraConfig

__all__ = ["WHEELS", "CarConfig", "Driver", "actuators_xml", "car_xml", "fovy"]

WHEELS = ("fl", "fr", "rl", "rr")
_FREE_DAMPING = 1e-4
"""Damping of a wheel's spin joint with the brake off (N m s / rad)."""


@dataclass(frozen=True)
class CarConfig:
    """Mass, wheels, suspension and drivetrain of the MuJoCo car."""

    mass_kg: float = 2.6
    """Chassis mass (m); wheels add 4 x ``wheel_mass_kg``."""
    wheel_radius_m: float = 0.055
    wheel_width_m: float = 0.045
    wheel_mass_kg: float = 0.12
    track_m: float = 0.25
    """Distance between the left and right wheel centres (m)."""
    spring_n_per_m: float = 900.0
    """Suspension stiffness per wheel (N/m)."""
    damper_n_s_per_m: float = 30.0
    """Suspension damping per wheel (N s/m)."""
    travel_m: float = 0.025
    """Suspension travel each way from the rest position (m)."""
    steer_kp: float = 8.0
    """Steering servo gain (N m / rad)."""
    brake_gain: float = 0.5
    """Largest brake damping per wheel, used to hold the car still (N m s / rad)."""
    rolling_torque_scale: float = 1.0
    """Scale of the per-material rolling resistance applied at the wheels."""
    delay_s: float = 0.04
    """Transport delay of the commands (s), as in the raster plant."""


def car_xml(
    params: VehicleParams,
    cfg: CarConfig,
    camera: CameraConfig,
    pose: tuple[float, float, float, float],
) -> str:
    """MJCF of the car at (x, y, z, yaw), with its front camera ``front``."""
    x, y, z, yaw = pose
    r, w = cfg.wheel_radius_m, cfg.wheel_width_m
    L, half_t = params.wheelbase, cfg.track_m / 2
    sag = (cfg.mass_kg * 9.81 / 4) / cfg.spring_n_per_m
    p = math.radians(camera.pitch_deg)
    cam_pos = (camera.forward_m, camera.lateral_m, camera.height_m)
    q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
    wheels = []
    for name in WHEELS:
        wx = L if name[0] == "f" else 0.0
        wy = half_t if name[1] == "l" else -half_t
        spin = (
            f'<body name="wheel_{name}"><joint name="spin_{name}" type="hinge" axis="0 1 0" damping="{_FREE_DAMPING}"/>'
            f'<geom name="tyre_{name}" type="ellipsoid" size="{r} {w / 2} {r}" '
            f'mass="{cfg.wheel_mass_kg}" friction="0.9 0.01 0.001" condim="3" contype="2" conaffinity="1" rgba="0.08 0.08 0.08 1"/>'
            f'<geom name="hub_{name}" type="cylinder" size="{0.5 * r} {w / 2 + 0.002}" quat="0.70711 0.70711 0 0" '
            f'contype="0" conaffinity="0" mass="0.001" rgba="0.7 0.7 0.7 1"/></body>'
        )
        if name[0] == "f":
            spin = (
                f'<body name="knuckle_{name}"><joint name="steer_{name}" type="hinge" axis="0 0 1" '
                f'range="-{params.max_steer + 0.1} {params.max_steer + 0.1}" damping="0.05" armature="0.001"/>'
                f'<geom type="sphere" size="0.01" mass="0.02" contype="0" conaffinity="0" rgba="0.5 0.5 0.5 1"/>'
                f"{spin}</body>"
            )
        wheels.append(
            f'<body name="hub_{name}" pos="{wx} {wy} {r - sag:.5f}">'
            f'<joint name="susp_{name}" type="slide" axis="0 0 1" stiffness="{cfg.spring_n_per_m}" '
            f'damping="{cfg.damper_n_s_per_m}" range="{-cfg.travel_m} {cfg.travel_m}" limited="true"/>'
            f'<geom type="sphere" size="0.01" mass="0.03" contype="0" conaffinity="0" rgba="0.5 0.5 0.5 1"/>'
            f"{spin}</body>"
        )
    cam_z = cam_pos[2]
    body = (
        f'<body name="car" pos="{x:.4f} {y:.4f} {z:.4f}" quat="{q[0]:.6f} 0 0 {q[3]:.6f}">'
        '<freejoint name="car"/>'
        f'<geom name="chassis" type="box" size="{0.42 * params.length} {params.width / 2 - 0.03} 0.03" '
        f'pos="{L / 2} 0 {r + 0.045}" mass="{cfg.mass_kg}" contype="2" conaffinity="1" rgba="0.45 0.08 0.08 1"/>'
        f'<geom name="shell" type="box" size="{0.2 * params.length} {params.width / 2 - 0.05} 0.025" '
        f'pos="{0.2 * L} 0 {r + 0.095}" mass="0.01" contype="0" conaffinity="0" rgba="0.45 0.08 0.08 1"/>'
        f'<site name="imu" pos="{L / 2} 0 {r + 0.05}"/>'
        f'<camera name="front" pos="{cam_pos[0]} {cam_pos[1]} {cam_z:.4f}" '
        f'xyaxes="0 -1 0 {math.sin(p):.6f} 0 {math.cos(p):.6f}" fovy="{fovy(camera):.5f}"/>'
        + "".join(wheels)
        + "</body>"
    )
    return body


def fovy(camera: CameraConfig) -> float:
    """Vertical field of view (deg) of ``camera``, as MuJoCo's ``fovy`` takes it."""
    f = (camera.width / 2) / math.tan(math.radians(camera.hfov_deg) / 2)
    return math.degrees(2 * math.atan((camera.height / 2) / f))


def actuators_xml(params: VehicleParams, cfg: CarConfig) -> str:
    """Steering servos on the front hinges and torque motors on all four wheels."""
    out = [
        f'<position name="steer_{n}" joint="steer_{n}" kp="{cfg.steer_kp}" forcerange="-3 3" ctrlrange="-0.6 0.6"/>'
        for n in ("fl", "fr")
    ]
    out += [f'<motor name="torque_{n}" joint="spin_{n}" ctrlrange="-5 5"/>' for n in WHEELS]
    return "<actuator>" + "".join(out) + "</actuator>"


class Driver:
    """Turns [accel, steer_rate] into servo targets and wheel torques, with the command delay."""

    def __init__(self, params: VehicleParams, cfg: CarConfig, substep_s: float) -> None:
        self.params = params
        self.cfg = cfg
        self.dt = substep_s
        n = max(0, int(round(cfg.delay_s / substep_s)))
        self._queue: deque[np.ndarray] = deque([np.zeros(2)] * n)
        self.steer = 0.0
        """Commanded steering angle (rad), the integral of the steering rate."""
        self.total_mass = cfg.mass_kg + 4 * cfg.wheel_mass_kg + 4 * 0.03 + 2 * 0.02

    def reset(self) -> None:
        self._queue = deque([np.zeros(2)] * len(self._queue))
        self.steer = 0.0

    def controls(
        self, command: np.ndarray, v: float, spin: np.ndarray, rolling: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Actuator controls [steer_fl, steer_fr, torque x 4] and wheel damping (x 4) for one substep.

        ``v``: forward speed (m/s); ``spin``: wheel angular speeds (rad/s); ``rolling``: rolling
        resistance of the ground under each wheel (m/s^2 of deceleration). Brakes act as wheel
        damping, which MuJoCo integrates implicitly, so holding still does not chatter.
        """
        p, cfg = self.params, self.cfg
        self._queue.append(np.asarray(command, float))
        a, rate = self._queue.popleft()
        rate = float(np.clip(rate, -p.max_steer_rate, p.max_steer_rate))
        self.steer = float(np.clip(self.steer + rate * self.dt, -p.max_steer, p.max_steer))
        a = float(np.clip(a, -p.max_brake, p.max_accel))
        left, right = _ackermann(self.steer, p.wheelbase, cfg.track_m)
        r = cfg.wheel_radius_m
        tq = np.zeros(4)
        damping = np.full(4, _FREE_DAMPING)
        if a >= 0.0 and v < p.max_speed:
            tq[2:] = self.total_mass * a * r / 2
        if a < 0.0:
            brake = self.total_mass * -a * r / 4
            damping[:] = np.minimum(cfg.brake_gain, brake / np.maximum(np.abs(spin), 1e-3))
        if v < 0.05 and a <= 0.0:
            damping[:] = cfg.brake_gain
        roll = self.cfg.rolling_torque_scale * self.total_mass / 4 * rolling * r
        tq -= np.tanh(spin / 2.0) * roll
        return np.concatenate([[left, right], tq]), damping


def _ackermann(steer: float, wheelbase: float, track: float) -> tuple[float, float]:
    """Left and right front wheel angles for a bicycle steering angle (rad)."""
    if abs(steer) < 1e-6:
        return steer, steer
    R = wheelbase / math.tan(steer)
    left = math.atan(wheelbase / (R - track / 2))
    right = math.atan(wheelbase / (R + track / 2))
    return left, right
