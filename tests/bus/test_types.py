"""Wire compatibility: DDS samples serialise to exactly rosbags' ROS 2 CDR, under ROS 2 names."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.bus import convert
from adverbnav.bus.pilot import zero_twist
from adverbnav.bus.types import (
    TYPESTORE,
    dds_type_name,
    from_wire,
    idl_class,
    message,
    ros_time,
    to_wire,
    topic_name,
)
from adverbnav.control.vehicle import VehicleParams
from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import CameraConfig


def _examples() -> list:
    rgb = np.random.default_rng(0).integers(0, 255, (6, 8, 3), dtype=np.uint8)
    u, state, params = np.array([0.7, -0.3]), np.array([1.0, 2.0, 0.3, 1.5, 0.05]), VehicleParams()
    grid = np.array([[0, 100, -1], [100, 0, 0]], np.int8)
    return [
        convert.image_msg(rgb, 1.25),
        convert.compressed_image(rgb, 1.25),
        convert.compressed_image(rgb, 1.25, fmt="png"),
        convert.camera_info(CameraConfig(), 0.5),
        convert.navsat(3.0, -4.0, 2.0, convert.Datum(), 0.03),
        convert.imu(0.4, 2.0, 0.01),
        convert.odometry(1.7, 2.0, 0.02),
        convert.odometry(1.7, 2.0, 0.02, pose=(1.0, 2.0, 0.5)),
        convert.twist_from_command(u, state, 0.1, params),
        convert.ackermann_from_command(u, state, 0.1, params, 3.0),
        convert.occupancy_grid(grid, 0.1, (0.0, -6.0), 3.0),
        convert.json_string({"leg": 1, "status": "driving"}),
        message("rosgraph_msgs/msg/Clock", clock=ros_time(12.5)),
        zero_twist(),
    ]


@pytest.mark.parametrize("msg", _examples(), ids=lambda m: m.__msgtype__.split("/")[-1])
def test_wire_bytes_equal_rosbags_cdr(msg) -> None:
    wire = to_wire(msg).serialize()
    assert wire == bytes(TYPESTORE.serialize_cdr(msg, msg.__msgtype__))
    assert wire[:2] == b"\x00\x01"  # CDR little endian, the encapsulation ROS 2 uses


@pytest.mark.parametrize("msg", _examples(), ids=lambda m: m.__msgtype__.split("/")[-1])
def test_wire_round_trip(msg) -> None:
    cls = idl_class(msg.__msgtype__)
    back = from_wire(cls.deserialize(to_wire(msg).serialize()), msg.__msgtype__)
    assert bytes(TYPESTORE.serialize_cdr(back, msg.__msgtype__)) == bytes(
        TYPESTORE.serialize_cdr(msg, msg.__msgtype__)
    )


def test_rosbags_bytes_decode_as_dds_samples() -> None:
    msg = convert.odometry(2.5, 7.0, 0.02, pose=(1.0, -2.0, 0.25))
    raw = bytes(TYPESTORE.serialize_cdr(msg, "nav_msgs/msg/Odometry"))
    sample = idl_class("nav_msgs/msg/Odometry").deserialize(raw)
    assert sample.twist.twist.linear.x == 2.5
    assert sample.pose.pose.position.y == -2.0


@pytest.mark.parametrize(
    "msgtype, name",
    [
        ("geometry_msgs/msg/Twist", "geometry_msgs::msg::dds_::Twist_"),
        ("sensor_msgs/msg/Image", "sensor_msgs::msg::dds_::Image_"),
        ("nav_msgs/msg/OccupancyGrid", "nav_msgs::msg::dds_::OccupancyGrid_"),
        ("std_msgs/msg/Header", "std_msgs::msg::dds_::Header_"),
        (
            "ackermann_msgs/msg/AckermannDriveStamped",
            "ackermann_msgs::msg::dds_::AckermannDriveStamped_",
        ),
    ],
)
def test_dds_type_names_follow_ros2(msgtype: str, name: str) -> None:
    assert dds_type_name(msgtype) == name
    assert idl_class(msgtype).__idl_typename__ == name


def test_topic_names() -> None:
    assert topic_name("/cmd_vel") == "rt/cmd_vel"
    assert topic_name("camera/image_raw", namespace="/car1") == "rt/car1/camera/image_raw"
    assert topic_name("odom") == "rt/odom"
    for bad in ("", "/1abc", "/a b", "/double__underscore", "/trailing_", "/a//b"):
        with pytest.raises(ConfigError, match="not a valid ROS 2 name"):
            topic_name(bad)
