"""Navigator values <-> ROS 2 messages."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.bus import convert
from adverbnav.control.vehicle import VehicleParams
from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import CameraConfig


def test_datum_round_trip_is_millimetre_exact() -> None:
    datum = convert.Datum(45.5, -73.6)
    for x, y in [(0.0, 0.0), (120.5, -37.25), (-2000.0, 1500.0)]:
        lat, lon = datum.to_fix(x, y)
        assert datum.to_local(lat, lon) == pytest.approx((x, y), abs=1e-6)


def test_measurements_from_sensor_messages() -> None:
    datum = convert.Datum()
    fix = convert.measurement_from_msg(convert.navsat(3.0, -4.0, 1.5, datum, 0.03), datum)
    assert (fix.t, fix.x, fix.y) == pytest.approx((1.5, 3.0, -4.0), abs=1e-6)
    assert fix.yaw is None and fix.speed is None
    imu = convert.measurement_from_msg(convert.imu(-2.5, 1.6, 0.01), datum)
    assert imu.yaw == pytest.approx(-2.5) and imu.x is None
    odom = convert.measurement_from_msg(convert.odometry(1.25, 1.7, 0.02), datum)
    assert odom.speed == 1.25 and odom.x is None
    posed = convert.odometry(1.25, 1.7, 0.02, pose=(4.0, 5.0, 0.3))
    both = convert.measurement_from_msg(posed, datum, odom_pose=True)
    assert (both.x, both.y, both.yaw) == pytest.approx((4.0, 5.0, 0.3))
    unposed = convert.measurement_from_msg(convert.odometry(1.0, 1.7, 0.02), datum, odom_pose=True)
    assert unposed.x is None  # covariance -1: the pose is not measured


def test_no_fix_is_refused() -> None:
    msg = convert.navsat(0.0, 0.0, 1.0, convert.Datum(), 0.03)
    msg.status.status = -1
    with pytest.raises(ValueError, match="no fix"):
        convert.measurement_from_msg(msg, convert.Datum())


def test_twist_then_low_level_loop_gives_the_command_back() -> None:
    params = VehicleParams()
    state = np.array([0.0, 0.0, 0.0, 2.0, 0.1])
    u = np.array([0.8, -0.5])
    twist = convert.twist_from_command(u, state, 0.1, params)
    assert twist.linear.x == pytest.approx(2.08)
    assert twist.angular.z == pytest.approx(2.08 * math.tan(0.05) / params.wheelbase)
    assert convert.action_from_twist(twist, state, 0.1, params) == pytest.approx(u, abs=1e-9)


def test_standstill_twist_holds_the_steering() -> None:
    params = VehicleParams()
    state = np.array([0.0, 0.0, 0.0, 0.0, 0.2])
    twist = convert.twist_from_command(np.array([0.0, 1.0]), state, 0.1, params)
    action = convert.action_from_twist(twist, state, 0.1, params)
    assert action[1] == 0.0 and action[0] == 0.0


def test_ackermann_carries_the_rates_as_limits() -> None:
    msg = convert.ackermann_from_command(
        np.array([-1.0, 0.5]), np.array([0, 0, 0, 1.0, 0.0]), 0.1, VehicleParams(), 2.0
    )
    assert msg.drive.acceleration == 1.0 and msg.drive.steering_angle_velocity == 0.5
    assert msg.drive.speed == pytest.approx(0.9) and msg.drive.steering_angle == pytest.approx(0.05)


def test_ackermann_round_trip_gives_the_command_back() -> None:
    params = VehicleParams()
    state = np.array([0.0, 0.0, 0.0, 1.0, 0.1])
    for u in (np.array([0.8, -0.3]), np.array([-2.0, 0.4])):
        msg = convert.ackermann_from_command(u, state, 0.1, params, 0.0)
        action = convert.action_from_ackermann(msg, state, 0.1, params)
        assert action == pytest.approx(u, abs=1e-5)


def test_ackermann_limits_and_the_stop() -> None:
    params = VehicleParams()
    state = np.array([0.0, 0.0, 0.0, 2.0, 0.2])
    slow = convert.ackermann_stop(0.0, 0.5, steer=0.2)
    assert convert.action_from_ackermann(slow, state, 0.1, params) == pytest.approx([-0.5, 0.0])
    hard = convert.ackermann_stop(0.0, params.max_brake, steer=0.2)
    assert convert.action_from_ackermann(hard, state, 0.1, params)[0] == -params.max_brake
    free = convert.ackermann_stop(0.0, 0.0)  # 0: as fast as the car can
    assert convert.action_from_ackermann(free, state, 0.1, params)[0] == -params.max_brake


def test_camera_info_round_trip_keeps_the_mount() -> None:
    ours = CameraConfig(width=320, height=240, hfov_deg=90.0)
    mount = CameraConfig(height_m=0.4, pitch_deg=20.0)
    back = convert.camera_config_from_info(convert.camera_info(ours, 0.0), mount)
    assert (back.width, back.height) == (320, 240)
    assert back.hfov_deg == pytest.approx(90.0)
    assert (back.height_m, back.pitch_deg) == (0.4, 20.0)


def test_off_centre_camera_is_refused_with_a_sentence() -> None:
    info = convert.camera_info(CameraConfig(), 0.0)
    info.k[2] = 10.0
    with pytest.raises(ConfigError, match="centred principal point"):
        convert.camera_config_from_info(info, CameraConfig())


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "mono8"])
def test_image_encodings(encoding: str) -> None:
    rgb = np.random.default_rng(1).integers(0, 255, (4, 5, 3), dtype=np.uint8)
    msg = convert.image_msg(rgb, 0.0)
    if encoding == "bgr8":
        msg.data = np.ascontiguousarray(rgb[..., ::-1]).reshape(-1)
        msg.encoding = "bgr8"
    if encoding == "mono8":
        msg.data = np.ascontiguousarray(rgb[..., 0]).reshape(-1)
        msg.encoding, msg.step = "mono8", 5
    out = convert.image_from_msg(msg)
    expected = np.repeat(rgb[..., :1], 3, axis=2) if encoding == "mono8" else rgb
    assert np.array_equal(out, expected)


def test_png_is_lossless_and_unknown_encodings_are_refused() -> None:
    rgb = np.random.default_rng(2).integers(0, 255, (6, 8, 3), dtype=np.uint8)
    assert np.array_equal(
        convert.image_from_msg(convert.compressed_image(rgb, 0.0, fmt="png")), rgb
    )
    msg = convert.image_msg(rgb, 0.0)
    msg.encoding = "yuv422"
    with pytest.raises(ValueError, match="yuv422"):
        convert.image_from_msg(msg)
