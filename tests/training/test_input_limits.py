"""train-seg options a hostile user can give: one sentence and exit 2 before any training."""

from __future__ import annotations

import pytest

from tests.cli_runner import assert_one_line_error


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (("--threads", "0"), ("--threads", "1 to 256")),
        (("--seed", "-1"), ("--seed", "4294967295")),
        (("--size", "100000x100000"), ("--size", "4096")),
        (("--n-images", "1000000000000"), ("--n-images",)),
    ],
)
def test_train_seg_numbers_are_bounded(tmp_path, extra, words):
    out = tmp_path / "w.onnx"
    assert_one_line_error(["train-seg", "--out", str(out), "--max-steps", "1", *extra], *words)
    assert not out.exists()


def test_train_seg_out_under_a_file_fails_before_training(tmp_path):
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    assert_one_line_error(["train-seg", "--out", str(blocker / "w.onnx")], "--out", "file")
    assert_one_line_error(["train-seg", "--out", str(tmp_path)], "--out")
