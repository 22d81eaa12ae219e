"""Dice, IoU, coverage bins and per-bin statistics against values computed independently."""

from __future__ import annotations

import statistics
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adverbnav.eval import metrics
from adverbnav.eval.metrics import (
    IGNORE,
    coverage_bin,
    dice_iou,
    summarise,
    target_counts,
    target_counts_batch,
)


def reference(pred: np.ndarray, truth: np.ndarray) -> tuple[float, float, float]:
    """Dice, IoU and coverage of query 0 written the plain way, over non-ignored pixels."""
    valid = truth != IGNORE
    p = (pred == 0) & valid
    t = (truth == 0) & valid
    inter = int(np.logical_and(p, t).sum())
    union = int(np.logical_or(p, t).sum())
    total = int(p.sum()) + int(t.sum())
    dice = 1.0 if total == 0 else 2 * inter / total
    iou = 1.0 if union == 0 else inter / union
    return dice, iou, int(t.sum()) / int(valid.sum())


def test_counts_match_a_plain_computation() -> None:
    rng = np.random.default_rng(3)
    pred = rng.integers(0, 3, (40, 50), dtype=np.uint8)
    truth = rng.integers(0, 3, (40, 50), dtype=np.uint8)
    truth[rng.random((40, 50)) < 0.1] = IGNORE
    counts = target_counts(pred, truth)
    dice, iou, coverage = reference(pred, truth)
    assert counts.dice == pytest.approx(dice)
    assert counts.iou == pytest.approx(iou)
    assert counts.coverage == pytest.approx(coverage)
    assert counts.valid == int((truth != IGNORE).sum())


def test_half_overlap_gives_known_dice_and_iou() -> None:
    truth = np.ones((10, 10), dtype=np.uint8)
    truth[:, :4] = 0  # 40 target pixels
    pred = np.ones((10, 10), dtype=np.uint8)
    pred[:, 2:6] = 0  # 40 predicted, 20 shared
    counts = target_counts(pred, truth)
    assert (counts.intersection, counts.predicted, counts.truth) == (20, 40, 40)
    assert counts.dice == pytest.approx(0.5)
    assert counts.iou == pytest.approx(20 / 60)
    assert counts.coverage == pytest.approx(0.4)


def test_empty_prediction_scores_zero() -> None:
    truth = np.zeros((4, 4), dtype=np.uint8)
    counts = target_counts(np.ones((4, 4), dtype=np.uint8), truth)
    assert (counts.dice, counts.iou, counts.coverage) == (0.0, 0.0, 1.0)
    assert not counts.both_empty


def test_empty_truth_with_a_prediction_scores_zero() -> None:
    pred = np.zeros((4, 4), dtype=np.uint8)
    counts = target_counts(pred, np.ones((4, 4), dtype=np.uint8))
    assert (counts.dice, counts.iou, counts.coverage) == (0.0, 0.0, 0.0)


def test_both_empty_scores_one() -> None:
    ones = np.ones((4, 4), dtype=np.uint8)
    counts = target_counts(ones, ones)
    assert counts.both_empty
    assert (counts.dice, counts.iou) == (1.0, 1.0)


def test_ignored_pixels_count_nowhere() -> None:
    truth = np.full((4, 4), IGNORE, dtype=np.uint8)
    truth[0] = 0
    pred = np.zeros((4, 4), dtype=np.uint8)  # predicts target on ignored pixels too
    counts = target_counts(pred, truth)
    assert (counts.predicted, counts.truth, counts.valid) == (4, 4, 4)
    assert counts.dice == 1.0
    assert counts.coverage == 1.0


@pytest.mark.parametrize(
    ("truth", "valid", "expected"),
    [
        (0, 100, 0),
        (9, 100, 0),
        (10, 100, 1),
        (1, 5, 2),  # 0.2 exactly, where 0.2 * 10 in floats is fine but 1/5 is not exact
        (3, 10, 3),
        (50, 100, 5),  # coverage exactly 0.5
        (7, 10, 7),
        (99, 100, 9),
        (100, 100, 9),  # coverage 1.0 falls in the last bin
        (0, 0, 0),
    ],
)
def test_coverage_bin_edges(truth: int, valid: int, expected: int) -> None:
    assert int(coverage_bin(np.array([truth]), np.array([valid]))[0]) == expected


def test_coverage_bin_matches_exact_fractions() -> None:
    rng = np.random.default_rng(0)
    valid = rng.integers(1, 400, 2000)
    truth = (rng.random(2000) * (valid + 1)).astype(np.int64)
    truth = np.minimum(truth, valid)
    got = coverage_bin(truth, valid)
    expected = [
        min(9, int(Fraction(int(t), int(v)) * 10)) for t, v in zip(truth, valid, strict=True)
    ]
    assert got.tolist() == expected


def test_summary_matches_independent_statistics() -> None:
    rng = np.random.default_rng(7)
    n = 300
    valid = np.full(n, 1000)
    truth = rng.integers(0, 1001, n)
    predicted = rng.integers(0, 1001, n)
    intersection = np.minimum(truth, predicted) * rng.random(n)
    intersection = intersection.astype(np.int64)
    truth[:5] = 0
    predicted[:5] = 0
    intersection[:5] = 0
    summary = summarise(intersection, predicted, truth, valid)

    dice = [
        1.0 if p + t == 0 else 2 * i / (p + t)
        for i, p, t in zip(intersection, predicted, truth, strict=True)
    ]
    iou = [
        1.0 if p + t == 0 else i / (p + t - i)
        for i, p, t in zip(intersection, predicted, truth, strict=True)
    ]
    bins: dict[int, list[int]] = {}
    for k, t in enumerate(truth):
        bins.setdefault(min(9, int(t) * 10 // 1000), []).append(k)
    for k, stats in enumerate(summary.bins):
        members = bins.get(k, [])
        assert stats.count == len(members)
        assert (stats.lo, stats.hi) == (pytest.approx(k / 10), pytest.approx((k + 1) / 10))
        if members:
            assert stats.mean_dice == pytest.approx(statistics.fmean(dice[m] for m in members))
            assert stats.var_dice == pytest.approx(statistics.pvariance([dice[m] for m in members]))
            assert stats.mean_iou == pytest.approx(statistics.fmean(iou[m] for m in members))
        else:
            assert stats.mean_dice is None and stats.var_dice is None
    assert summary.mean_dice == pytest.approx(statistics.fmean(dice))
    assert summary.mean_iou == pytest.approx(statistics.fmean(iou))
    high = [dice[k] for k in range(n) if truth[k] >= 200]
    assert summary.mean_dice_coverage_ge_20 == pytest.approx(statistics.fmean(high))
    assert summary.n_both_empty == 5
    assert summary.n_images == n


def test_summary_of_nothing_is_empty_not_nan() -> None:
    empty = np.zeros(0, dtype=np.int64)
    summary = summarise(empty, empty, empty, empty)
    assert summary.mean_dice is None and summary.mean_dice_coverage_ge_20 is None
    assert all(b.count == 0 for b in summary.bins)


def test_batch_equals_one_by_one_across_chunk_edges(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(11)
    pred = rng.integers(0, 3, (13, 16, 20), dtype=np.uint8)
    truth = rng.integers(0, 3, (13, 16, 20), dtype=np.uint8)
    truth[truth == 2] = IGNORE
    monkeypatch.setattr(metrics, "CHUNK_PIXELS", 16 * 20 * 4)  # chunks of 4 masks
    batch = target_counts_batch(pred, truth)
    for k in range(13):
        one = target_counts(pred[k], truth[k])
        assert (one.intersection, one.predicted, one.truth, one.valid) == tuple(
            int(a[k]) for a in batch
        )


def test_target_other_than_zero() -> None:
    truth = np.array([[2, 2, 1, 0]], dtype=np.uint8)
    pred = np.array([[2, 1, 1, 2]], dtype=np.uint8)
    counts = target_counts(pred, truth, target=2)
    assert (counts.intersection, counts.predicted, counts.truth) == (1, 2, 2)


def test_mismatched_shapes_are_refused() -> None:
    with pytest.raises(ValueError, match="shape"):
        target_counts(np.zeros((2, 3), np.uint8), np.zeros((3, 2), np.uint8))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 500), st.integers(0, 500), st.integers(0, 500))
def test_dice_and_iou_are_consistent(i: int, p: int, t: int) -> None:
    i = min(i, p, t)
    dice, iou = dice_iou(np.array([i]), np.array([p]), np.array([t]))
    assert 0.0 <= iou[0] <= dice[0] <= 1.0
    assert dice[0] == pytest.approx(2 * iou[0] / (1 + iou[0]))
