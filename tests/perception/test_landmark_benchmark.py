"""The landmark benchmark's diagnostics: why a frame is no sighting, and whose score a landmark's
pixels get (short runs on the true labels)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from adverbnav.perception.landmarks import LandmarkSettings, Sighting
from tests.benchmarks import load_benchmark

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def bench():
    return load_benchmark("perception_landmarks")


def sighting(**fields) -> Sighting:
    base = dict(pixels=400, bottom=(160.0, 150.0), ground=(8.0, 0.0), distance_m=8.0, score=0.9)
    return Sighting(**{**base, **fields})


@pytest.mark.parametrize(
    ("fields", "reason"),
    [
        (dict(pixels=0), "no blob"),
        (dict(pixels=5), "small"),
        (dict(score=0.5), "score"),
        (dict(lead=0.1), "look-alike"),
        (dict(extent=0.2), "extent"),
        (dict(distance_m=22.0), "distance"),
        (dict(lead=0.8, extent=0.9), "counts"),
        ({}, "counts"),
    ],
)
def test_why_not_names_the_first_gate_a_blob_fails(bench, fields, reason) -> None:
    assert bench._why_not(sighting(**fields), LandmarkSettings(), 320 * 240) == reason


def test_a_blob_failing_two_gates_is_told_by_the_first(bench) -> None:
    both = sighting(score=0.3, distance_m=40.0)
    assert bench._why_not(both, LandmarkSettings(), 320 * 240) == "score"
    assert bench._why_not(None, LandmarkSettings(), 320 * 240) == "no blob"


def test_truth_run_gives_every_kind_its_own_score_and_counts_early_triggers(bench) -> None:
    result = bench.landmarks(
        ROOT / "adverbnav" / "perception" / "weights" / "lseg_mini.onnx",
        n_passes=3,
        seed=5,
        drive_minutes=0.05,
        truth=True,
    )
    shares = result["score_share_by_kind"]
    assert shares, "no drive-by had its landmark in view within 15 m"
    for kind, by_query in shares.items():
        assert by_query[kind] == pytest.approx(1.0), (kind, by_query)
        assert math.isclose(sum(by_query.values()), 1.0, abs_tol=1e-5)
    for row in result["by_min_score"]:
        assert 0 <= row["early_triggers"] <= row["false_triggers"]
    for why in result["missed_frames_by_kind"].values():
        assert why["frames"] > 0
        assert sum(v for r, v in why.items() if r != "frames") == pytest.approx(1.0)


def test_blob_truth_counts_the_true_classes_under_the_largest_blob_only(bench) -> None:
    labels = np.zeros((8, 8), np.uint8)
    labels[2:, :] = 6  # grass, class id 6
    mask = np.zeros((4, 4), bool)
    mask[0:2, 0:2] = True  # the large blob, on a coarser grid: label rows and columns 0-3
    mask[3, 3] = True  # a one-cell blob apart from it (on grass), not counted
    under = bench._blob_truth(mask, labels)
    assert under == {"sky": 8, "grass": 8}
    assert bench._blob_truth(np.zeros((4, 4), bool), labels) == {}
