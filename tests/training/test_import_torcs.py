"""Sorting TORCS's track surfaces into material folders (a data tree written by the test)."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.sim.photo_textures import photo_library
from adverbnav.training.import_torcs import main, material_of, sort_textures
from tests.training.photos import write_photo


@pytest.mark.parametrize(
    ("name", "material"),
    [
        ("tr-asphalt.rgb", "asphalt road"),
        ("ROAD02.png", "asphalt road"),
        ("GRASS03.png", "grass"),
        ("tr-sand2.rgb", "sandy road"),
        ("concrete2.rgb", "concrete road"),
        ("tr-water.rgb", "water"),
        ("tr-b-asphalt-grass6.rgb", None),  # a road edge: two materials
        ("roadsand.png", None),
        ("asphalt-bw-w1-lines-l.png", None),  # painted lines
        ("tr-asphalt_nmm.rgb", None),  # a normal map
        ("dirt-3.png", None),  # a track's outline
        ("GRASS03_n.png", None),
    ],
)
def test_names_map_to_one_material_or_are_left_out(name, material) -> None:
    assert material_of(name) == material


def test_tracks_are_sorted_split_and_deduplicated(tmp_path) -> None:
    torcs = tmp_path / "torcs"
    write_photo(torcs / "data" / "textures" / "tr-asphalt.rgb")
    write_photo(torcs / "tracks" / "road" / "alpine-1" / "tr-asphalt.rgb")  # the same bytes again
    write_photo(torcs / "tracks" / "road" / "alpine-1" / "grass01.png", seed=1)
    write_photo(torcs / "tracks" / "road" / "alpine-1" / "CAMPER1.png", seed=2)
    out = tmp_path / "out"
    counts = sort_textures(torcs, out, heldout_share=0.0)
    assert counts == {"train/asphalt road": 1, "train/grass": 1}
    assert [p.name for p in (out / "train" / "grass").iterdir()] == ["alpine-1_grass01.png"]
    assert "TORCS" in (out / "train" / "SOURCE.txt").read_text()
    tiles = photo_library(str(out / "train")).world_textures(np.random.default_rng(1), 0.08)
    assert set(tiles) == {"asphalt road", "grass"}


def test_a_folder_without_tracks_is_refused_in_one_sentence(tmp_path, capsys) -> None:
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "install torcs-data" in err and err.count("\n") == 1
    (tmp_path / "tracks").mkdir()
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
