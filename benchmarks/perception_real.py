"""The real-terrain proxy: segmenters on frames whose ground textures training never used.

For each texture family (``train``: the textures the shipped weights were trained on;
``heldout``: never used in training; ``dir:PATH``: a folder of photographs) it renders the
same random worlds and poses and prints, through the eval-seg harness:

- road Dice and grass Dice (each against ``other``) at true coverage >= 20 %, for the model
  and the two baselines that never look at the surface: ``prior:bottom=0.4`` (the lower
  40 % of the frame is the target) and ``oracle:all-but=sky`` (every non-sky pixel is it);
- the model's terrain mIoU over the ten terrain materials (trained names + ``other``).

``--views varied`` renders the frames with ``train-seg --views varied``'s cameras and poses (a
third off road, tilted horizons at any height, 0.15-1.7 m cameras), where the ``prior``
baseline loses its footing: a model that learnt where road usually lies loses with it.

    python benchmarks/perception_real.py --n 300 --seed 1000 --json real_proxy.json
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from reporting import write_json

from adverbnav.eval.harness import EvalSettings, run_evaluation
from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, LSegMini, LSegMiniSettings
from adverbnav.perception.segmenter import frame_scores
from adverbnav.sim.classes import CLASS_IDS, TERRAIN_MATERIALS
from adverbnav.sim.dataset import VIEWS, DatasetConfig, generate_frames, view_preset

BASELINES = ("prior:bottom=0.4", "oracle:all-but=sky")
"""Segmenters that know where the target usually is, not what it looks like."""


def dice_at_20(
    weights: Path, family: str, target: str, n: int, seed: int, views: str = "default"
) -> dict[str, float]:
    """Mean Dice of ``target`` vs other at coverage >= 20 % per segmenter."""
    model = f"lseg-mini:{weights}"
    result = run_evaluation(
        EvalSettings(
            dataset=f"sim:{n},textures={family},views={views}",
            queries=f"{target},other",
            segmenters=(model, *BASELINES),
            seed=seed,
            workers=1,
            progress=False,
        )
    )
    return {
        ("model" if spec == model else spec): r.summary.mean_dice_coverage_ge_20
        for spec, r in result.segmenters.items()
    }


def terrain_miou(seg: LSegMini, family: str, n: int, seed: int, views: str = "default") -> float:
    """mIoU over the terrain materials present (>= 0.1 % of the pixels)."""
    queries = [*TERRAIN_MATERIALS, "other"]
    ids = [CLASS_IDS[c] for c in TERRAIN_MATERIALS]
    inter = np.zeros(len(queries))
    union = np.zeros(len(queries))
    present = np.zeros(len(queries))
    config = DatasetConfig(frames_per_world=12, textures=(family,), **view_preset(views))
    total = 0
    for frame in generate_frames(n, seed, (320, 240), config):
        truth = np.full(frame.labels.shape, len(queries) - 1)
        for q, class_id in enumerate(ids):
            truth[frame.labels == class_id] = q
        pred = frame_scores(seg.segment(frame.image, queries), *frame.labels.shape).argmax(0)
        for q in range(len(queries)):
            t, p = truth == q, pred == q
            inter[q] += (t & p).sum()
            union[q] += (t | p).sum()
            present[q] += t.sum()
        total += frame.labels.size
    ious = [inter[q] / union[q] for q in range(len(ids)) if present[q] > 0.001 * total]
    return float(np.mean(ious))


def _cell(value: float | None) -> str:
    return "  -  " if value is None else f"{value:.3f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=300, help="frames per family and query")
    parser.add_argument("--seed", type=int, default=1000, help="seed of the evaluation frames")
    parser.add_argument("--weights", type=Path, default=DEFAULT_WEIGHTS)
    parser.add_argument(
        "--families", default="train,heldout", help="texture families, comma-separated"
    )
    parser.add_argument(
        "--views", choices=VIEWS, default="default", help="simulator cameras and poses"
    )
    parser.add_argument("--json", type=Path, help="write the figures as JSON")
    args = parser.parse_args(argv)
    seg = LSegMini(LSegMiniSettings(weights=args.weights))
    report: dict = {
        "n": args.n, "seed": args.seed, "weights": args.weights.name, "views": args.views,
        "families": {},
    }  # fmt: skip
    for family in args.families.split(","):
        road = dice_at_20(args.weights, family, "road", args.n, args.seed, args.views)
        grass = dice_at_20(args.weights, family, "grass", args.n, args.seed, args.views)
        miou = terrain_miou(seg, family, args.n, args.seed, args.views)
        report["families"][family] = {"road": road, "grass": grass, "terrain_miou": miou}
    header = f"{'textures':10s} {'segmenter':20s} {'road@20%':>9s} {'grass@20%':>9s} {'mIoU':>6s}"
    print(header)
    for family, figures in report["families"].items():
        for name in ("model", *BASELINES):
            miou = figures["terrain_miou"] if name == "model" else None
            print(
                f"{family:10s} {name:20s} {_cell(figures['road'][name]):>9s} "
                f"{_cell(figures['grass'][name]):>9s} {_cell(miou):>6s}"
            )
    write_json(args.json, report, announce=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
