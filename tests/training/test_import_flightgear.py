"""Sorting FlightGear ground textures into material folders (a Textures tree written by the test)."""

from __future__ import annotations

import numpy as np
from PIL import Image

from adverbnav.sim.photo_textures import photo_library
from adverbnav.training.import_flightgear import MATERIALS, main, sort_textures
from tests.training.photos import write_photo


def test_the_named_files_are_sorted_and_make_a_texture_family(tmp_path) -> None:
    textures = tmp_path / "Textures"
    write_photo(textures / "Terrain" / "grass.png")
    write_photo(textures / "Runway" / "grass_rwy.png", (64, 64))
    write_photo(textures / "Terrain" / "gravel.png")
    write_photo(textures / "Terrain" / "town-europe.png")  # land from the air: not a material
    out = tmp_path / "fg"
    assert sort_textures(textures, out) == {"grass": 2, "gravel road": 1}
    assert sorted(p.name for p in (out / "grass").iterdir()) == ["grass.png", "grass_rwy.png"]
    with Image.open(out / "grass" / "grass.png") as img:
        assert max(img.size) == 512  # scaled down to at most 512 px a side
    assert "GPL" in (out / "SOURCE.txt").read_text()
    library = photo_library(str(out))
    tiles = library.world_textures(np.random.default_rng(1), 0.08)
    assert set(tiles) == {"grass", "gravel road"}


def test_every_material_is_one_the_simulator_knows_and_no_file_is_named_twice() -> None:
    from adverbnav.sim.classes import TERRAIN_MATERIALS

    assert set(MATERIALS) <= set(TERRAIN_MATERIALS)
    names = [n for files in MATERIALS.values() for n in files]
    assert len(names) == len(set(names))


def test_a_folder_without_terrain_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "install flightgear-data-base" in err and err.count("\n") == 1
    (tmp_path / "Terrain").mkdir()
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
