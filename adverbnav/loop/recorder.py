"""What a closed-loop run records, and the run folder it writes.

The records (``plan.json``, ``trajectory.csv``, ``events.json``, ``summary.json``) are written
first, with Ctrl-C held back; then the plots, the video and the bag. The folder is written under
a unique ``NAME.XXXX.partial`` name and renamed when complete (``record.folder.publish``).
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from dataclasses import asdict
from datetime import UTC, datetime
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from adverbnav.lifeline import ctrl_c_held_back
from adverbnav.messages import EventKind, NavStep, Status
from adverbnav.navigator import Navigator
from adverbnav.plan import Plan
from adverbnav.record.folder import publish
from adverbnav.sim.env import SimEventKind

if TYPE_CHECKING:
    from adverbnav.loop.runner import RunConfig

__all__ = ["SETTLE_S", "TRAJECTORY_COLUMNS", "Recorder", "RunStop"]

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "yaw", "v", "steer", "x_est", "y_est", "yaw_est", "v_est", "steer_est",
    "theta_est", "accel_cmd", "steer_rate_cmd", "leg", "speed_cap", "leg_speed", "material",
)  # fmt: skip


SETTLE_S = 2.0
"""Time after a leg starts before its speed cap is held to (s): braking takes a moment."""


class RunStop(StrEnum):
    """Why a run ended short of its goal when neither the simulator nor the navigator failed
    (a run's ``failure_cause`` is this, a simulator event kind, or the navigator's reason)."""

    INTERRUPTED = "interrupted"
    """Ctrl-C."""
    TIME_LIMIT = "time limit"
    """The run's ``max_time_s`` was used up."""
    HELD_BY_VOICE = "held by voice"
    """A spoken stop held the car and nothing more was to be said."""
    TIMEOUT = "timeout"
    """The loop ended (the simulator done) without the goal or the last landmark."""


class Recorder:
    """Collects rows, events and video frames during a run and writes the folder."""

    def __init__(self, config: RunConfig) -> None:
        self.config = config
        self.rows: list[list[Any]] = []
        self.events: list[dict[str, Any]] = []
        self.frames: list[np.ndarray] = []
        self.timings: dict[str, list[float]] = {}
        self.step_count = 0
        self.leg_switch_points: list[tuple[float, float]] = []
        self.failure_points: list[tuple[float, float, str]] = []

    def record(
        self,
        obs: Any,
        sim: Any,
        step: NavStep,
        sim_events: list[Any],
        nav_ms: float,
        leg_speed: float,
    ) -> None:
        truth = np.asarray(sim.truth.state, dtype=float)
        est = step.state
        self.rows.append([
            round(float(obs.t), 4), *np.round(truth[:5], 5), *np.round(est[:5], 5),
            round(step.theta, 4), round(step.command.accel, 4), round(step.command.steer_rate, 4),
            step.leg, round(step.speed_cap, 4), leg_speed, getattr(sim.truth, "material", ""),
        ])  # fmt: skip
        for name, value in step.timings_ms.items():
            self.timings.setdefault(name, []).append(value)
        self.timings.setdefault("navigator", []).append(nav_ms)
        for event in step.events:
            self.events.append({"source": "navigator", **asdict(event)})
            if event.kind is EventKind.LEG_SWITCH:
                self.leg_switch_points.append((truth[0], truth[1]))
        for event in sim_events:
            record = _event_dict(event)
            record["terminal"] = bool(event.terminal)
            self.events.append({"source": "simulator", **record})
            if record["terminal"] and record.get("kind") != SimEventKind.GOAL:
                self.failure_points.append((truth[0], truth[1], str(record.get("kind"))))
        keep = self.step_count % self.config.video_every == 0
        if self.config.video and keep and len(self.frames) < self.config.video_max_frames:
            self.frames.append(_overlay(obs.image, step))
        self.step_count += 1

    def summary(
        self, plan: Plan, sim: Any, nav: Navigator, interrupted: bool, stop_reason: RunStop | None
    ) -> dict[str, Any]:
        rows = (
            np.array([r[:17] for r in self.rows], dtype=float) if self.rows else np.zeros((0, 17))
        )
        distance = (
            float(np.sum(np.hypot(np.diff(rows[:, 1]), np.diff(rows[:, 2]))))
            if len(rows) > 1
            else 0.0
        )
        sim_failures = [
            e
            for e in self.events
            if e["source"] == "simulator"
            and e.get("terminal")
            and e.get("kind") != SimEventKind.GOAL
        ]
        reached_goal = any(
            e["source"] == "simulator" and e.get("kind") == SimEventKind.GOAL for e in self.events
        )
        nav_failed = nav.status is Status.FAILED
        stopped_at_landmark = nav.status is Status.STOPPED and plan.legs[-1].until is not None
        if sim_failures:
            cause = str(sim_failures[0].get("kind"))
        elif nav_failed:
            cause = nav.failure
        elif interrupted:
            cause = RunStop.INTERRUPTED
        elif not (reached_goal or stopped_at_landmark):
            cause = stop_reason or RunStop.TIMEOUT
        else:
            cause = None
        per_leg = []
        for index, leg in enumerate(plan.legs):
            mask = rows[:, 14] == index if len(rows) else np.zeros(0, bool)
            settled = mask & (rows[:, 0] >= rows[mask, 0].min() + SETTLE_S) if mask.any() else mask
            per_leg.append({
                "leg": index + 1, "speed_cap": leg.speed,
                "max_speed": float(rows[mask, 4].max()) if mask.any() else None,
                "max_speed_settled": float(rows[settled, 4].max()) if settled.any() else None,
                "time_s": float(mask.sum() * self.config.dt),
            })  # fmt: skip
        timing = {
            name: {"median_ms": float(np.median(v)), "p99_ms": float(np.percentile(v, 99))}
            for name, v in self.timings.items() if v
        }  # fmt: skip
        return {
            "scenario": self.config.scenario,
            "world": self.config.world,
            "seed": self.config.seed,
            "segmenter": self.config.segmenter,
            "success": cause is None,
            "failure_cause": cause,
            "failure_detail": (
                sim_failures[0].get("cause")
                if sim_failures
                else (f"failed: {nav.failure}" if nav_failed else None)
            ),
            "time_s": float(rows[-1, 0]) if len(rows) else 0.0,
            "distance_m": distance,
            "legs_completed": nav.leg_index + (1 if cause is None else 0),
            **_tracking(rows, sim),
            "per_leg": per_leg,
            "timings": timing,
            "interrupted": interrupted,
        }

    def write(
        self, out_dir: Path, plan: Plan, sim: Any, summary: dict[str, Any], bag: Any = None
    ) -> Path:
        """Write the run folder: the records first (with Ctrl-C held back), then the plots, the
        video and the bag; a Ctrl-C during those keeps the records and drops the unfinished file."""
        stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
        name = f"{Path(self.config.scenario).stem}-seed{self.config.seed}-{stamp}"
        out_dir.mkdir(parents=True, exist_ok=True)
        partial = Path(tempfile.mkdtemp(prefix=f"{name}.", suffix=".partial", dir=out_dir))
        umask = os.umask(0)
        os.umask(umask)
        partial.chmod(0o777 & ~umask)
        hold = ctrl_c_held_back()
        hold.__enter__()
        try:
            self._write_records(partial, plan, summary)
        except BaseException:
            shutil.rmtree(partial, ignore_errors=True)
            hold.__exit__(None, None, None)
            raise
        try:
            hold.__exit__(None, None, None)  # a Ctrl-C held back so far lands here
            self._write_extras(partial, plan, sim, bag)
        except BaseException:  # Ctrl-C or a failed plot: keep the records, drop the rest
            with ctrl_c_held_back():
                for leftover in partial.glob(".*.tmp*"):
                    leftover.unlink(missing_ok=True)
                publish(partial, out_dir, name)
            raise
        with ctrl_c_held_back():
            final = publish(partial, out_dir, name)
        return final

    def _write_records(self, folder: Path, plan: Plan, summary: dict[str, Any]) -> None:
        (folder / "plan.json").write_text(plan.to_json(indent=2) + "\n")
        with open(folder / "trajectory.csv", "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(TRAJECTORY_COLUMNS)
            writer.writerows(self.rows)
        (folder / "events.json").write_text(
            json.dumps(self.events, indent=2, default=_jsonable) + "\n"
        )
        (folder / "summary.json").write_text(
            json.dumps(summary, indent=2, default=_jsonable) + "\n"
        )

    def _write_extras(self, folder: Path, plan: Plan, sim: Any, bag: Any = None) -> None:
        from adverbnav.loop import plots

        def put(name: str, write: Any) -> None:
            temp = folder / f".{name}.tmp{Path(name).suffix}"
            write(temp)
            os.replace(temp, folder / name)

        if self.config.plots:
            put("topview.png", lambda path: plots.top_view(
                path, sim, self.rows, self.leg_switch_points, self.failure_points))  # fmt: skip
            put("speed.png", lambda path: plots.speed_plot(path, self.rows, plan))
        if self.config.video and self.frames:
            fps = max(1, int(round(1 / (self.config.dt * self.config.video_every))))
            put("video.mp4", lambda path: plots.write_video(path, self.frames, fps=fps))

        if bag is not None:
            bag.finish(folder)


def _tracking(rows: np.ndarray, sim: Any) -> dict[str, Any]:
    """Estimation error, distance from the nearest road centre line, and the loop's length."""
    if not len(rows):
        return {}
    error = np.hypot(rows[:, 1] - rows[:, 6], rows[:, 2] - rows[:, 7])
    roads = list(sim.world.roads.values())
    sample = rows[:: max(1, len(rows) // 400)]
    offsets = [min(r.distance(x, y) for r in roads) for x, y in sample[:, 1:3]] if roads else []
    closed = [r.length for r in roads if r.closed]
    return {
        "mean_position_error_m": float(error.mean()),
        "max_position_error_m": float(error.max()),
        "mean_offset_from_centre_m": float(np.mean(offsets)) if offsets else None,
        "max_offset_from_centre_m": float(np.max(offsets)) if offsets else None,
        "lap_length_m": float(closed[0]) if closed else None,
    }


def _event_dict(event: Any) -> dict[str, Any]:
    if hasattr(event, "__dataclass_fields__"):
        return {k: _jsonable(v) for k, v in asdict(event).items()}
    return {"kind": str(event)}


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, tuple):
        return list(value)
    return value


_PALETTE = np.array(
    [
        [40, 200, 60],
        [60, 120, 255],
        [255, 170, 0],
        [230, 40, 200],
        [0, 220, 220],
        [255, 255, 60],
        [120, 120, 120],
    ],
    dtype=np.uint8,
)


def _overlay(image: np.ndarray, step: NavStep) -> np.ndarray:
    """Camera frame beside its segmentation (class colours over the image)."""
    class_map = step.class_map
    colours = np.zeros_like(image)
    if class_map.shape != image.shape[:2] and class_map.size:
        size = (image.shape[1], image.shape[0])
        class_map = cv2.resize(class_map, size, interpolation=cv2.INTER_NEAREST)
    if class_map.shape == image.shape[:2]:
        for index in range(len(step.queries)):
            colour = (
                _PALETTE[-1]
                if step.queries[index] == "other"
                else _PALETTE[index % (len(_PALETTE) - 1)]
            )
            colours[class_map == index] = colour
    blended = (0.5 * image + 0.5 * colours).astype(np.uint8)
    return np.concatenate([image, blended], axis=1)
