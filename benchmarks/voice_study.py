"""paper_study2 with a voice: a spoken stop at a random moment, and "slower" on the mountain road.

- **stop**: per seed, one of the stop clips is said at a seeded random time between 5 s and
  60 s; the run must end held (standing still), having driven no farther after the end of the
  word than the reaction (latency x speed) plus the braking distance v^2 / (2 a_brake).
- **slower**: "slower" is said at ``--slower-at`` s (on the mountain road); the run must
  succeed, and the cap of the leg being driven must drop.

The same-run peer is the study without a voice (``adverbnav study paper2``): its success rate
is printed by that command.

    python benchmarks/voice_study.py --seeds 20 --workers 2
    python benchmarks/voice_study.py --seeds 2 --parts stop --json out.json

Runs go to ``--workers`` local processes (``adverbnav.parallel``); each row is printed as its
run ends (``--json`` is rewritten after every row, so a sweep cut short keeps its seeds).
"""

from __future__ import annotations

import argparse
import csv
import json
import tempfile
from pathlib import Path

import numpy as np

from adverbnav import parallel
from adverbnav.control.vehicle import Vehicle
from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop
from adverbnav.loop.study import PAPER2_INSTRUCTION
from adverbnav.plan import Plan
from adverbnav.voice.drive import VoiceConfig
from adverbnav.voice.feed import parse_say

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "voice"
STOP_CLIPS = sorted(p.name for p in DATA.glob("stop_0[0-7].wav"))


def _run(plan, say: list[str], seed: int, segmenter: str, out: Path, max_time: float | None):
    voice = VoiceConfig(say=tuple(parse_say(s) for s in say))
    config = RunConfig(scenario="paper_study2", seed=seed, segmenter=segmenter, video=False,
                       plots=False, progress=False, voice=voice, max_time_s=max_time)  # fmt: skip
    return run_closed_loop(plan, config, out)


def _trajectory(folder: Path) -> np.ndarray:
    with open(folder / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r["t"]), float(r["x"]), float(r["y"]), float(r["v"])] for r in rows])


def stop_seed(plan, seed: int, segmenter: str, out: Path) -> dict:
    rng = np.random.default_rng(1000 + seed)
    t = float(rng.uniform(5.0, 60.0))
    clip = STOP_CLIPS[seed % len(STOP_CLIPS)]
    result = _run(plan, [f"{t:.2f}:{DATA / clip}"], seed, segmenter, out, t + 15.0)
    voice = result.summary["voice"]
    traj = _trajectory(result.folder)
    row = {"seed": seed, "say_t": t, "clip": clip, "stops": len(voice["stops"]),
           "held": voice["held_at_end"], "failure": result.summary["failure_cause"]}  # fmt: skip
    if voice["stops"]:
        stop = voice["stops"][0]
        end = stop["word_end"] or t
        i = int(np.argmin(np.abs(traj[:, 0] - end)))
        v = float(traj[i, 3])
        after = float(np.sum(np.hypot(np.diff(traj[i:, 1]), np.diff(traj[i:, 2]))))
        allowed = (stop["latency_s"] or 0.0) * v + v**2 / (2 * Vehicle().params.max_brake)
        row.update(latency_s=stop["latency_s"], speed=v, after_m=after, allowed_m=allowed,
                   standing=abs(float(traj[-1, 3])) < 0.05)  # fmt: skip
    row["ok"] = bool(
        row["held"]
        and row.get("standing")
        and row.get("after_m", 1e9) <= row.get("allowed_m", 0) + 0.3
    )
    return row


def slower_seed(plan, seed: int, segmenter: str, out: Path, at: float) -> dict:
    result = _run(plan, [f"{at}:{DATA / 'amend_00.wav'}"], seed, segmenter, out, None)
    voice = result.summary["voice"]
    heard = voice["amendments"][0] if voice["amendments"] else {}
    final = voice["final_plan"]["legs"]
    return {"seed": seed, "success": result.summary["success"],
            "failure": result.summary["failure_cause"], "heard": heard.get("text"),
            "applied": heard.get("applied"), "readback": heard.get("readback"),
            "caps": [leg["speed"] for leg in final]}  # fmt: skip


def run_job(job: dict) -> dict:
    """One seeded run of one part, in a worker; its row."""
    plan = Plan.from_dict(job["plan"])
    with tempfile.TemporaryDirectory() as tmp:
        if job["part"] == "stop":
            return stop_seed(plan, job["seed"], job["segmenter"], Path(tmp))
        return slower_seed(plan, job["seed"], job["segmenter"], Path(tmp), job["at"])


def _row_line(part: str, r: dict) -> str:
    nan = float("nan")
    if part == "stop":
        return (f"| {r['seed']} | {r['say_t']:.1f} s | {r['clip']} | {r.get('latency_s') or nan:.2f} s | "
                f"{r.get('speed', nan):.2f} | {r.get('after_m', nan):.2f} m | "
                f"{r.get('allowed_m', nan):.2f} m | {'yes' if r['ok'] else 'NO'} |")  # fmt: skip
    return f"| {r['seed']} | {r['heard']} | {r['applied']} | {r['caps']} | {r['success']} ({r['failure']}) |"


HEADERS = {
    "stop": "| seed | said at | clip | latency | speed | driven after | allowed | stopped |\n"
    "|---|---|---|---|---|---|---|---|",
    "slower": "| seed | heard | applied | caps after | success |\n|---|---|---|---|---|",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--parts", default="stop,slower")
    ap.add_argument("--segmenter", default="lseg-mini")
    ap.add_argument("--slower-at", type=float, default=28.0, help="when 'slower' is said (s)")
    ap.add_argument("--workers", type=int, default=1, help="local worker processes")
    ap.add_argument("--json")
    args = ap.parse_args()
    plan = RulesParser().parse(PAPER2_INSTRUCTION).to_dict()
    parts = [p for p in ("stop", "slower") if p in args.parts.split(",")]
    jobs = [
        {"part": part, "seed": s, "plan": plan, "segmenter": args.segmenter, "at": args.slower_at}
        for s in range(args.seeds)
        for part in parts
    ]  # seeds interleaved, so a sweep cut short has seeds of both parts
    results: dict = {part: [] for part in parts}

    def done(job: dict, row: dict) -> None:
        results[job["part"]].append(row)
        print(f"{job['part']}: " + _row_line(job["part"], row), flush=True)
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=1, default=str) + "\n")

    parallel.run(run_job, jobs, workers=args.workers, on_result=done)
    for part in parts:
        rows = sorted(results[part], key=lambda r: r["seed"])
        print(f"\n{HEADERS[part]}")
        for r in rows:
            print(_row_line(part, r))
        if part == "stop":
            print(
                f"stopped every time: {all(r['ok'] for r in rows)} ({sum(r['ok'] for r in rows)}/{len(rows)})"
            )
        else:
            said = [leg["speed"] for leg in plan["legs"]]
            ok = sum(bool(r["success"]) and min(r["caps"]) < min(said) for r in rows)
            print(f"succeeded with the cap lowered: {ok}/{len(rows)}")


if __name__ == "__main__":
    main()
