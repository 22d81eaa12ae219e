"""Nonlinear MPC on the kinematic bicycle: speed caps from adverbs become speed constraints.

Multiple shooting over N stages with ``casadi.nlpsol``. The decision vector is ordered stage by
stage, ``[x_0, u_0, x_1, u_1, ..., x_N, s_N]`` with ``u_k = (accel, steer_rate, s_k)`` (``s_k``
is the slack of the soft lateral-acceleration limit), and the constraints are ordered
``[x_1 - F(x_0, u_0), path_0, x_2 - F(x_1, u_1), path_1, ..., path_N]``: that is the block
structure fatrop detects by itself (``structure_detection='auto'``). fatrop solves first; ipopt
takes over when fatrop fails; when both fail ``step`` returns a safe stop (brake, hold
steering) with the reason, never an exception.

Constraints: ``0 <= v <= cap - margin`` (the margin absorbs state-estimate error) with per-stage
upper bounds that start at the current speed and fall at an achievable deceleration until they
reach the cap (so a cap below the current speed means "brake", never "infeasible"); steering
and steering-rate limits; commanded acceleration within the car's limits, which the model
scales by the traction (``v' = traction * accel``);
``|v^2 tan(steer) / L| <= mu * traction * g * margin`` as a soft constraint (L1 + L2 penalty).
Cost: cross-track and along-track error to the reference (pseudo-Huber: quadratic near the
reference, linear far from it), heading alignment on paths, speed toward the cap (slower while
turning toward a direction far from the heading), acceleration, steering angle and steering
rate. Warm start by shifting; a cold start rolls the model out under pure pursuit.

With ``jit=True`` the NLP functions run compiled (``control/solver.py``: code generation and
the compile cache).
"""

from __future__ import annotations

import math
import time
from typing import Any

import casadi as ca
import numpy as np

from adverbnav.control.mpc_problem import build_mpc_problem, pseudo_huber
from adverbnav.control.mpc_settings import MpcSettings, MpcSolution, MpcWeights, StageData
from adverbnav.control.references import NREF, stage_references
from adverbnav.control.solver import SolverSlot, silent_options, solver_slot, solver_status
from adverbnav.control.vehicle import NU, NX, Vehicle
from adverbnav.errors import SolverFailed, reraise_interrupt

__all__ = [
    "Mpc",
    "MpcSettings",
    "MpcSolution",
    "MpcWeights",
    "StageData",
    "pseudo_huber",
]

GRAVITY = 9.81
"""Standard gravity (m/s^2)."""


class Mpc:
    """Receding-horizon controller: build once, call ``step`` every control period.

    ``compiled`` tells per solver whether it runs compiled C; ``unavailable`` lists solvers
    that could not be built (skipped in the fallback chain)."""

    def __init__(self, vehicle: Vehicle | None = None, settings: MpcSettings | None = None) -> None:
        self.vehicle = vehicle or Vehicle()
        self.settings = settings or MpcSettings()
        self._build_problem()
        self._solvers: list[tuple[str, SolverSlot, SolverSlot]] = []  # name, warm, cold
        self.compiled: dict[str, bool] = {}
        self.unavailable: dict[str, str] = {}
        order = ["fatrop", "ipopt"] if self.settings.solver == "fatrop" else ["ipopt"]
        if self.settings.solver == "fatrop" and not self.settings.fallback:
            order = ["fatrop"]
        for index, plugin in enumerate(order):
            max_iter = self.settings.max_iter if index == 0 else self.settings.fallback_max_iter
            # fatrop gets a second instance for cold starts: a warm start wants a small
            # initial barrier parameter, a cold start a large one
            mus = (
                [self.settings.mu_init, self.settings.cold_mu_init]
                if plugin == "fatrop"
                else [self.settings.mu_init]
            )
            built = []
            for mu in mus:
                options = silent_options(plugin, max_iter, self.settings.tolerance, mu)
                if plugin == "fatrop":
                    options["structure_detection"] = "auto"
                    options["equality"] = self._equality
                try:
                    jit = self.settings.jit and index == 0  # the rare fallback runs uncompiled
                    name, cache = f"adverbnav_mpc_{plugin}", self.settings.cache
                    slot, compiled = solver_slot(
                        name, plugin, self._nlp, options, jit, cache, self._packed
                    )
                    built.append(slot)
                except RuntimeError as error:  # e.g. a casadi build without this plugin
                    self.unavailable[plugin] = str(error).splitlines()[-1]
                    break
                self.compiled[plugin] = compiled
            if len(built) == len(mus):
                self._solvers.append((plugin, built[0], built[-1]))
        if not self._solvers:
            raise SolverFailed(
                "No NLP solver could be built for the MPC ("
                + "; ".join(f"{k}: {v}" for k, v in self.unavailable.items())
                + "); check the casadi installation.",
                status="unavailable",
            )
        self.reset()

    def _packed(self, solver: ca.Function) -> ca.Function:
        """The solver behind one vector in, one vector out: numpy <-> casadi conversions cost
        tens of microseconds each, so a step makes one of each instead of eight.

        In: (x0, p, ubx, ubg, lam_x0, lam_g0); out: (x, lam_x, lam_g). The constant lower
        bounds are built in."""
        nw, ng, npar = self._nw, self._ng, int(self._nlp["p"].numel())
        sizes = [nw, npar, nw, ng, nw, ng]
        z = ca.MX.sym("z", sum(sizes))
        x0, par, ubx, ubg, lam_x, lam_g = ca.vertsplit(z, np.cumsum([0, *sizes]).tolist())
        sol = solver(
            x0=x0, p=par, lbx=self._lbx, ubx=ubx, lbg=self._lbg, ubg=ubg, lam_x0=lam_x, lam_g0=lam_g
        )
        return ca.Function(
            f"{solver.name()}_packed", [z], [ca.vertcat(sol["x"], sol["lam_x"], sol["lam_g"])]
        )

    # ------------------------------------------------------------------ problem
    def _build_problem(self) -> None:
        problem = build_mpc_problem(self.vehicle, self.settings)
        self._nlp = problem.nlp
        self._equality = problem.equality
        self._nw, self._ng = problem.nw, problem.ng
        self._x_index, self._u_index = problem.x_index, problem.u_index
        self._lat_rows = problem.lat_rows
        self._shift_x, self._shift_g = problem.shift_x, problem.shift_g
        self._lbx, self._ubx = problem.lbx, problem.ubx
        self._lbg, self._ubg = problem.lbg, problem.ubg

    # ------------------------------------------------------------------ public
    def reset(self) -> None:
        """Forget the warm start (e.g. after a jump in the state estimate or a new task);
        the next step then depends on its inputs only."""
        self._guess: np.ndarray | None = None
        self._lam_g: np.ndarray | None = None
        self._lam_x: np.ndarray | None = None
        for _, warm, cold in getattr(self, "_solvers", []):
            warm.refresh()
            cold.refresh()

    def step(
        self,
        state: np.ndarray,
        target: np.ndarray,
        speed_cap: float,
        traction: float = 1.0,
    ) -> MpcSolution:
        """Solve once from ``state`` toward ``target`` under ``speed_cap`` (m/s).

        ``target`` is a goal point (x, y) or a short reference path (M, 2) in the world frame;
        ``traction`` is the estimated share of commanded acceleration the ground delivers.
        Never raises: invalid inputs and solver failures return a safe stop with ``ok=False``.
        """
        start = time.perf_counter()
        try:
            return self._step(state, target, speed_cap, traction, start)
        except Exception as error:  # the contract: a control loop never sees an exception
            reraise_interrupt(error)
            self.reset()
            return self._safe_stop(state, f"internal error: {error!r}", start)

    def _step(
        self, state: Any, target: Any, speed_cap: Any, traction: Any, start: float
    ) -> MpcSolution:
        try:
            x0, path, goal, cap, trac = self._check_inputs(state, target, speed_cap, traction)
        except ValueError as error:
            return self._safe_stop(state, str(error), start)
        try:
            par, _, ubx, ubg = self._numeric_problem(x0, path, goal, cap, trac)
        except (ValueError, FloatingPointError) as error:
            return self._safe_stop(x0, f"could not build the problem: {error}", start, trac)
        guess, lam_x, lam_g = self._warm_start(x0, trac, par)
        packed = np.concatenate(
            [
                guess,
                par,
                ubx,
                ubg,
                np.broadcast_to(lam_x, guess.shape),
                np.broadcast_to(lam_g, ubg.shape),
            ]
        )
        reasons = []
        nw, ng = self._nw, self._ng
        cold = self._guess is None
        for plugin, warm_solver, cold_solver in self._solvers:
            solver = cold_solver if cold else warm_solver
            try:
                out = solver(packed)
                stats = solver.stats()
            except RuntimeError as error:
                reasons.append(f"{plugin}: {str(error).splitlines()[-1]}")
                continue
            status = solver_status(stats)
            w = out[:nw]
            if not stats.get("success", False) or not np.all(np.isfinite(w)):
                reasons.append(f"{plugin}: {status}")
                continue
            self._guess = w
            self._lam_x = out[nw : 2 * nw]
            self._lam_g = out[2 * nw : 2 * nw + ng]
            u = w[self._u_index[0, :NU]].copy()
            predicted = w[self._x_index].copy()
            if reasons:
                status = f"{status} (after {'; '.join(reasons)})"
            return MpcSolution(
                u=u,
                predicted=predicted,
                status=status,
                solver=plugin,
                solve_ms=(time.perf_counter() - start) * 1e3,
                ok=True,
            )
        self.reset()
        return self._safe_stop(x0, "every solver failed: " + "; ".join(reasons), start, trac)

    # ------------------------------------------------------------------ helpers
    def _check_inputs(
        self, state: Any, target: Any, speed_cap: Any, traction: Any
    ) -> tuple[np.ndarray, np.ndarray, bool, float, float]:
        p = self.vehicle.params
        x0 = _as_floats(state)
        if x0 is None or x0.shape != (NX,) or not np.all(np.isfinite(x0)):
            raise ValueError(f"invalid input: state must be 5 finite numbers, got {state!r}")
        tgt = _as_floats(target, flat=False)
        if tgt is None:
            raise ValueError(f"invalid input: target must be numbers, got {target!r}")
        if tgt.ndim == 2 and tgt.shape == (1, 2):
            tgt = tgt[0]  # a one-point path is a goal point
        goal = tgt.shape == (2,)
        if goal:
            path = np.vstack([x0[:2], tgt])
        elif tgt.ndim == 2 and tgt.shape[1] == 2 and tgt.shape[0] >= 2:
            path = tgt
        else:
            raise ValueError(
                f"invalid input: target must be a point (2,) or a path (M, 2), got shape {tgt.shape}"
            )
        if not np.all(np.isfinite(path)):
            raise ValueError("invalid input: target holds NaN or inf")
        cap = _as_float(speed_cap)
        if not math.isfinite(cap) or cap < 0:
            raise ValueError(f"invalid input: speed_cap must be finite and >= 0, got {speed_cap!r}")
        trac = _as_float(traction)
        if not math.isfinite(trac) or trac <= 0:
            raise ValueError(f"invalid input: traction must be finite and > 0, got {traction!r}")
        x0 = x0.copy()
        x0[4] = float(np.clip(x0[4], -p.max_steer, p.max_steer))
        return x0, path, goal, min(cap, p.max_speed), float(np.clip(trac, 0.1, 1.5))

    def stage_data(
        self, state: np.ndarray, target: np.ndarray, speed_cap: float, traction: float = 1.0
    ) -> StageData:
        """The per-stage references and bounds ``step`` would use (for plots and peers).

        Raises ``ValueError`` on inputs ``step`` would reject.
        """
        x0, path, goal, cap, trac = self._check_inputs(state, target, speed_cap, traction)
        return self._stage_data(x0, path, goal, cap, trac)

    def _stage_data(
        self, x0: np.ndarray, path: np.ndarray, goal: bool, cap: float, trac: float
    ) -> StageData:
        s = self.settings
        p = self.vehicle.params
        n = s.horizon
        cap = max(cap - s.cap_margin, 0.0)
        refs = stage_references(
            x0,
            path,
            cap,
            n,
            s.dt,
            accel=s.accel_share * trac * p.max_accel,
            decel=s.stop_decel_share * trac * p.max_brake,
            turn_speed=s.turn_speed,
        )
        w = s.weights
        braking = s.brake_share * trac * p.max_brake * s.dt * np.arange(1, n + 1)
        return StageData(
            state=x0,
            traction=trac,
            points=refs[:, 0:2],
            tangents=refs[:, 2:4],
            speeds=refs[:, 4],
            along_weight=w.cross_track if goal else w.along_track,
            heading_weight=0.0 if goal else w.heading,
            speed_bounds=np.minimum(p.max_speed, np.maximum(cap, x0[3] - braking)),
            lateral_limit=s.nominal_mu * trac * GRAVITY * s.lateral_margin,
        )

    def _numeric_problem(
        self, x0: np.ndarray, path: np.ndarray, goal: bool, cap: float, trac: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        data = self._stage_data(x0, path, goal, cap, trac)
        refs = np.empty((self.settings.horizon + 1, NREF))
        refs[:, 0:2] = data.points
        refs[:, 2:4] = data.tangents
        refs[:, 4] = data.speeds
        refs[:, 5] = data.along_weight
        refs[:, 6] = data.heading_weight
        par = np.concatenate([x0, [trac], refs.ravel()])
        ubx = self._ubx.copy()
        ubx[self._x_index[1:, 3]] = data.speed_bounds
        ubg = self._ubg.copy()
        ubg[self._lat_rows] = data.lateral_limit
        return par, self._lbx, ubx, ubg

    def _warm_start(
        self, x0: np.ndarray, trac: float, par: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray | float, np.ndarray | float]:
        if self._guess is None:
            return self._cold_guess(x0, trac, par), 0.0, 0.0
        guess = self._guess[self._shift_x]
        yaw = self._x_index[:, 2]
        guess[yaw] += 2 * math.pi * round((x0[2] - guess[yaw[0]]) / (2 * math.pi))
        guess[self._x_index[0]] = x0
        return guess, self._lam_x[self._shift_x], self._lam_g[self._shift_g]

    def _cold_guess(self, x0: np.ndarray, trac: float, par: np.ndarray | None) -> np.ndarray:
        """A first guess without a previous solution: roll the model out under a pure-pursuit
        steering law and a speed P-controller on the stage references, so the solver starts
        near a drivable trajectory (a straight-line guess fails on sharp turns at speed)."""
        n = self.settings.horizon
        dt = self.settings.dt
        p = self.vehicle.params
        guess = np.zeros(self._nw)
        refs = None if par is None else par[NX + 1 :].reshape(n + 1, NREF)
        x = x0.copy()
        for k in range(n + 1):
            guess[self._x_index[k]] = x
            if k == n:
                break
            u = np.zeros(NU)
            if refs is not None:
                aim = refs[min(k + 5, n), :2] - x[:2]
                alpha = math.atan2(aim[1], aim[0]) - x[2]
                look = max(math.hypot(*aim), 0.5)
                steer = math.atan2(2 * p.wheelbase * math.sin(alpha), look)
                steer = float(np.clip(steer, -p.max_steer, p.max_steer))
                u[1] = float(np.clip((steer - x[4]) / dt, -p.max_steer_rate, p.max_steer_rate))
                u[0] = float(np.clip(2.0 * (refs[k + 1, 4] - x[3]), -p.max_brake, p.max_accel))
            guess[self._u_index[k, :NU]] = u
            x = self.vehicle.step(x, u, trac, dt)
        return guess

    def _safe_stop(
        self, state: Any, reason: str, start: float, traction: float = 1.0
    ) -> MpcSolution:
        """Brake (to standstill, without reversing) and hold the steering angle."""
        p = self.vehicle.params
        n = self.settings.horizon
        dt = self.settings.dt
        x = _as_floats(state)
        predicted = np.full((n + 1, NX), np.nan)
        if x is not None and x.shape == (NX,) and np.all(np.isfinite(x)):
            accel = -min(p.max_brake, max(float(x[3]), 0.0) / (traction * dt))
            predicted[0] = x
            for k in range(n):
                a = -min(p.max_brake, max(predicted[k, 3], 0.0) / (traction * dt))
                predicted[k + 1] = self.vehicle.step(predicted[k], np.array([a, 0.0]), traction, dt)
        else:
            accel = -p.max_brake
        return MpcSolution(
            u=np.array([accel, 0.0]),
            predicted=predicted,
            status=f"safe stop: {reason}",
            solver="safe_stop",
            solve_ms=(time.perf_counter() - start) * 1e3,
            ok=False,
        )


def _as_floats(value: Any, flat: bool = True) -> np.ndarray | None:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None
    return array.reshape(-1) if flat else array


def _as_float(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")
