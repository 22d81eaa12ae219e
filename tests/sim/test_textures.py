"""Texture families: the trained textures, the held-out family, and folders of photographs."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.sim.classes import TERRAIN_MATERIALS
from adverbnav.sim.dataset import DatasetConfig, generate_frames
from adverbnav.sim.photo_textures import PhotoLibrary
from adverbnav.sim.textures import base_textures, check_family, world_textures


def write_photo(path: Path, colour: tuple[int, int, int], seed: int) -> None:
    """A small generated 'photograph': a colour with noise."""
    rng = np.random.default_rng(seed)
    rgb = np.clip(np.asarray(colour) + rng.normal(0, 20, (96, 128, 3)), 0, 255).astype(np.uint8)
    path.parent.mkdir(parents=True, exist_ok=True)
    assert cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))


def test_heldout_family_is_other_detail_of_every_material() -> None:
    train, heldout = base_textures("train"), base_textures("heldout")
    assert set(train) == set(heldout)
    for name in TERRAIN_MATERIALS:
        assert heldout[name].shape == train[name].shape
        correlation = float(np.corrcoef(train[name].ravel(), heldout[name].ravel())[0, 1])
        assert abs(correlation) < 0.5, name


def test_world_textures_of_a_family_are_seeded() -> None:
    a = world_textures(np.random.default_rng(4), family="heldout")
    b = world_textures(np.random.default_rng(4), family="heldout")
    c = world_textures(np.random.default_rng(4), family="train")
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["grass"], c["grass"])


def test_photo_folder_gives_its_colours_and_keeps_train_for_the_rest(tmp_path: Path) -> None:
    write_photo(tmp_path / "grass" / "a.png", (200, 30, 30), 1)
    write_photo(tmp_path / "grass" / "b.jpg", (190, 40, 20), 2)
    write_photo(tmp_path / "asphalt_road" / "c.png", (20, 20, 200), 3)
    family = check_family(f"dir:{tmp_path}")
    textures = world_textures(np.random.default_rng(0), family=family)
    assert set(textures) == set(TERRAIN_MATERIALS)
    assert textures["grass"].shape == (512, 512, 3) and textures["grass"].dtype == np.uint8
    red, _, blue = textures["grass"].reshape(-1, 3).mean(axis=0)
    assert red > 150 and blue < 60
    assert textures["asphalt road"].reshape(-1, 3).mean(axis=0)[2] > 150
    train = world_textures(np.random.default_rng(0), family="train")
    assert textures["mud"].shape == train["mud"].shape
    tile = PhotoLibrary(tmp_path).tile(tmp_path / "grass" / "a.png", np.random.default_rng(1))
    np.testing.assert_array_equal(tile[:, :256], tile[:, 256:][:, ::-1])


def test_photo_folder_errors_name_the_problem(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="does not exist"):
        check_family(f"dir:{tmp_path / 'none'}")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match="holds no photographs"):
        check_family(f"dir:{tmp_path / 'empty'}")
    write_photo(tmp_path / "odd" / "lava" / "x.png", (200, 60, 0), 0)
    with pytest.raises(ConfigError, match="lava"):
        check_family(f"dir:{tmp_path / 'odd'}")
    with pytest.raises(ConfigError, match="Unknown texture family 'marble'"):
        check_family("marble")


def test_frames_with_another_family_keep_their_labels() -> None:
    config = DatasetConfig(frames_per_world=3, textures=("heldout",))
    train = list(generate_frames(3, 9, (96, 72)))
    heldout = list(generate_frames(3, 9, (96, 72), config))
    for a, b in zip(train, heldout, strict=True):
        np.testing.assert_array_equal(a.labels, b.labels)
        assert b.meta["textures"] == "heldout"
    assert any(not np.array_equal(a.image, b.image) for a, b in zip(train, heldout, strict=True))
