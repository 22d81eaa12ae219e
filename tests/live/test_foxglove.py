"""The live Foxglove view: a websocket client on 127.0.0.1 receives frames and commands."""

from __future__ import annotations

import json
import threading
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.live.foxglove import LiveView
from tests.live.foxglove_client import FoxgloveClient, jpeg_in


def _step(t: float) -> SimpleNamespace:
    return SimpleNamespace(
        state=np.array([1.0 + t, 2.0, 0.1, 1.5, 0.0]), speed_cap=3.0, leg=0, status="driving",
        u=np.array([0.5, -0.1]),
    )  # fmt: skip


def test_client_receives_camera_frames_and_commands() -> None:
    view = LiveView(port=0)
    client = FoxgloveClient(view.port)
    stop = threading.Event()
    image = np.zeros((48, 64, 3), np.uint8)
    image[:, :32] = (200, 30, 30)

    def feed() -> None:
        t = 0.0
        while not stop.is_set():
            view.frame(t, image)
            view.navigator(t, _step(t), {"speed": 1.55, "yaw_rate": 0.02})
            t += 0.1
            stop.wait(0.05)

    try:
        client.subscribe(["/camera", "/cmd", "/speed", "/pose"])
        feeder = threading.Thread(target=feed, daemon=True)
        feeder.start()
        client.collect({"/camera": 2, "/cmd": 2, "/speed": 1, "/pose": 1})
    finally:
        stop.set()
        client.close()
        view.close()
    frame = cv2.imdecode(np.frombuffer(jpeg_in(client.received["/camera"][0]), np.uint8), 1)
    assert frame.shape == (48, 64, 3)
    assert frame[:, :32, 2].mean() > 150 and frame[:, 32:].mean() < 20  # red left half (BGR)
    cmd = json.loads(client.received["/cmd"][0])
    assert cmd["speed"] == 1.55 and cmd["accel"] == 0.5
    assert client.channels["/camera"]["schemaName"] == "foxglove.CompressedImage"


def test_a_taken_port_is_one_sentence() -> None:
    first = LiveView(port=0)
    try:
        with pytest.raises(ConfigError, match="pick a free port"):
            LiveView(port=first.port)
    finally:
        first.close()
