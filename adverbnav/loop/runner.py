"""One closed-loop run in the simulator, written to a run folder.

The runner is the only place where the navigator and the simulator meet: it hands the
navigator the camera frame and the measurements a robot would get, applies the command to the
simulated car, and records both the true and the estimated state. A segmenter that is handed
the true labels (the oracle) gets them here, before each step, never through the navigator. The run folder holds
``plan.json``, ``trajectory.csv``, ``events.json``, ``summary.json``, ``topview.png``,
``speed.png``, a short camera + segmentation video and ``run.mcap`` (a ROS 2 bag). It is
written under a unique ``NAME.XXXX.partial`` name and renamed when complete (to ``NAME``, or
``NAME-1``, ... when that is taken), also after a failure or Ctrl-C; the records are written
with Ctrl-C held back, so a second Ctrl-C during the plots still leaves a valid folder
(without them).
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from adverbnav.lifeline import ctrl_c_held_back
from adverbnav.messages import NavStep, Status
from adverbnav.navigator import Navigator, NavigatorSettings
from adverbnav.perception.segmenter import Segmenter, TruthAware, create
from adverbnav.plan import Plan
from adverbnav.progress import progress_bar
from adverbnav.record.folder import publish

__all__ = ["RunConfig", "RunResult", "run_closed_loop"]

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "yaw", "v", "steer", "x_est", "y_est", "yaw_est", "v_est", "steer_est",
    "theta_est", "accel_cmd", "steer_rate_cmd", "leg", "speed_cap", "leg_speed", "material",
)  # fmt: skip


SETTLE_S = 2.0
"""Time after a leg starts before its speed cap is held to (s): braking takes a moment."""


@dataclass(frozen=True)
class RunConfig:
    """What to run and what to record."""

    scenario: str = "paper_study2"
    """Shipped scenario name or a path to a scenario YAML."""
    world: str = "raster"
    """Simulator: ``raster`` or ``mujoco`` (``adverbnav.sim.worlds``)."""
    seed: int = 0
    """Seed of the simulator (noise, lighting, start offset)."""
    segmenter: str = "lseg-mini"
    """Segmenter spec (see ``adverbnav.perception.segmenter.create``)."""
    max_time_s: float | None = None
    """Stop after this much simulated time (s); None uses the scenario's timeout."""
    dt: float = 0.1
    """Control period (s)."""
    video: bool = True
    """Write a camera + segmentation video."""
    video_every: int = 3
    """Keep every n-th frame in the video."""
    video_max_frames: int = 400
    """Most frames kept in the video."""
    plots: bool = True
    """Write the top-view and speed plots."""
    progress: bool = True
    """Show a progress bar."""
    navigator: NavigatorSettings = field(default_factory=NavigatorSettings)
    """Navigator settings."""
    bag: str = "jpeg"
    """Camera frames in ``run.mcap``: 'jpeg' (small), 'png' (lossless) or 'none' (no bag)."""
    voice: Any = None
    """A ``voice.drive.VoiceConfig`` to listen while driving (``--say``, ``--listen``); None: deaf."""


@dataclass
class RunResult:
    """The summary of a run and where its folder is (None when nothing was written)."""

    summary: dict[str, Any]
    folder: Path | None


def run_closed_loop(
    plan: Plan,
    config: RunConfig,
    out_dir: Path | None = None,
    segmenter: Segmenter | None = None,
    observers: Sequence[Any] = (),
) -> RunResult:
    """Drive ``plan`` in ``config.scenario``; write a run folder under ``out_dir`` if given.

    Each of ``observers`` (a live view) gets ``observe(observation, step, navigator)`` after
    every step; with ``out_dir`` and ``config.bag`` a ``RunBag`` writes ``run.mcap``."""
    from adverbnav.sim import CLASSES, GROUPS
    from adverbnav.sim.worlds import make_sim

    sim = make_sim(config.world, config.scenario, seed=config.seed)
    seg = segmenter or create(config.segmenter)
    names = {int(k): v for k, v in CLASSES.items()}
    oracle = isinstance(seg, TruthAware)
    nav = Navigator(plan, sim.camera, seg, config.navigator, check_lookalikes=not oracle)
    recorder = _Recorder(config)
    interrupted = False
    stop_reason = None
    obs = sim.reset()
    nav.reset()
    bag = None
    if out_dir is not None and config.bag != "none":
        from adverbnav.record.runbag import RunBag

        bag = RunBag(Path(out_dir), sim, plan, config.bag)
    watchers = [*observers, *([bag] if bag else [])]
    limit = config.max_time_s or sim.scenario.time_limit_s or 3600.0
    steps = int(math.ceil(limit / config.dt))
    bar = progress_bar(config.progress)
    task = bar.add_task(Path(config.scenario).stem, total=steps)
    bar.start()
    voice = _voice(config, plan)
    try:
        for _ in range(steps):
            if oracle:
                seg.provide_truth(sim.truth.labels, names, GROUPS)
            speed = float(recorder.rows[-1][4]) if recorder.rows else 0.0
            if voice is not None:
                voice.before_step(nav, obs.t, speed)
            started = time.perf_counter()
            step = nav.step(obs.image, obs.measurements, obs.t)
            nav_ms = (time.perf_counter() - started) * 1e3
            for watcher in watchers:
                watcher.observe(obs, step, nav)
            if voice is not None:  # a stop heard inside the period brakes from that instant
                obs, sim_events = voice.step_sim(
                    sim, nav, step.command.array(), obs.t, config.dt, speed
                )
            else:
                obs, sim_events = sim.step(step.command.array(), config.dt)
            recorder.record(obs, sim, step, sim_events, nav_ms, nav.plan.legs[step.leg].speed)
            bar.advance(task)
            if sim.done or nav.finished:
                break
            if _voice_done(voice, nav, obs.t):
                stop_reason = "held by voice"
                break
        else:
            stop_reason = "time limit"
    except KeyboardInterrupt:
        interrupted = True
    except Exception:
        if bag is not None:
            bag.discard()
        raise
    finally:
        bar.stop()
        if segmenter is None:
            seg.close()
        if voice is not None:
            voice.finish(nav, obs.t)
            voice.close()
    folder = None
    try:
        summary = recorder.summary(nav.plan, sim, nav, interrupted, stop_reason)
        if voice is not None:
            recorder.events.extend(voice.events())
            summary["voice"] = voice.summary(nav)
        if out_dir is not None:
            folder = recorder.write(Path(out_dir), plan, sim, summary, bag)
    finally:
        if bag is not None and folder is None:
            bag.discard()
        getattr(sim, "close", lambda: None)()
    if interrupted:
        raise _Interrupted(RunResult(summary, folder))
    return RunResult(summary, folder)


def _voice(config: RunConfig, plan: Plan) -> Any:
    if config.voice is None:
        return None
    from adverbnav.voice.drive import VoiceLoop

    return VoiceLoop(config.voice, plan, config.seed)


def _voice_done(voice: Any, nav: Navigator, t: float) -> bool:
    """A run held by voice ends once the car stands and nothing more is to be said."""
    from adverbnav.messages import Status

    if voice is None or nav.status is not Status.HELD or voice.config.listen:
        return False
    return t > voice.schedule.end_s() + 3.0 and voice.listener.pending() == 0


class _Interrupted(KeyboardInterrupt):
    """Ctrl-C after the run folder was completed; carries the result."""

    def __init__(self, result: RunResult) -> None:
        super().__init__("interrupted")
        self.result = result


class _Recorder:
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
            if event.kind == "leg_switch":
                self.leg_switch_points.append((truth[0], truth[1]))
        for event in sim_events:
            record = _event_dict(event)
            record["terminal"] = bool(event.terminal)
            self.events.append({"source": "simulator", **record})
            if record["terminal"] and record.get("kind") != "goal":
                self.failure_points.append((truth[0], truth[1], str(record.get("kind"))))
        keep = self.step_count % self.config.video_every == 0
        if self.config.video and keep and len(self.frames) < self.config.video_max_frames:
            self.frames.append(_overlay(obs.image, step))
        self.step_count += 1

    def summary(
        self, plan: Plan, sim: Any, nav: Navigator, interrupted: bool, stop_reason: str | None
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
            if e["source"] == "simulator" and e.get("terminal") and e.get("kind") != "goal"
        ]
        reached_goal = any(
            e["source"] == "simulator" and e.get("kind") == "goal" for e in self.events
        )
        nav_failed = nav.status is Status.FAILED
        stopped_at_landmark = nav.status is Status.STOPPED and plan.legs[-1].until is not None
        if sim_failures:
            cause = str(sim_failures[0].get("kind"))
        elif nav_failed:
            cause = nav.failure
        elif interrupted:
            cause = "interrupted"
        elif not (reached_goal or stopped_at_landmark):
            cause = stop_reason or "timeout"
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
