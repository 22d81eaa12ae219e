"""Moving-horizon estimator for the bicycle state and the traction parameter.

Over a window of the last M+1 measurement times it finds the states x_0..x_M and the traction
theta_0..theta_M that best explain the measurements (position, yaw, speed; any may be missing)
given the applied inputs, as the weighted least-squares problem

    min  |x_0 - xbar|^2_P + (theta_0 - thetabar)^2 / s_a^2                 arrival cost
       + sum_k sum_j mask_kj (y_kj - h_j(x_k))^2 / r_j^2                   measurements
       + sum_k |x_{k+1} - F(x_k, u_k, theta_k, dt_k)|^2_Q                  process noise
       + sum_k (theta_{k+1} - theta_k)^2 / s_w^2                           random walk

with the process noise as the stages' controls (so fatrop sees an optimal-control problem),
solved by fatrop with ipopt as fallback, compiled like the MPC. The steering angle is not
measured: it follows from the applied steering rates and shows in the yaw rate. Traction is
fitted only from windows whose commanded accelerations are large enough to reveal it (see
``Mhe._excited``) and held otherwise. After each solve the arrival prior moves to the window's
second node. Non-finite measurement fields are rejected (treated as missing), and a field far
from the one-step prediction (a jump of metres) is gated out rather than followed; after
``reinit_after`` gated position samples in a row the estimator restarts at the measurement
(then it was the estimate that was wrong). A first fix without yaw or speed starts them at 0.
"""

from __future__ import annotations

import math
import time
from typing import Any

import casadi as ca
import numpy as np

from adverbnav.control.mhe_settings import Estimate, MheSettings
from adverbnav.control.solver import SolverSlot, solver_slot, solver_status
from adverbnav.control.vehicle import NU, NX, Vehicle
from adverbnav.messages import Measurement

__all__ = ["Estimate", "Mhe", "MheSettings"]

_NY = 4  # measured channels: x, y, yaw, speed
_FIELDS = ("x", "y", "yaw", "speed")


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


class Mhe:
    """Moving-horizon estimator: build once, call ``step`` at every measurement."""

    def __init__(self, vehicle: Vehicle | None = None, settings: MheSettings | None = None) -> None:
        self.vehicle = vehicle or Vehicle()
        self.settings = settings or MheSettings()
        self._build_problem()
        plugins = ["fatrop", "ipopt"] if self.settings.solver == "fatrop" else ["ipopt"]
        self._solvers: list[tuple[str, SolverSlot]] = []
        self.compiled: dict[str, bool] = {}
        for index, plugin in enumerate(plugins):
            options: dict[str, Any] = {"print_time": False}
            if plugin == "fatrop":
                options["structure_detection"] = "auto"
                options["equality"] = self._equality
                options["fatrop"] = {
                    "print_level": 0,
                    "max_iter": self.settings.max_iter,
                    "tolerance": self.settings.tolerance,
                    "mu_init": 1e-3,
                }
            else:
                options["ipopt"] = {
                    "print_level": 0,
                    "sb": "yes",
                    "max_iter": self.settings.max_iter,
                    "tol": self.settings.tolerance,
                }
            jit = self.settings.jit and index == 0  # the rare fallback runs uncompiled
            name, cache = f"adverbnav_mhe_{plugin}", self.settings.cache
            slot, compiled = solver_slot(name, plugin, self._nlp, options, jit, cache, self._packed)
            self._solvers.append((plugin, slot))
            self.compiled[plugin] = compiled
        self.reset()

    def _packed(self, solver: ca.Function) -> ca.Function:
        """The solver as one vector (x0, p) in, the solution out (one numpy conversion each)."""
        npar = int(self._nlp["p"].numel())
        z = ca.MX.sym("z", self._nw + npar)
        x0, par = ca.vertsplit(z, [0, self._nw, self._nw + npar])
        sol = solver(
            x0=x0, p=par, lbx=self._lbx, ubx=self._ubx, lbg=self._zeros_g, ubg=self._zeros_g
        )
        return ca.Function(f"{solver.name()}_packed", [z], [sol["x"]])

    def _build_problem(self) -> None:
        """Stage-ordered NLP ``[z_0, w_0, z_1, w_1, ..., z_M]`` with ``z = (x, theta)`` and the
        process noise ``w`` as the stage's controls, so fatrop sees an optimal-control problem:
        ``z_{k+1} = (F(x_k, u_k, theta_k, dt_k), theta_k) + w_k``."""
        s = self.settings
        m = s.horizon
        nz = NX + 1
        zs = [ca.SX.sym(f"z{k}", nz) for k in range(m + 1)]
        ws = [ca.SX.sym(f"w{k}", nz) for k in range(m)]
        y = ca.SX.sym("y", _NY, m + 1)
        mask = ca.SX.sym("mask", _NY, m + 1)
        u = ca.SX.sym("u", NU, m)
        dt = ca.SX.sym("dt", m)
        zbar = ca.SX.sym("zbar", nz)
        thsig = ca.SX.sym("thsig")
        walk = ca.SX.sym("walk")
        r = np.array([s.sigma_position, s.sigma_position, s.sigma_yaw, s.sigma_speed])
        q = np.array(
            [
                s.process_position,
                s.process_position,
                s.process_yaw,
                s.process_speed,
                s.process_steer,
            ]
        )
        pa = np.array(
            [
                s.arrival_position,
                s.arrival_position,
                s.arrival_yaw,
                s.arrival_speed,
                s.arrival_steer,
            ]
        )
        cost = ca.sumsqr((zs[0][:NX] - zbar[:NX]) / pa) + ((zs[0][NX] - zbar[NX]) / thsig) ** 2
        variables: list[ca.SX] = []
        gaps: list[ca.SX] = []
        for k in range(m + 1):
            z = zs[k]
            variables.append(z)
            cost += ca.sumsqr(mask[:, k] * (y[:, k] - z[:_NY]) / r)
            if k < m:
                variables.append(ws[k])
                cost += ca.sumsqr(ws[k][:NX] / q) + (ws[k][NX] / walk) ** 2
                pred = self.vehicle.rk4(z[:NX], u[:, k], z[NX], dt[k])
                gaps.append(zs[k + 1] - ca.vertcat(pred, z[NX]) - ws[k])
        par = ca.vertcat(ca.vec(y), ca.vec(mask), ca.vec(u), dt, zbar, thsig, walk)
        self._nlp = {"x": ca.vertcat(*variables), "p": par, "f": cost, "g": ca.vertcat(*gaps)}
        self._equality = [True] * (nz * m)
        stride = 2 * nz
        self._nw = stride * m + nz
        self._z_index = np.array([[k * stride + i for i in range(nz)] for k in range(m + 1)])
        self._w_index = np.array([[k * stride + nz + i for i in range(nz)] for k in range(m)])
        shift = np.arange(self._nw)
        for k in range(m):
            shift[self._z_index[k]] = self._z_index[k + 1]
        for k in range(m - 1):
            shift[self._w_index[k]] = self._w_index[k + 1]
        self._shift = shift
        low, high = s.theta_bounds
        self._lbx = np.full(self._nw, -np.inf)
        self._ubx = np.full(self._nw, np.inf)
        self._lbx[self._z_index[:, NX]] = low
        self._ubx[self._z_index[:, NX]] = high
        self._zeros_g = np.zeros(nz * m)

    # ------------------------------------------------------------------ public
    def reset(self) -> None:
        """Forget everything; the next measurement with a position starts a new track."""
        for _, slot in getattr(self, "_solvers", []):
            slot.refresh()
        m = self.settings.horizon
        self._initialised = False
        self._y = np.zeros((m + 1, _NY))
        self._mask = np.zeros((m + 1, _NY))
        self._u = np.zeros((m, NU))
        self._dt = np.zeros(m)
        self._xs = np.zeros((m + 1, NX))
        self._th = np.full(m + 1, self.settings.initial_theta)
        self._xbar = np.zeros(NX)
        self._thbar = self.settings.initial_theta
        self._thsig = self.settings.initial_theta_sigma
        self._gated_in_row = 0
        self._last_u = np.zeros(NU)
        self._w: np.ndarray | None = None

    @property
    def state(self) -> np.ndarray:
        """Latest state estimate (yaw wrapped)."""
        x = self._xs[-1].copy()
        x[2] = _wrap(x[2])
        return x

    @property
    def theta(self) -> float:
        """Latest traction estimate."""
        return float(self._th[-1])

    def step(self, measurement: Measurement, u_applied: Any, dt: float) -> Estimate:
        """Take one measurement; ``u_applied`` (accel, steer_rate) was held for the ``dt``
        seconds since the previous one. Never raises on bad numbers: they are rejected."""
        start = time.perf_counter()
        notes: list[str] = []
        values = self._finite_fields(measurement, notes)
        try:
            u = np.asarray(u_applied, dtype=float).reshape(NU)
            if not np.all(np.isfinite(u)):
                raise ValueError
        except (ValueError, TypeError):
            notes.append("non-finite input replaced by the previous one")
            u = self._last_u
        self._last_u = u
        try:
            dt = float(dt)
        except (TypeError, ValueError):
            dt = float("nan")
        if not math.isfinite(dt) or dt < 0:
            notes.append(f"invalid dt {dt!r} treated as 0")
            dt = 0.0

        if not self._initialised:
            if values[0] is None or values[1] is None:
                return Estimate(
                    state=np.zeros(NX),
                    theta=self.settings.initial_theta,
                    status="waiting for a position fix" + _join(notes),
                    solve_ms=(time.perf_counter() - start) * 1e3,
                    ok=False,
                )
            self._initialise(values)
            return self._answer("initialised" + _join(notes), start, ok=True)

        predicted = self.vehicle.step(self._xs[-1], u, self._th[-1], dt)
        values = self._gate(values, predicted, notes)
        if self._gated_in_row >= self.settings.reinit_after:
            notes.append(f"{self._gated_in_row} position samples gated in a row: restarted")
            theta = self._th[-1]
            self.reset()
            self._initialise(values)
            self._th[:] = theta
            self._thbar = theta
            return self._answer("restarted" + _join(notes), start, ok=True)
        self._push(values, predicted, u, dt)
        status, ok = self._solve()
        return self._answer(status + _join(notes), start, ok=ok)

    # ------------------------------------------------------------------ helpers
    def _finite_fields(self, measurement: Measurement, notes: list[str]) -> list[float | None]:
        values: list[float | None] = []
        for name in _FIELDS:
            raw = getattr(measurement, name, None)
            if raw is None:
                values.append(None)
                continue
            try:
                value = float(raw)
            except (TypeError, ValueError):
                value = float("nan")
            if not math.isfinite(value):
                notes.append(f"rejected non-finite {name}")
                values.append(None)
            else:
                values.append(value)
        if values[0] is None or values[1] is None:
            values[0] = values[1] = None
        return values

    def _initialise(self, values: list[float | None]) -> None:
        x0 = np.array([values[0], values[1], values[2] or 0.0, values[3] or 0.0, 0.0])
        self._xs[:] = x0
        self._xbar = x0.copy()
        self._y[:] = 0.0
        self._mask[:] = 0.0
        self._set_node(-1, values, x0)
        self._th[:] = self.settings.initial_theta
        self._initialised = True
        self._gated_in_row = 0

    def _gate(
        self, values: list[float | None], predicted: np.ndarray, notes: list[str]
    ) -> list[float | None]:
        s = self.settings
        out = list(values)
        if out[0] is not None:
            jump = math.hypot(out[0] - predicted[0], out[1] - predicted[1])
            if jump > s.gate_position:
                notes.append(f"gated position jump {jump:.2f} m")
                out[0] = out[1] = None
                self._gated_in_row += 1
            else:
                self._gated_in_row = 0
        if out[2] is not None:
            out[2] = predicted[2] + _wrap(out[2] - predicted[2])
            if abs(out[2] - predicted[2]) > s.gate_yaw:
                notes.append("gated yaw")
                out[2] = None
        if out[3] is not None and abs(out[3] - predicted[3]) > s.gate_speed:
            notes.append("gated speed")
            out[3] = None
        if self._gated_in_row >= s.reinit_after:
            return list(values)
        return out

    def _set_node(self, index: int, values: list[float | None], x: np.ndarray) -> None:
        for j, value in enumerate(values):
            if value is None:
                self._y[index, j] = x[j]
                self._mask[index, j] = 0.0
            else:
                self._y[index, j] = value
                self._mask[index, j] = 1.0
        if values[2] is not None:
            self._y[index, 2] = x[2] + _wrap(values[2] - x[2])

    def _push(
        self, values: list[float | None], predicted: np.ndarray, u: np.ndarray, dt: float
    ) -> None:
        # the arrival prior moves to the node that becomes the first one
        self._xbar = self._xs[1].copy()
        self._thbar = float(self._th[1])
        self._y = np.roll(self._y, -1, axis=0)
        self._mask = np.roll(self._mask, -1, axis=0)
        self._u = np.roll(self._u, -1, axis=0)
        self._dt = np.roll(self._dt, -1)
        self._xs = np.roll(self._xs, -1, axis=0)
        self._th = np.roll(self._th, -1)
        self._u[-1] = u
        self._dt[-1] = dt
        self._xs[-1] = predicted
        self._th[-1] = self._th[-2]
        self._set_node(-1, values, predicted)

    def _excited(self) -> bool:
        """Whether the window's commanded accelerations are large enough to reveal traction.

        In closed loop the controller's small corrections are correlated with the measurement
        noise (it reacts to the estimate), which biases a traction fit upward; so traction is
        only learned from windows with real speed changes and held otherwise."""
        used = self._dt > 0
        if not np.any(used):
            return False
        rms = math.sqrt(float(np.mean(self._u[used, 0] ** 2)))
        return rms >= self.settings.excitation_accel

    def _theta_weights(self) -> list[float]:
        """Traction prior, arrival and random-walk standard deviations for this window; an
        excited window also shrinks the arrival uncertainty for the next one (evidence gained)."""
        s = self.settings
        if not self._excited():
            return [self._thbar, s.theta_hold, s.theta_hold]
        sigma = self._thsig
        self._thsig = s.arrival_theta + (self._thsig - s.arrival_theta) * 0.9
        return [self._thbar, sigma, s.theta_walk]

    def _solve(self) -> tuple[str, bool]:
        par = np.concatenate(
            [
                self._y.ravel(),
                self._mask.ravel(),
                self._u.ravel(),
                self._dt,
                self._xbar,
                self._theta_weights(),
            ]
        )
        guess = self._w[self._shift] if self._w is not None else np.zeros(self._nw)
        guess[self._w_index[-1]] = 0.0
        guess[self._z_index[:, :NX]] = self._xs
        guess[self._z_index[:, NX]] = self._th
        reasons = []
        for plugin, solver in self._solvers:
            try:
                w = solver(np.concatenate([guess, par]))
                stats = solver.stats()
            except RuntimeError as error:
                reasons.append(f"{plugin}: {str(error).splitlines()[-1]}")
                continue
            status = solver_status(stats)
            if not stats.get("success", False) or not np.all(np.isfinite(w)):
                reasons.append(f"{plugin}: {status}")
                continue
            self._w = w
            self._xs = w[self._z_index[:, :NX]]
            self._th = w[self._z_index[:, NX]]
            if reasons:
                status = f"{status} (after {'; '.join(reasons)})"
            return f"{plugin}: {status}", True
        self._w = None
        return "every solver failed: " + "; ".join(reasons) + " (prediction kept)", False

    def _answer(self, status: str, start: float, ok: bool) -> Estimate:
        return Estimate(
            state=self.state,
            theta=self.theta,
            status=status,
            solve_ms=(time.perf_counter() - start) * 1e3,
            ok=ok,
        )


def _join(notes: list[str]) -> str:
    return "; " + "; ".join(notes) if notes else ""
