"""Write ground photographs from a game's or simulator's data into ``dir:`` texture folders.

Shared by the importers (FlightGear, SuperTuxKart, TORCS): each picks which of its source's
files show one material close up; this reads them (PNG, JPEG, SGI ``.rgb`` through Pillow),
scales them to at most 512 px a side and writes ``OUT/<material>/<name>.png`` with
``OUT/SOURCE.txt`` naming the source and licence, which the weights' metadata copies.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

__all__ = ["copy_listed", "run_import", "split_of", "write_texture"]

_MAX_SIDE = 512


def split_of(name: str, heldout_share: float) -> str:
    """``heldout`` for about ``heldout_share`` of names (a stable hash of the name), else ``train``."""
    digest = int(hashlib.sha256(name.encode()).hexdigest()[:8], 16) / 0xFFFFFFFF
    return "heldout" if digest < heldout_share else "train"


def write_texture(source: Path, folder: Path, stem: str | None = None) -> bool:
    """Write ``source`` as ``folder/<stem>.png``, at most 512 px a side; False if unreadable."""
    import cv2
    import numpy as np
    from PIL import Image

    try:
        with Image.open(source) as img:
            rgb = np.asarray(img.convert("RGB"))
    except (OSError, ValueError):
        return False
    scale = _MAX_SIDE / max(rgb.shape[:2])
    if scale < 1:
        rgb = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    folder.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(folder / f"{stem or source.stem}.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    return True


def copy_listed(
    root: Path, materials: Mapping[str, Iterable[str]], out: Path, source: str
) -> dict[str, int]:
    """Write the files ``materials`` names (relative to ``root``); the count per material."""
    counts: dict[str, int] = {}
    for material, files in materials.items():
        folder = out / material.replace(" ", "_")
        for name in files:
            path = root / name
            if path.is_file() and write_texture(path, folder):
                counts[material] = counts.get(material, 0) + 1
    if counts:
        (out / "SOURCE.txt").write_text(source + "\n")
    return counts


def run_import(
    argv: list[str] | None,
    doc: str,
    sort: Callable[..., dict[str, int]],
    *,
    source_name: str,
    source_help: str,
    marker: str,
    install: str,
    out_help: str = "folder to write one sub-folder per material into",
    heldout_share: float | None = None,
    width: int = 14,
) -> int:
    """An importer's command line: ``SOURCE OUT`` (and ``--heldout-share`` where the importer
    splits), refused in one sentence unless ``SOURCE/marker`` is a folder; prints the counts
    ``sort(source, out)`` returns and exits 2 when it found nothing."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("source", type=Path, help=source_help)
    parser.add_argument("out", type=Path, help=out_help)
    if heldout_share is not None:
        parser.add_argument("--heldout-share", type=float, default=heldout_share)
    args = parser.parse_args(argv)
    if not (args.source / marker).is_dir():
        print(f"{args.source} has no {marker} folder; {install}.", file=sys.stderr)
        return 2
    split = {} if heldout_share is None else {"heldout_share": args.heldout_share}
    counts = sort(args.source, args.out, **split)
    if not counts:
        print(f"No {source_name} ground texture was found under {args.source}.", file=sys.stderr)
        return 2
    for key, count in sorted(counts.items()):
        print(f"{key:{width}s} {count}")
    return 0
