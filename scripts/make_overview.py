"""Make the README's picture from a run folder: camera frames beside their segmentation
(taken from the run's video) above the run's top view.

    python scripts/make_overview.py runs/paper_study2-seed0-... docs/overview.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from PIL import Image


def overview(run_folder: Path, out: Path, frame_times: tuple[float, ...]) -> None:
    video = run_folder / "video.mp4"
    fps = iio.immeta(video, plugin="pyav")["fps"]
    frames = [iio.imread(video, index=int(t * fps), plugin="pyav") for t in frame_times]
    strip = np.concatenate(frames, axis=0)
    top = Image.open(run_folder / "topview.png").convert("RGB")
    width = strip.shape[1]
    top = top.resize((width, round(top.height * width / top.width)), Image.LANCZOS)
    picture = np.concatenate([strip, np.asarray(top)], axis=0)
    Image.fromarray(picture).save(out, optimize=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_folder", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--at", default="4.7,83", help="video seconds of the frames to show")
    args = parser.parse_args()
    times = tuple(float(t) for t in args.at.split(","))
    overview(args.run_folder, args.out, times)


if __name__ == "__main__":
    main()
