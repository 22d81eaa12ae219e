"""The whole loop as two processes over DDS on 127.0.0.1: ``sim serve`` and ``drive``."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SHORT_ROAD = "Drive on the asphalt road. After the parked car take the sandy road."


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _adverbnav(*args: str, log: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    handle = open(log, "w")  # noqa: SIM115 (closed with the process)
    return subprocess.Popen([sys.executable, "-m", "adverbnav", *args], env=env,
                            stdout=handle, stderr=subprocess.STDOUT)  # fmt: skip


def _logs(folder: Path) -> str:
    """Both processes' output, for a failure's message."""
    return "\n".join(f"--- {log.name}:\n{log.read_text()}" for log in sorted(folder.glob("*.log")))


def _folder(out: Path, prefix: str) -> Path:
    (folder,) = [p for p in out.iterdir() if p.name.startswith(prefix) and p.is_dir()]
    assert not folder.name.endswith(".partial")
    return folder


@pytest.mark.slow
def test_short_road_over_the_bus_reaches_its_goal_and_replays(
    tmp_path: Path, ros_domain: int
) -> None:
    from tests.live.foxglove_client import FoxgloveClient, jpeg_in

    port = _free_port()
    serve = _adverbnav("sim", "serve", "--bus", "ros2", "--scenario", "short_road", "--seed", "0",
                       "--out", str(tmp_path), log=tmp_path / "serve.log")  # fmt: skip
    drive = _adverbnav("drive", "--bus", "ros2", "--instruction", SHORT_ROAD, "--out", str(tmp_path),
                       "--exit-on-silence", "3", "--foxglove", str(port), "--watchdog", "5",
                       log=tmp_path / "drive.log")  # fmt: skip
    try:
        try:
            client = FoxgloveClient(port, timeout_s=120)
            client.subscribe(["/camera", "/cmd"], timeout_s=120)
            client.collect({"/camera": 3, "/cmd": 3}, timeout_s=120)
        except (TimeoutError, OSError) as error:
            raise AssertionError(f"{error}\n{_logs(tmp_path)}") from error
        client.close()
        assert serve.wait(timeout=900) == 0, (tmp_path / "serve.log").read_text()
        assert drive.wait(timeout=60) == 0, (tmp_path / "drive.log").read_text()
    finally:
        for proc in (serve, drive):
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    import cv2

    frame = cv2.imdecode(np.frombuffer(jpeg_in(client.received["/camera"][-1]), np.uint8), 1)
    assert frame.shape == (240, 320, 3)
    assert json.loads(client.received["/cmd"][-1])["speed"] > 0.0

    robot = _folder(tmp_path, "serve-short_road")
    summary = json.loads((robot / "summary.json").read_text())
    assert summary["success"], summary
    node = _folder(tmp_path, "drive")
    drove = json.loads((node / "summary.json").read_text())
    assert drove["legs_completed"] >= 1 and drove["steps"] > 100
    assert (node / "run.mcap").stat().st_size > 0

    from adverbnav.bus.replay import ReplaySettings, replay
    from adverbnav.language.adverbs import load_speed_config
    from adverbnav.language.rules import RulesParser
    from adverbnav.perception.segmenter import create

    plan = RulesParser(load_speed_config(None)).parse(SHORT_ROAD)
    segmenter = create("lseg-mini")
    try:
        result, folder = replay(robot / "run.mcap", plan, segmenter, tmp_path / "replay",
                                ReplaySettings(video=False))  # fmt: skip
    finally:
        segmenter.close()
    assert result["compared"] == summary["commands"] == drove["steps"]
    assert result["max_speed_diff"] < 1e-3 and result["max_yaw_rate_diff"] < 1e-3, result
    assert (folder / "commands.csv").is_file() and (folder / "run.mcap").is_file()


WATCHED_ROBOT = """
import sys, time
from adverbnav.bus import convert
from adverbnav.bus.dds import LATCHED, SENSOR, Node
from adverbnav.geometry.camera import CameraConfig
from adverbnav.sim import Sim
sim = Sim("short_road", seed=1)
obs = sim.reset()
node = Node("robot")
pubs = {n: node.publisher(t, ty, SENSOR) for n, t, ty in [
    ("cam", "/camera/image_raw", "sensor_msgs/msg/Image"), ("fix", "/fix", "sensor_msgs/msg/NavSatFix"),
    ("imu", "/imu", "sensor_msgs/msg/Imu"), ("odom", "/odom", "nav_msgs/msg/Odometry")]}
info = node.publisher("/camera/camera_info", "sensor_msgs/msg/CameraInfo", LATCHED)
info.publish(convert.camera_info(CameraConfig(), 0.0))
datum = convert.Datum()
moves = 0
t0 = time.monotonic()
while pubs["cam"].matched == 0 and time.monotonic() - t0 < 120:  # until drive listens
    time.sleep(0.05)
heard = []
node.subscribe("/cmd_vel", "geometry_msgs/msg/Twist", lambda m: heard.append(m.linear.x))
while (moves < 30 or len(heard) < 8) and time.monotonic() - t0 < 240:
    x, y, yaw, v = sim.truth.state[:4]
    pubs["fix"].publish(convert.navsat(x, y, obs.t, datum, 0.03))
    pubs["imu"].publish(convert.imu(yaw, obs.t, 0.01))
    pubs["odom"].publish(convert.odometry(v, obs.t, 0.02))
    pubs["cam"].publish(convert.image_msg(obs.image, obs.t))
    time.sleep(0.1)
    obs, _ = sim.step([0.5, 0.0])
    moves += 1
print("silent now", flush=True)
time.sleep(3)  # stay on the graph, publishing nothing
"""


@pytest.mark.slow
def test_silent_sensors_bring_a_zero_command(tmp_path: Path, ros_domain: int) -> None:
    from adverbnav.bus.dds import Node
    from adverbnav.bus.types import message

    plan = tmp_path / "plan.json"
    plan.write_text('{"legs": [{"terrain": ["asphalt road"], "speed": 1.0}]}')
    commands: list[tuple[float, float]] = []
    events: list[dict] = []
    with Node("observer") as node:
        node.subscribe("/cmd_vel", "geometry_msgs/msg/Twist",
                       lambda m: commands.append((time.monotonic(), m.linear.x)))  # fmt: skip
        node.subscribe("/adverbnav/events", "std_msgs/msg/String",
                       lambda m: events.append(json.loads(m.data)))  # fmt: skip
        drive = _adverbnav("drive", "--plan", str(plan), "--out", str(tmp_path),
                           "--exit-on-silence", "2", log=tmp_path / "drive.log")  # fmt: skip
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        robot = subprocess.Popen([sys.executable, "-c", WATCHED_ROBOT], env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
        try:
            say = node.publisher("/adverbnav/instruction", "std_msgs/msg/String")
            deadline = time.monotonic() + 240
            while not any("sandy road" in e.get("detail", "") for e in events):
                assert time.monotonic() < deadline, "the instruction on the bus was not taken"
                if commands:  # the node is driving: tell it something new
                    say.publish(message("std_msgs/msg/String", data="Slowly take the sandy road."))
                time.sleep(0.5)
            line = robot.stdout.readline()  # blocks until the robot stops publishing
            silent_at = time.monotonic()
            out, err = robot.communicate(timeout=300)
            out = line + out
            assert drive.wait(timeout=60) == 0, (tmp_path / "drive.log").read_text()
        finally:
            for proc in (robot, drive):
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()
    assert "silent now" in out, err
    moving = [v for t, v in commands if t < silent_at]
    after = [v for t, v in commands if t > silent_at + 0.6]
    assert moving and max(moving) > 0.0
    assert after and all(v == 0.0 for v in after)
    assert any(e["kind"] == "watchdog" and "silent" in e["detail"] for e in events)
    replanned = [
        e for e in events if e["kind"] == "plan" and "sandy road at 1.5 m/s" in e["detail"]
    ]
    assert replanned, events


@pytest.mark.slow
def test_ctrl_c_brings_a_zero_command_and_a_run_folder(tmp_path: Path, ros_domain: int) -> None:
    import signal

    from adverbnav.bus.dds import Node

    plan = tmp_path / "plan.json"
    plan.write_text('{"legs": [{"terrain": ["asphalt road"], "speed": 1.0}]}')
    commands: list[float] = []
    with Node("observer") as node:
        reader = node.subscribe("/cmd_vel", "geometry_msgs/msg/Twist",
                                lambda m: commands.append(m.linear.x))  # fmt: skip
        drive = _adverbnav("drive", "--plan", str(plan), "--out", str(tmp_path),
                           "--segmenter", "oracle", log=tmp_path / "drive.log")  # fmt: skip
        try:
            deadline = time.monotonic() + 120
            while not reader.get_matched_publications() and time.monotonic() < deadline:
                time.sleep(0.1)
            time.sleep(1.0)
            drive.send_signal(signal.SIGINT)
            code = drive.wait(timeout=60)
            time.sleep(0.5)
        finally:
            if drive.poll() is None:
                drive.kill()
                drive.wait()
    log = (tmp_path / "drive.log").read_text()
    assert code == 1 and "Ended: interrupted" in log, log
    assert commands and all(v == 0.0 for v in commands)
    assert [p for p in tmp_path.iterdir() if p.name.startswith("drive-") and p.is_dir()]


@pytest.mark.slow
def test_compressed_camera_in_ackermann_out_over_the_bus(tmp_path: Path, ros_domain: int) -> None:
    """``sim serve`` publishes JPEG CompressedImage and obeys only Ackermann; ``drive`` decodes
    the frames and drives it with AckermannDriveStamped, which a third participant decodes."""
    import cv2

    from adverbnav.bus.dds import SENSOR, Node

    drives: list = []
    frames: list = []
    with Node("observer") as node:
        node.subscribe("/ackermann_cmd", "ackermann_msgs/msg/AckermannDriveStamped", drives.append)
        node.subscribe("/camera/image_raw/compressed", "sensor_msgs/msg/CompressedImage",
                       frames.append, SENSOR)  # fmt: skip
        serve = _adverbnav("sim", "serve", "--scenario", "short_road", "--max-time", "8",
                           "--camera-type", "compressed", "--command", "ackermann",
                           "--out", str(tmp_path), log=tmp_path / "serve.log")  # fmt: skip
        drive = _adverbnav("drive", "--instruction", "Drive on the asphalt road", "--ackermann",
                           "--camera-type", "compressed", "--exit-on-silence", "3",
                           "--watchdog", "5", "--out", str(tmp_path), log=tmp_path / "drive.log")  # fmt: skip
        try:
            assert serve.wait(timeout=600) == 1, (tmp_path / "serve.log").read_text()  # time limit
            assert drive.wait(timeout=60) == 0, (tmp_path / "drive.log").read_text()
        finally:
            for proc in (serve, drive):
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()
    robot = json.loads((_folder(tmp_path, "serve-short_road") / "summary.json").read_text())
    node_summary = json.loads((_folder(tmp_path, "drive") / "summary.json").read_text())
    assert robot["failure_cause"] == "time limit" and robot["distance_m"] > 8.0, robot
    assert robot["commands"] >= 70 and node_summary["steps"] >= 70, (robot, node_summary)
    assert node_summary["undecodable"] == {}  # every JPEG frame decoded (repeats are "dropped")
    assert frames and frames[-1].format.lower().startswith("jpeg")
    image = cv2.imdecode(np.frombuffer(bytes(frames[-1].data), np.uint8), cv2.IMREAD_COLOR)
    assert image.shape == (240, 320, 3)
    moving = [m for m in drives if m.drive.speed > 0.5]
    assert len(moving) > 30, [m.drive.speed for m in drives]
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in drives]
    assert stamps == sorted(stamps)
    assert all(m.drive.acceleration >= 0.0 and m.drive.steering_angle_velocity >= 0.0
               for m in drives)  # fmt: skip
    last = drives[-1].drive  # the exit's stop command
    assert last.speed == 0.0 and last.acceleration > 0.0


@pytest.mark.slow
def test_a_drive_that_cannot_start_says_what_it_waits_for(
    tmp_path: Path, ros_domain: int, capfd: pytest.CaptureFixture
) -> None:
    """Frames, a fix and a heading but no odometry: the node says so (once), then starts when
    odometry comes and ends on silence."""
    import threading

    from adverbnav.bus import convert
    from adverbnav.bus.dds import LATCHED, SENSOR, Node
    from adverbnav.bus.drive import DriveNode, DriveSettings
    from adverbnav.geometry.camera import CameraConfig
    from adverbnav.perception.segmenter import create
    from adverbnav.plan import Plan
    from adverbnav.sim import Sim

    sim = Sim("short_road", seed=1)
    obs = sim.reset()
    segmenter = create("lseg-mini")
    plan = Plan.from_dict({"legs": [{"terrain": ["asphalt road"], "speed": 1.0}]})
    drive = DriveNode(segmenter, plan, DriveSettings(waiting_note_s=1.0, exit_on_silence_s=2.0))
    ran: dict = {}
    thread = threading.Thread(target=lambda: ran.update(out=drive.run(tmp_path)), daemon=True)
    try:
        with Node("robot") as robot:
            pubs = {n: robot.publisher(t, ty, SENSOR) for n, t, ty in [
                ("cam", "/camera/image_raw", "sensor_msgs/msg/Image"),
                ("fix", "/fix", "sensor_msgs/msg/NavSatFix"), ("imu", "/imu", "sensor_msgs/msg/Imu"),
                ("odom", "/odom", "nav_msgs/msg/Odometry")]}  # fmt: skip
            info = robot.publisher("/camera/camera_info", "sensor_msgs/msg/CameraInfo", LATCHED)
            info.publish(convert.camera_info(CameraConfig(), 0.0))
            thread.start()
            deadline = time.monotonic() + 120
            while any(p.matched == 0 for p in pubs.values()):
                assert time.monotonic() < deadline, "drive never subscribed"
                time.sleep(0.05)
            datum = convert.Datum()
            for period in range(60):  # 3 s without odometry, then 3 s with it
                x, y, yaw, v = sim.truth.state[:4]
                pubs["fix"].publish(convert.navsat(x, y, obs.t, datum, 0.03))
                pubs["imu"].publish(convert.imu(yaw, obs.t, 0.01))
                if period >= 30:
                    pubs["odom"].publish(convert.odometry(v, obs.t, 0.02))
                pubs["cam"].publish(convert.image_msg(obs.image, obs.t))
                time.sleep(0.1)
                obs, _ = sim.step([0.5, 0.0])
            thread.join(timeout=120)
        assert not thread.is_alive(), "drive did not end on silence"
    finally:
        segmenter.close()
    summary, _ = ran["out"]
    waiting = [e["detail"] for e in drive.events if e["kind"] == "waiting"]
    assert any("no Odometry on /odom" in w for w in waiting), waiting
    assert len(waiting) == len(set(waiting))  # each reason said once
    assert summary["steps"] > 0 and summary["end"] == "sensors silent", summary
    assert "adverbnav: still waiting: frames come, but no odometry" in capfd.readouterr().err
