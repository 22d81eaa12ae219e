"""The navigator's state estimate: merging measurements, and the model when the MHE fails."""

from __future__ import annotations

import numpy as np

from adverbnav.control.mhe import Mhe, MheSettings
from adverbnav.control.vehicle import Vehicle
from adverbnav.messages import Measurement
from adverbnav.navigator.estimate import StateEstimate, merge


def test_merge_keeps_the_newest_value_of_each_field():
    merged = merge(
        [Measurement(t=0.0, x=1.0, y=2.0, speed=0.5), Measurement(t=0.05, x=1.1, yaw=0.2)], 0.1
    )
    assert (merged.t, merged.x, merged.y, merged.yaw, merged.speed) == (0.1, 1.1, 2.0, 0.2, 0.5)


def test_the_first_position_starts_the_state_and_the_mhe_follows_it():
    vehicle = Vehicle()
    estimate = StateEstimate(vehicle, Mhe(vehicle, MheSettings()), 0.1)
    x = 0.0
    for k in range(15):
        x += 0.1
        m = Measurement(t=0.1 * k, x=x, y=0.0, yaw=0.0, speed=1.0)
        assert estimate.update([m], np.array([0.0, 0.0]), 0.1 * k) is None
    assert abs(estimate.state[0] - x) < 0.2 and abs(estimate.state[3] - 1.0) < 0.2
    assert 0.2 <= estimate.theta <= 1.5
    estimate.reset()
    assert estimate.state is None and estimate.theta == 1.0
