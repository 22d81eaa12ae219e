"""Settings and answer of the moving-horizon estimator (``control/mhe.py``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from adverbnav.control.mpc_settings import check_horizon, check_positive, check_solver
from adverbnav.errors import ConfigError

__all__ = ["Estimate", "MheSettings"]


@dataclass(frozen=True)
class MheSettings:
    """Window, noise model and gates of the estimator; validated once."""

    horizon: int = 20
    """Number of intervals M in the window (M+1 measurement times)."""
    sigma_position: float = 0.05
    """Standard deviation of a position measurement (m)."""
    sigma_yaw: float = 0.02
    """Standard deviation of a heading measurement (rad)."""
    sigma_speed: float = 0.05
    """Standard deviation of a speed measurement (m/s)."""
    process_position: float = 0.01
    """Process noise on position per interval (m)."""
    process_yaw: float = 0.01
    """Process noise on heading per interval (rad)."""
    process_speed: float = 0.02
    """Process noise on speed per interval (m/s)."""
    process_steer: float = 0.01
    """Process noise on the steering angle per interval (rad)."""
    theta_walk: float = 0.003
    """Random-walk standard deviation of traction per interval (-)."""
    excitation_accel: float = 0.5
    """RMS commanded acceleration over the window below which traction is held, not fitted
    (m/s^2)."""
    theta_hold: float = 1e-4
    """Arrival and random-walk standard deviation of traction while it is held (-)."""
    arrival_position: float = 0.05
    """Arrival-cost standard deviation of position (m)."""
    arrival_yaw: float = 0.02
    """Arrival-cost standard deviation of heading (rad)."""
    arrival_speed: float = 0.05
    """Arrival-cost standard deviation of speed (m/s)."""
    arrival_steer: float = 0.02
    """Arrival-cost standard deviation of the steering angle (rad)."""
    arrival_theta: float = 0.02
    """Arrival-cost standard deviation of traction once evidence has accumulated; it shrinks
    from initial_theta_sigma toward this over excited windows (-)."""
    initial_theta: float = 1.0
    """Traction assumed before any evidence (-)."""
    initial_theta_sigma: float = 0.3
    """Standard deviation of the initial traction guess (-)."""
    theta_bounds: tuple[float, float] = (0.2, 1.5)
    """Range the traction estimate is kept in (-)."""
    gate_position: float = 1.0
    """Largest accepted distance between measured and predicted position (m)."""
    gate_yaw: float = 0.6
    """Largest accepted heading innovation (rad)."""
    gate_speed: float = 1.5
    """Largest accepted speed innovation (m/s)."""
    reinit_after: int = 10
    """Restart at the measurement after this many gated position samples in a row."""
    solver: Literal["fatrop", "ipopt"] = "fatrop"
    """First solver; with "fatrop", ipopt is the automatic fallback."""
    jit: bool = True
    """Compile the first solver's NLP functions to C (-O2, cached) when a C compiler is
    present; the rarely needed fallback runs uncompiled."""
    max_iter: int = 30
    """Iteration limit of each solver."""
    tolerance: float = 1e-6
    """Convergence tolerance of the solvers (-)."""
    cache: str | None = None
    """Folder for compiled solvers; None uses the MPC's default cache folder."""

    def __post_init__(self) -> None:
        check_horizon("MheSettings", self.horizon)
        for name, value in self.__dict__.items():
            if name in (
                "horizon",
                "theta_bounds",
                "jit",
                "cache",
                "reinit_after",
                "max_iter",
                "solver",
            ):
                continue
            check_positive("MheSettings", name, value)
        low, high = self.theta_bounds
        if not 0 < low < self.initial_theta < high:
            raise ConfigError(
                "MheSettings.theta_bounds must satisfy 0 < low < initial_theta < high, "
                f"got {self.theta_bounds} with initial_theta {self.initial_theta}."
            )
        check_solver("MheSettings", self.solver)
        if self.reinit_after < 1 or self.max_iter < 1:
            raise ConfigError("MheSettings.reinit_after and max_iter must be at least 1.")


@dataclass(frozen=True)
class Estimate:
    """The estimator's answer after one measurement."""

    state: np.ndarray
    """Estimated state (x m, y m, yaw rad in [-pi, pi), v m/s, steer rad)."""
    theta: float
    """Estimated traction (-)."""
    status: str
    """Solver status plus any rejected or gated fields."""
    solve_ms: float
    """Wall time of the whole step (ms)."""
    ok: bool
    """False before the first position fix (then ``state`` is zeros, never NaN) or when the
    solve failed (then the prediction)."""
