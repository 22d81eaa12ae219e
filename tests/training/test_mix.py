"""Mixing real-layout data sets with the simulator, texture families, views and augmentation."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from adverbnav.errors import ConfigError, DatasetError
from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings
from adverbnav.sim.dataset import DatasetConfig
from adverbnav.training.augment import MILD, heavy_photometric, mixed_photometric
from adverbnav.training.labels import LabelSetSampler
from adverbnav.training.ontology import natural_classes, natural_names
from adverbnav.training.sources import DatasetFrames, SimFrames, data_parts, dataset_config
from adverbnav.training.train import TrainSettings, read_frames, train
from tests.eval.builders import write_rugd
from tests.training.test_train import _run


def rugd_maps(n: int = 4) -> list[np.ndarray]:
    """RUGD class ids: sky on top, grass below, an asphalt strip, a void corner."""
    maps = []
    for i in range(n):
        labels = np.full((60, 80), 3, np.uint8)
        labels[:20] = 7
        labels[40:, 10 * i : 10 * i + 40] = 10
        labels[0, 0] = 0
        maps.append(labels)
    return maps


def test_data_parts_set_the_shares() -> None:
    assert data_parts("sim", 50) == [("sim", 50)]
    assert data_parts(("rugd:/d", "sim:200", "goose:/g@30"), 50) == [
        ("rugd:/d", None),
        ("sim", 200),
        ("goose:/g", 30),
    ]
    with pytest.raises(DatasetError, match="positive number"):
        data_parts(("sim:0",), 5)


def test_ontology_names_real_classes_in_our_vocabulary() -> None:
    classes, groups = natural_classes(
        {0: "void", 1: "asphalt", 3: "grass", 7: "sky", 9: "mulch", 11: "Low_Grass"},
        {"road": ["asphalt", "gravel"]},
        ignore=("mulch",),
    )
    assert classes == {1: "asphalt road", 3: "grass", 7: "sky", 11: "grass"}
    assert groups == {"road": ["asphalt road", "gravel road"]}
    assert "tarmac" in natural_names("asphalt road")
    assert "wood chips" in natural_names("mulch")
    assert natural_names("picnic table")[0] == "picnic table"


def test_a_rugd_set_gives_natural_names_and_its_road_group(tmp_path) -> None:
    write_rugd(tmp_path, rugd_maps())
    part = DatasetFrames(f"rugd:{tmp_path}").frames(4, seed=0)
    assert part.images.shape == (4, 120, 160, 3)
    assert part.class_names[10] == "asphalt road" and 0 not in part.class_names
    assert "asphalt road" in part.groups["road"]
    sampler = LabelSetSampler(part.class_names, part.groups, seed=3)
    names, target = sampler.sample(part.labels[0])
    assert target[part.labels[0] == 0].max() == -1  # void is not scored
    vocabulary = set(sampler.names)
    assert {"tarmac", "road", "grass"} <= vocabulary
    repeated = DatasetFrames(f"rugd:{tmp_path}", repeat=True).frames(10, seed=0)
    assert len(repeated.images) == 10


def test_training_mixes_a_real_layout_set_with_the_simulator(tmp_path) -> None:
    write_rugd(tmp_path / "rugd", rugd_maps())
    settings = TrainSettings(
        n_images=4,
        epochs=1,
        batch_size=4,
        max_steps=2,
        frames_per_world=4,
        data=(f"rugd:{tmp_path / 'rugd'}", "sim:4"),
        textures=("heldout",),
        views="varied",
        augment="heavy",
    )
    parts = read_frames(settings)
    assert [len(p.images) for p in parts] == [4, 4]
    result = train(tmp_path / "mix.onnx", settings, frames=parts, log=lambda message: None)
    assert result.steps == 2 and np.isfinite(result.final_loss)
    meta = LSegMini(LSegMiniSettings(weights=tmp_path / "mix.onnx")).metadata
    assert meta["data"] == f"rugd:{tmp_path / 'rugd'} sim:4"
    assert meta["textures"] == "heldout" and "Moon" in meta["texture_sources"]
    assert meta["views"] == "varied" and meta["augment"] == "heavy"


def test_varied_views_widen_the_cameras() -> None:
    config = dataset_config(12, ("train",), "varied")
    default = DatasetConfig()
    assert config.hfov_deg == (60.0, 110.0) and config.height_m[1] >= 1.5
    assert config.roll_std_deg > default.roll_std_deg
    frames = SimFrames(frames_per_world=4, views="varied", textures=("heldout",)).frames(4, 2)
    assert frames.images.shape == (4, 120, 160, 3)
    with pytest.raises(DatasetError, match="Unknown views"):
        dataset_config(12, ("train",), "fisheye")


def test_heavy_photometric_is_seeded_and_keeps_the_shape() -> None:
    rng = np.random.default_rng(0)
    images = rng.integers(0, 256, (6, 24, 32, 3), dtype=np.uint8)
    a = heavy_photometric(images, np.random.default_rng(5))
    b = heavy_photometric(images, np.random.default_rng(5))
    assert a.shape == images.shape and a.dtype == np.uint8
    np.testing.assert_array_equal(a, b)
    assert (a != images).mean() > 0.5


def test_mixed_photometric_moves_a_share_of_images_and_keeps_their_hue_close() -> None:
    images = np.zeros((200, 16, 16, 3), dtype=np.uint8)
    images[..., 0], images[..., 1], images[..., 2] = 200, 120, 40
    out = mixed_photometric(images, np.random.default_rng(3))
    changed = np.array([(o != i).any() for o, i in zip(out, images, strict=True)])
    assert 0.25 < changed.mean() < 0.55
    np.testing.assert_array_equal(out[~changed], images[~changed])
    hue = cv2.cvtColor(out[changed][:, 8:9, 8].reshape(-1, 1, 3), cv2.COLOR_RGB2HSV)[:, 0, 0]
    base = cv2.cvtColor(images[:1, 8:9, 8], cv2.COLOR_RGB2HSV)[0, 0, 0]
    assert np.median(np.abs(hue.astype(int) - int(base))) <= MILD.hue + 2


def test_train_seg_options_reach_the_metadata(tmp_path) -> None:
    write_rugd(tmp_path / "rugd", rugd_maps())
    out = tmp_path / "w.onnx"
    argv = ["train-seg", "--out", str(out), "--n-images", "4", "--epochs", "1",
            "--batch-size", "4", "--max-steps", "1", "--data", f"rugd:{tmp_path / 'rugd'}@3",
            "--data", "sim:3", "--textures", "heldout", "--augment", "heavy"]  # fmt: skip
    assert _run(argv) == 0
    meta = LSegMini(LSegMiniSettings(weights=out)).metadata
    assert f"--data rugd:{tmp_path / 'rugd'}@3 --data sim:3" in meta["command"]
    assert "--textures heldout --augment heavy" in meta["command"]


def test_bad_texture_and_augment_options(tmp_path) -> None:
    with pytest.raises(ConfigError, match="Unknown texture family 'marble'"):
        _run(["train-seg", "--out", str(tmp_path / "w.onnx"), "--textures", "marble"])
    with pytest.raises(ConfigError, match="does not exist"):
        _run(["train-seg", "--out", str(tmp_path / "w.onnx"), "--textures", "dir:/nowhere"])
    with pytest.raises(ConfigError, match="Unknown augment"):
        train(tmp_path / "x.onnx", TrainSettings(augment="wild"), frames=[])


def test_a_wider_network_with_context_trains_and_exports(tmp_path) -> None:
    from adverbnav.training.network import LSegNet

    shipped = sum(p.numel() for p in LSegNet(64).parameters())
    wider = sum(p.numel() for p in LSegNet(64, width=1.5, context=2).parameters())
    assert shipped == 887913 and wider > 3 * shipped
    frames = SimFrames(frames_per_world=4).frames(4, seed=1)
    settings = TrainSettings(n_images=4, epochs=1, batch_size=4, max_steps=1, width=1.5, context=2)
    result = train(tmp_path / "wide.onnx", settings, frames=frames, log=lambda message: None)
    assert result.parameters == wider
    seg = LSegMini(LSegMiniSettings(weights=tmp_path / "wide.onnx"))
    image = frames.images[0]
    scores = seg.segment(image, ["road", "other"])  # on the model's grid, covering the image
    assert (
        scores.shape[0] == 2
        and scores.shape[1] * image.shape[1] == scores.shape[2] * image.shape[0]
    )
    with pytest.raises(ConfigError, match="--width"):
        train(tmp_path / "x.onnx", TrainSettings(width=9.0), frames=frames)
