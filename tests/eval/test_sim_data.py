"""sim:N frames and the simulator's export, read through the folder reader, agree."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbnav.eval.harness import EvalSettings, run_evaluation
from adverbnav.sim.dataset import CLASSES, GROUPS, export_dataset, generate_frames


def evaluate(dataset: str, **extra) -> object:
    return run_evaluation(
        EvalSettings(dataset=dataset, segmenters=("oracle",), progress=False, **extra)
    )


def test_sim_frames_scored_by_the_oracle() -> None:
    result = evaluate("sim:6", seed=3, size=(96, 72))
    assert result.n_images == 6
    assert result.segmenters["oracle"].summary.mean_dice == 1.0
    road_ids = [i for i, name in CLASSES.items() if name in GROUPS["road"]]
    frames = list(generate_frames(6, seed=3, size=(96, 72)))
    expected = [float(np.isin(f.labels, road_ids).mean()) for f in frames]
    assert [r.counts.coverage for r in result.images] == expected
    assert [r.key for r in result.images] == [f"{i:06d}" for i in range(6)]


def test_export_reads_back_as_the_same_frames(tmp_path: Path) -> None:
    export_dataset(tmp_path / "export", 4, seed=5, size=(96, 72))
    on_the_fly = evaluate("sim:4", seed=5, size=(96, 72))
    from_disk = evaluate(f"folder:{tmp_path / 'export'}")
    assert [(r.key, r.counts) for r in from_disk.images] == [
        (r.key, r.counts) for r in on_the_fly.images
    ]


def test_the_bottom_prior_is_scored_beside_the_model_and_the_oracle() -> None:
    result = run_evaluation(
        EvalSettings(
            dataset="sim:3,textures=heldout",
            segmenters=("oracle", "prior:bottom=0.4", "oracle:all-but=sky"),
            size=(96, 72),
            seed=2,
            progress=False,
        )
    )
    assert result.segmenters["oracle"].summary.mean_dice == 1.0
    prior = [r for r in result.images if r.segmenter == "prior:bottom=0.4"]
    assert [r.counts.predicted for r in prior] == [29 * 96] * 3
    assert 0.0 < result.segmenters["prior:bottom=0.4"].summary.mean_dice < 1.0
