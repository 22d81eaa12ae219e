"""``drive --bus ros2``: the navigator as a node on the ROS 2 graph.

Subscribes to the camera (Image or CompressedImage, best effort), CameraInfo, NavSatFix, Imu,
Odometry and instructions (``std_msgs/String``); publishes ``cmd_vel`` (Twist; Ackermann as an
option), status, plan (latched), events, the overlay image and the occupancy grid. Received
messages are queued by Cyclone's listener thread; the main thread steps the ``Pilot`` on the
newest frame. Safety: a zero command when the camera or odometry is silent for more than
``watchdog_s`` once driving, when the navigator stops or fails, on Ctrl-C and on exit.

With a listener (``voice``: ``--listen`` or ``--say``, see ``bus.voice``) the audio up to each
frame is heard before its step: a stop word publishes a zero command at once (it answers the
frame; the step that follows keeps the estimate and the plan, its command is not sent again),
the navigator stays held, commanding zero, until "go" / "carry on"; an amendment changes the
plan (published on the plan topic); every utterance is an event and is in the next status.

The run ends when the plan ends (stopped or failed), after ``max_time_s`` of robot time, on
Ctrl-C, or when every sensor has been silent for ``exit_on_silence_s``. It writes a run folder
with ``plan.json``, ``commands.csv``, ``events.json``, ``summary.json`` and ``run.mcap``.
"""

from __future__ import annotations

import csv
import json
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.dds import LATCHED, SENSOR, Node
from adverbnav.bus.pilot import Pilot, PilotSettings, PilotStep, zero_ackermann, zero_twist
from adverbnav.bus.safety import Watchdog
from adverbnav.bus.topics import Topics
from adverbnav.bus.types import stamp_seconds
from adverbnav.errors import ConfigError
from adverbnav.messages import Status
from adverbnav.plan import Plan
from adverbnav.record.bag import BagWriter
from adverbnav.record.folder import new_run_folder
from adverbnav.record.runbag import record_step

__all__ = ["DriveNode", "DriveSettings"]


@dataclass(frozen=True)
class DriveSettings:
    """The node's topics, safety limits and ending rules."""

    topics: Topics = field(default_factory=Topics)
    camera_type: str = "raw"
    """'raw' (Image on ``topics.camera``) or 'compressed' (on ``topics.camera_compressed``)."""
    pilot: PilotSettings = field(default_factory=PilotSettings)
    ackermann: bool = False
    """Also publish AckermannDriveStamped on ``topics.ackermann``."""
    watchdog_s: float = 0.5
    """Camera or odometry silent this long (wall clock) while driving: zero command (s)."""
    camera_info_timeout_s: float = 60.0
    """Longest wait for the first CameraInfo (s)."""
    max_time_s: float | None = None
    """End after this much robot time from the first frame (s)."""
    exit_on_silence_s: float | None = None
    """End when every sensor has been silent this long after the first frame (s)."""
    waiting_note_s: float = 10.0
    """No first step this long after CameraInfo: say what is missing (each reason once, on
    stderr and as a ``waiting`` event), s."""


class DriveNode:
    """The navigator on the bus (``run`` returns the summary and the run folder)."""

    def __init__(
        self,
        segmenter: Any,
        plan: Plan | None,
        settings: DriveSettings | None = None,
        parse: Callable[[str], Plan] | None = None,
        live: Any = None,
        voice: Any = None,
    ) -> None:
        """``voice``: a ``voice.drive.VoiceConfig`` to listen while driving; None: deaf."""
        self.settings = settings or DriveSettings()
        self.pilot = Pilot(segmenter, self.settings.pilot)
        self.initial_plan = plan
        self.parse = parse
        self.live = live
        self._cond = threading.Condition()
        self._frame: tuple[Any, float] | None = None
        self._info: Any = None
        self._texts: list[str] = []
        self.latencies_ms: list[float] = []
        self.watchdog = Watchdog(("camera", "odom"), self.settings.watchdog_s)
        self._sensors_heard = time.monotonic()
        self._last_frame_stamp = float("-inf")
        self.node: Node | None = None
        self.voice_config = voice
        self.voice: Any = None
        self._heard: list[dict[str, Any]] = []

    # -- listener thread
    def _on_frame(self, msg: Any) -> None:
        arrived = time.perf_counter()
        stamp = stamp_seconds(msg.header.stamp)
        with self._cond:
            if stamp > self._last_frame_stamp:  # a fresh frame, not one sent again
                self._last_frame_stamp = stamp
                self.watchdog.feed("camera")
            self._frame = (msg, arrived)
            self._sensors_heard = time.monotonic()
            self._cond.notify_all()

    def _on_info(self, msg: Any) -> None:
        with self._cond:
            self._info = msg
            self._cond.notify_all()

    def _on_measurement(self, stream: str) -> Callable[[Any], None]:
        topic = getattr(self.settings.topics, stream)

        def take(msg: Any) -> None:
            with self._cond:
                self._sensors_heard = time.monotonic()
                if not self.pilot.measurement(msg, stream):
                    return
                if stream == "odom":
                    self.watchdog.feed("odom")
                if self.bag is not None:
                    self.bag.write(topic, msg, stamp_seconds(msg.header.stamp))

        return take

    def _on_text(self, msg: Any) -> None:
        self.instruct(msg.data)

    def instruct(self, text: str) -> None:
        """Queue a new instruction in words (thread-safe): what arrives on the instruction
        topic, or what a listener hosted beside the node heard."""
        with self._cond:
            self._texts.append(text)
            self._cond.notify_all()

    # -- main thread
    def run(self, out_dir: Path | None = None) -> tuple[dict[str, Any], Path | None]:
        self.node = node = Node("adverbnav")
        folder = new_run_folder(out_dir, "drive")
        self.bag = BagWriter(folder.partial / "run.mcap", background=True) if folder else None
        self.rows: list[list[Any]] = []
        self.events: list[dict[str, Any]] = []
        self.pub: dict[str, Any] = {}
        cause = None
        try:
            try:
                self._advertise(node)
                self._setup(node)
                cause = self._loop()
            except KeyboardInterrupt:
                cause = "interrupted"
            voice = self._finish_voice()
        except BaseException:
            self._stop(node)
            if folder is not None:
                folder.discard()
            raise
        finally:
            if self.voice is not None:
                self.voice.close()
        self._stop(node)
        summary = self._summary(cause)
        if voice is not None:
            summary["voice"] = voice
        if folder is None:
            return summary, None
        return summary, self._write(folder, summary)

    def _advertise(self, node: Node) -> None:
        """The publishers, made inside the run's guard: a Ctrl-C while they are being made
        still ends in zero commands on those already there and a run folder."""
        s, topics = self.settings, self.settings.topics
        self.pub["cmd"] = node.publisher(topics.cmd_vel, "geometry_msgs/msg/Twist")
        self.pub |= {
            "status": node.publisher(topics.status, "std_msgs/msg/String"),
            "plan": node.publisher(topics.plan, "std_msgs/msg/String", LATCHED),
            "events": node.publisher(topics.events, "std_msgs/msg/String"),
            "overlay": node.publisher(topics.overlay, "sensor_msgs/msg/Image", SENSOR),
            "grid": node.publisher(topics.grid, "nav_msgs/msg/OccupancyGrid"),
            "estimate": node.publisher(topics.estimate, "nav_msgs/msg/Odometry"),
        }
        if s.ackermann:
            self.pub["ackermann"] = node.publisher(
                topics.ackermann, "ackermann_msgs/msg/AckermannDriveStamped"
            )

    def _zero(self, t: float) -> None:
        """The stop command on every command topic there is."""
        if "cmd" in self.pub:
            self.pub["cmd"].publish(zero_twist())
        if "ackermann" in self.pub:
            state = self.pilot.last_state
            self.pub["ackermann"].publish(zero_ackermann(t, self.settings.pilot.vehicle, state))

    def _stop(self, node: Node) -> None:
        """Zero commands (reliable, three times), then leave the graph and close the bag."""
        for _ in range(3):
            self._zero(self._last_frame_stamp if self.rows else 0.0)
        time.sleep(0.05)
        node.close()
        self.node = None
        if self.bag is not None:
            self.bag.close()

    def _setup(self, node: Node) -> None:
        s, topics = self.settings, self.settings.topics
        node.subscribe(topics.camera_info, "sensor_msgs/msg/CameraInfo", self._on_info, LATCHED)
        node.subscribe(topics.instruction, "std_msgs/msg/String", self._on_text)
        deadline = time.monotonic() + s.camera_info_timeout_s
        with self._cond:
            while self._info is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise ConfigError(
                        f"No CameraInfo on {topics.camera_info} within "
                        f"{s.camera_info_timeout_s:g} s; start the camera driver or rename the "
                        "topic with --topic camera_info=/your/camera_info."
                    )
                self._cond.wait(min(left, 0.1))  # short: a Ctrl-C on another thread is seen
        self.pilot.camera_info(self._info)
        if self.bag is not None:
            self.bag.write(topics.camera_info, self._info, stamp_seconds(self._info.header.stamp))
        if self.initial_plan is not None:
            self._new_plan(self.initial_plan, 0.0)
        if s.camera_type == "raw":
            node.subscribe(topics.camera, "sensor_msgs/msg/Image", self._on_frame, SENSOR)
        else:
            node.subscribe(topics.camera_compressed, "sensor_msgs/msg/CompressedImage",
                           self._on_frame, SENSOR)  # fmt: skip
        node.subscribe(topics.fix, "sensor_msgs/msg/NavSatFix", self._on_measurement("fix"), SENSOR)
        node.subscribe(topics.imu, "sensor_msgs/msg/Imu", self._on_measurement("imu"), SENSOR)
        node.subscribe(topics.odom, "nav_msgs/msg/Odometry", self._on_measurement("odom"), SENSOR)

    def _new_plan(self, plan: Plan, t: float) -> None:
        self.pilot.set_plan(plan)
        self._show_plan(plan, t)
        if self.voice_config is None:
            return
        if self.voice is None:
            from adverbnav.bus.voice import BusVoice

            self.voice = BusVoice(self.voice_config, plan)
        else:
            self.voice.new_plan(plan)

    def _show_plan(self, plan: Plan, t: float, **extra: Any) -> None:
        self.pub["plan"].publish(convert.json_string(json.loads(plan.to_json())))
        if self.live is not None:
            self.live.plan(plan)
        self._event(t, "plan", plan.readback(), **extra)

    def _listen(self, msg: Any) -> bool:
        """Hear the audio up to this frame; True when a stop word was just obeyed (the zero
        command is out: it answers this frame)."""
        nav, t = self.pilot.navigator, stamp_seconds(msg.header.stamp)
        if self.voice is not None:
            self.voice.start(t)
        if self.voice is None or nav is None or self.pilot.last_state is None:
            return False
        heard = self.voice.hear(nav, t, float(self.pilot.last_state[3]))
        if heard.held:
            self._zero(t)
        for record in heard.events:
            self._heard.append(dict(record))
            self._event(record.pop("t"), record.pop("kind"), record.pop("detail"), **record)
        if heard.held:
            stop = self.voice.robot_event(self.voice.loop.stops[-1])
            self._event(t, "voice_stop", f"'{stop['word']}': zero command", **stop)
        if heard.plan is not None:
            self.pilot.plan = heard.plan
            self._show_plan(heard.plan, t, source="voice")
        return heard.held

    def _finish_voice(self) -> dict[str, Any] | None:
        nav = self.pilot.navigator
        if self.voice is None or nav is None:
            return None
        summary = self.voice.finish(nav)
        for record in self.voice.remaining_events():
            self._event(record.pop("t"), record.pop("kind"), record.pop("detail"), **record)
        return summary

    def _event(self, t: float, kind: str, detail: str, **extra: Any) -> None:
        record = {"t": round(t, 4), "kind": kind, "detail": detail, **extra}
        self.events.append(record)
        msg = convert.json_string(record)
        self.pub["events"].publish(msg)
        if self.bag is not None:
            self.bag.write(self.settings.topics.events, msg, t)
        if self.live is not None:
            self.live.event(record)

    def _loop(self) -> str | None:
        s = self.settings
        first_t: float | None = None
        driving = False
        silent_since_zero = 0.0
        last_t = 0.0
        waiting_since = started = time.monotonic()
        noted: set[str] = set()  # each reason for not starting is said once
        while True:
            if first_t is None and time.monotonic() - started > s.waiting_note_s:
                missing = self._missing()
                if missing is not None and missing not in noted:
                    noted.add(missing)
                    print(f"adverbnav: still waiting: {missing}", file=sys.stderr, flush=True)
                    self._event(0.0, "waiting", missing)
            with self._cond:
                if self._frame is None and not self._texts:
                    self._cond.wait(0.05)
                frame, self._frame = self._frame, None
                texts, self._texts = self._texts, []
                heard = self._sensors_heard
            for text in texts:
                self._instruction(text, last_t)
            if frame is None:
                silent = self.watchdog.silent(waiting_since)
                if driving and silent and time.monotonic() - silent_since_zero > 0.1:
                    self._zero(last_t)
                    if silent_since_zero == 0.0:
                        self._event(last_t, "watchdog", f"silent: {', '.join(silent)}")
                    silent_since_zero = time.monotonic()
                quiet = time.monotonic() - heard
                if first_t is not None and s.exit_on_silence_s and quiet > s.exit_on_silence_s:
                    return "sensors silent"
                continue
            msg, arrived = frame
            answered = self._listen(msg)
            out = self.pilot.frame(msg)  # listeners keep receiving while it steps
            if out is None:
                if driving and self.pilot.held and not answered:
                    self._zero(stamp_seconds(msg.header.stamp))
                    self._event(stamp_seconds(msg.header.stamp), "watchdog", self.pilot.held)
                    waiting_since = time.monotonic()
                continue
            silent_since_zero = 0.0
            if not answered:
                self.pub["cmd"].publish(out.twist)
            waiting_since = time.monotonic()
            self.latencies_ms.append((time.perf_counter() - arrived) * 1e3)
            driving = True
            last_t = out.t
            first_t = out.t if first_t is None else first_t
            self._publish(out, answered)
            nav = self.pilot.navigator
            if nav.finished:
                return None if nav.status is Status.STOPPED else f"failed: {nav.failure}"
            if s.max_time_s is not None and out.t - first_t >= s.max_time_s - 1e-9:
                return "time limit"

    def _missing(self) -> str | None:
        """What keeps the first step from coming, in words; None when nothing is missing that
        the node can name (a plan still to come is announced when the node starts)."""
        topics, pilot = self.settings.topics, self.pilot
        if pilot.navigator is None:
            return None
        camera = topics.camera if self.settings.camera_type == "raw" else topics.camera_compressed
        if self._last_frame_stamp == float("-inf"):  # no frame yet
            return (
                f"no camera frame on {camera}; check the topic (--topic camera=...) and "
                "--camera-type."
            )
        if not pilot.has_position:
            return f"frames come, but no position: no NavSatFix on {topics.fix} (or --odom-pose)."
        if not pilot.has_heading:
            return f"frames come, but no heading: no Imu on {topics.imu} (or --odom-pose)."
        if pilot.held:
            return f"frames come, but no odometry: no Odometry on {topics.odom}."
        return None

    def _instruction(self, text: str, t: float) -> None:
        if self.parse is None:
            self._event(t, "instruction_ignored", "no parser")
            return
        try:
            plan = self.parse(text)
        except Exception as error:  # a bad instruction on the bus is reported, never fatal
            self._event(t, "instruction_rejected", f"{text!r}: {error}")
            return
        self._new_plan(plan, t)

    def _publish(self, out: PilotStep, answered: bool = False) -> None:
        s, topics, pilot = self.settings, self.settings.topics, self.pilot
        if s.ackermann and not answered:
            self.pub["ackermann"].publish(pilot.ackermann(out))
        status = pilot.status(out)
        if self._heard:
            status["heard"], self._heard = self._heard, []
        status_msg = convert.json_string(status)
        self.pub["status"].publish(status_msg)
        overlay = pilot.overlay(out)
        self.pub["overlay"].publish(overlay)
        grid = pilot.grid(out)
        self.pub["grid"].publish(grid)
        self.pub["estimate"].publish(pilot.estimate(out))
        for event in out.step.events:
            self._event(event.t, event.kind, event.detail, leg=event.leg)
        step = out.step
        self.rows.append([
            round(out.t, 4), round(float(step.u[0]), 5), round(float(step.u[1]), 5),
            round(out.twist.linear.x, 5), round(out.twist.angular.z, 5), step.leg,
            round(step.speed_cap, 4), str(step.status), round(out.navigator_ms, 2),
            round(self.latencies_ms[-1], 2),
        ])  # fmt: skip
        if self.live is not None:
            self.live.step(out, status, pilot)
        if self.bag is not None:
            record_step(self.bag, topics, out, status_msg, overlay, grid, pilot.estimate(out))

    def _summary(self, cause: str | None) -> dict[str, Any]:
        nav = self.pilot.navigator
        lat = np.array(self.latencies_ms) if self.latencies_ms else np.zeros(0)
        nav_ms = np.array([r[8] for r in self.rows]) if self.rows else np.zeros(0)
        return {
            "bus": "ros2",
            "success": cause is None and nav is not None and nav.status is Status.STOPPED,
            "end": cause or "plan ended",
            "status": str(nav.status) if nav else "no plan",
            "failure": nav.failure if nav else None,
            "legs_completed": (nav.leg_index + (nav.status is Status.STOPPED)) if nav else 0,
            "steps": len(self.rows),
            "time_s": float(self.rows[-1][0] - self.rows[0][0]) if self.rows else 0.0,
            "frame_to_cmd_ms": {
                "median": float(np.median(lat)) if lat.size else None,
                "p90": float(np.percentile(lat, 90)) if lat.size else None,
            },
            "navigator_ms_median": float(np.median(nav_ms)) if nav_ms.size else None,
            "dropped": dict(self.pilot.gate.dropped),
            "undecodable": dict(self.pilot.dropped),
        }

    def _write(self, folder: Any, summary: dict[str, Any]) -> Path:
        if self.pilot.plan is not None:
            (folder.partial / "plan.json").write_text(self.pilot.plan.to_json(indent=2) + "\n")
        with open(folder.partial / "commands.csv", "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(("t", "accel", "steer_rate", "cmd_speed", "cmd_yaw_rate", "leg",
                             "speed_cap", "status", "navigator_ms", "frame_to_cmd_ms"))  # fmt: skip
            writer.writerows(self.rows)
        (folder.partial / "events.json").write_text(json.dumps(self.events, indent=2) + "\n")
        (folder.partial / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        return folder.finish()
