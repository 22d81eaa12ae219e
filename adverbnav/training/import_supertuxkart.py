"""Sort SuperTuxKart's ground textures into material folders, an evaluation family never trained on.

SuperTuxKart (Debian ``supertuxkart-data``, 0.6 GB; textures under CC BY-SA and other free
licences, listed in the package's copyright file) ships its shared textures in ``data/textures/``,
many of them photographs of asphalt, concrete, earth, sand and grass. :data:`MATERIALS` keeps,
by name, the ones that show one material close up (chosen by looking at the pictures, fixed
before any weights were scored on them); they are written as PNG to ``OUT/<material>/``, a
``dir:OUT`` family for ``benchmarks/perception_real.py``. Materials it has no photograph of
(mud) keep the built-in ``train`` textures in those frames.

    python -m adverbnav.training.import_supertuxkart /usr/share/games/supertuxkart/data OUT
"""

from __future__ import annotations

import sys
from pathlib import Path

from adverbnav.training.texture_files import copy_listed, run_import

__all__ = ["MATERIALS", "SOURCE", "sort_textures"]

SOURCE = (
    "SuperTuxKart shared textures (the SuperTuxKart team and contributors, CC BY-SA and other "
    "free licences listed in the Debian package's copyright file; Debian supertuxkart-data)"
)

MATERIALS: dict[str, tuple[str, ...]] = {
    "asphalt road": (
        "city_asphalt_1.jpg", "city_asphalt_2.jpg", "racetrack_asphalt.jpg", "tarmac.jpg",
        "roadway.png",
    ),
    "concrete road": (
        "city_concrete.png", "concrete2.png", "concrete_plain.png",
        "stktex_generic_concreteA.png", "Paving_stones_2.jpg", "stktex_generic_cobbleStoneA.png",
    ),
    "gravel road": ("stklama_gravelRoad_a.png", "stktex_generic_gravelA.png"),
    "dirt road": (
        "canyon_dirt_road.jpg", "dirt.jpg", "stk_generic_dirtA.png", "earth.png",
        "stktex_generic_earth_a.png", "cracked-earth-texture.jpg",
    ),
    "sandy road": ("sand.png", "sand2.jpg", "stk_generic_sand_a.png", "stk_generic_sandRoad_a.png"),
    "grass": (
        "grass2.jpg", "racetrack_grass.jpg", "stk_generic_grassA.png", "stk_generic_grassB.png",
        "stk_generic_grassC.png", "grass_dark.jpg",
    ),
    "tall grass": ("grass3.jpg",),
    "water": ("oceanicWater.png", "jungleWater.png", "canyon_water.png"),
}  # fmt: skip
"""Material -> files in ``data/textures/`` that show it from close by."""


def sort_textures(data: Path, out: Path) -> dict[str, int]:
    """Write the PNGs of :data:`MATERIALS` found under ``data/textures``; the count per material."""
    return copy_listed(data / "textures", MATERIALS, out, SOURCE)


def main(argv: list[str] | None = None) -> int:
    return run_import(
        argv, __doc__, sort_textures, source_name="SuperTuxKart",
        source_help="SuperTuxKart's data folder", marker="textures",
        install="install supertuxkart-data and pass /usr/share/games/supertuxkart/data",
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
