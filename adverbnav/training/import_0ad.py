"""Sort 0 A.D.'s terrain photographs into material folders for ``train-seg --textures dir:``.

0 A.D. (Debian ``0ad-data``, CC BY-SA 3.0, Wildfire Games) ships several hundred terrain
textures, most painted from photographs, in ``mods/public/public.zip`` under
``art/textures/terrain/types/`` as DDS files named by what they show (``grass_field_dry``,
``desert_sand_dunes_50``, ``medit_city_pavement`` ...). This reads that archive, keeps the
colour maps (not the normal, specular or alpha maps), maps each name to one of our terrain
materials by its words, and writes them as PNG (at most 512 px a side) to
``OUT/<split>/<material>/`` (with ``OUT/<split>/SOURCE.txt`` naming the source and licence,
which the weights' metadata copies) where ``split`` is ``train`` or ``heldout`` (a stable hash of the
name puts about ``heldout_share`` of each material aside). The files stay outside the
repository; anything trained on them carries their licence's attribution in its metadata.

    python -m adverbnav.training.import_0ad /usr/share/games/0ad/mods/public/public.zip OUT
"""

from __future__ import annotations

import argparse
import io
import re
import sys
import zipfile
from pathlib import Path

import numpy as np

from adverbnav.training.texture_files import split_of

__all__ = ["material_of", "sort_textures"]

_PREFIX = "art/textures/terrain/types/"
SOURCE = "0 A.D. terrain textures (Wildfire Games, CC BY-SA 3.0; Debian 0ad-data)"
_SKIP = re.compile(r"_(norm|spec|pers|alpha)\b|lava|snow|ice|glacial|cliff|wave|foam|grid|"
                   r"underwater|blackness|\b(blue|brown|gray|green|light blue)\b|bridge|cave")  # fmt: skip
_MIXED = re.compile(r"(grass|lawn|meadow).*(dirt|soil)|(dirt|soil).*(grass|lawn|meadow)")
_RULES: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("mud", re.compile(r"mud|marsh|swamp|bog")),
    ("sandy road", re.compile(r"sand|dune|beach|sahara")),
    ("gravel road", re.compile(r"gravel|pebble|shore_stones|rubble")),
    ("concrete road", re.compile(r"pavement|city_tile|paving|cobble|plaza|road")),
    ("dirt road", re.compile(r"dirt|farmland|furrow|clay|soil|forestfloor|lakebed|riparian")),
    ("tall grass", re.compile(r"grass_field|wild|meadow|shrub|tall|steppe|savanna")),
    ("grass", re.compile(r"grass|lawn|moss|flora")),
)


def material_of(name: str) -> str | None:
    """Our terrain material for a 0 A.D. texture file name, or None to leave it out.

    The rules are tried in order; a name's ground word wins over its region word
    (``savanna_dirt_a`` is dirt, not tall grass), and a name that mixes grass with dirt
    (``grass_dirt_01``) is left out, since it is neither material.
    """
    stem = name.lower().split(".")[0]
    if _SKIP.search(stem) or _MIXED.search(stem):
        return None
    return next((material for material, rule in _RULES if rule.search(stem)), None)


def sort_textures(archive: Path, out: Path, heldout_share: float = 0.25) -> dict[str, int]:
    """Write the sorted PNGs; returns the count per ``split/material``."""
    import cv2
    from PIL import Image

    counts: dict[str, int] = {}
    with zipfile.ZipFile(archive) as z:
        for info in z.infolist():
            if not info.filename.startswith(_PREFIX) or not info.filename.endswith(".dds"):
                continue
            name = info.filename.rsplit("/", 1)[-1]
            material = material_of(name)
            if material is None:
                continue
            with Image.open(io.BytesIO(z.read(info))) as img:
                rgb = np.asarray(img.convert("RGB"))
            scale = 512 / max(rgb.shape[:2])
            if scale < 1:
                rgb = cv2.resize(rgb, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
            key = f"{split_of(name, heldout_share)}/{material}"
            folder = out / key.replace(" ", "_")
            folder.mkdir(parents=True, exist_ok=True)
            stem = name.split(".")[0].replace(" ", "_")
            cv2.imwrite(str(folder / f"{stem}.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
            counts[key] = counts.get(key, 0) + 1
    for split in {key.split("/")[0] for key in counts}:
        (out / split / "SOURCE.txt").write_text(SOURCE + "\n")
    return counts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("archive", type=Path, help="0 A.D.'s mods/public/public.zip")
    parser.add_argument("out", type=Path, help="folder to write train/ and heldout/ into")
    parser.add_argument("--heldout-share", type=float, default=0.25)
    args = parser.parse_args(argv)
    if not args.archive.is_file():
        print(f"The archive {args.archive} does not exist; install 0ad-data.", file=sys.stderr)
        return 2
    for key, count in sorted(sort_textures(args.archive, args.out, args.heldout_share).items()):
        print(f"{key:28s} {count}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
