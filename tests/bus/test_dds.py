"""Two processes on 127.0.0.1 talk ROS 2's wire through Cyclone DDS."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from adverbnav.bus import dds
from adverbnav.bus.dds import LATCHED, SENSOR, Node
from adverbnav.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]

PUBLISHER = """
import sys, time, numpy as np
from adverbnav.bus.dds import Node, SENSOR
from adverbnav.bus import convert
from adverbnav.bus.types import message
node = Node("peer")
cmd = node.publisher("/cmd_vel", "geometry_msgs/msg/Twist")
cam = node.publisher("/camera/image_raw", "sensor_msgs/msg/Image", SENSOR)
rgb = np.arange(240 * 320 * 3, dtype=np.uint32).astype(np.uint8).reshape(240, 320, 3)
end = time.monotonic() + 20
i = 0
while time.monotonic() < end and not sys.stdin.closed:
    v = message("geometry_msgs/msg/Vector3", x=0.5 + i, y=0.0, z=0.0)
    w = message("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=-0.25)
    cmd.publish(message("geometry_msgs/msg/Twist", linear=v, angular=w))
    cam.publish(convert.image_msg(rgb, i * 0.1))
    i += 1
    time.sleep(0.05)
"""


def _peer() -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-c", PUBLISHER], env=env, stdin=subprocess.PIPE)


def _wait(condition, timeout_s: float = 30.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while not condition() and time.monotonic() < deadline:
        time.sleep(0.02)
    return condition()


def test_two_processes_exchange_twist_and_images(ros_domain: int) -> None:
    twists, images = [], []
    lock = threading.Lock()
    with Node("listener") as node:
        node.subscribe("/cmd_vel", "geometry_msgs/msg/Twist", lambda m: twists.append(m))
        node.subscribe("/camera/image_raw", "sensor_msgs/msg/Image",
                       lambda m: images.append(m), SENSOR)  # fmt: skip
        peer = _peer()
        try:
            assert _wait(lambda: len(twists) >= 3 and len(images) >= 3), "nothing arrived"
        finally:
            peer.kill()
            peer.wait()
    with lock:
        twist, image = twists[-1], images[-1]
    assert twist.linear.x % 1.0 == pytest.approx(0.5) and twist.angular.z == -0.25
    expected = np.arange(240 * 320 * 3, dtype=np.uint32).astype(np.uint8)
    assert (image.width, image.height, image.encoding) == (320, 240, "rgb8")
    assert np.array_equal(image.data, expected)


def test_latched_topic_reaches_a_late_subscriber(ros_domain: int) -> None:
    from adverbnav.bus.types import message

    got = []
    with Node("a") as a, Node("b") as b:
        pub = a.publisher("/plan", "std_msgs/msg/String", LATCHED)
        pub.publish(message("std_msgs/msg/String", data="latched"))
        b.subscribe("/plan", "std_msgs/msg/String", lambda m: got.append(m.data), LATCHED)
        assert _wait(lambda: got == ["latched"], 10.0)


def test_loopback_configuration_and_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("CYCLONEDDS_URI", raising=False)
    uri = dds.configure_loopback()
    assert "<NetworkInterface name='lo'/>" in uri and "<AllowMulticast>false" in uri
    assert "127.0.0.1" in uri and os.environ["CYCLONEDDS_URI"] == uri
    monkeypatch.setenv("CYCLONEDDS_URI", "file:///etc/own.xml")
    assert dds.configure_loopback() == "file:///etc/own.xml"  # the user's own is honoured
    monkeypatch.setenv("ROS_DOMAIN_ID", "42")
    assert dds.domain_id() == 42
    monkeypatch.delenv("ROS_DOMAIN_ID")
    assert dds.domain_id() == 0
    monkeypatch.setenv("ROS_DOMAIN_ID", "lab")
    with pytest.raises(ConfigError, match="ROS_DOMAIN_ID='lab'"):
        dds.domain_id()
