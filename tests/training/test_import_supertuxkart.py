"""Sorting SuperTuxKart's shared textures into material folders (a data tree written by the test)."""

from __future__ import annotations

import numpy as np
from PIL import Image

from adverbnav.sim.classes import TERRAIN_MATERIALS
from adverbnav.sim.photo_textures import photo_library
from adverbnav.training.import_supertuxkart import MATERIALS, main, sort_textures
from tests.training.photos import write_photo


def test_the_named_files_are_sorted_and_make_a_texture_family(tmp_path) -> None:
    textures = tmp_path / "data" / "textures"
    write_photo(textures / "tarmac.jpg")
    write_photo(textures / "grass2.jpg", (64, 64))
    write_photo(textures / "oceanicWater.png")
    write_photo(textures / "Sara_Cloth_Dif.png")  # a kart driver's clothes: not a material
    (textures / "dirt.jpg").write_bytes(b"not an image")  # unreadable files are skipped
    out = tmp_path / "stk"
    assert sort_textures(tmp_path / "data", out) == {"asphalt road": 1, "grass": 1, "water": 1}
    assert sorted(p.name for p in (out / "asphalt_road").iterdir()) == ["tarmac.png"]
    with Image.open(out / "asphalt_road" / "tarmac.png") as img:
        assert max(img.size) == 512
    assert not (out / "dirt_road").exists()
    assert "SuperTuxKart" in (out / "SOURCE.txt").read_text()
    tiles = photo_library(str(out)).world_textures(np.random.default_rng(1), 0.08)
    assert set(tiles) == {"asphalt road", "grass", "water"}


def test_every_material_is_one_the_simulator_knows_and_no_file_is_named_twice() -> None:
    assert set(MATERIALS) <= set(TERRAIN_MATERIALS)
    names = [n for files in MATERIALS.values() for n in files]
    assert len(names) == len(set(names))


def test_a_folder_without_textures_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "install supertuxkart-data" in err and err.count("\n") == 1
    (tmp_path / "textures").mkdir()
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
