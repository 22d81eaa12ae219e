"""Closed-loop benchmark of the NMPC + MHE against do-mpc on the same problem, in the same run.

1000 steps at dt = 0.1 s (N = 25) along a curved path under the speed-cap schedule
1.5 -> 3.0 -> 1.0 m/s. The plant is the shared bicycle model with traction 0.7 of nominal;
the MHE sees noisy position, yaw and speed (plus two position jumps of metres and one NaN yaw)
and feeds the MPC its state and traction estimates. Every step's problem (state estimate,
stage references, bounds) is recorded, and do-mpc (ipopt) then solves the same 1000 problems in
the same order, warm-starting itself, in the same process: both solve identical problems, and
the gap between their inputs shows they agree.

    python benchmarks/control.py [--json FILE] [--steps 1000] [--seed 0] [--no-dompc]

Timings are wall times of the whole step call (Python included) for both controllers; the
``*_cpu_ms`` figures are the thread CPU time of the same calls, which other processes on a
loaded machine disturb less.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import importlib.util
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from adverbnav.control import Mhe, Mpc, MpcSettings, StageData, Vehicle
from adverbnav.control.mpc import pseudo_huber
from adverbnav.messages import Measurement

DT = 0.1
TRUE_TRACTION = 0.7
CAPS = (1.5, 3.0, 1.0)
SIGMA = {"position": 0.05, "yaw": 0.02, "speed": 0.05}
OUTLIER_STEPS = {300: (4.0, -3.0), 800: (-5.0, 2.0)}
NAN_YAW_STEP = 500


def curved_path(length: float = 400.0, spacing: float = 0.1) -> np.ndarray:
    """A sine-shaped lane: 3 m amplitude, 20 m wavelength (tightest radius about 3.4 m)."""
    s = np.arange(0.0, length, spacing)
    return np.column_stack([s, 3.0 * np.sin(2 * np.pi * s / 20.0)])


def cap_at(step: int, steps: int) -> tuple[float, int]:
    """Speed cap in force at ``step`` and the step at which it started."""
    third = math.ceil(steps / 3)
    index = min(step // third, 2)
    return CAPS[index], index * third


@contextlib.contextmanager
def legacy_numpy_mode() -> Iterator[None]:
    """casadi's legacy numpy behaviour, silently, for the duration of do-mpc calls only."""
    import casadi as ca

    if not hasattr(ca.GlobalOptions, "setNumpyMode"):
        yield
        return
    previous = ca.GlobalOptions.getNumpyMode()
    ca.GlobalOptions.setNumpyMode(-1)
    try:
        yield
    finally:
        ca.GlobalOptions.setNumpyMode(previous)


class DoMpcPeer:
    """The same NMPC in do-mpc: same RK4 model, cost, per-stage speed bounds, soft lateral limit
    (do-mpc's soft constraints carry a linear penalty only; ours adds a small quadratic one).

    Workaround for do-mpc 5.1.2 with casadi 3.8: do-mpc calls numpy functions on casadi values
    (e.g. ``np.any`` on a DM in its bound checks), which casadi 3.8 answers with a FutureWarning
    (its numpy-mode change, casadi issue #2959); ``GlobalOptions.setNumpyMode(-1)`` keeps the
    legacy behaviour do-mpc was written for, silently; it is set only around do-mpc's calls.
    """

    def __init__(self, vehicle: Vehicle, settings: MpcSettings) -> None:
        with legacy_numpy_mode():
            self._setup(vehicle, settings)

    def _setup(self, vehicle: Vehicle, settings: MpcSettings) -> None:
        import casadi as ca

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # do-mpc warns that its optional opcua part is absent
            import do_mpc

        n = settings.horizon
        w = settings.weights
        p = vehicle.params
        model = do_mpc.model.Model("discrete", "SX")
        x = model.set_variable("_x", "x", (5, 1))
        u = model.set_variable("_u", "u", (2, 1))
        ref = model.set_variable("_tvp", "ref", (7, 1))
        vmax = model.set_variable("_tvp", "vmax")
        theta = model.set_variable("_tvp", "theta")
        alat = model.set_variable("_tvp", "alat")
        model.set_rhs("x", vehicle.rk4(x, u, theta, settings.dt))
        model.setup()

        def stage_cost(xx, r, scale):
            err = xx[:2] - r[:2]
            cross = -r[3] * err[0] + r[2] * err[1]
            along = r[2] * err[0] + r[3] * err[1]
            heading = (ca.cos(xx[2]) - r[2]) ** 2 + (ca.sin(xx[2]) - r[3]) ** 2
            tracking = (
                w.cross_track * pseudo_huber(cross, w.huber)
                + r[5] * pseudo_huber(along, w.huber)
                + r[6] * heading
            )
            return scale * tracking + w.speed * (xx[3] - r[4]) ** 2 + w.steer * xx[4] ** 2

        mpc = do_mpc.controller.MPC(model)
        mpc.settings.n_horizon = n
        mpc.settings.t_step = settings.dt
        mpc.settings.n_robust = 0
        mpc.settings.store_full_solution = False
        mpc.settings.nlpsol_opts = {
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "print_time": 0,
            "ipopt.tol": settings.tolerance,
        }
        lterm = stage_cost(x, ref, 1.0) + w.accel * u[0] ** 2 + w.steer_rate * u[1] ** 2
        mpc.set_objective(lterm=lterm, mterm=stage_cost(x, ref, w.terminal))
        mpc.set_rterm(u=np.zeros(2))
        big = 1e9
        mpc.bounds["lower", "_x", "x"] = np.array([-big, -big, -big, 0.0, -p.max_steer])
        mpc.bounds["upper", "_x", "x"] = np.array([big, big, big, p.max_speed, p.max_steer])
        mpc.bounds["lower", "_u", "u"] = np.array([-p.max_brake, -p.max_steer_rate])
        mpc.bounds["upper", "_u", "u"] = np.array([p.max_accel, p.max_steer_rate])
        mpc.set_nl_cons("speed_cap", x[3] - vmax, ub=0.0)
        a_lat = vehicle.lateral_accel(x)
        for name, expr in (("lat_hi", a_lat - alat), ("lat_lo", -a_lat - alat)):
            mpc.set_nl_cons(name, expr, ub=0.0, soft_constraint=True, penalty_term_cons=w.slack_l1)
        self._template = mpc.get_tvp_template()
        mpc.set_tvp_fun(lambda _t: self._template)
        mpc.setup()
        self._mpc = mpc
        self._n = n
        self._started = False

    def step(self, data: StageData) -> tuple[np.ndarray, float]:
        """Solve the problem described by ``data``; returns the input and the wall time (ms)."""
        start = time.perf_counter()
        t = self._template
        for k in range(self._n + 1):
            t["_tvp", k, "ref"] = np.r_[
                data.points[k], data.tangents[k], data.speeds[k],
                data.along_weight, data.heading_weight,
            ]  # fmt: skip
            # stage 0 is the fixed initial state: its bound only has to admit it
            t["_tvp", k, "vmax"] = data.speed_bounds[k - 1] if k else data.state[3] + 10.0
            t["_tvp", k, "theta"] = data.traction
            t["_tvp", k, "alat"] = data.lateral_limit
        if not self._started:
            self._mpc.x0 = data.state
            self._mpc.set_initial_guess()
            self._started = True
        with legacy_numpy_mode():
            u = np.asarray(self._mpc.make_step(data.state), dtype=float).ravel()
        return u, (time.perf_counter() - start) * 1e3

    @property
    def status(self) -> str:
        return str(self._mpc.solver_stats.get("return_status", "unknown"))


def run(steps: int, seed: int, with_dompc: bool) -> dict[str, float | int | str | bool | None]:
    """Run the closed loop and return the figures."""
    rng = np.random.default_rng(seed)
    vehicle = Vehicle()
    settings = MpcSettings()
    built = time.perf_counter()
    mpc = Mpc(vehicle, settings)
    mhe = Mhe(vehicle)
    build_s = time.perf_counter() - built
    gc.collect()
    gc.freeze()  # setup objects are not rescanned by every collection during the loop
    path = curved_path()
    truth = np.array([0.0, 0.0, math.atan2(3.0 * 2 * math.pi / 20.0, 1.0), 0.0, 0.0])
    u = np.zeros(2)
    mpc_ms, mhe_ms, dompc_ms, u_gap = [], [], [], []
    mpc_cpu, mhe_cpu, dompc_cpu = [], [], []
    solvers: dict[str, int] = {}
    theta_err, pos_err, speed_err, cross_track, excess = [], [], [], [], []
    dompc_fail = 0
    problems: list[tuple[StageData, np.ndarray]] = []
    for k in range(steps):
        noise = rng.normal(0.0, 1.0, 4)
        meas_x = truth[0] + SIGMA["position"] * noise[0]
        meas_y = truth[1] + SIGMA["position"] * noise[1]
        if k in OUTLIER_STEPS:
            meas_x += OUTLIER_STEPS[k][0]
            meas_y += OUTLIER_STEPS[k][1]
        yaw = math.remainder(truth[2] + SIGMA["yaw"] * noise[2], 2 * math.pi)
        meas = Measurement(
            t=k * DT,
            x=meas_x,
            y=meas_y,
            yaw=float("nan") if k == NAN_YAW_STEP else yaw,
            speed=truth[3] + SIGMA["speed"] * noise[3],
        )
        cpu = time.thread_time()
        est = mhe.step(meas, u, DT if k else 0.0)
        mhe_cpu.append((time.thread_time() - cpu) * 1e3)
        mhe_ms.append(est.solve_ms)
        if k >= steps // 2:
            theta_err.append(abs(est.theta - TRUE_TRACTION))
        pos_err.append(math.hypot(*(est.state[:2] - truth[:2])))
        speed_err.append(abs(est.state[3] - truth[3]))

        cap, cap_start = cap_at(k, steps)
        near = int(np.argmin(np.hypot(*(path - est.state[:2]).T)))
        window = path[near : near + 150]
        cpu = time.thread_time()
        sol = mpc.step(est.state, window, cap, est.theta)
        mpc_cpu.append((time.thread_time() - cpu) * 1e3)
        mpc_ms.append(sol.solve_ms)
        solvers[sol.solver] = solvers.get(sol.solver, 0) + 1
        if with_dompc:
            problems.append((mpc.stage_data(est.state, window, cap, est.theta), sol.u))
        u = sol.u
        truth = vehicle.step(truth, u, TRUE_TRACTION, DT)
        j = int(np.argmin(np.hypot(*(path - truth[:2]).T)))
        cross_track.append(float(np.hypot(*(path[j] - truth[:2]))))
        if (k + 1 - cap_start) * DT > 1.0:
            excess.append(truth[3] - cap)

    # do-mpc is built after our loop and solves the recorded problems in the same order
    # (warm-starting itself), so neither controller's objects or caches disturb the other
    peer = DoMpcPeer(vehicle, settings) if with_dompc else None
    gc.collect()
    gc.freeze()
    for data, ours in problems if peer is not None else []:
        try:
            cpu = time.thread_time()
            u_peer, ms = peer.step(data)
            dompc_cpu.append((time.thread_time() - cpu) * 1e3)
            dompc_ms.append(ms)
            u_gap.append(np.abs(u_peer - ours))
            if not peer.status.startswith("Solve_Succeeded"):
                dompc_fail += 1
        except RuntimeError:
            dompc_fail += 1

    gc.unfreeze()
    mpc_arr = np.array(mpc_ms)
    result: dict[str, float | int | str | bool | None] = {
        "steps": steps,
        "seed": seed,
        "mpc_median_ms": float(np.median(mpc_arr)),
        "mpc_p99_ms": float(np.percentile(mpc_arr, 99)),
        "mpc_max_ms": float(mpc_arr.max()),
        "failures": solvers.get("safe_stop", 0),
        "ipopt_fallbacks": solvers.get("ipopt", 0),
        "cap_violation_mps": float(max(0.0, max(excess))),
        "speed_minus_cap_max_mps": float(max(excess)),
        "dompc_median_ms": float(np.median(dompc_ms)) if dompc_ms else None,
        "dompc_p99_ms": float(np.percentile(dompc_ms, 99)) if dompc_ms else None,
        "dompc_failures": dompc_fail if with_dompc else None,
        "speedup_vs_dompc": float(np.median(dompc_ms) / np.median(mpc_arr)) if dompc_ms else None,
        "dompc_accel_gap_mean": float(np.mean([g[0] for g in u_gap])) if u_gap else None,
        "dompc_steer_rate_gap_mean": float(np.mean([g[1] for g in u_gap])) if u_gap else None,
        "mpc_median_cpu_ms": float(np.median(mpc_cpu)),
        "mpc_p99_cpu_ms": float(np.percentile(mpc_cpu, 99)),
        "dompc_median_cpu_ms": float(np.median(dompc_cpu)) if dompc_cpu else None,
        "mhe_median_ms": float(np.median(mhe_ms)),
        "mhe_p99_ms": float(np.percentile(mhe_ms, 99)),
        "mhe_median_cpu_ms": float(np.median(mhe_cpu)),
        "theta_error": float(np.mean(theta_err)),
        "mhe_position_error_m": float(np.mean(pos_err[10:])),
        "mhe_speed_error_mps": float(np.mean(speed_err[10:])),
        "cross_track_mean_m": float(np.mean(cross_track)),
        "cross_track_max_m": float(np.max(cross_track)),
        "distance_m": float(truth[0]),
        "mpc_compiled": bool(mpc.compiled.get("fatrop", False)),
        "mhe_compiled": bool(mhe.compiled.get("fatrop", False)),
        "build_s": build_s,
        "load_average_1min": os.getloadavg()[0],
    }
    return result


TARGETS = {
    "mpc_median_ms": ("<=", 1.5),
    "mpc_p99_ms": ("<=", 4.0),
    "speedup_vs_dompc": (">=", 5.0),
    "failures": ("<=", 0),
    "cap_violation_mps": ("<=", 0.05),
    "mhe_median_ms": ("<=", 2.0),
    "theta_error": ("<=", 0.05),
}


def print_table(result: dict) -> None:
    """Print the figures with their targets."""
    print(f"{'figure':<28}{'value':>12}  target")
    for key, value in result.items():
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        target = ""
        if key in TARGETS and value is not None:
            op, bound = TARGETS[key]
            passed = value <= bound if op == "<=" else value >= bound
            target = f"{op} {bound}  {'ok' if passed else 'MISSED'}"
        print(f"{key:<28}{text:>12}  {target}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write the figures to this JSON file")
    parser.add_argument("--steps", type=int, default=1000, help="closed-loop steps (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="measurement-noise seed")
    parser.add_argument("--no-dompc", action="store_true", help="skip the do-mpc peer")
    args = parser.parse_args(argv)
    if args.steps < 30:
        parser.error("--steps must be at least 30")
    if not args.no_dompc and importlib.util.find_spec("do_mpc") is None:
        print(
            "do-mpc is not installed: install it with pip install 'adverbnav[dev]', "
            "or run with --no-dompc.",
            file=sys.stderr,
        )
        return 2
    result = run(args.steps, args.seed, not args.no_dompc)
    print_table(result)
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(result, indent=2) + "\n")
        os.replace(tmp, args.json)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
