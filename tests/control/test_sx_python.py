"""CasADi SX functions as Python: the very bits CasADi gives, or no translation."""

from __future__ import annotations

import casadi as ca
import numpy as np

from adverbnav.control.sx_python import python_function
from adverbnav.control.vehicle import NX, Vehicle


def test_the_vehicle_step_gives_casadis_bits_on_random_states():
    vehicle = Vehicle()
    assert vehicle._step_python is not None  # the numeric step takes the Python path
    rng = np.random.default_rng(11)
    for _ in range(3000):
        x = rng.normal(0.0, 3.0, NX)
        u = rng.normal(0.0, 2.0, 2)
        theta, dt = rng.uniform(0.0, 1.5), rng.choice([0.01, 0.1, rng.uniform(0.0, 0.3)])
        want = np.asarray(vehicle.step_function(x, u, theta, dt), float).reshape(NX)
        assert np.array_equal(vehicle.step(x, u, theta, dt), want)


def test_non_finite_states_answer_as_casadi_does():
    vehicle = Vehicle()
    for x in ([0, 0, np.inf, 1, 0], [0, 0, 0, np.nan, 0], [0, 0, 0, 1, np.inf]):
        want = np.asarray(vehicle.step_function(x, [0.5, 0.1], 1.0, 0.1), float).reshape(NX)
        assert np.array_equal(vehicle.step(x, [0.5, 0.1], 1.0, 0.1), want, equal_nan=True)


def test_every_listed_operation_matches_and_others_are_not_translated():
    x = ca.SX.sym("x", 2)
    y = ca.SX.sym("y")
    out = ca.vertcat(
        -x[0] + 2 * x[1] - y / 3, ca.sin(x[0]) * ca.cos(y), ca.tan(x[1]) ** 2,
        ca.atan(x[0]), ca.sqrt(y * y + 1), ca.exp(-y),
    )  # fmt: skip
    f = ca.Function("f", [x, y], [out])
    fast = python_function(f)
    assert fast is not None
    for a, b, c in np.random.default_rng(2).normal(0.0, 1.0, (200, 3)):
        want = np.asarray(f([a, b], c), float).ravel()
        assert np.array_equal(np.array(fast([a, b], [c])[0]), want)
    assert python_function(ca.Function("g", [y], [ca.log(y)])) is None
    mx = ca.MX.sym("m")
    assert python_function(ca.Function("h", [mx], [2 * mx])) is None
