"""MHE: convergence on simulated data, outlier gating, rejected NaN, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.control import Mhe, MheSettings, Vehicle
from adverbnav.errors import ConfigError
from adverbnav.messages import Measurement

TRUE_THETA = 0.7
DT = 0.1


def inputs(k: int) -> np.ndarray:
    """Accelerate, cruise, brake, accelerate again, while weaving (excites speed and yaw)."""
    accel = 1.5 if k % 60 < 15 else (-1.5 if 30 <= k % 60 < 40 else 0.0)
    return np.array([accel, 0.6 * math.cos(0.4 * k)])


def simulate(vehicle: Vehicle, steps: int, seed: int = 1):
    """True states, applied inputs and noisy measurements of a drive with traction 0.7."""
    rng = np.random.default_rng(seed)
    x = np.array([0.0, 0.0, 0.3, 0.5, 0.0])
    truth, us, meas = [], [], []
    u = np.zeros(2)
    for k in range(steps):
        n = rng.normal(size=4)
        meas.append(
            Measurement(
                t=k * DT,
                x=x[0] + 0.05 * n[0],
                y=x[1] + 0.05 * n[1],
                yaw=math.remainder(x[2] + 0.02 * n[2], 2 * math.pi),
                speed=x[3] + 0.05 * n[3],
            )
        )
        truth.append(x.copy())
        us.append(u.copy())  # input held since the previous sample
        u = inputs(k)
        x = vehicle.step(x, u, TRUE_THETA, DT)
    return np.array(truth), us, meas


def feed(mhe: Mhe, us: list[np.ndarray], meas: list[Measurement]) -> list:
    """Run the estimator over a recorded drive (the first sample has no interval before it)."""
    return [mhe.step(m, u, DT if k else 0.0) for k, (u, m) in enumerate(zip(us, meas, strict=True))]


def test_converges_on_simulated_data(mhe: Mhe, vehicle: Vehicle) -> None:
    truth, us, meas = simulate(vehicle, 200)
    estimates = feed(mhe, us, meas)
    assert all(e.ok for e in estimates), [e.status for e in estimates if not e.ok][:3]
    late = range(120, 200)
    theta_error = np.mean([abs(estimates[k].theta - TRUE_THETA) for k in late])
    pos_error = np.mean([np.hypot(*(estimates[k].state[:2] - truth[k, :2])) for k in late])
    speed_error = np.mean([abs(estimates[k].state[3] - truth[k, 3]) for k in late])
    steer_error = np.mean([abs(estimates[k].state[4] - truth[k, 4]) for k in late])
    yaw_error = np.mean(
        [abs(math.remainder(estimates[k].state[2] - truth[k, 2], 2 * math.pi)) for k in late]
    )
    assert theta_error < 0.05
    assert pos_error < 0.05  # below the 0.05 m measurement noise
    assert speed_error < 0.04
    assert yaw_error < 0.02
    assert steer_error < 0.03  # never measured: inferred from the steering rates and yaw


def test_ignores_an_outlier(mhe: Mhe, vehicle: Vehicle) -> None:
    truth, us, meas = simulate(vehicle, 80)
    jump = 60
    bad = meas[jump]
    meas[jump] = Measurement(t=bad.t, x=bad.x + 4.0, y=bad.y - 3.0, yaw=bad.yaw, speed=bad.speed)
    estimates = feed(mhe, us, meas)
    assert "gated position" in estimates[jump].status
    for k in range(jump, 80):
        assert np.hypot(*(estimates[k].state[:2] - truth[k, :2])) < 0.15


def test_rejects_nan_and_inf_fields(mhe: Mhe, vehicle: Vehicle) -> None:
    truth, us, meas = simulate(vehicle, 40)
    m = meas[30]
    meas[30] = Measurement(t=m.t, x=m.x, y=m.y, yaw=float("nan"), speed=float("inf"))
    meas[31] = Measurement(t=meas[31].t, x=float("nan"), y=meas[31].y)
    estimates = feed(mhe, us, meas)
    assert "rejected non-finite yaw" in estimates[30].status
    assert "rejected non-finite speed" in estimates[30].status
    assert "rejected non-finite x" in estimates[31].status
    for e in estimates[30:]:
        assert e.ok and np.all(np.isfinite(e.state))
    assert np.hypot(*(estimates[31].state[:2] - truth[31, :2])) < 0.15


def test_waits_for_a_position_fix(mhe: Mhe) -> None:
    first = mhe.step(Measurement(t=0.0, yaw=0.1, speed=0.0), np.zeros(2), 0.0)
    assert not first.ok and "position" in first.status
    second = mhe.step(Measurement(t=0.1, x=1.0, y=2.0, yaw=0.1, speed=0.0), np.zeros(2), 0.1)
    assert second.ok and np.allclose(second.state[:2], [1.0, 2.0])


def test_restarts_after_a_persistent_jump(mhe: Mhe, vehicle: Vehicle) -> None:
    """A fix that moves by metres and stays there was right: the estimator follows it."""
    truth, us, meas = simulate(vehicle, 60)
    shifted = [
        Measurement(t=m.t, x=m.x + 5.0, y=m.y, yaw=m.yaw, speed=m.speed) if k >= 30 else m
        for k, m in enumerate(meas)
    ]
    estimates = feed(mhe, us, shifted)
    reinit = mhe.settings.reinit_after
    assert "restarted" in estimates[30 + reinit - 1].status
    assert abs(estimates[-1].state[0] - (truth[-1, 0] + 5.0)) < 0.2


def test_missing_fields_and_bad_inputs_do_not_raise(mhe: Mhe) -> None:
    mhe.step(Measurement(t=0.0, x=0.0, y=0.0, yaw=0.0, speed=1.0), np.zeros(2), 0.0)
    e = mhe.step(Measurement(t=0.1, speed=1.0), [float("nan"), 0.0], 0.1)
    assert e.ok and "non-finite input" in e.status
    e = mhe.step(Measurement(t=0.2, x=0.2, y=0.0), np.zeros(2), float("nan"))
    assert e.ok and "invalid dt" in e.status
    assert np.all(np.isfinite(e.state))


def test_same_inputs_same_outputs(mhe: Mhe, vehicle: Vehicle) -> None:
    _, us, meas = simulate(vehicle, 50)
    first = feed(mhe, us, meas)
    mhe.reset()
    second = feed(mhe, us, meas)
    assert all(
        np.array_equal(a.state, b.state) and a.theta == b.theta
        for a, b in zip(first, second, strict=True)
    )


@pytest.mark.parametrize(
    "kwargs",
    [{"horizon": 1}, {"sigma_yaw": 0.0}, {"theta_bounds": (1.2, 1.5)}, {"reinit_after": 0}],
)
def test_bad_settings_raise_config_error(kwargs: dict) -> None:
    with pytest.raises(ConfigError):
        MheSettings(**kwargs)


def test_fatrop_and_ipopt_find_the_same_estimate(mhe: Mhe, vehicle: Vehicle) -> None:
    """The same least-squares problem, two solvers: a check on the stage formulation."""
    _, us, meas = simulate(vehicle, 40)
    fatrop = feed(mhe, us, meas)
    ipopt = feed(Mhe(vehicle, MheSettings(solver="ipopt", jit=False)), us, meas)
    assert all(e.status.startswith("fatrop") for e in fatrop[1:])
    assert all(e.status.startswith("ipopt") for e in ipopt[1:])
    for a, b in zip(fatrop, ipopt, strict=True):
        assert np.allclose(a.state, b.state, atol=1e-5) and abs(a.theta - b.theta) < 1e-5


def test_traction_is_held_without_excitation(mhe: Mhe, vehicle: Vehicle) -> None:
    """Cruising gives no evidence about traction: the estimate stays where it was."""
    rng = np.random.default_rng(3)
    x = np.array([0.0, 0.0, 0.0, 1.5, 0.0])
    u = np.zeros(2)
    for k in range(120):
        n = rng.normal(size=4)
        m = Measurement(
            t=k * DT, x=x[0] + 0.05 * n[0], y=x[1] + 0.05 * n[1], yaw=x[2] + 0.02 * n[2],
            speed=x[3] + 0.05 * n[3],
        )  # fmt: skip
        e = mhe.step(m, u, DT if k else 0.0)
        u = np.array([0.1 * rng.normal(), 0.3 * math.sin(0.2 * k)])
        x = vehicle.step(x, u, TRUE_THETA, DT)
    assert abs(e.theta - mhe.settings.initial_theta) < 1e-3
    assert abs(e.state[3] - x[3]) < 0.1
