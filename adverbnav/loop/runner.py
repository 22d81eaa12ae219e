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

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from adverbnav.loop.recorder import SETTLE_S, TRAJECTORY_COLUMNS, Recorder, RunStop
from adverbnav.messages import Status
from adverbnav.navigator import Navigator, NavigatorSettings
from adverbnav.perception.segmenter import Segmenter, TruthAware, create
from adverbnav.plan import Plan
from adverbnav.progress import progress_bar

__all__ = ["SETTLE_S", "TRAJECTORY_COLUMNS", "RunConfig", "RunResult", "run_closed_loop"]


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
    recorder = Recorder(config)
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
    voice = None
    try:  # from the bar's start on, a Ctrl-C ends the run with its folder written
        bar.start()
        voice = _voice(config, plan)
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
                stop_reason = RunStop.HELD_BY_VOICE
                break
        else:
            stop_reason = RunStop.TIME_LIMIT
    except KeyboardInterrupt:
        interrupted = True
    except Exception:
        if bag is not None:
            bag.discard()
        raise
    finally:
        bar.stop()
        nav.close()  # the segmentation worker is idle before its segmenter closes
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

    if voice is None or nav.status is not Status.HELD or voice.config.listen:
        return False
    return t > voice.schedule.end_s() + 3.0 and voice.listener.pending() == 0


class _Interrupted(KeyboardInterrupt):
    """Ctrl-C after the run folder was completed; carries the result."""

    def __init__(self, result: RunResult) -> None:
        super().__init__("interrupted")
        self.result = result
