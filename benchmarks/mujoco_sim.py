"""The MuJoCo world's costs beside the raster simulator's, measured in the same run.

    python benchmarks/mujoco_sim.py [--steps 150] [--rounds 2] [--scenario short_road] [--json FILE]

For each world and render setting, a 10 Hz drive at ~2 m/s along the scenario's first road
(``Sim.step`` with dt = 0.1 s: physics, sensors, failure checks and the camera frame):

- build: making the world (raster: ``Sim``; MuJoCo: the scene compiled with its textures);
- step (no frame): ``render_images=False``;
- step + frame: what a closed loop pays per step, for the render settings named;
- labels: the per-pixel labels of one frame (raster: made with the frame; MuJoCo: the
  segmentation and depth renders plus the material lookup).

The settings run interleaved for ``--rounds`` rounds, so a change in the machine's load
touches all of them alike. Wall time and the process's CPU time (llvmpipe draws on its own
threads) are reported as medians; the ratio column is against the raster step with its frame.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from adverbnav.sim import Sim, SimConfig


def _settings():
    from adverbnav.sim.mujoco import RenderSettings

    return {
        "fast (no shadows, no reflections, no MSAA)": RenderSettings(),
        "shadows 1024": RenderSettings(shadows=True),
        "shadows + reflections + 4x MSAA": RenderSettings(
            shadows=True, reflections=True, multisample=4
        ),
    }


def _make(world: str, scenario: str, render: bool, settings=None):
    cfg = SimConfig(render_images=render)
    t0 = time.perf_counter()
    if world == "raster":
        sim = Sim(scenario, seed=0, config=cfg)
    else:
        from adverbnav.sim.mujoco import MujocoConfig, MujocoSim

        sim = MujocoSim(scenario, seed=0, config=cfg, mujoco=MujocoConfig(render=settings))
    return sim, time.perf_counter() - t0


def _drive(sim, steps: int, labels: bool) -> tuple[list[float], list[float], list[float]]:
    sim.reset()
    wall, cpu, lab = [], [], []
    for _ in range(steps):
        v = float(sim.truth.state[3])
        a = float(np.clip(2.0 * (2.0 - v), -2.0, 2.0))
        steer = float(np.clip(-2.0 * sim.truth.state[1] - 2.0 * sim.truth.state[2], -1.0, 1.0))
        t0, c0 = time.perf_counter(), time.process_time()
        sim.step([a, steer], 0.1)
        wall.append((time.perf_counter() - t0) * 1e3)
        cpu.append((time.process_time() - c0) * 1e3)
        if labels:
            t0 = time.perf_counter()
            _ = sim.truth.labels
            lab.append((time.perf_counter() - t0) * 1e3)
        if sim.done:
            sim.reset()
    return wall, cpu, lab


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--scenario", default="short_road")
    ap.add_argument("--json")
    args = ap.parse_args()
    cases = [("raster", "step (no frame)", False, None), ("raster", "step + frame", True, None)]
    cases.append(("mujoco", "step (no frame)", False, next(iter(_settings().values()))))
    cases += [("mujoco", f"step + frame, {k}", True, s) for k, s in _settings().items()]
    sims, builds = {}, {}
    for world, name, render, settings in cases:
        sims[(world, name)], builds[(world, name)] = _make(world, args.scenario, render, settings)
    res: dict = {key: {"wall": [], "cpu": [], "labels": []} for key in sims}
    for _ in range(args.rounds):
        for world, name, render, _s in cases:
            w, c, lab = _drive(sims[(world, name)], args.steps, render and world == "mujoco")
            res[(world, name)]["wall"] += w
            res[(world, name)]["cpu"] += c
            res[(world, name)]["labels"] += lab
    peer = float(np.median(res[("raster", "step + frame")]["wall"]))
    rows = []
    print(f"{args.scenario}, 320x240 frames, {args.rounds} x {args.steps} steps interleaved")
    print(
        f"{'world':7} {'what':52} {'build s':>8} {'wall ms':>8} {'cpu ms':>8} {'x raster':>9} {'labels ms':>10}"
    )
    for (world, name), r in res.items():
        wall, cpu = float(np.median(r["wall"])), float(np.median(r["cpu"]))
        lab = float(np.median(r["labels"])) if r["labels"] else None
        rows.append({"world": world, "what": name, "build_s": builds[(world, name)],
                     "wall_ms": wall, "cpu_ms": cpu, "ratio": wall / peer, "labels_ms": lab})  # fmt: skip
        lab_s = f"{lab:10.1f}" if lab is not None else f"{'-':>10}"
        print(
            f"{world:7} {name:52} {builds[(world, name)]:8.2f} {wall:8.1f} {cpu:8.1f} {wall / peer:9.2f} {lab_s}"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
