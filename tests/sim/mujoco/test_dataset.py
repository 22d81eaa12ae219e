"""MuJoCo frames: seeded, labelled on tilted ground, and readable as the `mujoco:N` data set."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.errors import DatasetError
from adverbnav.eval.datasets import open_dataset
from adverbnav.sim.classes import CLASS_IDS, CLASSES, ROAD_MATERIALS

pytestmark = pytest.mark.usefixtures("gl")


def test_frames_are_seeded_labelled_and_tilted() -> None:
    from adverbnav.sim.mujoco.dataset import generate_frames

    a = list(generate_frames(6, seed=4, size=(160, 120)))
    b = list(generate_frames(6, seed=4, size=(160, 120)))
    assert [f.image.shape for f in a] == [(120, 160, 3)] * 6
    for fa, fb in zip(a, b, strict=True):
        np.testing.assert_array_equal(fa.image, fb.image)
        np.testing.assert_array_equal(fa.labels, fb.labels)
    seen = set(np.unique(np.concatenate([f.labels.ravel() for f in a])).tolist())
    assert seen <= set(CLASSES)
    assert CLASS_IDS["sky"] in seen and seen & {CLASS_IDS[m] for m in ROAD_MATERIALS}
    assert max(abs(f.meta["ground_pitch"]) + abs(f.meta["ground_roll"]) for f in a) > 0.01


def test_mujoco_dataset_spec() -> None:
    ds = open_dataset("mujoco:2", seed=1, size=(96, 72))
    assert ds.kind == "mujoco" and len(ds) == 2
    samples = list(ds)
    assert [s.image.shape for s in samples] == [(72, 96, 3)] * 2
    assert ds.classes == dict(CLASSES)
    with pytest.raises(DatasetError, match="mujoco:200"):
        open_dataset("mujoco:0")
