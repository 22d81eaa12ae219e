"""The real-photograph probe: labels from polygons, the folder it writes, and its checks."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from adverbnav.errors import DatasetError
from adverbnav.eval.datasets import open_dataset
from adverbnav.eval.photo_probe import (
    BOUNDARY_BAND_PX,
    CLASSES,
    PHOTOS,
    ProbePhoto,
    build_probe,
    centre_cut,
    label_image,
    main,
)
from tests.benchmarks import load_benchmark

IDS = {name: class_id for class_id, name in CLASSES.items()}
LOWER_HALF = (("sky", ((0, 0), (320, 0), (320, 120), (0, 120))),
              ("grass", ((0, 120), (320, 120), (320, 240), (0, 240))),
              ("dirt road", ((120, 240), (200, 240), (170, 150), (150, 150))))  # fmt: skip


def _photo(root: Path, name: str = "field", width: int = 400, height: int = 240) -> ProbePhoto:
    """A wide test photograph: sky above grass (green) with a brown road up its middle, laid out
    so that its 4:3 centre cut matches LOWER_HALF."""
    image = np.zeros((height, width, 3), dtype=np.uint8)
    image[: height // 2] = (90, 150, 240)
    image[height // 2 :] = (40, 160, 40)
    cut = (width - height * 4 // 3) // 2
    labels = label_image(LOWER_HALF, band=0)
    image[:, cut : cut + 320][labels == IDS["dirt road"]] = (150, 100, 50)
    path = root / "usr" / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    return ProbePhoto(name, "test-package", f"usr/{name}.png", digest, "test", LOWER_HALF)


def test_labels_paint_in_order_and_void_the_edges():
    labels = label_image(LOWER_HALF)
    assert labels.shape == (240, 320)
    assert labels[10, 10] == IDS["sky"] and labels[230, 10] == IDS["grass"]
    assert labels[235, 160] == IDS["dirt road"]
    assert (labels[120 - BOUNDARY_BAND_PX : 120 + BOUNDARY_BAND_PX, 10] == IDS["void"]).all()
    assert labels[120 - BOUNDARY_BAND_PX - 2, 10] == IDS["sky"]


def test_an_unknown_class_is_named():
    with pytest.raises(DatasetError, match="'lava' is not one of"):
        label_image((("lava", ((0, 0), (10, 0), (10, 10))),))


def test_every_shipped_label_is_a_known_class_and_labels_most_of_its_frame():
    for photo in PHOTOS:
        labels = label_image(photo.regions)
        assert (labels != IDS["void"]).mean() > 0.75, photo.name


def test_centre_cut_keeps_the_middle_at_4_to_3():
    wide = np.zeros((300, 600, 3), dtype=np.uint8)
    wide[:, 100:500] = 255
    cut = centre_cut(wide)
    assert cut.shape == (240, 320, 3) and (cut == 255).all()


def test_the_probe_folder_reads_back_and_the_oracle_scores_it_whole(tmp_path):
    photo = _photo(tmp_path / "root")
    written = build_probe(tmp_path / "root", tmp_path / "probe", (photo,))
    assert [p.name for p in written] == ["field.png"]
    dataset = open_dataset(f"folder:{tmp_path / 'probe'}")
    assert dataset.size == 1 and dataset.groups["road"] == ("dirt road", "asphalt road")
    bench = load_benchmark("perception_photos")
    road = bench.dice_per_photo(tmp_path / "probe", "road", ("oracle", "prior:bottom=0.4"))
    assert road["oracle"]["field"] == pytest.approx(1.0)
    assert 0.0 < road["prior:bottom=0.4"]["field"] < 0.6
    grass = bench.dice_per_photo(tmp_path / "probe", "grass", ("oracle:all-but=sky",))
    assert 0.8 < grass["oracle:all-but=sky"]["field"] < 1.0


def test_a_missing_or_changed_photograph_is_one_sentence_and_writes_nothing(tmp_path, capsys):
    photo = _photo(tmp_path / "root")
    (tmp_path / "root" / photo.path).write_bytes(b"not the photograph")
    with pytest.raises(DatasetError, match="not the file the labels were drawn on"):
        build_probe(tmp_path / "root", tmp_path / "probe", (photo,))
    assert not (tmp_path / "probe").exists()
    assert main([str(tmp_path / "empty"), str(tmp_path / "probe")]) == 1
    message = capsys.readouterr().err
    assert "apt-get download lomiri-wallpapers-16.04" in message and "Traceback" not in message
    assert list(tmp_path.iterdir()) == [tmp_path / "root"]
