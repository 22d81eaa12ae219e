"""Sort Red Eclipse's ground textures into material folders (a texture family; in the shipped
weights' training since the sixteenth session, an evaluation family never trained on before).

Red Eclipse (Debian ``redeclipse-data``, 0.86 GB; textures under CC BY-SA 3.0, CC BY 3.0 and
CC0, named in each author's ``readme.txt``) ships photograph-based textures per author in
``data/<author>/``, among them close-ups of grass, earth, sand and asphalt. :data:`MATERIALS`
keeps, by name, the ones that show one material close up (chosen by looking at the pictures,
fixed before any weights were scored on them); they are written as PNG to
``OUT/<material>/``, a ``dir:OUT`` family for ``benchmarks/perception_real.py``. Materials it
has no photograph of (gravel, tall grass, mud, water) keep the built-in ``train`` textures.

    python -m adverbnav.training.import_redeclipse /usr/share/games/redeclipse/data OUT
"""

from __future__ import annotations

import sys
from pathlib import Path

from adverbnav.training.texture_files import copy_listed, run_import

__all__ = ["MATERIALS", "SOURCE", "sort_textures"]

SOURCE = (
    "Red Eclipse textures (jojo, Wicked, LuckyStrike and Appleflap: CC BY-SA 3.0; the authors "
    "are named in each folder's readme.txt; Debian redeclipse-data)"
)

MATERIALS: dict[str, tuple[str, ...]] = {
    "asphalt road": ("luckystrike/asphalt_01.jpg",),
    "concrete road": ("jojo/concrete02.png",),
    "dirt road": (
        "wicked/wickedground01.jpg", "wicked/wickedground03.jpg", "wicked/wickedground04.jpg",
    ),
    "sandy road": ("jojo/sand01.png", "wicked/wickedground05.jpg"),
    "grass": (
        "jojo/grass01.png", "jojo/grass02.png", "jojo/grass04.png", "jojo/grass07.png",
        "wicked/wickedgrass01.jpg", "wicked/wickedgrass02.jpg", "wicked/wickedgrass03.jpg",
        "appleflap/applegrass.jpg",
    ),
}  # fmt: skip
"""Material -> files under ``data/`` that show it from close by."""


def sort_textures(data: Path, out: Path) -> dict[str, int]:
    """Write the PNGs of :data:`MATERIALS` found under ``data``; the count per material."""
    return copy_listed(data, MATERIALS, out, SOURCE)


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="Red Eclipse",
        source_help="Red Eclipse's data folder", marker="wicked",
        install="install redeclipse-data and pass /usr/share/games/redeclipse/data",
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
