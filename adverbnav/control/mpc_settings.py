"""Settings and results of the NMPC (``control/mpc.py``)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from adverbnav.errors import ConfigError

__all__ = [
    "MpcSettings",
    "MpcSolution",
    "MpcWeights",
    "StageData",
    "check_horizon",
    "check_positive",
    "check_solver",
]


def check_horizon(owner: str, horizon: object) -> None:
    """``owner.horizon`` must be an integer >= 2 (one sentence otherwise)."""
    if not isinstance(horizon, int) or horizon < 2:
        raise ConfigError(f"{owner}.horizon must be an integer >= 2, got {horizon!r}.")


def check_positive(owner: str, name: str, value: object) -> None:
    """``owner.name`` must be a finite number > 0 (one sentence otherwise)."""
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ConfigError(f"{owner}.{name} must be a positive number, got {value!r}.")


def check_solver(owner: str, solver: object) -> None:
    """``owner.solver`` must name a solver the controllers build: fatrop or ipopt."""
    if solver not in ("fatrop", "ipopt"):
        raise ConfigError(f"{owner}.solver must be 'fatrop' or 'ipopt', got {solver!r}.")


@dataclass(frozen=True)
class MpcWeights:
    """Cost weights (dimensionless multipliers of squared SI errors)."""

    cross_track: float = 10.0
    """Squared cross-track (and, toward a goal point, radial) position error (1/m^2)."""
    along_track: float = 0.5
    """Squared along-track error to the moving reference point on a path (1/m^2)."""
    heading: float = 2.0
    """Heading misalignment with the path tangent, |(cos yaw, sin yaw) - t|^2."""
    speed: float = 4.0
    """Squared error to the reference speed, which rises toward the cap (s^2/m^2)."""
    accel: float = 0.1
    """Squared commanded acceleration (s^4/m^2)."""
    steer: float = 0.1
    """Squared steering angle (1/rad^2)."""
    steer_rate: float = 0.5
    """Squared steering rate (s^2/rad^2)."""
    huber: float = 1.0
    """Position errors larger than this grow the cost linearly, not quadratically, which keeps
    far goals from swamping every other term (m)."""
    terminal: float = 5.0
    """Multiplier of the position and heading terms at the last stage."""
    slack_l1: float = 200.0
    """Linear penalty on lateral-acceleration excess (s^2/m)."""
    slack_l2: float = 10.0
    """Quadratic penalty on lateral-acceleration excess (s^4/m^2)."""

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"MpcWeights.{name} must be a number >= 0, got {value!r}.")
        if self.huber <= 0:
            raise ConfigError(f"MpcWeights.huber must be > 0 m, got {self.huber!r}.")


@dataclass(frozen=True)
class MpcSettings:
    """What the NMPC solves and how; validated once when the controller is built."""

    horizon: int = 25
    """Number of shooting stages N."""
    dt: float = 0.1
    """Stage length and control period (s)."""
    weights: MpcWeights = field(default_factory=MpcWeights)
    """Cost weights."""
    solver: Literal["fatrop", "ipopt"] = "fatrop"
    """First solver; with "fatrop", ipopt is the automatic fallback."""
    fallback: bool = True
    """Try ipopt when fatrop fails (only meaningful with solver="fatrop")."""
    jit: bool = True
    """Compile the first solver's NLP functions to C (-O2, cached) when a C compiler is
    present; the fallback, rarely needed, runs uncompiled (halves the first build)."""
    lateral_margin: float = 0.8
    """Share of the friction limit mu*traction*g the lateral acceleration may use (-)."""
    nominal_mu: float = 0.9
    """Tyre-ground friction coefficient on nominal ground (traction 1.0) (-)."""
    cap_margin: float = 0.05
    """Speed kept below the cap to absorb state-estimate error; the reference and the bounds
    use cap - margin (m/s)."""
    turn_speed: float = 0.5
    """Lowest reference speed while turning toward a direction far from the heading; the
    reference speed scales with (1 + cos(heading error)) / 2 above it (m/s)."""
    brake_share: float = 0.8
    """Share of the traction-scaled braking the per-stage speed bounds assume (-)."""
    accel_share: float = 0.5
    """Share of the traction-scaled acceleration the reference-speed ramp assumes (-)."""
    stop_decel_share: float = 0.4
    """Share of the traction-scaled braking used to slow down toward the end of a path (-)."""
    max_iter: int = 50
    """Iteration limit of the first solver."""
    fallback_max_iter: int = 200
    """Iteration limit of the fallback solver (ipopt)."""
    tolerance: float = 1e-3
    """Convergence tolerance of both solvers; in the benchmark 1e-3 left the inputs within
    about 0.01 m/s^2 of the peer's and needed 4.6 instead of 5.8 iterations a step (-)."""
    mu_init: float = 1e-3
    """Initial barrier parameter of fatrop when warm-started from the shifted solution (-)."""
    cold_mu_init: float = 0.1
    """Initial barrier parameter of fatrop for a cold start (first step, after a reset) (-)."""
    cache: str | None = None
    """Folder for compiled solvers; None uses $ADVERBNAV_CACHE or the user's cache folder."""

    def __post_init__(self) -> None:
        check_horizon("MpcSettings", self.horizon)
        checks = {
            "dt": self.dt,
            "lateral_margin": self.lateral_margin,
            "nominal_mu": self.nominal_mu,
            "brake_share": self.brake_share,
            "accel_share": self.accel_share,
            "stop_decel_share": self.stop_decel_share,
            "tolerance": self.tolerance,
            "turn_speed": self.turn_speed,
            "mu_init": self.mu_init,
            "cold_mu_init": self.cold_mu_init,
        }
        for name, value in checks.items():
            check_positive("MpcSettings", name, value)
        for name in ("brake_share", "accel_share", "stop_decel_share"):
            if getattr(self, name) > 1.0:
                raise ConfigError(
                    f"MpcSettings.{name} must lie in (0, 1], got {getattr(self, name)}."
                )
        if not (math.isfinite(self.cap_margin) and self.cap_margin >= 0):
            raise ConfigError(f"MpcSettings.cap_margin must be >= 0 m/s, got {self.cap_margin!r}.")
        check_solver("MpcSettings", self.solver)
        if self.max_iter < 1 or self.fallback_max_iter < 1:
            raise ConfigError("MpcSettings.max_iter and fallback_max_iter must be at least 1.")


@dataclass(frozen=True)
class MpcSolution:
    """One MPC step: the input to apply now and what the controller expects to happen."""

    u: np.ndarray
    """Input to apply now: (accel m/s^2, steer_rate rad/s)."""
    predicted: np.ndarray
    """Predicted states, shape (N+1, 5), starting at the given state."""
    status: str
    """Solver return status, or the reason for a safe stop."""
    solver: str
    """Which solver produced ``u``: "fatrop", "ipopt" or "safe_stop"."""
    solve_ms: float
    """Wall time of the whole step (ms)."""
    ok: bool
    """False when ``u`` is the safe stop."""


@dataclass(frozen=True)
class StageData:
    """References and bounds of one MPC problem, stage by stage (k = 0..N)."""

    state: np.ndarray
    """Initial state after clipping the steering angle into its limits."""
    traction: float
    """Traction used in the prediction (clipped to [0.1, 1.5])."""
    points: np.ndarray
    """Reference positions (N+1, 2) (m)."""
    tangents: np.ndarray
    """Unit path tangents at the reference positions (N+1, 2)."""
    speeds: np.ndarray
    """Reference speeds (N+1,) (m/s)."""
    along_weight: float
    """Weight of the along-track error (the cross-track weight toward a goal point)."""
    heading_weight: float
    """Weight of heading misalignment (0 toward a goal point)."""
    speed_bounds: np.ndarray
    """Upper speed bounds of stages 1..N (N,) (m/s)."""
    lateral_limit: float
    """Soft lateral-acceleration limit (m/s^2)."""
