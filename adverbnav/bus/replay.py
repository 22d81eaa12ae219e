"""``replay BAG``: the navigator open-loop over a recorded ROS 2 bag.

Frames, camera info and sensor messages are read from the bag (an ``.mcap`` file or a rosbag2
folder, MCAP or sqlite3) in time order and fed to the same ``Pilot`` that ``drive`` uses, so
the replay commands exactly what the live node would have for those inputs. Where the bag
holds the commands that were issued (``cmd_vel``), each replayed command is compared with the
one recorded for the same frame. The run folder holds ``commands.csv`` (both, side by side),
``summary.json`` (the largest differences), ``run.mcap`` (commands, overlay, grid, status)
and a short overlay video.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.pilot import CAMERA_TYPES, Pilot, PilotSettings
from adverbnav.bus.topics import Topics
from adverbnav.bus.types import stamp_seconds
from adverbnav.errors import DatasetError
from adverbnav.messages import Status
from adverbnav.plan import Plan
from adverbnav.record.bag import BagWriter, read_bag
from adverbnav.record.folder import new_run_folder

__all__ = ["ReplaySettings", "replay"]

STREAMS = {
    "sensor_msgs/msg/NavSatFix": "fix",
    "sensor_msgs/msg/Imu": "imu",
    "nav_msgs/msg/Odometry": "odom",
}


@dataclass(frozen=True)
class ReplaySettings:
    topics: Topics = field(default_factory=Topics)
    pilot: PilotSettings = field(default_factory=PilotSettings)
    video: bool = True
    """Write an overlay video."""


def replay(
    bag: Path,
    plan: Plan,
    segmenter: Any,
    out_dir: Path | None,
    settings: ReplaySettings | None = None,
) -> tuple[dict[str, Any], Path | None]:
    """Run ``plan`` over ``bag``; the summary and the run folder."""
    s = settings or ReplaySettings()
    topics = s.topics
    pilot = Pilot(segmenter, s.pilot)
    recorded: dict[int, Any] = {}
    messages = list(read_bag(bag))
    cameras = {topics.camera, topics.camera_compressed}
    infos = [m for m in messages if m.msgtype == "sensor_msgs/msg/CameraInfo"]
    if not infos:
        raise DatasetError(
            f"Bag '{bag}' holds no sensor_msgs/CameraInfo; record the camera_info topic."
        )
    if not any(m.msgtype in CAMERA_TYPES and m.topic in cameras for m in messages):
        raise DatasetError(
            f"Bag '{bag}' holds no camera frames on {topics.camera} or {topics.camera_compressed}; "
            "rename with --topic camera=/your/image."
        )
    for m in messages:
        if m.topic == topics.cmd_vel and m.msgtype == "geometry_msgs/msg/Twist":
            recorded[m.log_time_ns] = m.message
    pilot.camera_info(infos[0].message)
    pilot.set_plan(plan)
    folder = new_run_folder(out_dir, f"replay-{Path(bag).stem}")
    writer = BagWriter(folder.partial / "run.mcap") if folder else None
    rows: list[list[Any]] = []
    frames: list[np.ndarray] = []
    try:
        for m in messages:
            if m.msgtype in STREAMS:
                pilot.measurement(m.message, STREAMS[m.msgtype])
                continue
            if m.msgtype not in CAMERA_TYPES or m.topic not in cameras:
                continue
            out = pilot.frame(m.message)
            if out is None:
                continue
            t_ns = int(round(stamp_seconds(m.message.header.stamp) * 1e9))
            issued = recorded.get(t_ns)
            rows.append([
                round(out.t, 4), round(out.twist.linear.x, 6), round(out.twist.angular.z, 6),
                None if issued is None else round(issued.linear.x, 6),
                None if issued is None else round(issued.angular.z, 6),
                out.step.leg, str(out.step.status),
            ])  # fmt: skip
            overlay = pilot.overlay(out)
            if writer is not None:
                writer.write(topics.cmd_vel, out.twist, out.t)
                writer.write(topics.status, convert.json_string(pilot.status(out)), out.t)
                writer.write(topics.grid, pilot.grid(out), out.t)
                pixels = np.asarray(overlay.data).reshape(overlay.height, overlay.width, 3)
                writer.write(
                    topics.overlay_compressed, convert.compressed_image(pixels, out.t), out.t
                )
                writer.write(topics.estimate, pilot.estimate(out), out.t)
            if s.video and len(rows) % 3 == 1 and len(frames) < 400:
                frames.append(np.asarray(overlay.data).reshape(overlay.height, overlay.width, 3))
            if pilot.navigator.finished:
                break
    finally:
        if writer is not None:
            writer.close()
    summary = _summary(rows, pilot, bag)
    if folder is None:
        return summary, None
    (folder.partial / "plan.json").write_text(plan.to_json(indent=2) + "\n")
    with open(folder.partial / "commands.csv", "w", newline="") as handle:
        w = csv.writer(handle)
        w.writerow(
            ("t", "speed", "yaw_rate", "recorded_speed", "recorded_yaw_rate", "leg", "status")
        )
        w.writerows(rows)
    (folder.partial / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if frames:
        from adverbnav.loop.plots import write_video

        write_video(folder.partial / "video.mp4", frames, fps=3)
    return summary, folder.finish()


def _summary(rows: list[list[Any]], pilot: Pilot, bag: Path) -> dict[str, Any]:
    paired = np.array([r[1:5] for r in rows if r[3] is not None], float).reshape(-1, 4)
    nav = pilot.navigator
    return {
        "bag": str(bag),
        "frames": len(rows),
        "compared": len(paired),
        "max_speed_diff": float(np.abs(paired[:, 0] - paired[:, 2]).max()) if len(paired) else None,
        "max_yaw_rate_diff": float(np.abs(paired[:, 1] - paired[:, 3]).max())
        if len(paired)
        else None,
        "status": str(nav.status) if nav else None,
        "failure": nav.failure if nav else None,
        "legs_completed": nav.leg_index + (nav.status is Status.STOPPED) if nav else 0,
        "dropped": dict(pilot.gate.dropped),
        "undecodable": dict(pilot.dropped),
    }
