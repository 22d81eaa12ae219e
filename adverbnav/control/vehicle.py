"""Kinematic bicycle for a 1/10 RC car: one CasADi definition for the MPC, the MHE and the plant.

State  x = [px (m), py (m), yaw (rad), v (m/s), steer (rad)]
Input  u = [accel (m/s^2, commanded), steer_rate (rad/s)]
Param  theta = traction (1.0 nominal): the share of the commanded acceleration the ground delivers.

    px'    = v cos(yaw)
    py'    = v sin(yaw)
    yaw'   = v tan(steer) / wheelbase
    v'     = theta * accel
    steer' = steer_rate

Steering is a state (its rate the input) so the MPC can limit the rate and fatrop sees the
stage structure it needs. Discretised with one classic RK4 step of length dt. The numeric step
(the plant's ten substeps per frame, the MHE's prediction) runs the CasADi step function's own
instructions as Python (``control.sx_python``): the same bits, without CasADi's call overhead.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from adverbnav.control.sx_python import python_function
from adverbnav.lifeline import ctrl_c_noted

__all__ = ["INPUT_NAMES", "NU", "NX", "STATE_NAMES", "Vehicle", "VehicleParams"]

NX = 5
NU = 2
STATE_NAMES = ("x", "y", "yaw", "v", "steer")
INPUT_NAMES = ("accel", "steer_rate")


@dataclass(frozen=True)
class VehicleParams:
    """Geometry and actuator limits; defaults fit a 1/10 RC car."""

    wheelbase: float = 0.33
    """Distance between the axles (m)."""
    length: float = 0.50
    """Body length, for footprints and collisions (m)."""
    width: float = 0.30
    """Body width (m)."""
    max_steer: float = 0.45
    """Largest steering angle magnitude (rad)."""
    max_steer_rate: float = 2.0
    """Largest steering rate magnitude (rad/s)."""
    max_accel: float = 2.5
    """Largest commanded forward acceleration on nominal ground (m/s^2)."""
    max_brake: float = 4.0
    """Largest commanded deceleration on nominal ground (m/s^2)."""
    max_speed: float = 5.0
    """Top speed of the car (m/s)."""


class Vehicle:
    """The bicycle model as CasADi functions, built once and shared."""

    def __init__(self, params: VehicleParams | None = None) -> None:
        self.params = params or VehicleParams()

    def ode(self, x: ca.SX | ca.MX, u: ca.SX | ca.MX, theta: ca.SX | ca.MX) -> ca.SX | ca.MX:
        """Continuous-time state derivative (symbolic)."""
        wheelbase = self.params.wheelbase
        return ca.vertcat(
            x[3] * ca.cos(x[2]),
            x[3] * ca.sin(x[2]),
            x[3] * ca.tan(x[4]) / wheelbase,
            theta * u[0],
            u[1],
        )

    def rk4(
        self, x: ca.SX | ca.MX, u: ca.SX | ca.MX, theta: ca.SX | ca.MX, dt: float | ca.SX
    ) -> ca.SX | ca.MX:
        """One RK4 step of length ``dt`` with inputs held constant (symbolic)."""
        k1 = self.ode(x, u, theta)
        k2 = self.ode(x + dt / 2 * k1, u, theta)
        k3 = self.ode(x + dt / 2 * k2, u, theta)
        k4 = self.ode(x + dt * k3, u, theta)
        return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    def lateral_accel(self, x: ca.SX | ca.MX) -> ca.SX | ca.MX:
        """Lateral (centripetal) acceleration v^2 tan(steer) / wheelbase (m/s^2, symbolic)."""
        return x[3] ** 2 * ca.tan(x[4]) / self.params.wheelbase

    @cached_property
    def step_function(self) -> ca.Function:
        """CasADi Function F(x, u, theta, dt) -> x_next. Built with Ctrl-C noted, not raised
        (``ctrl_c_noted``): a KeyboardInterrupt raised inside CasADi's argument conversions (its
        SWIG layer tries them in turn) is swallowed there, and the run would go on as if no
        Ctrl-C had come."""
        with ctrl_c_noted():
            x = ca.SX.sym("x", NX)
            u = ca.SX.sym("u", NU)
            theta = ca.SX.sym("theta")
            dt = ca.SX.sym("dt")
            return ca.Function(
                "bicycle_rk4",
                [x, u, theta, dt],
                [self.rk4(x, u, theta, dt)],
                ["x", "u", "theta", "dt"],
                ["x_next"],
            )

    @cached_property
    def _step_python(self):
        function = self.step_function
        with ctrl_c_noted():  # CasADi calls, as in step_function
            return python_function(function)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("_step_python", None)  # made again on demand (code built at run time)
        return state

    def step(self, x: np.ndarray, u: np.ndarray, theta: float, dt: float) -> np.ndarray:
        """Numeric RK4 step, for the plant and the MHE's prediction (``step_function``'s
        result to the bit)."""
        fast = self._step_python
        if fast is not None:
            args = [np.asarray(a, dtype=float).reshape(-1).tolist() for a in (x, u, theta, dt)]
            if [len(a) for a in args] == [NX, NU, 1, 1]:
                try:
                    return np.array(fast(*args)[0])
                except (ArithmeticError, ValueError):  # inf into sin/cos/tan: CasADi gives nan
                    pass
        with ctrl_c_noted():  # CasADi's conversions of the arguments, as in step_function
            result = self.step_function(x, u, theta, dt)
        return np.asarray(result, dtype=float).reshape(NX)
