"""Int8 beside float lseg-mini on the same simulated frames: quality, agreement, time.

    python benchmarks/int8.py [--n 300] [--seed 1000] [--frames-per-world 12]
                              [--weights FILE] [--json FILE]

``--weights`` is a float ``train-seg`` export (default: the shipped one); its int8 file
(``NAME.int8.onnx``, ``adverbnav quantize-seg``) must lie beside it. Prints, for both:
- road vs other: Dice through the eval-seg harness on ``sim:N`` frames of ``--seed`` (mean,
  and mean over images where road covers >= 20%), the coverage-bin table of both;
- terrain mIoU over the ten terrain materials (the perception benchmark's scorer) on ``--n``
  frames of random worlds, ``--frames-per-world`` from each;
- the share of pixels whose winning terrain query is the same in both;
- segment time per 320x240 frame, 8 queries, the two interleaved in this process (a ratio:
  run it on an idle machine for the absolute figures).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from perception import _frames, terrain_miou
from reporting import write_json

from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, LSegMini, LSegMiniSettings, int8_path
from adverbnav.perception.segmenter import frame_scores
from adverbnav.sim.classes import TERRAIN_MATERIALS


def road_dice(weights: Path, n: int, seed: int) -> dict:
    from adverbnav.eval.harness import EvalSettings, run_evaluation
    from adverbnav.eval.report import format_table, to_json

    specs = {"float": f"lseg-mini-float:{weights}", "int8": f"lseg-mini:{weights}"}
    settings = EvalSettings(
        dataset=f"sim:{n}",
        queries="road,other",
        segmenters=tuple(specs.values()),
        seed=seed,
        workers=1,
        progress=False,
    )
    result = run_evaluation(settings)
    print(format_table(result))
    table = to_json(result)["segmenters"]
    return {name: table[spec] for name, spec in specs.items()}


def agreement(models: dict[str, LSegMini], frames: list) -> float:
    queries = [*TERRAIN_MATERIALS, "other"]
    same = []
    for frame in frames:
        a, b = (
            frame_scores(m.segment(frame.image, queries), *frame.labels.shape).argmax(0)
            for m in models.values()
        )
        same.append(float(np.mean(a == b)))
    return float(np.mean(same))


def timing(models: dict[str, LSegMini], frames: list, rounds: int = 3) -> dict[str, float]:
    queries = ["asphalt road", "sandy road", "grass", "parked car", "water", "drop", "mud"]
    queries.append("other")
    times: dict[str, list[float]] = {name: [] for name in models}
    for model in models.values():
        model.segment(frames[0].image, queries)
    for _ in range(rounds):
        for name, model in models.items():
            for frame in frames[:100]:
                start = time.perf_counter()
                model.segment(frame.image, queries)
                times[name].append(1e3 * (time.perf_counter() - start))
    return {name: float(np.median(values)) for name, values in times.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=300, help="frames of each part")
    parser.add_argument("--seed", type=int, default=1000, help="seed of the frames")
    parser.add_argument("--frames-per-world", type=int, default=12)
    parser.add_argument("--weights", type=Path, default=DEFAULT_WEIGHTS)
    parser.add_argument("--json", type=Path, help="write the figures as JSON")
    args = parser.parse_args(argv)
    models = {
        "float": LSegMini(LSegMiniSettings(weights=args.weights, int8=False)),
        "int8": LSegMini(LSegMiniSettings(weights=args.weights)),
    }
    if models["int8"].precision != "int8":
        raise SystemExit(
            f"No int8 file made from {args.weights} lies beside it; make it with "
            f"'adverbnav quantize-seg {args.weights}' ({int8_path(args.weights).name})."
        )
    report: dict = {"n": args.n, "seed": args.seed, "weights": args.weights.name}
    report["road_vs_other"] = road_dice(args.weights, args.n, args.seed)
    frames = _frames(args.n, args.seed, args.frames_per_world)
    report["terrain"] = {name: terrain_miou(model, frames) for name, model in models.items()}
    report["terrain_argmax_agreement"] = agreement(models, frames)
    report["segment_ms"] = timing(models, frames)
    road, terrain = report["road_vs_other"], report["terrain"]
    print(f"\n{'':<28}{'float':>8}{'int8':>8}{'int8 - float':>14}")
    rows = [
        ("road Dice (mean)", road["float"]["mean_dice"], road["int8"]["mean_dice"]),
        (
            "road Dice (coverage >= 20%)",
            road["float"]["mean_dice_coverage_ge_20"],
            road["int8"]["mean_dice_coverage_ge_20"],
        ),
        ("terrain mIoU", terrain["float"]["miou"], terrain["int8"]["miou"]),
        ("segment ms (same run)", *report["segment_ms"].values()),
    ]
    for label, a, b in rows:
        print(f"{label:<28}{a:>8.3f}{b:>8.3f}{b - a:>+14.3f}")
    print(f"terrain argmax agreement: {report['terrain_argmax_agreement']:.4f}")
    if args.json:
        write_json(args.json, report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
