"""The true vehicle: the shared bicycle model plus what a controller does not know.

The kinematics are ``adverbnav.control.vehicle.Vehicle`` (one model for MPC, MHE and plant).
On top of it the plant adds, per substep:

- actuator limits (acceleration, braking, steering angle and rate, top speed; no reverse)
  and a small transport delay on the commands;
- traction per material: the model's theta scales the commanded acceleration; rolling
  resistance slows the car on soft ground;
- skid: when the lateral acceleration v^2 |tan(steer)| / L exceeds mu g of the ground, the
  tyres hold only mu g, so the car turns on a wider circle and slides outward;
- sensors: noisy position (GNSS-like), heading and speed, each at its own rate.

Everything random comes from the generator handed in, so a seed fixes the run bit for bit.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from adverbnav.control.vehicle import NX, Vehicle
from adverbnav.messages import Measurement
from adverbnav.sim.classes import Material

__all__ = ["G", "Plant", "PlantConfig", "PlantStep"]

G = 9.81
"""Gravity (m/s^2)."""


@dataclass(frozen=True)
class PlantConfig:
    """Plant physics and sensor settings."""

    substep_s: float = 0.01
    """Integration step (s); ``Sim.step`` splits its dt into these."""
    delay_s: float = 0.04
    """Transport delay of the commands (s)."""
    slide_gain_s: float = 0.6
    """Outward slide speed per unit of excess lateral acceleration while skidding (s)."""
    slide_tau_s: float = 0.15
    """Time constant of the slide speed approaching its target (s)."""
    gnss_rate_hz: float = 10.0
    """Rate of position samples (Hz, 0 = off)."""
    gnss_std_m: float = 0.03
    """Position noise (m, per axis)."""
    heading_rate_hz: float = 50.0
    """Rate of heading samples (Hz, 0 = off)."""
    heading_std_rad: float = 0.01
    """Heading noise (rad)."""
    speed_rate_hz: float = 50.0
    """Rate of wheel-speed samples (Hz, 0 = off)."""
    speed_std: float = 0.02
    """Speed noise (m/s)."""


@dataclass(frozen=True)
class PlantStep:
    """What one substep did: the ground under the car and whether it skidded."""

    material: Material
    skidding: bool
    lateral_accel: float
    """Lateral acceleration the steering asked for (m/s^2)."""


class Plant:
    """State x = [px, py, yaw, v, steer] at the rear axle, advanced in fixed substeps."""

    def __init__(self, vehicle: Vehicle, config: PlantConfig, rng: np.random.Generator) -> None:
        self.vehicle = vehicle
        self.config = config
        self.rng = rng
        self.x = np.zeros(NX)
        self.slide = 0.0
        """Lateral slide speed (m/s, left positive in the body frame)."""
        self.k = 0
        self._queue: deque[tuple[int, np.ndarray]] = deque()
        self._u = np.zeros(2)
        cfg = config
        self._delay_k = int(round(cfg.delay_s / cfg.substep_s))

        def period(rate: float) -> int:
            return max(1, int(round(1.0 / (rate * cfg.substep_s)))) if rate > 0 else 0

        self._periods = (
            period(cfg.gnss_rate_hz),
            period(cfg.heading_rate_hz),
            period(cfg.speed_rate_hz),
        )

    @property
    def t(self) -> float:
        return self.k * self.config.substep_s

    def reset(self, x0: np.ndarray) -> None:
        self.x = np.asarray(x0, float).copy()
        self.slide = 0.0
        self.k = 0
        self._queue.clear()
        self._u = np.zeros(2)

    def command(self, action: np.ndarray) -> None:
        """Queue a command [accel, steer_rate]; it acts after the transport delay."""
        p = self.vehicle.params
        a = np.asarray(action, float).reshape(-1)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise ValueError(
                f"action must be two finite numbers [accel, steer_rate], got {action!r}"
            )
        u = np.array(
            [
                np.clip(a[0], -p.max_brake, p.max_accel),
                np.clip(a[1], -p.max_steer_rate, p.max_steer_rate),
            ]
        )
        self._queue.append((self.k + self._delay_k, u))

    def substep(self, ground: Material) -> PlantStep:
        """Advance one substep on ``ground``."""
        cfg, p = self.config, self.vehicle.params
        dt = cfg.substep_s
        while self._queue and self._queue[0][0] <= self.k:
            self._u = self._queue.popleft()[1]
        u = self._u
        x = self.x
        v, steer = x[3], x[4]
        kappa = math.tan(steer) / p.wheelbase
        a_lat = v * v * abs(kappa)
        limit = ground.mu * G
        skidding = a_lat > limit and v > 0.05
        x_eff = x.copy()
        if skidding:
            # The tyres hold only mu g: the car follows the widest curve they allow.
            k_eff = math.copysign(limit / (v * v), kappa)
            x_eff[4] = math.atan(k_eff * p.wheelbase)
            target = -math.copysign(cfg.slide_gain_s * (a_lat - limit), kappa)
        else:
            target = 0.0
        # Braking uses the ground's grip as accelerating does.
        nxt = self.vehicle.step(x_eff, u, ground.traction, dt)
        nxt[4] = float(np.clip(steer + u[1] * dt, -p.max_steer, p.max_steer))
        speed = nxt[3] - math.copysign(min(ground.rolling * dt, abs(nxt[3])), nxt[3])
        nxt[3] = float(np.clip(speed, 0.0, p.max_speed))
        if skidding:
            self.slide += (target - self.slide) * min(1.0, dt / cfg.slide_tau_s)
        else:
            decay = limit * dt
            self.slide = math.copysign(max(abs(self.slide) - decay, 0.0), self.slide)
        if self.slide != 0.0:
            nxt[0] += -math.sin(nxt[2]) * self.slide * dt
            nxt[1] += math.cos(nxt[2]) * self.slide * dt
        self.x = nxt
        self.k += 1
        return PlantStep(ground, skidding, a_lat)

    def sense(self) -> Measurement | None:
        """The measurement due at the current substep, or None."""
        gp, hp, sp = self._periods
        k = self.k
        gnss = gp and k % gp == 0
        head = hp and k % hp == 0
        spd = sp and k % sp == 0
        if not (gnss or head or spd):
            return None
        cfg, r, x = self.config, self.rng, self.x
        mx = my = myaw = ms = None
        if gnss:
            mx = float(x[0] + r.normal(0.0, cfg.gnss_std_m))
            my = float(x[1] + r.normal(0.0, cfg.gnss_std_m))
        if head:
            myaw = float(math.remainder(x[2] + r.normal(0.0, cfg.heading_std_rad), 2 * math.pi))
        if spd:
            ms = float(max(0.0, x[3] + r.normal(0.0, cfg.speed_std)))
        return Measurement(t=round(self.t, 9), x=mx, y=my, yaw=myaw, speed=ms)
