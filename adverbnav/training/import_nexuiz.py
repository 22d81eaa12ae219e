"""Sort Nexuiz's ground textures into material folders (a texture family; in the shipped
weights' training since the sixteenth session, an evaluation family never trained on before).

Nexuiz (Debian ``nexuiz-textures`` 2.5.2, 456 MB download; GPL-2+) ships its textures in
``textures.pk3``, a zip archive. Its ``terrain_data`` folder holds photograph-based close-ups
of grass, earth, gravel and sand, and ``evil1_floors`` a plain asphalt. :data:`MATERIALS` keeps,
by name, the ones that show one material close up (chosen by looking at the pictures, fixed
before any weights were scored on them); they are written as PNG to ``OUT/<material>/``, a
``dir:OUT`` family for ``benchmarks/perception_real.py``. Materials it has no photograph of
(concrete, tall grass, mud, water) keep the built-in ``train`` textures.

    unzip -q /usr/share/games/nexuiz/data/textures.pk3 -d NEXUIZ
    python -m adverbnav.training.import_nexuiz NEXUIZ OUT
"""

from __future__ import annotations

import sys
from pathlib import Path

from adverbnav.training.texture_files import copy_listed, run_import

__all__ = ["MATERIALS", "SOURCE", "sort_textures"]

SOURCE = "Nexuiz textures (GPL-2+; Debian nexuiz-textures, textures.pk3)"

MATERIALS: dict[str, tuple[str, ...]] = {
    "asphalt road": ("textures/evil1_floors/asphalt.jpg",),
    "gravel road": ("textures/terrain_data/gravel01.tga",),
    "dirt road": (
        "textures/terrain_data/mudground01.tga", "textures/terrain_data/mudground02.tga",
        "textures/terrain_data/rockyground01.tga",
    ),
    "sandy road": ("textures/terrain_data/sand.tga", "textures/desertfactory_stone/sand01.tga"),
    "grass": (
        "textures/terrain_data/grass01.tga", "textures/terrain_data/grass02.tga",
        "textures/terrain_data/ground01.tga", "textures/terrain_data/ground03.tga",
    ),
}  # fmt: skip
"""Material -> files under the unpacked ``textures.pk3`` that show it from close by."""


def sort_textures(data: Path, out: Path) -> dict[str, int]:
    """Write the PNGs of :data:`MATERIALS` found under ``data``; the count per material."""
    return copy_listed(data, MATERIALS, out, SOURCE)


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="Nexuiz",
        source_help="the folder textures.pk3 was unpacked into", marker="textures/terrain_data",
        install="install nexuiz-textures and unzip /usr/share/games/nexuiz/data/textures.pk3 "
        "into a folder to pass",
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
