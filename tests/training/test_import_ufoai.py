"""Sorting UFO:AI's textures into material folders (a data tree written by the test)."""

from __future__ import annotations

from adverbnav.training.import_ufoai import MATERIALS, main, sort_textures
from tests.training.photos import (
    assert_material_table,
    assert_refused_without,
    assert_written_family,
    write_photo,
)


def test_the_named_files_are_sorted_and_make_a_texture_family(tmp_path) -> None:
    data = tmp_path / "ufoai"
    write_photo(data / "textures" / "tex_ctp1" / "asphalt_b_1.jpg")
    write_photo(data / "textures" / "tex_nature" / "grass_tall_green_a.jpg", (1024, 1024))
    write_photo(data / "textures" / "tex_nature" / "grass_tall_green_a_nm.jpg")  # not a material
    (data / "textures" / "tex_nature" / "sand.jpg").write_bytes(b"not an image")
    out = tmp_path / "ufo"
    assert sort_textures(data, out) == {"asphalt road": 1, "tall grass": 1}
    assert sorted(p.name for p in (out / "tall_grass").iterdir()) == ["grass_tall_green_a.png"]
    assert not (out / "sandy_road").exists()
    assert_written_family(
        out,
        out / "tall_grass" / "grass_tall_green_a.png",
        "UFO: Alien Invasion",
        {"asphalt road", "tall grass"},
    )


def test_every_material_is_one_the_simulator_knows_and_no_file_is_named_twice() -> None:
    assert_material_table(MATERIALS)


def test_a_folder_without_the_textures_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert_refused_without(main, tmp_path, capsys, "textures/tex_nature", "install ufoai-textures")
