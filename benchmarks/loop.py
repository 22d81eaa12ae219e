"""Closed-loop step time, stage by stage, at 320x240.

    python benchmarks/loop.py [--steps 300] [--segmenter lseg-mini] [--scenario paper_study2] [--json FILE]

Drives the paper's instruction in the scenario and times each stage of every step: the
simulator (render + plant), segmentation, post-processing, the landmark (with its look-alike
check), the bird's-eye grid, the MHE and the NMPC; ``step_median_ms`` is the whole step
(simulator + navigator). Target: <= 25 ms on 2 cores, so a 10 Hz loop runs at least four
times faster than real time.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from adverbnav.language.rules import RulesParser
from adverbnav.loop.study import PAPER2_INSTRUCTION
from adverbnav.navigator import Navigator
from adverbnav.perception.segmenter import TruthAware, create


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--segmenter", default="lseg-mini")
    ap.add_argument("--scenario", default="paper_study2")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    from adverbnav.sim import CLASSES, GROUPS, Sim

    plan = RulesParser().parse(PAPER2_INSTRUCTION)
    sim = Sim(args.scenario, seed=args.seed)
    segmenter = create(args.segmenter)
    oracle = isinstance(segmenter, TruthAware)
    nav = Navigator(plan, sim.camera, segmenter, check_lookalikes=not oracle)
    obs = sim.reset()
    names = {int(k): v for k, v in CLASSES.items()}
    stages: dict[str, list[float]] = {"simulator": [], "navigator": [], "step": []}
    for _ in range(args.steps):
        if oracle:
            segmenter.provide_truth(sim.truth.labels, names, GROUPS)
        start = time.perf_counter()
        step = nav.step(obs.image, obs.measurements, obs.t)
        mid = time.perf_counter()
        obs, _ = sim.step(step.u, 0.1)
        end = time.perf_counter()
        stages["navigator"].append((mid - start) * 1e3)
        stages["simulator"].append((end - mid) * 1e3)
        stages["step"].append((end - start) * 1e3)
        for name, value in step.timings_ms.items():
            stages.setdefault(name, []).append(value)
        if sim.done or nav.finished:
            obs = sim.reset()
            nav.reset()
    order = [
        "simulator",
        "segment",
        "postprocess",
        "landmark",
        "grid",
        "mhe",
        "mpc",
        "navigator",
        "step",
    ]
    print(f"\nclosed-loop step, {args.scenario}, segmenter {args.segmenter}, {args.steps} steps")
    print(f"{'stage':<14}{'median ms':>11}{'p95 ms':>9}")
    result = {}
    for name in order:
        values = np.array(stages.get(name, []))
        if not len(values):
            continue
        med, p95 = float(np.median(values)), float(np.percentile(values, 95))
        result[f"{name}_median_ms"] = med
        print(f"{name:<14}{med:>11.2f}{p95:>9.2f}")
    result["step_median_ms"] = result.pop("step_median_ms")
    print(f"\nstep_median_ms = {result['step_median_ms']:.2f} (target <= 25)")
    print(f"real-time factor at 10 Hz = {100.0 / result['step_median_ms']:.1f}x")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
