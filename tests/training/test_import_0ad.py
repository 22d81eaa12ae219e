"""Sorting 0 A.D. terrain texture names into our materials (an archive written by the test)."""

from __future__ import annotations

import io
import zipfile

import numpy as np
import pytest
from PIL import Image

from adverbnav.training.import_0ad import main, material_of, sort_textures


@pytest.mark.parametrize(
    ("name", "material"),
    [
        ("grass_field_dry.dds.cached.dds", "tall grass"),
        ("grass_01.png.cached.dds", "grass"),
        ("grass_01_norm.png.cached.dds", None),
        ("desert_sand_dunes_50.dds.cached.dds", "sandy road"),
        ("medit_city_pavement.png.cached.dds", "concrete road"),
        ("dirt_brown_a.dds.cached.dds", "dirt road"),
        ("gravel_dirt_01.png.cached.dds", "gravel road"),
        ("grass_mud_01.png.cached.dds", "mud"),
        ("alpine_snow_a.dds.cached.dds", None),
        ("LavaTest01.dds.cached.dds", None),
        ("cliff_granite.dds.cached.dds", None),
        ("savanna_dirt_rocks_a.png.cached.dds", "dirt road"),
        ("steppe_dirt_b.png.cached.dds", "dirt road"),
        ("savanna_grass_a.png.cached.dds", "tall grass"),
        ("grass_dirt_02.png.cached.dds", None),
        ("alpine_dirt_grass_50.png.cached.dds", None),
    ],
)
def test_names_map_to_materials(name: str, material: str | None) -> None:
    assert material_of(name) == material


def test_archive_is_sorted_into_split_material_folders(tmp_path) -> None:
    archive = tmp_path / "public.zip"
    with zipfile.ZipFile(archive, "w") as z:
        for i, name in enumerate(["grass_01", "grass_02", "dirt_03", "grass_01_norm", "lava"]):
            buffer = io.BytesIO()
            pixels = np.full((64, 96, 3), 40 * i, np.uint8)
            Image.fromarray(pixels).save(buffer, format="DDS")
            z.writestr(f"art/textures/terrain/types/x/{name}.png.cached.dds", buffer.getvalue())
        z.writestr("art/textures/skies/sky.png.cached.dds", b"not a terrain")
    counts = sort_textures(archive, tmp_path / "out", heldout_share=0.0)
    assert counts == {"train/grass": 2, "train/dirt road": 1}
    assert sorted(p.name for p in (tmp_path / "out" / "train" / "grass").iterdir()) == [
        "grass_01.png",
        "grass_02.png",
    ]
    assert "CC BY-SA" in (tmp_path / "out" / "train" / "SOURCE.txt").read_text()
    assert main([str(tmp_path / "missing.zip"), str(tmp_path / "o2")]) == 2


def test_weights_metadata_names_a_folders_source(tmp_path) -> None:
    from adverbnav.training.train import texture_sources

    (tmp_path / "photos").mkdir()
    assert "their own licence" in texture_sources([f"dir:{tmp_path / 'photos'}"])
    (tmp_path / "photos" / "SOURCE.txt").write_text("Someone's photos, CC0\n")
    shares = ["train", "train", f"dir:{tmp_path / 'photos'}", f"dir:{tmp_path / 'photos'}"]
    described = texture_sources(shares)
    assert described.endswith("Someone's photos, CC0")
    assert described.count("scikit-image") == 1 and described.count("CC0") == 1
