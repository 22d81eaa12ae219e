"""Closed-loop step time, stage by stage, at 320x240, beside the previous release.

    python benchmarks/loop.py [--steps 300] [--segmenter lseg-mini] [--scenario paper_study2]
                              [--previous DIR] [--rounds 2] [--also SEGMENTER] [--json FILE]

Drives the paper's instruction in the scenario and times each stage of every step: the
simulator (render + plant), segmentation, post-processing, the landmark (with its look-alike
check), the bird's-eye grid, the MHE and the NMPC; ``step_median_ms`` is the whole step
(simulator + navigator). Target: <= 13 ms on 2 cores, half the previous release's. The
segmenter runs on a worker thread beside the MHE, so those two stages overlap.

``--previous DIR``: a checkout of the previous release (``git worktree add DIR 2b8ba0a``).
Its own ``benchmarks/loop.py`` and this one then run in turn, ``--rounds`` times each, as
subprocesses with their own code on PYTHONPATH, so both see the same machine load; the table
holds the median of each stage over the rounds and the ratio previous / this.
``--also SEGMENTER`` (repeatable) runs this release once more per round with that segmenter
(e.g. ``lseg-mini-float``: the float model, to tell the int8 encoder's share from the rest),
shown in a column of its own.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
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
    ap.add_argument("--previous", type=Path, help="checkout of the previous release")
    ap.add_argument("--rounds", type=int, default=2, help="runs of each release (--previous)")
    ap.add_argument(
        "--also", action="append", default=[], help="another segmenter for this release"
    )
    args = ap.parse_args(argv)
    if args.previous is not None:
        return _compare(args)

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
    print(f"\nstep_median_ms = {result['step_median_ms']:.2f} (target <= 13)")
    print(f"real-time factor at 10 Hz = {100.0 / result['step_median_ms']:.1f}x")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


def _run_release(root: Path, args: argparse.Namespace, segmenter: str) -> dict[str, float]:
    """One run of ``root``'s own loop benchmark in a subprocess with ``root`` on PYTHONPATH."""
    script = root / "benchmarks" / "loop.py"
    if not script.is_file():
        raise SystemExit(f"{root} holds no benchmarks/loop.py; give a checkout of a release.")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "result.json"
        command = [sys.executable, str(script), "--steps", str(args.steps), "--segmenter",
                   segmenter, "--scenario", args.scenario, "--seed", str(args.seed),
                   "--json", str(out)]  # fmt: skip
        env = {**os.environ, "PYTHONPATH": str(root)}
        subprocess.run(command, check=True, env=env, cwd=root, stdout=subprocess.DEVNULL)
        return json.loads(out.read_text())


def _compare(args: argparse.Namespace) -> int:
    here = Path(__file__).resolve().parents[1]
    releases = [("previous", args.previous.resolve(), args.segmenter)]
    releases.append(("this", here, args.segmenter))
    releases += [(f"this {seg}", here, seg) for seg in args.also]
    runs: dict[str, list[dict[str, float]]] = {name: [] for name, _, _ in releases}
    for r in range(args.rounds):
        for name, root, segmenter in releases:
            runs[name].append(_run_release(root, args, segmenter))
            step = runs[name][-1]["step_median_ms"]
            print(f"round {r + 1}: {name:<8} step median {step:.2f} ms", flush=True)
    keys = [k for k in runs["this"][0] if k in runs["previous"][0]]
    print(f"\nclosed-loop step, {args.scenario}, {args.segmenter}, {args.steps} steps x "
          f"{args.rounds} rounds (median of the rounds' medians)")  # fmt: skip
    extra = [name for name, _, _ in releases[2:]]
    head = "".join(f"{name:>26}" for name in extra)
    print(f"{'stage':<14}{'previous ms':>13}{'this ms':>10}{'ratio':>8}{head}")
    table = {}
    for key in keys:
        medians = {name: float(np.median([run[key] for run in runs[name]])) for name in runs}
        before, after = medians["previous"], medians["this"]
        table[key] = {"previous_ms": before, "this_ms": after, "ratio": before / after}
        cells = ""
        for name in extra:
            table[key][f"{name}_ms"] = medians[name]
            cells += f"{medians[name]:>17.2f} ({before / medians[name]:.1f}x)"
        print(f"{key.removesuffix('_median_ms'):<14}{before:>13.2f}{after:>10.2f}"
              f"{before / after:>7.1f}x{cells}")  # fmt: skip
    ratios = [
        p["step_median_ms"] / t["step_median_ms"]
        for p, t in zip(runs["previous"], runs["this"], strict=True)
    ]
    print(f"\nstep ratio previous / this per round: {', '.join(f'{x:.2f}' for x in ratios)}")
    if args.json:
        result = {"stages": table, "round_ratios": ratios, "runs": runs}
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
