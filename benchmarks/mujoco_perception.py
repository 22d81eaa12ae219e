"""Perception transfer: lseg-mini's terrain mIoU on MuJoCo frames beside raster frames.

    python benchmarks/mujoco_perception.py [--n 120] [--seed 1000] [--frames-per-world 12]
        [--weights FILE.onnx] [--json F]

Both worlds' frames come from random worlds of the same seed (the MuJoCo ones with random
hills, so the ground tilts), scored with ``benchmarks/perception.py``'s ``terrain_miou`` (10
terrain materials by their trained names + ``other``, argmax). Beside the model, a trivial
baseline: every pixel called the most common terrain material of the frames. Road/other
Dice comes from ``adverbnav eval-seg --dataset mujoco:N`` (docs/mujoco.md). ``--weights``
scores another lseg-mini file (e.g. one trained with ``--data mujoco:N``) instead of the
shipped one.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
from pathlib import Path

import numpy as np

from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings
from adverbnav.sim.classes import CLASS_IDS, TERRAIN_MATERIALS


def _perception_module():
    spec = importlib.util.spec_from_file_location(
        "perception_bench", Path(__file__).with_name("perception.py")
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _majority_miou(frames: list) -> dict:
    """mIoU of calling every pixel the most common terrain material (over the same classes)."""
    ids = np.array([CLASS_IDS[c] for c in TERRAIN_MATERIALS])
    counts = sum(np.bincount(f.labels.ravel(), minlength=256) for f in frames)
    total = float(sum(f.labels.size for f in frames))
    top = int(ids[np.argmax(counts[ids])])
    present = [int(c) for c in ids if counts[c] > 0.001 * total]
    ious = [counts[top] / total if c == top else 0.0 for c in present]
    name = next(k for k, v in CLASS_IDS.items() if v == top)
    return {"class": name, "miou": float(np.mean(ious))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=120)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--frames-per-world", type=int, default=12)
    ap.add_argument("--weights", type=Path, help="lseg-mini ONNX file (default: the shipped one)")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    bench = _perception_module()
    from adverbnav.sim.dataset import DatasetConfig
    from adverbnav.sim.dataset import generate_frames as raster_frames
    from adverbnav.sim.mujoco.dataset import MujocoDatasetConfig
    from adverbnav.sim.mujoco.dataset import generate_frames as mujoco_frames

    seg = LSegMini(LSegMiniSettings(weights=args.weights or bench.DEFAULT_WEIGHTS))
    base = DatasetConfig(frames_per_world=args.frames_per_world)
    worlds = {
        "raster": lambda: list(raster_frames(args.n, args.seed, (320, 240), base)),
        "mujoco": lambda: list(
            mujoco_frames(args.n, args.seed, (320, 240), MujocoDatasetConfig(base=base))
        ),
    }
    report = {}
    for world, make in worlds.items():
        print(f"\n== {world}: {args.n} frames, seed {args.seed}")
        frames = make()
        result = bench.terrain_miou(seg, frames)
        result["majority_baseline"] = _majority_miou(frames)
        print(f"  trivial baseline (all {result['majority_baseline']['class']}): "
              f"mIoU {result['majority_baseline']['miou']:.3f}")  # fmt: skip
        report[world] = result
    print("\nworld    lseg-mini mIoU   trivial mIoU")
    for world, r in report.items():
        print(f"{world:8} {r['miou']:14.3f} {r['majority_baseline']['miou']:14.3f}")
    if args.json:
        args.json.write_text(json.dumps(report, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
