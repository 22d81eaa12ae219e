"""Data sets and eval-seg options a hostile user can give: one sentence and exit 2, early."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from adverbnav.errors import DatasetError
from adverbnav.eval.datasets import open_dataset, read_classes_file
from tests.cli_runner import assert_one_line_error
from tests.eval.builders import label_maps, write_folder


def test_a_jpeg_renamed_png_mask_is_not_a_png(tmp_path):
    write_folder(tmp_path, label_maps(1))
    mask = next((tmp_path / "masks").iterdir())
    ok, jpeg = cv2.imencode(".jpg", np.full((20, 30), 24, np.uint8))
    assert ok
    mask.write_bytes(jpeg.tobytes())
    dataset = open_dataset(f"folder:{tmp_path}")
    with pytest.raises(DatasetError, match="is not a PNG .*a JPEG"):
        next(iter(dataset)).load()


def test_a_text_file_named_png_is_neither_png_nor_jpeg(tmp_path):
    write_folder(tmp_path, label_maps(1))
    next((tmp_path / "images").iterdir()).write_text("not an image")
    with pytest.raises(DatasetError, match="neither a PNG nor a JPEG"):
        next(iter(open_dataset(f"folder:{tmp_path}"))).load()


def test_a_png_header_of_a_gigantic_image_is_refused_before_decoding(tmp_path):
    write_folder(tmp_path, label_maps(1))
    mask = next((tmp_path / "masks").iterdir())
    data = bytearray(mask.read_bytes())
    data[16:24] = (100_000).to_bytes(4, "big") * 2
    mask.write_bytes(bytes(data))
    with pytest.raises(DatasetError, match="100000x100000 pixels"):
        next(iter(open_dataset(f"folder:{tmp_path}"))).load()


@pytest.mark.parametrize("bad_id", [10**12, -1, "x", 1.5, True])
def test_class_ids_outside_16_bits_are_refused(tmp_path, bad_id):
    (tmp_path / "classes.json").write_text(
        json.dumps({"classes": [{"id": 0, "name": "road"}, {"id": bad_id, "name": "grass"}]})
    )
    with pytest.raises(DatasetError, match="class id"):
        read_classes_file(tmp_path)


def test_a_huge_class_id_in_classes_txt_is_refused(tmp_path):
    (tmp_path / "classes.txt").write_text("0 road\n1000000000000 grass\n")
    with pytest.raises(DatasetError, match="0..65535"):
        read_classes_file(tmp_path)


def _eval(*extra: str) -> list[str]:
    return ["eval-seg", "--dataset", "sim:2", "--segmenters", "oracle", "--workers", "1", *extra]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (("--seed", "-1"), ("--seed", "4294967295")),
        (("--size", "100000x100000"), ("--size", "4096")),
        (("--workers", "100000"), ("--workers", "256")),
    ],
)
def test_eval_seg_numbers_are_bounded(extra, words):
    assert_one_line_error(_eval(*extra), *words)


def test_eval_seg_json_onto_a_folder_fails_before_scoring(tmp_path, capsys):
    assert_one_line_error(_eval("--json", str(tmp_path)), "--json", "is a folder")


def test_eval_seg_json_under_a_file_fails_before_scoring(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert_one_line_error(_eval("--json", str(blocker / "s.json")), "--json", "is a file")
    assert_one_line_error(_eval("--out", str(blocker)), "--out", "is a file")
