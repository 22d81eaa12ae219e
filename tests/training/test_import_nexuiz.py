"""Sorting Nexuiz's textures into material folders (a data tree written by the test)."""

from __future__ import annotations

from adverbnav.training.import_nexuiz import MATERIALS, main, sort_textures
from tests.training.photos import (
    assert_material_table,
    assert_refused_without,
    assert_written_family,
    write_photo,
)


def test_the_named_files_are_sorted_and_make_a_texture_family(tmp_path) -> None:
    data = tmp_path / "nexuiz"
    write_photo(data / "textures" / "evil1_floors" / "asphalt.jpg")
    write_photo(data / "textures" / "terrain_data" / "grass01.tga", (1024, 1024))
    write_photo(data / "textures" / "terrain_data" / "grass01_bump.tga")  # not a material
    (data / "textures" / "terrain_data" / "sand.tga").write_bytes(b"not an image")
    out = tmp_path / "nx"
    assert sort_textures(data, out) == {"asphalt road": 1, "grass": 1}
    assert sorted(p.name for p in (out / "grass").iterdir()) == ["grass01.png"]
    assert not (out / "sandy_road").exists()
    assert_written_family(out, out / "grass" / "grass01.png", "Nexuiz", {"asphalt road", "grass"})


def test_every_material_is_one_the_simulator_knows_and_no_file_is_named_twice() -> None:
    assert_material_table(MATERIALS)


def test_a_folder_without_the_textures_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert_refused_without(
        main, tmp_path, capsys, "textures/terrain_data", "install nexuiz-textures"
    )
