"""Larger lseg-mini backbones: parameters and ms per 320x240 frame, beside the shipped weights.

Each candidate (``--width`` x channels, ``--context`` extra dilated blocks) is exported with
random weights (speed does not depend on them) and run through ``lseg-mini`` in ONNX Runtime
on the same frames as the shipped network, interleaved, so the ratio holds under load.

    python benchmarks/seg_backbones.py --frames 40 --candidates 1x0,1.5x2,2x2
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from adverbnav.perception.lseg_mini import (
    DEFAULT_WEIGHTS,
    LSegMini,
    LSegMiniSettings,
    text_cache_path,
)
from adverbnav.sim.dataset import DatasetConfig, generate_frames
from adverbnav.training.network import LSegNet, export_onnx

QUERIES = ["asphalt road", "grass", "dirt road", "other"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--candidates", default="1x0,1.5x2,2x2", help="WIDTHxCONTEXT, ...")
    parser.add_argument("--threads", type=int, default=1, help="ONNX Runtime threads")
    args = parser.parse_args(argv)
    frames = [f.image for f in generate_frames(args.frames, 7, (320, 240), DatasetConfig())]
    models = {"shipped": DEFAULT_WEIGHTS}
    tmp = Path(tempfile.mkdtemp(prefix="backbones."))
    try:
        for item in args.candidates.split(","):
            width, _, context = item.partition("x")
            torch.manual_seed(0)
            net = LSegNet(64, width=float(width), context=int(context or 0)).eval()
            path = tmp / f"w{width}_c{context}.onnx"
            export_onnx(net, path, {"parameters": str(sum(p.numel() for p in net.parameters()))})
            shutil.copy(text_cache_path(DEFAULT_WEIGHTS), text_cache_path(path))
            models[item] = path
        segs = {
            k: LSegMini(LSegMiniSettings(weights=v, threads=args.threads))
            for k, v in models.items()
        }
        times: dict[str, list[float]] = {k: [] for k in segs}
        for seg in segs.values():
            seg.segment(frames[0], QUERIES)
        for image in frames:
            for k, seg in segs.items():
                start = time.perf_counter()
                seg.segment(image, QUERIES)
                times[k].append((time.perf_counter() - start) * 1e3)
        base = float(np.median(times["shipped"]))
        print(f"{'network':10s} {'params':>9s} {'ms/frame':>9s} {'x shipped':>9s}")
        for k, seg in segs.items():
            ms = float(np.median(times[k]))
            params = seg.metadata.get("parameters", "?")
            print(f"{k:10s} {params:>9s} {ms:9.2f} {ms / base:9.2f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
