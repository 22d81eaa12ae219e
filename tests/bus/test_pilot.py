"""The pilot on hand-made messages: what makes it step, hold or wait."""

from __future__ import annotations

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.pilot import Pilot
from adverbnav.geometry.camera import CameraConfig
from adverbnav.plan import Plan
from adverbnav.sim import Sim


def test_a_frame_held_for_odometry_is_taken_when_it_comes_again() -> None:
    """Lock-step robots (``sim serve``) send an unanswered frame again with the same stamp: a
    frame held because odometry had not come yet must not count as seen, or the robot waits
    for ever (seen once in CI: the drive over the bus never moved)."""
    from adverbnav.perception.segmenter import create

    sim = Sim("short_road", seed=0)
    obs = sim.reset()
    segmenter = create("lseg-mini")
    try:
        pilot = Pilot(segmenter)
        pilot.camera_info(convert.camera_info(CameraConfig(), 0.0))
        pilot.set_plan(Plan.from_dict({"legs": [{"terrain": ["asphalt road"], "speed": 1.0}]}))
        datum = convert.Datum()
        x, y, yaw, v = sim.truth.state[:4]
        assert pilot.measurement(convert.navsat(x, y, obs.t, datum, 0.03), "fix")
        assert pilot.measurement(convert.imu(yaw, obs.t, 0.01), "imu")
        frame = convert.image_msg(obs.image, obs.t)
        assert pilot.frame(frame) is None
        assert pilot.held == "odometry silent"
        assert pilot.measurement(convert.odometry(v, obs.t, 0.02), "odom")
        step = pilot.frame(frame)  # the same frame, sent again
        assert step is not None and pilot.held is None
        assert np.isfinite(step.step.state).all()
        assert pilot.frame(frame) is None  # now it is a repeat
        assert pilot.gate.dropped == {"camera": 1}
    finally:
        segmenter.close()
