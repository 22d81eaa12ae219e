"""Sort UFO: Alien Invasion's ground textures into material folders, an evaluation family never
trained on.

UFO:AI (Debian ``ufoai-textures`` 2.5, 336 MB download; GPL-2+, some files CC BY 3.0 or
CC BY-SA, listed in the package's copyright file) ships its textures in ``0textures.pk3``, a
zip archive. Its ``tex_nature``, ``tex_ctp1``, ``tex_mattn`` and ``tex_streets`` folders hold
photograph-based close-ups of grass (mown and tall, green and dry), earth, sand, gravel,
asphalt and concrete. :data:`MATERIALS` keeps, by name, the ones that show one material close
up (chosen by looking at the pictures, fixed before any weights were scored on them); they are
written as PNG to ``OUT/<material>/``, a ``dir:OUT`` family for
``benchmarks/perception_real.py``. Materials it has no photograph of (mud, water) keep the
built-in ``train`` textures.

    unzip -q /usr/share/games/ufoai/base/0textures.pk3 -d UFOAI
    python -m adverbnav.training.import_ufoai UFOAI OUT
"""

from __future__ import annotations

import sys
from pathlib import Path

from adverbnav.training.texture_files import copy_listed, run_import

__all__ = ["MATERIALS", "SOURCE", "sort_textures"]

SOURCE = (
    "UFO: Alien Invasion textures (the UFO:AI Team and the authors listed in the package's "
    "copyright file; GPL-2+, CC BY 3.0, CC BY-SA; Debian ufoai-textures, 0textures.pk3)"
)

MATERIALS: dict[str, tuple[str, ...]] = {
    "asphalt road": ("textures/tex_ctp1/asphalt_b_1.jpg", "textures/tex_streets/street001.png"),
    "concrete road": ("textures/tex_mattn/street010.jpg", "textures/tex_mattn/street011.jpg"),
    "gravel road": ("textures/tex_mattn/ground_dirt2.jpg", "textures/tex_mattn/sand001.jpg"),
    "dirt road": (
        "textures/tex_ctp1/dirt_01.jpg", "textures/tex_ctp1/dirt_b_2.jpg",
        "textures/tex_mattn/dirt003.png", "textures/tex_nature/dirt002.png",
        "textures/tex_nature/dirt_se01.png",
    ),
    "sandy road": (
        "textures/tex_nature/sand.jpg", "textures/tex_nature/desert004.png",
        "textures/tex_nature/desert006.png", "textures/tex_mattn/dirt001.jpg",
    ),
    "grass": (
        "textures/tex_ctp1/grass_g_4.jpg", "textures/tex_ctp1/grass_g_7.jpg",
        "textures/tex_ctp1/grass_g_8.jpg", "textures/tex_mattn/grass002.jpg",
        "textures/tex_mattn/grass003.jpg", "textures/tex_nature/grass001.jpg",
        "textures/tex_nature/grass004.jpg", "textures/tex_nature/grass_lush.png",
        "textures/tex_nature/grass_mowed_dry_a.jpg", "textures/tex_nature/grass_mowed_green_a.jpg",
        "textures/tex_nature/grass_mowed_green_b.jpg",
    ),
    "tall grass": (
        "textures/tex_nature/grass_tall_dry_a.jpg", "textures/tex_nature/grass_tall_green_a.jpg",
        "textures/tex_nature/grass_tall_green_b.jpg",
    ),
}  # fmt: skip
"""Material -> files under the unpacked ``0textures.pk3`` that show it from close by."""


def sort_textures(data: Path, out: Path) -> dict[str, int]:
    """Write the PNGs of :data:`MATERIALS` found under ``data``; the count per material."""
    return copy_listed(data, MATERIALS, out, SOURCE)


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="UFO:AI",
        source_help="the folder 0textures.pk3 was unpacked into", marker="textures/tex_nature",
        install="install ufoai-textures and unzip /usr/share/games/ufoai/base/0textures.pk3 "
        "into a folder to pass",
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
