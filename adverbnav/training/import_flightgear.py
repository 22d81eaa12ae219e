"""Sort FlightGear's ground photographs into material folders, an evaluation family never trained on.

FlightGear (Debian ``flightgear-data-base``, GPL-2+, the FlightGear team) ships photo-based
ground textures under ``Textures/Terrain/`` and ``Textures/Runway/``. Most show land from the
air (fields, towns, forests), so only the ones that show one ground material close enough to
drive on are kept, by name (:data:`MATERIALS`, chosen by looking at the pictures). They are
written as PNG (at most 512 px a side) to ``OUT/<material>/`` with ``OUT/SOURCE.txt`` naming the
source and licence: a ``dir:OUT`` family for ``benchmarks/perception_real.py``. No shipped
weights saw any of them, so its figures are unseen ones. Materials it has no photograph of
(concrete, mud, water) keep the built-in ``train`` textures in those frames.

    python -m adverbnav.training.import_flightgear /usr/share/games/flightgear/Textures OUT
"""

from __future__ import annotations

import sys
from pathlib import Path

from adverbnav.training.texture_files import copy_listed, run_import

__all__ = ["MATERIALS", "SOURCE", "sort_textures"]

SOURCE = "FlightGear ground textures (the FlightGear team, GPL-2+; Debian flightgear-data-base)"

MATERIALS: dict[str, tuple[str, ...]] = {
    "grass": (
        "Terrain/airport-grass.png", "Terrain/airport-grass-summer.png",
        "Terrain/airport-grass-summer2.png", "Terrain/airport_grass2.png", "Terrain/grass.png",
        "Terrain/grass10b.png", "Terrain/grass10c.png", "Terrain/grass_green_hires.png",
        "Terrain/grass_green_hires-autumn.png", "Terrain/grass_hires.png",
        "Terrain/grass-caribbean.png", "Terrain/iceland_grass.png", "Runway/grass_rwy.png",
    ),
    "tall grass": (
        "Terrain/pampas-grass.png", "Terrain/pampas-grass-hires.png",
        "Terrain/savanna-grass2.png", "Terrain/dry_pasture4.png",
    ),
    "dirt road": (
        "Terrain/dirtrock.png", "Terrain/dirtrock_dark.png", "Terrain/gravel_brown.png",
        "Runway/dirt_rwy.png", "Runway/lakebed_taxiway.png", "Terrain/wash.png",
    ),
    "gravel road": ("Terrain/gravel.png", "Terrain/gravel_gray.png", "Terrain/gravel_red.png"),
    "sandy road": (
        "Terrain/california-sand.png", "Terrain/sand4.png", "Terrain/sand5.png",
        "Terrain/sand6_hires.png", "Terrain/sand_hires.png", "Terrain/sand-hawaii4.png",
    ),
    "asphalt road": ("Terrain/asphalt.png",),
}  # fmt: skip
"""Material -> FlightGear files (relative to ``Textures/``) that show it from close by."""


def sort_textures(textures: Path, out: Path) -> dict[str, int]:
    """Write the PNGs of :data:`MATERIALS` found under ``textures``; the count per material."""
    return copy_listed(textures, MATERIALS, out, SOURCE)


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="FlightGear",
        source_help="FlightGear's Textures folder", marker="Terrain",
        install="install flightgear-data-base and pass /usr/share/games/flightgear/Textures",
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
