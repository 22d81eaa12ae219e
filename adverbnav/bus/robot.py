"""``sim serve``: our simulator as a ROS 2 robot on the bus.

Each control period the robot publishes what its sensors gave since the last one (GNSS on
``/fix``, heading on ``/imu``, wheel speed on ``/odom``, each sample with its own stamp), then
the camera frame (``/camera/image_raw`` or ``.../compressed``) and ``/clock``; the camera
model is on ``/camera/camera_info`` (latched). It then waits for a command on ``/cmd_vel``
(or ``/ackermann_cmd``), which its low-level loop turns into (accel, steering rate) for the
next period (``convert.action_from_twist``, ``action_from_ackermann``: the speed and steering
angle asked for, within the message's rate limits), and steps the world. Simulated time advances
only when a command came (lock-step: a slow navigator does not make the car drive blind); an
unanswered frame is sent again every ``resend_s``; no command within ``command_timeout_s``
is a zero command (the robot's own failsafe), none for ``idle_timeout_s`` ends the run.

The run ends with the scenario (goal, failure) or at ``max_time_s`` and writes a run folder:
``summary.json`` (``success``), ``trajectory.csv``, ``events.json`` and ``run.mcap``.
"""

from __future__ import annotations

import csv
import json
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.dds import LATCHED, SENSOR, Node
from adverbnav.bus.topics import Topics
from adverbnav.bus.types import message, ros_time
from adverbnav.record.bag import BagWriter
from adverbnav.record.folder import new_run_folder

__all__ = ["RobotSettings", "SimRobot"]


@dataclass(frozen=True)
class RobotSettings:
    """How the simulated robot talks on the bus."""

    topics: Topics = field(default_factory=Topics)
    camera_type: str = "raw"
    """'raw' (sensor_msgs/Image) or 'compressed' (JPEG CompressedImage)."""
    command: str = "twist"
    """Obey 'twist' (cmd_vel) or 'ackermann' (AckermannDriveStamped)."""
    datum: convert.Datum = field(default_factory=convert.Datum)
    """GNSS point of the world's origin."""
    dt: float = 0.1
    """Control period (s of simulated time)."""
    max_time_s: float | None = None
    """End after this much simulated time (s); None: the scenario's limit."""
    resend_s: float = 0.2
    """An unanswered frame is sent again after this long (s, wall clock)."""
    command_timeout_s: float = 5.0
    """No command this long after a frame (once driving): a zero command (s, wall clock)."""
    startup_timeout_s: float = 300.0
    """Longest wait for the first command (s, wall clock)."""
    idle_timeout_s: float = 30.0
    """No command at all for this long ends the run (s, wall clock)."""


class SimRobot:
    """One scenario served on the bus until it ends (``run`` returns the summary)."""

    def __init__(self, scenario: str, seed: int = 0, settings: RobotSettings | None = None) -> None:
        from adverbnav.sim import Sim

        self.settings = settings or RobotSettings()
        self.sim = Sim(scenario, seed=seed)
        self.scenario = scenario
        self.seed = seed
        self._lock = threading.Condition()
        self._command: Any = None
        self._commands = 0
        self.node: Node | None = None

    def _on_command(self, msg: Any) -> None:
        with self._lock:
            self._command = msg
            self._commands += 1
            self._lock.notify_all()

    def run(self, out_dir: Path | None = None) -> tuple[dict[str, Any], Path | None]:
        """Serve the scenario to its end; write a run folder under ``out_dir`` if given."""
        s, topics = self.settings, self.settings.topics
        self.node = node = Node("adverbnav_sim")
        folder = new_run_folder(out_dir, f"serve-{Path(self.scenario).stem}-seed{self.seed}")
        bag = BagWriter(folder.partial / "run.mcap") if folder else None
        if s.command == "ackermann":
            node.subscribe(topics.ackermann, "ackermann_msgs/msg/AckermannDriveStamped",
                           self._on_command)  # fmt: skip
        else:
            node.subscribe(topics.cmd_vel, "geometry_msgs/msg/Twist", self._on_command)
        camera_topic = topics.camera if s.camera_type == "raw" else topics.camera_compressed
        camera_type = (
            "sensor_msgs/msg/Image" if s.camera_type == "raw" else "sensor_msgs/msg/CompressedImage"
        )
        pub = {
            "camera": node.publisher(camera_topic, camera_type, SENSOR),
            "info": node.publisher(topics.camera_info, "sensor_msgs/msg/CameraInfo", LATCHED),
            "fix": node.publisher(topics.fix, "sensor_msgs/msg/NavSatFix", SENSOR),
            "imu": node.publisher(topics.imu, "sensor_msgs/msg/Imu", SENSOR),
            "odom": node.publisher(topics.odom, "nav_msgs/msg/Odometry", SENSOR),
            "clock": node.publisher(topics.clock, "rosgraph_msgs/msg/Clock", SENSOR),
        }
        sim = self.sim
        plant = sim.config.plant
        params = sim.vehicle.params
        info = convert.camera_info(sim.camera.config, 0.0)
        pub["info"].publish(info)
        rows: list[list[float]] = []
        events: list[dict[str, Any]] = []
        cause = None
        obs = sim.reset()
        limit = s.max_time_s or sim.scenario.time_limit_s or 3600.0
        last_command_wall = time.monotonic()
        started = False
        try:
            while True:
                sensed = convert.sensor_messages(obs.measurements, s.datum, plant)
                frame = (
                    convert.image_msg(obs.image, obs.t)
                    if s.camera_type == "raw"
                    else convert.compressed_image(obs.image, obs.t)
                )
                clock = message("rosgraph_msgs/msg/Clock", clock=ros_time(obs.t))
                if bag is not None:
                    if obs.t == 0.0:
                        bag.write(topics.camera_info, info, 0.0)
                    for name, msg, t in sensed:
                        bag.write(getattr(topics, name), msg, t)
                    bag.write(
                        topics.camera_compressed,
                        convert.compressed_image(obs.image, obs.t, fmt="png"),
                        obs.t,
                    )
                budget = s.command_timeout_s if started else s.startup_timeout_s
                command = self._exchange(pub, sensed, frame, clock, budget)
                now = time.monotonic()
                if command is None:
                    if not started or now - last_command_wall > s.idle_timeout_s:
                        cause = "no commands"
                        break
                    action = np.array([-params.max_brake, 0.0])  # the robot's own failsafe
                else:
                    started = True
                    last_command_wall = now
                    action = self._action(command, params)
                    if bag is not None:
                        topic = topics.ackermann if s.command == "ackermann" else topics.cmd_vel
                        bag.write(topic, command, obs.t)
                obs, new = sim.step(action, s.dt)
                x = sim.truth.state
                rows.append([round(obs.t, 4), *np.round(x[:5], 5), *np.round(action, 5),
                             sim.truth.material])  # fmt: skip
                for event in new:
                    events.append({**asdict(event), "terminal": event.terminal})
                if sim.done:
                    break
                if obs.t >= limit - 1e-9:
                    cause = "time limit"
                    break
        except KeyboardInterrupt:
            cause = "interrupted"
        except BaseException:
            if folder is not None:
                folder.discard()
            raise
        finally:
            node.close()
            self.node = None
            if bag is not None:
                bag.close()
        summary = self._summary(rows, events, cause)
        if folder is None:
            return summary, None
        return summary, self._write(folder, rows, events, summary)

    def _exchange(self, pub: dict, sensed: list, frame: Any, clock: Any, budget: float) -> Any:
        """Publish one period's sensors and frame; the command that answers it, or None."""
        s = self.settings
        with self._lock:
            seen = self._commands
        for name, msg, _ in sensed:
            pub[name].publish(msg)
        pub["camera"].publish(frame)
        pub["clock"].publish(clock)
        waited = time.monotonic()
        with self._lock:
            while self._commands == seen:
                left = min(s.resend_s, budget - (time.monotonic() - waited))
                if left <= 0:
                    return None
                if not self._lock.wait(left) and self._commands == seen:
                    for name, msg, _ in sensed:  # a lost or unanswered period: send it again
                        pub[name].publish(msg)
                    pub["camera"].publish(frame)
            return self._command

    def _action(self, command: Any, params: Any) -> np.ndarray:
        x = self.sim.truth.state
        if self.settings.command == "ackermann":
            return convert.action_from_ackermann(command, x, self.settings.dt, params)
        return convert.action_from_twist(command, x, self.settings.dt, params)

    def _summary(self, rows: list, events: list, cause: str | None) -> dict[str, Any]:
        sim = self.sim
        terminal = [e for e in events if e["terminal"] and e["kind"] != "goal"]
        if terminal:
            cause = terminal[0]["kind"]
        elif sim.success:
            cause = None
        elif cause is None:
            cause = "timeout"
        xy = np.array([r[1:3] for r in rows]) if rows else np.zeros((0, 2))
        distance = float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "bus": "ros2",
            "success": cause is None,
            "failure_cause": cause,
            "failure_detail": terminal[0]["cause"] if terminal else None,
            "time_s": float(rows[-1][0]) if rows else 0.0,
            "distance_m": distance,
            "commands": self._commands,
        }

    def _write(self, folder: Any, rows: list, events: list, summary: dict) -> Path:
        with open(folder.partial / "trajectory.csv", "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("t", "x", "y", "yaw", "v", "steer", "accel", "steer_rate", "material"))
            writer.writerows(rows)
        (folder.partial / "events.json").write_text(json.dumps(events, indent=2) + "\n")
        (folder.partial / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        return folder.finish()
