"""Sort TORCS's track-surface photographs into material folders for ``train-seg --textures dir:``.

TORCS (Debian ``torcs-data``, 0.33 GB download; GPL-2+ and Free Art licences, listed in the
package's copyright file) ships, in ``data/textures/`` and in every track's folder, photographs
of the surfaces its tracks are made of: dark and light asphalt, concrete, grass, sand, gravel,
dirt and water, named by what they show (``tr-asphalt.rgb``, ``GRASS03.png``, ``sand2.png`` ...).
This maps each name to one of our materials by its words (:func:`material_of`), leaves out names
that mix two materials (``tr-b-asphalt-grass6``: a road edge), painted lines, kerbs, pits,
walls, snow and the high/low/side variants of one picture (``asphalt-h``, ``-l``, ``-s``),
drops files whose bytes repeat, and writes PNGs (at most 512 px a side) to
``OUT/<split>/<material>/`` where a stable hash of the name puts about ``heldout_share`` aside
in ``heldout``. Our other photo sources have little or no asphalt; TORCS has dozens.

    python -m adverbnav.training.import_torcs /usr/share/games/torcs OUT
"""

from __future__ import annotations

import hashlib
import re
import sys
from pathlib import Path

from adverbnav.training.texture_files import run_import, split_of, write_texture

__all__ = ["SOURCE", "material_of", "sort_textures"]

SOURCE = (
    "TORCS track textures (the TORCS authors, GPL-2+ and Free Art licences listed in the Debian "
    "package's copyright file; Debian torcs-data)"
)
_SUFFIXES = (".png", ".rgb", ".jpg")
_SKIP = re.compile(
    r"_n$|_nmm|lines?\b|line|pit|border|stripe|tile|curb|kerb|wall|snow|edge|sign|turn|start|"
    r"end|park|fake|left|right|both|dark|white|black|grey-tracks|^dirt-\d|-l\d|l\dp$|-[lrp]$|"
    r"-\d?[hls]e?$|house|gconcrete|concsh|concretw|asconcr|conctp|side|asphalt-road|road1-asphalt"
)
_EXCLUDED = frozenset({"eroad_eroad", "ruudskogen_road03"})
"""Pictures whose names pass but that show a track map or a kerb (seen on a contact sheet)."""
_GROUPS: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("water", re.compile(r"water|wtr")),
    ("sandy road", re.compile(r"sand|sd$")),
    ("gravel road", re.compile(r"gravel|grvl")),
    ("dirt road", re.compile(r"dirt")),
    ("concrete road", re.compile(r"conc")),
    ("grass", re.compile(r"gras|grs")),
    ("asphalt road", re.compile(r"asph|tarmac|road")),
)


def material_of(name: str) -> str | None:
    """Our terrain material for a TORCS texture file name, or None to leave it out."""
    stem = name.lower().rsplit(".", 1)[0]
    if _SKIP.search(stem):
        return None
    found = [material for material, rule in _GROUPS if rule.search(stem)]
    return found[0] if len(found) == 1 else None


def sort_textures(torcs: Path, out: Path, heldout_share: float = 0.25) -> dict[str, int]:
    """Write the sorted PNGs; returns the count per ``split/material``."""
    counts: dict[str, int] = {}
    seen: set[str] = set()
    for path in sorted(p for p in torcs.rglob("*") if p.suffix.lower() in _SUFFIXES):
        material = material_of(path.name)
        if material is None or not path.is_file():
            continue
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        if digest in seen:
            continue
        seen.add(digest)
        stem = f"{path.parent.name}_{path.stem}".replace(" ", "_")
        if stem in _EXCLUDED:
            continue
        key = f"{split_of(stem, heldout_share)}/{material}"
        if write_texture(path, out / key.replace(" ", "_"), stem):
            counts[key] = counts.get(key, 0) + 1
    for split in {key.split("/")[0] for key in counts}:
        (out / split / "SOURCE.txt").write_text(SOURCE + "\n")
    return counts


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="TORCS",
        source_help="TORCS's data folder (/usr/share/games/torcs)", marker="tracks",
        install="install torcs-data and pass /usr/share/games/torcs",
        out_help="folder to write train/ and heldout/ into", heldout_share=0.25, width=28,
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
