"""Same outcome over the bus as in-process: a scenario driven both ways, seed by seed.

    python benchmarks/bus_outcomes.py --scenario short_road --seeds 0,1,2,3,4 [--json FILE]
    python benchmarks/bus_outcomes.py --scenario paper_study2 --seeds 1000,1001 [--json FILE]

For each seed: ``run_closed_loop`` in one process (the peer), then ``sim serve`` in a child
process with ``drive`` in this one over DDS on 127.0.0.1 (cmd_vel Twist through the robot's
low-level loop). Prints outcome, simulated time and distance of both, and the frame arrival ->
cmd_vel median of the bus run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
INSTRUCTIONS = {
    "short_road": "Drive on the asphalt road. After the parked car take the sandy road.",
}


def _instruction(scenario: str) -> str:
    from adverbnav.loop.study import PAPER2_INSTRUCTION

    return INSTRUCTIONS.get(scenario, PAPER2_INSTRUCTION)


def in_process(scenario: str, seed: int) -> dict:
    from adverbnav.language.rules import RulesParser
    from adverbnav.loop.runner import RunConfig, run_closed_loop

    plan = RulesParser().parse(_instruction(scenario))
    config = RunConfig(scenario=scenario, seed=seed, video=False, plots=False, progress=False)
    s = run_closed_loop(plan, config).summary
    return {"success": s["success"], "cause": s["failure_cause"], "time_s": s["time_s"],
            "distance_m": s["distance_m"]}  # fmt: skip


def over_bus(scenario: str, seed: int) -> dict:
    from adverbnav.bus.drive import DriveNode, DriveSettings
    from adverbnav.language.rules import RulesParser
    from adverbnav.perception.segmenter import create

    plan = RulesParser().parse(_instruction(scenario))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    with tempfile.TemporaryDirectory() as out:
        serve = subprocess.Popen(
            [sys.executable, "-m", "adverbnav", "sim", "serve", "--scenario", scenario,
             "--seed", str(seed), "--out", out],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )  # fmt: skip
        segmenter = create("lseg-mini")
        try:
            drive, _ = DriveNode(segmenter, plan, DriveSettings(exit_on_silence_s=3.0)).run(None)
        finally:
            segmenter.close()
            serve.wait(timeout=300)
        (folder,) = [p for p in Path(out).iterdir() if p.is_dir()]
        s = json.loads((folder / "summary.json").read_text())
    return {"success": s["success"], "cause": s["failure_cause"], "time_s": s["time_s"],
            "distance_m": s["distance_m"], "frame_to_cmd_ms": drive["frame_to_cmd_ms"]["median"]}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="short_road")
    ap.add_argument("--seeds", default="0,1,2,3,4")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    from adverbnav.bus.dds import configure_loopback

    configure_loopback()
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    rows = []
    print(f"{'seed':>6}  {'in-process':<22}{'over the bus':<22}{'arrival->cmd ms':>16}", flush=True)
    for seed in seeds:
        a, b = in_process(args.scenario, seed), over_bus(args.scenario, seed)
        rows.append({"seed": seed, "in_process": a, "bus": b})

        def text(r: dict) -> str:
            outcome = "goal" if r["success"] else r["cause"]
            return f"{outcome} {r['time_s']:.1f} s {r['distance_m']:.0f} m"

        print(f"{seed:>6}  {text(a):<22}{text(b):<22}{b['frame_to_cmd_ms']:>16.1f}", flush=True)
        if args.json:  # after every seed: a long sweep cut short keeps what it measured
            args.json.write_text(
                json.dumps({"scenario": args.scenario, "rows": rows}, indent=2) + "\n"
            )
    same = sum(r["in_process"]["success"] == r["bus"]["success"] for r in rows)
    print(f"\nsame outcome: {same}/{len(rows)}; goals in-process "
          f"{sum(r['in_process']['success'] for r in rows)}, over the bus "
          f"{sum(r['bus']['success'] for r in rows)}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
