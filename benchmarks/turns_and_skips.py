"""Said turns and skip-ahead in closed loop: which branch each run takes, and where it stops.

    python benchmarks/turns_and_skips.py [--seeds 10] [--seed-start 0] [--json FILE]

1. ``fork_same_terrain``: a fork of two asphalt branches just past a red barn. "Take the left
   road at the red barn" must end on the left branch and "... right ..." on the right one, on
   every seed (nothing in the terrain tells the branches apart; only the turn does). The
   same-run peer "take the road at the red barn" (no turn) shows the branch the navigator
   takes by itself (the one nearest its heading).
2. ``short_road``: "Drive past the fire hydrant and stop at the parked car." There is no fire
   hydrant, so the first leg's landmark is never seen; when the second leg's parked car is
   sighted first the plan skips ahead (a ``skip_ahead`` event) and the car stops at it.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop
from adverbnav.perception.segmenter import create

SKIP_INSTRUCTION = "Drive past the fire hydrant and stop at the parked car."
PARKED_CAR_XY = (20.0, 3.3)
"""Where short_road's parked car stands (road 'main' runs along +x from the origin)."""


def _run(plan: Any, scenario: str, seed: int, segmenter: Any, out: Path) -> dict[str, Any]:
    config = RunConfig(scenario=scenario, seed=seed, video=False, plots=False, progress=False)
    start = time.perf_counter()
    result = run_closed_loop(plan, config, out_dir=out, segmenter=segmenter)
    with open(result.folder / "trajectory.csv", encoding="utf-8") as f:
        last = list(csv.DictReader(f))[-1]
    events = json.loads((result.folder / "events.json").read_text(encoding="utf-8"))
    return {
        "seed": seed,
        "x": float(last["x"]),
        "y": float(last["y"]),
        "events": [e["kind"] for e in events if e["source"] == "navigator"],
        "success": result.summary["success"],
        "failure": result.summary["failure_cause"],
        "wall_s": time.perf_counter() - start,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--seed-start", type=int, default=0)
    ap.add_argument("--segmenter", default="lseg-mini")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)

    parser = RulesParser()
    segmenter = create(args.segmenter)
    table: dict[str, Any] = {"fork": {}, "skip": []}
    with tempfile.TemporaryDirectory() as tmp:
        for side in ("left", "right", "no turn"):
            words = "" if side == "no turn" else f" {side}"
            plan = parser.parse(f"take the{words} road at the red barn")
            runs = [
                _run(plan, "fork_same_terrain", seed, segmenter, Path(tmp))
                for seed in range(args.seed_start, args.seed_start + args.seeds)
            ]
            for r in runs:
                r["branch"] = "left" if r["y"] > 3.0 else "right" if r["y"] < -3.0 else "none"
            table["fork"][side] = runs
        plan = parser.parse(SKIP_INSTRUCTION)
        for seed in range(args.seed_start, args.seed_start + min(args.seeds, 3)):
            r = _run(plan, "short_road", seed, segmenter, Path(tmp))
            r["to_parked_car_m"] = (
                (r["x"] - PARKED_CAR_XY[0]) ** 2 + (r["y"] - PARKED_CAR_XY[1]) ** 2
            ) ** 0.5
            table["skip"].append(r)
    segmenter.close()

    print(f"\n{'instruction':<40}{'runs':>6}{'on the said branch':>20}{'wall s/run':>12}")
    for side, runs in table["fork"].items():
        right = sum(r["branch"] == side for r in runs)
        wall = sum(r["wall_s"] for r in runs) / len(runs)
        if side == "no turn":
            left = sum(r["branch"] == "left" for r in runs)
            said = f"left {left}, right {sum(r['branch'] == 'right' for r in runs)}"
            print(f"{'take the road at the red barn':<40}{len(runs):>6}{said:>20}{wall:>12.1f}")
            continue
        sentence = f"take the {side} road at the red barn"
        print(f"{sentence:<40}{len(runs):>6}{right:>14}/{len(runs):<5}{wall:>12.1f}")
    print(f"\n{SKIP_INSTRUCTION}")
    print(f"{'seed':>6}{'skip_ahead':>12}{'stopped':>9}{'success':>9}{'m to the parked car':>21}")
    for r in table["skip"]:
        print(
            f"{r['seed']:>6}{str('skip_ahead' in r['events']):>12}{str('stopped' in r['events']):>9}"
            f"{str(r['success']):>9}{r['to_parked_car_m']:>21.1f}"
        )
    if args.json:
        args.json.write_text(json.dumps(table, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
