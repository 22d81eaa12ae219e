"""Training on frames of the MuJoCo world: ``--data mujoco:N`` beside ``sim:M``."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.errors import DatasetError
from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings
from adverbnav.sim.classes import CLASSES
from adverbnav.training.sources import SimFrames, _shrink, data_parts, open_source
from tests.gl import gl  # noqa: F401
from tests.training.test_train import _run


def test_mujoco_specs_give_counts_like_sim() -> None:
    assert data_parts(("mujoco:3", "sim:2", "mujoco"), 7) == [
        ("mujoco", 3),
        ("sim", 2),
        ("mujoco", 7),
    ]
    with pytest.raises(DatasetError, match=r"e\.g\. mujoco:20000"):
        data_parts(("mujoco:none",), 5)
    with pytest.raises(DatasetError, match="mujoco:N"):
        open_source("mujoco:4")
    with pytest.raises(DatasetError, match="Unknown simulator 'unreal'"):
        SimFrames(world="unreal")


@pytest.mark.usefixtures("gl")
def test_mujoco_source_gives_the_eval_frames_at_the_input_size() -> None:
    from adverbnav.sim.mujoco.dataset import generate_frames

    part = open_source("mujoco").frames(2, seed=5)
    assert part.images.shape == (2, 120, 160, 3) and part.labels.shape == (2, 120, 160)
    assert part.class_names == {int(k): str(v) for k, v in CLASSES.items()}
    assert part.negatives["terrain"] and "road" in part.groups
    # the first frames of ``eval-seg --dataset mujoco:2 --seed 5`` (one world), shrunk
    for k, frame in enumerate(generate_frames(2, 5)):
        image, labels = _shrink(frame.image, frame.labels)
        np.testing.assert_array_equal(part.labels[k], labels)
        np.testing.assert_array_equal(part.images[k], image)
    assert len(np.unique(part.labels)) >= 3


@pytest.mark.usefixtures("gl")
def test_train_seg_mixes_mujoco_and_raster_frames(tmp_path, capsys) -> None:
    out = tmp_path / "mix.onnx"
    argv = ["train-seg", "--out", str(out), "--n-images", "3", "--epochs", "1",
            "--batch-size", "3", "--max-steps", "2", "--data", "mujoco:3", "--data", "sim:3"]  # fmt: skip
    assert _run(argv) == 0
    assert "2 steps" in capsys.readouterr().out
    meta = LSegMini(LSegMiniSettings(weights=out)).metadata
    assert meta["data"] == "mujoco:3 sim:3" and meta["steps"] == "2"
    assert "--data mujoco:3 --data sim:3" in meta["command"]
