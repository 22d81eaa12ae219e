"""The MPC's optimal control problem as a casadi NLP: variables, cost, constraints and bounds.

Multiple shooting over N stages. The decision vector is ordered stage by stage,
``[x_0, u_0, x_1, u_1, ..., x_N, s_N]`` with ``u_k = (accel, steer_rate, s_k)`` (``s_k`` is the
slack of the soft lateral-acceleration limit), and the constraints are ordered
``[x_1 - F(x_0, u_0), path_0, x_2 - F(x_1, u_1), path_1, ..., path_N]``: the block structure
fatrop detects by itself. Built once per :class:`adverbnav.control.mpc.Mpc`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from adverbnav.control.mpc_settings import MpcSettings
from adverbnav.control.references import NREF
from adverbnav.control.vehicle import NU, NX, Vehicle

__all__ = ["NUS", "MpcProblem", "build_mpc_problem", "pseudo_huber"]

NUS = NU + 1
"""Controls per stage: accel, steer_rate, lateral slack."""


@dataclass(frozen=True)
class MpcProblem:
    """The NLP and the index maps and bounds a step fills in."""

    nlp: dict[str, Any]
    """``{"x", "p", "f", "g"}`` for ``casadi.nlpsol``; ``p`` = (x_init, traction, references)."""
    equality: list[bool]
    """Per constraint row: an equality (dynamics, initial state) or not (lateral limit)."""
    nw: int
    """Number of decision variables."""
    ng: int
    """Number of constraint rows."""
    x_index: np.ndarray
    """(N + 1, NX) positions of the states in the decision vector."""
    u_index: np.ndarray
    """(N, NUS) positions of the controls and slacks."""
    lat_rows: np.ndarray
    """Constraint rows of the lateral-acceleration limit."""
    shift_x: np.ndarray
    """Index map moving a solution one stage forward (the last stage repeated)."""
    shift_g: np.ndarray
    """The same for the constraint multipliers."""
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray


def build_mpc_problem(vehicle: Vehicle, settings: MpcSettings) -> MpcProblem:
    """The NLP of ``settings.horizon`` stages of ``vehicle`` with the costs of ``settings``."""
    s = settings
    w = s.weights
    n = s.horizon
    p = vehicle.params
    xs = [ca.SX.sym(f"x{k}", NX) for k in range(n + 1)]
    us = [ca.SX.sym(f"u{k}", NUS) for k in range(n)]
    slack_n = ca.SX.sym("s_n")
    par = ca.SX.sym("p", NX + 1 + NREF * (n + 1))
    x_init = par[:NX]
    traction = par[NX]
    variables: list[ca.SX] = []
    constraints: list[ca.SX] = []
    equality: list[bool] = []
    cost = ca.SX(0)
    for k in range(n + 1):
        ref = par[NX + 1 + NREF * k : NX + 1 + NREF * (k + 1)]
        xk = xs[k]
        slack = us[k][NU] if k < n else slack_n
        variables += [xk, us[k] if k < n else slack_n]
        err = xk[:2] - ref[:2]
        tx, ty = ref[2], ref[3]
        cross = -ty * err[0] + tx * err[1]
        along = tx * err[0] + ty * err[1]
        heading = (ca.cos(xk[2]) - tx) ** 2 + (ca.sin(xk[2]) - ty) ** 2
        scale = w.terminal if k == n else 1.0
        position = w.cross_track * pseudo_huber(cross, w.huber)
        position += ref[5] * pseudo_huber(along, w.huber)
        cost += scale * (position + ref[6] * heading)
        cost += w.speed * (xk[3] - ref[4]) ** 2 + w.steer * xk[4] ** 2
        cost += w.slack_l1 * slack + w.slack_l2 * slack**2
        if k < n:
            uk = us[k]
            cost += w.accel * uk[0] ** 2 + w.steer_rate * uk[1] ** 2
            constraints.append(xs[k + 1] - vehicle.rk4(xk, uk[:NU], traction, s.dt))
            equality += [True] * NX
        if k == 0:
            constraints.append(xk - x_init)
            equality += [True] * NX
        else:
            a_lat = vehicle.lateral_accel(xk)
            constraints.append(ca.vertcat(a_lat - slack, -a_lat - slack))
            equality += [False, False]
    nlp = {
        "x": ca.vertcat(*variables),
        "p": par,
        "f": cost,
        "g": ca.vertcat(*constraints),
    }
    nw = int(nlp["x"].numel())
    ng = int(nlp["g"].numel())
    stride = NX + NUS
    x_index = np.array([[k * stride + i for i in range(NX)] for k in range(n + 1)])
    u_index = np.array([[k * stride + NX + i for i in range(NUS)] for k in range(n)])
    lat_rows = np.flatnonzero(~np.array(equality))
    shift_x, shift_g = _shift_maps(n, nw, ng, x_index, u_index)

    lbx = np.full(nw, -np.inf)
    ubx = np.full(nw, np.inf)
    for k in range(1, n + 1):
        lbx[x_index[k, 3]] = 0.0
        ubx[x_index[k, 3]] = p.max_speed
        lbx[x_index[k, 4]] = -p.max_steer
        ubx[x_index[k, 4]] = p.max_steer
    for k in range(n):
        lbx[u_index[k, 0]] = -p.max_brake
        ubx[u_index[k, 0]] = p.max_accel
        lbx[u_index[k, 1]] = -p.max_steer_rate
        ubx[u_index[k, 1]] = p.max_steer_rate
        lbx[u_index[k, 2]] = 0.0
    lbx[-1] = 0.0
    lbg = np.zeros(ng)
    lbg[lat_rows] = -np.inf
    ubg = np.zeros(ng)
    return MpcProblem(
        nlp, equality, nw, ng, x_index, u_index, lat_rows, shift_x, shift_g, lbx, ubx, lbg, ubg
    )


def _shift_maps(
    n: int, nw: int, ng: int, x_index: np.ndarray, u_index: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Index maps that move a solution one stage forward (the last stage is repeated)."""
    """Index maps that move a solution one stage forward (the last stage is repeated)."""
    shift_x = np.arange(nw)
    for k in range(n):
        shift_x[x_index[k]] = x_index[k + 1]
    for k in range(n - 1):
        shift_x[u_index[k]] = u_index[k + 1]
    # rows: stage 0 = dynamics (5) + initial state (5); stage 0<k<N = dynamics (5) +
    # lateral (2); stage N = lateral (2)
    dyn = [0] + [2 * NX + (k - 1) * (NX + 2) for k in range(1, n)]
    lat = [None] + [d + NX for d in dyn[1:]] + [2 * NX + (n - 1) * (NX + 2)]
    shift_g = np.arange(ng)
    for k in range(n - 1):
        shift_g[dyn[k] : dyn[k] + NX] = np.arange(dyn[k + 1], dyn[k + 1] + NX)
    for k in range(1, n):
        shift_g[lat[k] : lat[k] + 2] = np.arange(lat[k + 1], lat[k + 1] + 2)
    return shift_x, shift_g


def pseudo_huber(error: ca.SX, delta: float) -> ca.SX:
    """Pseudo-Huber penalty: error^2 near zero, about 2 * delta * |error| far away."""
    return 2 * delta**2 * (ca.sqrt(1 + (error / delta) ** 2) - 1)
