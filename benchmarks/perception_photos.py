"""The real-photograph probe: segmenters on four labelled outdoor photographs.

Builds the probe of :mod:`adverbnav.eval.photo_probe` (Debian wallpaper photographs of a
meadow, an alpine dirt trail, a forest path and a motorway, labelled coarsely by the project)
and prints, per photograph, through the eval-seg harness:

- road Dice and grass Dice, each against ``other`` (as the issue's real-photo check asks);
- with the queries ``road, grass, other``, the share of true grass pixels called road (the
  failure the issue names: real lawns called road).

Beside the model: ``--compare`` weights (e.g. those shipped before issue 18, from git) and the
two baselines that never look at the surface, ``prior:bottom=0.4`` and ``oracle:all-but=sky``.
Four photographs say where a segmenter fails, not how often: no target rests on them.

    python benchmarks/perception_photos.py --root ROOT --compare before/lseg_mini.onnx
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
from reporting import write_json

from adverbnav.errors import DatasetError
from adverbnav.eval.harness import EvalSettings, run_evaluation
from adverbnav.eval.photo_probe import CLASSES, PHOTOS, build_probe
from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS
from adverbnav.perception.segmenter import create, frame_scores

BASELINES = ("prior:bottom=0.4", "oracle:all-but=sky")
"""Segmenters that know where the target usually is, not what it looks like."""

GRASS_ID = next(k for k, v in CLASSES.items() if v == "grass")


def dice_per_photo(folder: Path, target: str, specs: tuple[str, ...]) -> dict[str, dict]:
    """{segmenter: {photo: Dice of ``target`` vs other, None where it is absent}}."""
    result = run_evaluation(
        EvalSettings(
            dataset=f"folder:{folder}",
            class_map=str(folder / "classmap.yaml"),
            queries=f"{target},other",
            segmenters=specs,
            progress=False,
        )
    )
    table: dict[str, dict] = {spec: {} for spec in specs}
    for image in result.images:
        table[image.segmenter][image.key] = image.counts.dice if image.counts.truth else None
    return table


def grass_called_road(folder: Path, specs: tuple[str, ...]) -> dict[str, dict]:
    """{model spec: {photo: share of true grass pixels whose best query is road}}."""
    from PIL import Image

    table: dict[str, dict] = {}
    queries = ["road", "grass", "other"]
    for spec in specs:
        segmenter = create(spec)
        table[spec] = {}
        try:
            for image_path in sorted((folder / "images").glob("*.png")):
                image = np.asarray(Image.open(image_path).convert("RGB"))
                labels = np.asarray(Image.open(folder / "masks" / image_path.name))
                best = frame_scores(segmenter.segment(image, queries), *labels.shape).argmax(0)
                table[spec][image_path.stem] = float((best[labels == GRASS_ID] == 0).mean())
        finally:
            segmenter.close()
    return table


def _cell(value: float | None) -> str:
    return "  -  " if value is None else f"{value:.3f}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--root", type=Path, required=True, help="where the wallpaper packages are extracted"
    )
    parser.add_argument("--weights", type=Path, default=DEFAULT_WEIGHTS)
    parser.add_argument("--compare", type=Path, help="other lseg-mini weights run beside")
    parser.add_argument("--json", type=Path, help="write the figures as JSON")
    args = parser.parse_args(argv)
    models = {"model": f"lseg-mini:{args.weights}"}
    if args.compare:
        models["compare"] = f"lseg-mini:{args.compare}"
    specs = (*models.values(), *BASELINES)
    names = {spec: name for name, spec in models.items()} | {b: b for b in BASELINES}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "probe"
        try:
            build_probe(args.root, folder)
        except DatasetError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        road = dice_per_photo(folder, "road", specs)
        grass = dice_per_photo(folder, "grass", specs)
        called_road = grass_called_road(folder, tuple(models.values()))
    photos = [photo.stem for photo in PHOTOS]
    report: dict = {"weights": str(args.weights.name), "photos": {}}
    print(f"{'photo':14s} {'segmenter':20s} {'road':>6s} {'grass':>6s} {'grass->road':>11s}")
    for photo in photos:
        report["photos"][photo] = {}
        for spec in specs:
            row = {
                "road": road[spec][photo],
                "grass": grass[spec][photo],
                "grass_called_road": called_road.get(spec, {}).get(photo),
            }
            report["photos"][photo][names[spec]] = row
            print(
                f"{photo:14s} {names[spec]:20s} {_cell(row['road']):>6s} "
                f"{_cell(row['grass']):>6s} {_cell(row['grass_called_road']):>11s}"
            )
    write_json(args.json, report, announce=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
