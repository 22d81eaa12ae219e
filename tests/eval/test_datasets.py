"""Dataset readers on tiny data sets written in each layout."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from adverbnav.errors import DatasetError
from adverbnav.eval.datasets import open_dataset
from tests.eval.builders import (
    FOLDER_CLASSES,
    GOOSE_CLASSES,
    RUGD_COLORMAP,
    label_maps,
    write_folder,
    write_goose,
    write_gray,
    write_rellis,
    write_rgb,
    write_rugd,
)


def test_folder_with_classes_json(tmp_path: Path) -> None:
    maps = label_maps(4)
    keys = write_folder(tmp_path, maps)
    dataset = open_dataset(f"folder:{tmp_path}")
    assert dataset.kind == "folder"
    assert dataset.classes == FOLDER_CLASSES
    assert dataset.groups["road"] == ("asphalt road", "gravel road")
    assert dataset.groups["paved"] == ("asphalt road",)
    samples = list(dataset)
    assert [s.key for s in samples] == keys
    image, labels = samples[2].load()
    assert image.shape == (*maps[2].shape, 3) and image.dtype == np.uint8
    np.testing.assert_array_equal(labels, maps[2])


def test_folder_with_classes_txt_jpg_and_subfolders(tmp_path: Path) -> None:
    maps = label_maps(4)
    keys = write_folder(tmp_path, maps, classes_format="txt", image_suffix=".jpg", nested=True)
    dataset = open_dataset(f"folder:{tmp_path}")
    assert dataset.classes == FOLDER_CLASSES
    assert dataset.groups == {}
    assert sorted(s.key for s in dataset) == sorted(keys)
    sample = next(s for s in dataset if s.key == keys[1])
    np.testing.assert_array_equal(sample.load()[1], maps[1])


def test_image_without_mask_is_named(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(3))
    (tmp_path / "masks" / "frame_001.png").unlink()
    with pytest.raises(DatasetError, match=r"frame_001\.png has no mask"):
        open_dataset(f"folder:{tmp_path}")


def test_mask_without_image_is_named(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(3))
    (tmp_path / "images" / "frame_002.png").unlink()
    with pytest.raises(DatasetError, match=r"frame_002\.png has no image"):
        open_dataset(f"folder:{tmp_path}")


def test_size_mismatch_is_named_on_load(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(3))
    write_gray(tmp_path / "masks" / "frame_001.png", np.zeros((7, 9), np.uint8))
    sample = [s for s in open_dataset(f"folder:{tmp_path}")][1]
    with pytest.raises(DatasetError, match=r"frame_001\.png is 9x7 .* is 30x20"):
        sample.load()


def test_colour_mask_in_an_id_folder_is_refused(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(2))
    rgb = np.zeros((20, 30, 3), np.uint8)
    rgb[..., 0] = 200
    write_rgb(tmp_path / "masks" / "frame_000.png", rgb)
    with pytest.raises(DatasetError, match="colour image"):
        next(iter(open_dataset(f"folder:{tmp_path}"))).load()


def test_folder_without_classes_file(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(2))
    (tmp_path / "classes.json").unlink()
    with pytest.raises(DatasetError, match="no classes.json or classes.txt"):
        open_dataset(f"folder:{tmp_path}")


def test_broken_classes_txt_line_is_named(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(2), classes_format="txt")
    (tmp_path / "classes.txt").write_text("0 sky\nroad\n")
    with pytest.raises(DatasetError, match="Line 2 of .*classes.txt"):
        open_dataset(f"folder:{tmp_path}")


def test_rugd_colours_are_read_from_the_colormap(tmp_path: Path) -> None:
    maps = []
    for i in range(3):
        labels = np.full((12, 16), 3, np.uint8)
        labels[:3] = 7
        labels[8:, : 4 * (i + 1)] = 10
        labels[8:, 12:] = 23
        labels[0, 0] = 0
        maps.append(labels)
    keys = write_rugd(tmp_path, maps)
    dataset = open_dataset(f"rugd:{tmp_path}")
    assert dataset.classes == {i: name for i, (name, _) in RUGD_COLORMAP.items()}
    samples = list(dataset)
    assert [s.key for s in samples] == keys
    for sample, labels in zip(samples, maps, strict=True):
        np.testing.assert_array_equal(sample.load()[1], labels)


def test_rugd_unknown_colour_is_named(tmp_path: Path) -> None:
    write_rugd(tmp_path, [np.full((6, 8), 3, np.uint8)])
    bad = np.zeros((6, 8, 3), np.uint8)
    bad[2, 5] = (1, 2, 3)
    write_rgb(tmp_path / "RUGD_annotations" / "creek" / "creek_00000.png", bad)
    with pytest.raises(DatasetError, match=r"creek_00000\.png holds the colour \(1, 2, 3\)"):
        next(iter(open_dataset(f"rugd:{tmp_path}"))).load()


def test_rugd_without_colormap(tmp_path: Path) -> None:
    write_rugd(tmp_path, [np.full((6, 8), 3, np.uint8)])
    (tmp_path / "RUGD_annotation-colormap.txt").unlink()
    with pytest.raises(DatasetError, match="RUGD_annotation-colormap.txt is missing"):
        open_dataset(f"rugd:{tmp_path}")


def test_rellis_layout_and_default_ontology(tmp_path: Path) -> None:
    maps = [np.full((10, 14), 3, np.uint8), np.full((10, 14), 10, np.uint8)]
    maps[0][6:] = 1
    keys = write_rellis(tmp_path / "Rellis-3D", maps)
    dataset = open_dataset(f"rellis:{tmp_path}")
    assert dataset.classes[10] == "asphalt" and dataset.classes[34] == "rubble"
    samples = list(dataset)
    assert [s.key for s in samples] == [f"Rellis-3D/{k}" for k in keys]
    np.testing.assert_array_equal(samples[0].load()[1], maps[0])


def test_rellis_image_without_label(tmp_path: Path) -> None:
    write_rellis(tmp_path, [np.full((10, 14), 3, np.uint8)] * 2)
    label = next((tmp_path / "00000" / "pylon_camera_node_label_id").glob("*.png"))
    label.unlink()
    with pytest.raises(DatasetError, match="has no label"):
        open_dataset(f"rellis:{tmp_path}")


def test_goose_layout(tmp_path: Path) -> None:
    maps = [np.full((10, 14), 17, np.uint8), np.full((10, 14), 11, np.uint8)]
    maps[0][:3] = 53
    keys = write_goose(tmp_path, maps)
    dataset = open_dataset(f"goose:{tmp_path}")
    assert dataset.classes == GOOSE_CLASSES
    samples = list(dataset)
    assert [s.key for s in samples] == keys
    assert samples[0].image_path.name.endswith("_windshield_vis.png")
    np.testing.assert_array_equal(samples[0].load()[1], maps[0])


def test_goose_label_without_image(tmp_path: Path) -> None:
    write_goose(tmp_path, [np.full((10, 14), 17, np.uint8)])
    next((tmp_path / "images").rglob("*.png")).unlink()
    with pytest.raises(DatasetError, match="has no image"):
        open_dataset(f"goose:{tmp_path}")


def test_goose_image_without_label(tmp_path: Path) -> None:
    write_goose(tmp_path, [np.full((10, 14), 17, np.uint8)] * 2)
    sorted((tmp_path / "labels").rglob("*_labelids.png"))[0].unlink()
    with pytest.raises(DatasetError, match="has no label"):
        open_dataset(f"goose:{tmp_path}")


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("nowhere", "Unknown dataset"),
        ("coco:/x", "Unknown dataset"),
        ("folder:", "Unknown dataset"),
        ("sim:0", "positive number"),
        ("sim:many", "positive number"),
        ("sim:5,seed=3", "use textures=FAMILY or views=default|varied"),
        ("sim:5,views=sideways", "Unknown option 'views=sideways'"),
        ("mujoco:5,views=varied", "takes no options"),
        ("sim:5,textures=marble", "Unknown texture family 'marble'"),
        ("folder:/does/not/exist", "does not exist"),
    ],
)
def test_bad_specs_say_what_to_do(spec: str, message: str) -> None:
    with pytest.raises(DatasetError, match=message):
        open_dataset(spec)


def test_folder_without_images_dir(tmp_path: Path) -> None:
    (tmp_path / "masks").mkdir()
    with pytest.raises(DatasetError, match="images is missing"):
        open_dataset(f"folder:{tmp_path}")


def test_two_images_with_one_stem_are_refused(tmp_path: Path) -> None:
    write_folder(tmp_path, label_maps(2))
    write_rgb(tmp_path / "images" / "frame_001.jpg", np.zeros((20, 30, 3), np.uint8))
    with pytest.raises(DatasetError, match="share the name 'frame_001'"):
        open_dataset(f"folder:{tmp_path}")


def test_sim_with_heldout_textures_keeps_the_labels() -> None:
    plain = list(open_dataset("sim:2", seed=4, size=(64, 48)))
    heldout = list(open_dataset("sim:2,textures=heldout", seed=4, size=(64, 48)))
    for a, b in zip(plain, heldout, strict=True):
        (image_a, labels_a), (image_b, labels_b) = a.load(), b.load()
        np.testing.assert_array_equal(labels_a, labels_b)
        assert not np.array_equal(image_a, image_b)


def test_sim_with_varied_views_sees_ground_that_is_not_road_below_the_horizon() -> None:
    """``views=varied`` renders train-seg's varied cameras: many frames off road, where the
    lower part of the frame, mostly road on the default views, holds little of it."""
    from adverbnav.sim.classes import CLASS_IDS, GROUPS

    road = [CLASS_IDS[n] for n in GROUPS["road"]]

    def road_low(spec: str) -> list[float]:
        shares = []
        for sample in open_dataset(spec, seed=4, size=(64, 48)):
            labels = sample.load()[1]
            shares.append(float(np.isin(labels[-19:], road).mean()))
        return shares

    default, varied = road_low("sim:48"), road_low("sim:48,textures=heldout,views=varied")
    assert sum(s < 0.05 for s in varied) > sum(s < 0.05 for s in default)
    assert np.mean(varied) < np.mean(default)
