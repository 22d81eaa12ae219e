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


@pytest.mark.slow
def test_run_with_foxglove_serves_frames_and_commands(tmp_path) -> None:
    import os
    import socket
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    run = subprocess.Popen(
        [sys.executable, "-m", "adverbnav", "run", "--scenario", "short_road", "--instruction",
         "Drive on the asphalt road.", "--max-time", "8", "--no-video", "--out", str(tmp_path),
         "--foxglove", str(port)],
        env={**os.environ, "PYTHONPATH": str(root)}, stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip
    try:
        client = FoxgloveClient(port, timeout_s=120)
        client.subscribe(["/camera", "/cmd", "/grid"], timeout_s=120)
        client.collect({"/camera": 3, "/cmd": 3, "/grid": 1}, timeout_s=120)
        client.close()
        output, _ = run.communicate(timeout=300)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert "Run folder:" in output, output
    frame = cv2.imdecode(np.frombuffer(jpeg_in(client.received["/camera"][-1]), np.uint8), 1)
    assert frame.shape == (240, 320, 3)
    assert json.loads(client.received["/cmd"][-1])["speed"] > 0.0
    (folder,) = [p for p in tmp_path.iterdir() if p.is_dir()]
    assert (folder / "run.mcap").is_file()
