"""NMPC: constraints on the solution, braking under a lowered cap, fallback and safe stop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from adverbnav.control import Mpc, MpcSettings, MpcWeights, Vehicle
from adverbnav.control.solver import cache_dir
from adverbnav.errors import ConfigError

TRACTION = 0.7


def curve(length: float = 60.0) -> np.ndarray:
    s = np.arange(0.0, length, 0.1)
    return np.column_stack([s, 2.0 * np.sin(2 * np.pi * s / 15.0)])


def window(path: np.ndarray, position: np.ndarray, ahead: int = 150) -> np.ndarray:
    i = int(np.argmin(np.hypot(*(path - position).T)))
    return path[i : i + ahead]


def test_constraints_hold_on_the_solution(mpc: Mpc, vehicle: Vehicle) -> None:
    p = vehicle.params
    state = np.array([0.0, 0.5, 0.3, 1.0, 0.1])
    cap = 2.0
    sol = mpc.step(state, curve()[:150], cap, TRACTION)
    assert sol.ok and sol.solver == "fatrop", sol.status
    pred = sol.predicted
    assert pred.shape == (mpc.settings.horizon + 1, 5)
    assert np.allclose(pred[0], state)
    # the first predicted step is the model's answer to the returned input
    assert np.allclose(pred[1], vehicle.step(state, sol.u, TRACTION, mpc.settings.dt), atol=1e-6)
    assert -p.max_brake - 1e-6 <= sol.u[0] <= p.max_accel + 1e-6
    assert abs(sol.u[1]) <= p.max_steer_rate + 1e-6
    assert np.all(pred[1:, 3] >= -1e-6) and np.all(pred[1:, 3] <= cap + 1e-6)
    assert np.all(np.abs(pred[1:, 4]) <= p.max_steer + 1e-6)
    steer_rate = np.diff(pred[:, 4]) / mpc.settings.dt
    assert np.all(np.abs(steer_rate) <= p.max_steer_rate + 1e-5)
    data = mpc.stage_data(state, curve()[:150], cap, TRACTION)
    a_lat = pred[1:, 3] ** 2 * np.tan(pred[1:, 4]) / p.wheelbase
    assert np.all(np.abs(a_lat) <= data.lateral_limit + 1e-4)


def test_lateral_limit_binds_on_a_tight_turn(mpc: Mpc, vehicle: Vehicle) -> None:
    """A 1.5 m radius turn at 3 m/s would need 6 m/s^2; the MPC slows or widens instead."""
    theta = np.linspace(0, math.pi, 60)
    turn = np.column_stack([1.5 * np.sin(theta), 1.5 - 1.5 * np.cos(theta)])
    path = np.vstack([np.column_stack([np.linspace(-6, 0, 30), np.zeros(30)]), turn[1:]])
    state = np.array([-6.0, 0.0, 0.0, 3.0, 0.0])
    limit = mpc.stage_data(state, path, 3.0, TRACTION).lateral_limit
    worst = 0.0
    for _ in range(40):
        sol = mpc.step(state, window(path, state[:2]), 3.0, TRACTION)
        assert sol.ok, sol.status
        state = vehicle.step(state, sol.u, TRACTION, mpc.settings.dt)
        worst = max(worst, abs(state[3] ** 2 * math.tan(state[4]) / vehicle.params.wheelbase))
    assert limit < 6.0
    assert worst <= limit * 1.05


def test_cap_below_current_speed_brakes_without_failure(mpc: Mpc, vehicle: Vehicle) -> None:
    state = np.array([0.0, 0.0, 0.0, 3.0, 0.0])
    path = np.column_stack([np.linspace(0, 80, 801), np.zeros(801)])
    speeds = []
    for k in range(20):
        sol = mpc.step(state, window(path, state[:2]), 1.0, TRACTION)
        assert sol.ok and sol.solver == "fatrop", sol.status
        if k == 0:
            assert sol.u[0] < -0.9 * vehicle.params.max_brake
            bounds = mpc.stage_data(state, window(path, state[:2]), 1.0, TRACTION).speed_bounds
            assert bounds[0] > 1.0  # the bound starts near the current speed and falls
            assert np.all(sol.predicted[1:, 3] <= bounds + 1e-6)
            assert sol.predicted[-1, 3] <= 1.0 + 1e-6
        state = vehicle.step(state, sol.u, TRACTION, mpc.settings.dt)
        speeds.append(state[3])
    # 2 m/s at traction 0.7 * 4 m/s^2 braking takes about 0.72 s
    assert speeds[9] <= 1.0 + 0.02
    assert max(speeds[10:]) <= 1.0 + 1e-3


def test_goal_point_is_reached_and_the_car_stops(mpc: Mpc, vehicle: Vehicle) -> None:
    state = np.array([0.0, 0.0, 0.0, 0.0, 0.0])
    goal = np.array([6.0, 2.0])
    for _ in range(120):
        sol = mpc.step(state, goal, 2.0, 1.0)
        assert sol.ok, sol.status
        state = vehicle.step(state, sol.u, 1.0, mpc.settings.dt)
    assert np.hypot(*(state[:2] - goal)) < 0.3
    assert abs(state[3]) < 0.1


def test_path_is_tracked_closely(mpc: Mpc, vehicle: Vehicle) -> None:
    path = curve()
    state = np.array([0.0, 0.3, 0.6, 0.0, 0.0])
    errors = []
    for _ in range(100):
        sol = mpc.step(state, window(path, state[:2]), 2.0, TRACTION)
        assert sol.ok, sol.status
        state = vehicle.step(state, sol.u, TRACTION, mpc.settings.dt)
        errors.append(np.min(np.hypot(*(path - state[:2]).T)))
    assert state[0] > 12.0
    assert max(errors[20:]) < 0.15


def test_ipopt_takes_over_when_fatrop_fails(vehicle: Vehicle) -> None:
    starved = Mpc(vehicle, MpcSettings(max_iter=1))
    sol = starved.step(np.array([0.0, 0.5, 0.0, 1.0, 0.0]), curve()[:150], 2.0, TRACTION)
    assert sol.ok and sol.solver == "ipopt"
    assert "fatrop" in sol.status


def test_every_solver_failing_gives_a_safe_stop(vehicle: Vehicle) -> None:
    starved = Mpc(vehicle, MpcSettings(max_iter=1, fallback_max_iter=1))
    state = np.array([0.0, 0.5, 0.0, 2.0, 0.2])
    sol = starved.step(state, curve()[:150], 2.0, TRACTION)
    assert not sol.ok and sol.solver == "safe_stop"
    assert "fatrop" in sol.status and "ipopt" in sol.status
    assert sol.u[0] == -vehicle.params.max_brake and sol.u[1] == 0.0
    assert np.all(np.diff(sol.predicted[:, 3]) <= 0) and sol.predicted[-1, 3] == 0.0
    assert np.allclose(sol.predicted[:, 4], 0.2)


@pytest.mark.parametrize(
    ("state", "target", "cap", "traction", "reason"),
    [
        ([0.0, 0.0, np.nan, 1.0, 0.0], [5.0, 0.0], 1.0, 1.0, "state"),
        ([0.0, 0.0, 0.0, 1.0], [5.0, 0.0], 1.0, 1.0, "state"),
        ([0.0, 0.0, 0.0, 1.0, 0.0], [[5.0, 0.0, 1.0]], 1.0, 1.0, "target"),
        ([0.0, 0.0, 0.0, 1.0, 0.0], [np.inf, 0.0], 1.0, 1.0, "target"),
        ([0.0, 0.0, 0.0, 1.0, 0.0], [5.0, 0.0], -1.0, 1.0, "speed_cap"),
        ([0.0, 0.0, 0.0, 1.0, 0.0], [5.0, 0.0], 1.0, float("nan"), "traction"),
        ("not a state", [5.0, 0.0], 1.0, 1.0, "state"),
    ],
)
def test_invalid_inputs_give_a_safe_stop_not_an_exception(
    mpc: Mpc, state: object, target: object, cap: float, traction: float, reason: str
) -> None:
    sol = mpc.step(state, target, cap, traction)  # type: ignore[arg-type]
    assert not sol.ok and sol.solver == "safe_stop"
    assert reason in sol.status
    assert sol.u[0] <= 0.0 and sol.u[1] == 0.0


def test_same_inputs_same_outputs(mpc: Mpc, vehicle: Vehicle) -> None:
    def rollout() -> np.ndarray:
        mpc.reset()
        state = np.array([0.0, 0.2, 0.4, 0.5, 0.0])
        out = []
        for _ in range(15):
            sol = mpc.step(state, window(curve(), state[:2]), 2.5, TRACTION)
            out.append(np.concatenate([sol.u, sol.predicted.ravel()]))
            state = vehicle.step(state, sol.u, TRACTION, 0.1)
        return np.array(out)

    assert np.array_equal(rollout(), rollout())


def test_compiled_and_plain_solvers_agree(mpc: Mpc, vehicle: Vehicle) -> None:
    plain = Mpc(vehicle, MpcSettings(jit=False))
    assert plain.compiled == {"fatrop": False, "ipopt": False}
    state = np.array([0.0, 0.4, 0.2, 1.2, -0.1])
    a = mpc.step(state, curve()[:150], 2.0, TRACTION)
    b = plain.step(state, curve()[:150], 2.0, TRACTION)
    assert a.ok and b.ok
    assert np.allclose(a.u, b.u, atol=1e-6) and np.allclose(a.predicted, b.predicted, atol=1e-6)


def test_compiled_code_is_cached(mpc: Mpc) -> None:
    if not mpc.compiled["fatrop"]:
        pytest.skip("no C compiler: the plain solver is used")
    libraries = sorted(cache_dir().glob("adverbnav_mpc_fatrop_*.so"))
    assert libraries
    before = {path: path.stat().st_mtime_ns for path in libraries}
    again = Mpc(mpc.vehicle, MpcSettings())
    assert again.compiled["fatrop"]
    assert {path: path.stat().st_mtime_ns for path in libraries} == before


@pytest.mark.parametrize(
    "kwargs",
    [
        {"horizon": 1},
        {"dt": 0.0},
        {"solver": "qpoases"},
        {"lateral_margin": -1},
        {"brake_share": 2},
    ],
)
def test_bad_settings_raise_config_error(kwargs: dict) -> None:
    with pytest.raises(ConfigError):
        MpcSettings(**kwargs)


@pytest.mark.parametrize("kwargs", [{"cross_track": -1.0}, {"huber": 0.0}, {"speed": float("nan")}])
def test_bad_weights_raise_config_error(kwargs: dict) -> None:
    with pytest.raises(ConfigError):
        MpcWeights(**kwargs)


def test_solvers_print_nothing(vehicle: Vehicle, capfd: pytest.CaptureFixture[str]) -> None:
    starved = Mpc(vehicle, MpcSettings(max_iter=1))  # fatrop fails, ipopt answers
    sol = starved.step(np.array([0.0, 0.5, 0.0, 1.0, 0.0]), curve()[:150], 2.0, TRACTION)
    assert sol.solver == "ipopt"
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_without_a_compiler_the_plain_solver_runs(
    vehicle: Vehicle, monkeypatch: pytest.MonkeyPatch, tmp_path
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))  # no gcc or cc to be found
    plain = Mpc(vehicle, MpcSettings(cache=str(tmp_path / "cache")))
    assert plain.compiled == {"fatrop": False, "ipopt": False}
    sol = plain.step(np.array([0.0, 0.5, 0.0, 1.0, 0.0]), curve()[:150], 2.0, TRACTION)
    assert sol.ok and sol.solver == "fatrop"


def test_goal_at_the_current_position_stops_the_car(mpc: Mpc, vehicle: Vehicle) -> None:
    state = np.array([2.0, 1.0, 0.3, 1.0, 0.0])
    for target in (state[:2].copy(), state[:2].reshape(1, 2).copy()):
        mpc.reset()
        x = state.copy()
        for _ in range(15):
            sol = mpc.step(x, target, 2.0, 1.0)
            assert sol.ok, sol.status
            x = vehicle.step(x, sol.u, 1.0, mpc.settings.dt)
        assert abs(x[3]) < 0.05
        assert np.hypot(*(x[:2] - state[:2])) < 0.6  # stopping from 1 m/s takes a few decimetres


def test_fatrop_and_ipopt_solve_the_same_problem(mpc: Mpc, vehicle: Vehicle) -> None:
    """A check on the stage ordering fatrop relies on: ipopt needs no structure."""
    ipopt = Mpc(vehicle, MpcSettings(solver="ipopt", jit=False, tolerance=1e-6))
    tight = Mpc(vehicle, MpcSettings(tolerance=1e-6))
    for state in ([0.0, 0.4, 0.2, 1.2, -0.1], [0.0, -0.3, -0.4, 2.9, 0.2]):
        tight.reset()  # unrelated problems: both cold
        ipopt.reset()
        a = tight.step(np.array(state), curve()[:150], 2.0, TRACTION)
        b = ipopt.step(np.array(state), curve()[:150], 2.0, TRACTION)
        assert a.solver == "fatrop" and b.solver == "ipopt"
        assert np.allclose(a.u, b.u, atol=1e-4) and np.allclose(a.predicted, b.predicted, atol=1e-4)


@settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    x=st.floats(-20, 20),
    y=st.floats(-20, 20),
    yaw=st.floats(-4, 4),
    v=st.floats(-0.2, 5.0),
    steer=st.floats(-0.6, 0.6),
    cap=st.floats(0.0, 6.0),
    traction=st.floats(0.05, 2.0),
    gx=st.floats(-30, 30),
    gy=st.floats(-30, 30),
)
def test_any_reasonable_input_gives_a_bounded_input(
    mpc: Mpc, x, y, yaw, v, steer, cap, traction, gx, gy
) -> None:
    """Whatever the state, cap and goal: an input within the actuator limits, no exception."""
    p = mpc.vehicle.params
    mpc.reset()
    sol = mpc.step(np.array([x, y, yaw, v, steer]), np.array([gx, gy]), cap, traction)
    assert np.all(np.isfinite(sol.u))
    assert -p.max_brake - 1e-6 <= sol.u[0] <= p.max_accel + 1e-6
    assert abs(sol.u[1]) <= p.max_steer_rate + 1e-6
    if sol.ok:
        assert np.all(sol.predicted[1:, 3] <= max(cap, v) + 1e-6)


def test_cold_starts_toward_goals_ahead_are_solved_by_fatrop(mpc: Mpc) -> None:
    """The navigator's usual case: a goal within 90 degrees of the heading, any speed up to 3.5."""
    rng = np.random.default_rng(7)
    for _ in range(30):
        yaw = rng.uniform(-3, 3)
        state = np.array([*rng.uniform(-5, 5, 2), yaw, rng.uniform(0, 3.5), rng.uniform(-0.3, 0.3)])
        bearing = yaw + rng.uniform(-1.5, 1.5)
        goal = state[:2] + rng.uniform(2, 20) * np.array([np.cos(bearing), np.sin(bearing)])
        mpc.reset()
        sol = mpc.step(state, goal, rng.uniform(0.5, 4.0), rng.uniform(0.3, 1.2))
        assert sol.solver == "fatrop", sol.status


def test_reset_leaves_no_history_behind(mpc: Mpc) -> None:
    """fatrop carries internal state between solves; after a reset, unrelated earlier problems
    must not change the answer to the same inputs."""
    state, goal = np.array([0.0, 0.0, 0.3, 2.0, 0.1]), np.array([10.0, 3.0])
    first = mpc.step(state, goal, 2.0, TRACTION)
    rng = np.random.default_rng(0)
    for _ in range(80):  # hard, unrelated cold problems (some make fatrop struggle)
        mpc.reset()
        x = [
            *rng.uniform(-20, 20, 2),
            rng.uniform(-4, 4),
            rng.uniform(-0.2, 5),
            rng.uniform(-0.6, 0.6),
        ]
        mpc.step(np.array(x), rng.uniform(-30, 30, 2), rng.uniform(0, 6), rng.uniform(0.05, 2))
    mpc.reset()
    again = mpc.step(state, goal, 2.0, TRACTION)
    assert again.status == first.status
    assert np.array_equal(again.u, first.u) and np.array_equal(again.predicted, first.predicted)


def test_an_unwritable_cache_falls_back_to_the_plain_solver(vehicle: Vehicle, tmp_path) -> None:
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the cache folder should be")
    plain = Mpc(vehicle, MpcSettings(cache=str(blocker)))
    assert plain.compiled["fatrop"] is False
    sol = plain.step(np.array([0.0, 0.5, 0.0, 1.0, 0.0]), curve()[:150], 2.0, TRACTION)
    assert sol.ok and sol.solver == "fatrop"
