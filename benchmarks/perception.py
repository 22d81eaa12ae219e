"""Perception benchmark: lseg-mini on simulated frames of seeds never used in training.

Prints tables and optionally writes JSON:
- road vs other (the reference's queries) through the eval-seg harness, with two trivial
  baselines beside the model: every non-sky pixel is road (``oracle:all-but=sky``), and
  every pixel is road;
- terrain mIoU over the ten terrain materials named by their trained names (+ ``other``);
- unseen phrasings (held-out synonyms, never shown in training) as Dice of the class against
  ``other``, with and without the WordNet-derived lexicon, beside the trained name;
- speed: ms per 320x240 frame in ONNX Runtime, and the model's load time;
- landmarks: recall when driving past landmarks from 30 m (with the true distance when the
  event fired), and false triggers per 10 minutes of driving along roads with a landmark
  query whose kind is not within 25 m.

    python benchmarks/perception.py --n 600 --seed 1000 --json perception.json --out figs/
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from perception_landmarks import landmarks
from reporting import write_json

from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, LSegMini, LSegMiniSettings
from adverbnav.perception.segmenter import frame_scores, register
from adverbnav.perception.synonyms import HELD_OUT_NAMES
from adverbnav.sim.classes import CLASS_IDS, GROUPS, TERRAIN_MATERIALS
from adverbnav.sim.dataset import DatasetConfig, generate_frames


class _AllRoad:
    """Baseline: the first query takes every pixel."""

    name = "all-road"

    def segment(self, image: np.ndarray, queries: list[str]) -> np.ndarray:
        out = np.zeros((len(queries), *image.shape[:2]), np.float32)
        out[0] = 1.0
        return out

    def close(self) -> None:
        pass


register("all-road", lambda _arg: _AllRoad())


def road_vs_other(weights: Path, n: int, seed: int, out: Path | None) -> dict:
    from adverbnav.eval.harness import EvalSettings, run_evaluation
    from adverbnav.eval.report import format_table, to_json, write_figure

    settings = EvalSettings(
        dataset=f"sim:{n}",
        queries="road,other",
        segmenters=(f"lseg-mini:{weights}", "oracle:all-but=sky", "all-road"),
        seed=seed,
        workers=1,
        progress=False,
    )
    result = run_evaluation(settings)
    print(format_table(result))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_figure(result, out / "road_dice_by_coverage.png")
    return to_json(result)


def _frames(n: int, seed: int, per_world: int) -> list:
    """``n`` evaluation frames, ``per_world`` from each random world (few frames per world
    means many worlds: with the generator's 48, 300 frames come from only 7 worlds, and one
    world's dirt road decides that material's IoU)."""
    return list(generate_frames(n, seed, (320, 240), DatasetConfig(frames_per_world=per_world)))


def terrain_miou(seg: LSegMini, frames: list) -> dict:
    queries = [*TERRAIN_MATERIALS, "other"]
    ids = [CLASS_IDS[c] for c in TERRAIN_MATERIALS]
    inter = np.zeros(len(queries))
    union = np.zeros(len(queries))
    present = np.zeros(len(queries))
    for frame in frames:
        truth = np.full(frame.labels.shape, len(queries) - 1)
        for q, class_id in enumerate(ids):
            truth[frame.labels == class_id] = q
        pred = frame_scores(seg.segment(frame.image, queries), *frame.labels.shape).argmax(0)
        for q in range(len(queries)):
            t, p = truth == q, pred == q
            inter[q] += (t & p).sum()
            union[q] += (t | p).sum()
            present[q] += t.sum()
    total = sum(f.labels.size for f in frames)
    per_class = {
        queries[q]: float(inter[q] / union[q])
        for q in range(len(queries) - 1)
        if present[q] > 0.001 * total
    }
    result = {
        "per_class_iou": per_class,
        "miou": float(np.mean(list(per_class.values()))),
        "other_iou": float(inter[-1] / max(union[-1], 1)),
        "absent": [c for c in TERRAIN_MATERIALS if c not in per_class],
    }
    print(f"\nterrain mIoU over {len(per_class)} materials present: {result['miou']:.3f}")
    for name, iou in per_class.items():
        print(f"  {name:14s} {iou:.3f}")
    return result


def unseen_phrasings(weights: Path, frames: list, min_cover: float = 0.1) -> dict:
    plain = LSegMini(LSegMiniSettings(weights=weights, expand_synonyms=False))
    lexicon = LSegMini(LSegMiniSettings(weights=weights, expand_synonyms=True))
    table = {}
    road_ids = [CLASS_IDS[c] for c in GROUPS["road"]]
    for concept, phrases in HELD_OUT_NAMES.items():
        if concept == "road":
            ids = road_ids
        elif concept in TERRAIN_MATERIALS:
            ids = [CLASS_IDS[concept]]
        else:
            continue
        chosen = [f for f in frames if np.isin(f.labels, ids).mean() >= min_cover]
        if len(chosen) < 3:
            continue
        row = {"images": len(chosen)}
        for phrase in (concept, *phrases):
            for label, seg in (("plain", plain), ("lexicon", lexicon)):
                dice = []
                for f in chosen:
                    truth = np.isin(f.labels, ids)
                    scores = seg.segment(f.image, [phrase, "other"])
                    pred = frame_scores(scores, *f.labels.shape).argmax(0) == 0
                    dice.append(2 * (pred & truth).sum() / max(pred.sum() + truth.sum(), 1))
                row[f"{phrase}|{label}"] = float(np.mean(dice))
        table[concept] = row
    print(f"\nDice vs other on images where the class covers >= {min_cover:.0%}")
    print(f"  {'class':14s} {'phrase':18s} {'plain':>6s} {'lexicon':>8s}  (first: trained name)")
    held = []
    for concept, row in table.items():
        for phrase in (concept, *HELD_OUT_NAMES[concept]):
            a, b = row[f"{phrase}|plain"], row[f"{phrase}|lexicon"]
            print(f"  {concept:14s} {phrase:18s} {a:6.3f} {b:8.3f}")
            if phrase != concept:
                held.append((a, b))
    summary = {
        "per_class": table,
        "held_out_mean_dice_plain": float(np.mean([a for a, _ in held])) if held else None,
        "held_out_mean_dice_lexicon": float(np.mean([b for _, b in held])) if held else None,
    }
    print(
        f"  held-out phrasings, mean Dice: plain {summary['held_out_mean_dice_plain']:.3f}, "
        f"with lexicon {summary['held_out_mean_dice_lexicon']:.3f}"
    )
    return summary


def speed(seg: LSegMini, frames: list, weights: Path) -> dict:
    """Wall time per frame with 2 threads and with 1 thread (run it on an idle machine: on a
    shared one wall time includes waiting for the CPU)."""
    queries = ["asphalt road", "sandy road", "parked car", "other"]
    one = LSegMini(LSegMiniSettings(weights=weights, threads=1))
    times, single = [], []
    for model, sink in ((seg, times), (one, single)):
        model.segment(frames[0].image, queries)
        for frame in frames[:200]:
            start = time.perf_counter()
            model.segment(frame.image, queries)
            sink.append(1000 * (time.perf_counter() - start))
    code = (
        "import time, numpy as np; t = time.perf_counter();"
        "from adverbnav.perception.segmenter import create;"
        f"s = create('lseg-mini:{weights}');"
        "s.segment(np.zeros((240, 320, 3), np.uint8), ['road', 'other']);"
        "print(time.perf_counter() - t)"
    )
    loads = []
    for _ in range(3):
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        loads.append(float(done.stdout.strip().splitlines()[-1]))
    result = {
        "ms_per_frame_median": float(np.median(times)),
        "ms_per_frame_p90": float(np.percentile(times, 90)),
        "ms_per_frame_1_thread_median": float(np.median(single)),
        "load_s_median": float(np.median(loads)),
    }
    print(
        f"\nspeed: {result['ms_per_frame_median']:.1f} ms median "
        f"(p90 {result['ms_per_frame_p90']:.1f}) wall per 320x240 frame, 4 queries, 2 threads; "
        f"{result['ms_per_frame_1_thread_median']:.1f} ms with 1 thread; "
        f"load + first frame {result['load_s_median']:.2f} s (median of 3 fresh processes)"
    )
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=600, help="frames for the Dice/IoU parts")
    parser.add_argument(
        "--frames-per-world",
        type=int,
        default=12,
        help="terrain/unseen/speed frames drawn from each random world (default 12)",
    )
    parser.add_argument("--seed", type=int, default=1000, help="seed of the evaluation frames")
    parser.add_argument("--weights", type=Path, default=DEFAULT_WEIGHTS)
    parser.add_argument("--passes", type=int, default=48, help="landmark drive-bys")
    parser.add_argument("--drive-minutes", type=float, default=10.0, help="road driving")
    parser.add_argument(
        "--parts", default="road,terrain,unseen,speed,landmarks", help="comma-separated parts"
    )
    parser.add_argument(
        "--truth-landmarks",
        action="store_true",
        help="landmark part on the true labels instead of the model (checks the detector)",
    )
    parser.add_argument(
        "--landmark-queries",
        default="navigator,reference",
        help="landmark query sets: navigator (road, hazards, obstacles, LANDMARK, other) "
        "and/or reference (road, grass, LANDMARK, other)",
    )
    parser.add_argument("--json", type=Path, help="write all figures as JSON")
    parser.add_argument("--out", type=Path, help="folder for the road Dice-by-coverage figure")
    args = parser.parse_args(argv)
    parts = set(args.parts.split(","))
    report: dict = {
        "n": args.n,
        "seed": args.seed,
        "frames_per_world": args.frames_per_world,
        "weights": args.weights.name,
    }
    seg = LSegMini(LSegMiniSettings(weights=args.weights))
    needs_frames = parts & {"terrain", "unseen", "speed"}
    frames = _frames(args.n, args.seed, args.frames_per_world) if needs_frames else []
    if "road" in parts:
        report["road_vs_other"] = road_vs_other(args.weights, args.n, args.seed, args.out)
    if "terrain" in parts:
        report["terrain"] = terrain_miou(seg, frames)
    if "unseen" in parts:
        report["unseen"] = unseen_phrasings(args.weights, frames)
    if "speed" in parts:
        report["speed"] = speed(seg, frames, args.weights)
    if "landmarks" in parts:
        for query_set in args.landmark_queries.split(","):
            if query_set not in ("navigator", "reference"):
                parser.error(f"--landmark-queries: '{query_set}' is not navigator or reference")
            key = "landmarks" if query_set == "navigator" else f"landmarks_{query_set}"
            report[key] = landmarks(
                args.weights,
                args.passes,
                args.seed,
                args.drive_minutes,
                args.truth_landmarks,
                query_set,
            )
    write_json(args.json, report, announce=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
