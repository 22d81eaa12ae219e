"""Sorting Red Eclipse's textures into material folders (a data tree written by the test)."""

from __future__ import annotations

from adverbnav.training.import_redeclipse import MATERIALS, main, sort_textures
from tests.training.photos import (
    assert_material_table,
    assert_refused_without,
    assert_written_family,
    write_photo,
)


def test_the_named_files_are_sorted_and_make_a_texture_family(tmp_path) -> None:
    data = tmp_path / "data"
    write_photo(data / "luckystrike" / "asphalt_01.jpg")
    write_photo(data / "wicked" / "wickedgrass02.jpg", (1024, 1024))
    write_photo(data / "wicked" / "wickedgrass02n.jpg")  # a normal map: not a material
    (data / "jojo").mkdir()
    (data / "jojo" / "sand01.png").write_bytes(b"not an image")  # unreadable files are skipped
    out = tmp_path / "re"
    assert sort_textures(data, out) == {"asphalt road": 1, "grass": 1}
    assert sorted(p.name for p in (out / "grass").iterdir()) == ["wickedgrass02.png"]
    assert not (out / "sandy_road").exists()
    assert_written_family(
        out, out / "grass" / "wickedgrass02.png", "Red Eclipse", {"asphalt road", "grass"}
    )


def test_every_material_is_one_the_simulator_knows_and_no_file_is_named_twice() -> None:
    assert_material_table(MATERIALS)


def test_a_folder_without_the_textures_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert_refused_without(main, tmp_path, capsys, "wicked", "install redeclipse-data")
