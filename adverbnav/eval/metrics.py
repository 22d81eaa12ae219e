"""Dice and IoU of a target class, coverage bins and per-bin statistics, vectorised.

The reference paper scores a language-driven segmenter by the Dice of one target class
("road" against "other") and splits the images into 10 bins by how much of the image the
true target covers. Everything here works on label maps of query indices (uint8, 0 is the
target; ``IGNORE`` marks pixels that are left out); counting runs over batches of masks
and the per-bin statistics are ``bincount`` sums, so thousands of frames cost about a second.

Conventions:
- Dice = 2|P∩T| / (|P|+|T|), IoU = |P∩T| / |P∪T|; both are 1.0 when prediction and truth
  are both empty (nothing to find, nothing found).
- coverage = |T| / (pixels not ignored); its bin is ``floor(10·coverage)`` computed in exact
  integer arithmetic, with coverage 1.0 in the last bin [0.9, 1.0].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "CHUNK_PIXELS",
    "IGNORE",
    "N_BINS",
    "BinStats",
    "TargetCounts",
    "Summary",
    "coverage_bin",
    "dice_iou",
    "summarise",
    "target_counts",
    "target_counts_batch",
]

IGNORE = 255
"""Label of a truth pixel that no score counts (void, unlabelled, a class no query names)."""

N_BINS = 10
"""Number of coverage bins: [0, 0.1), [0.1, 0.2), ..., [0.9, 1.0]."""

CHUNK_PIXELS = 1 << 23
"""Pixels compared per step of a batch (bounds the temporary boolean arrays)."""


@dataclass(frozen=True)
class TargetCounts:
    """Pixel counts of the target in one image (ignored pixels excluded from all four)."""

    intersection: int
    """Pixels that are target in both prediction and truth."""
    predicted: int
    """Pixels predicted as target."""
    truth: int
    """Pixels that are target in the truth."""
    valid: int
    """Pixels that are not ignored."""

    @property
    def dice(self) -> float:
        """2|P∩T| / (|P|+|T|); 1.0 when both are empty."""
        total = self.predicted + self.truth
        return 1.0 if total == 0 else 2.0 * self.intersection / total

    @property
    def iou(self) -> float:
        """|P∩T| / |P∪T|; 1.0 when both are empty."""
        union = self.predicted + self.truth - self.intersection
        return 1.0 if union == 0 else self.intersection / union

    @property
    def coverage(self) -> float:
        """Fraction of the counted pixels that the true target covers (0 if none counted)."""
        return self.truth / self.valid if self.valid else 0.0

    @property
    def both_empty(self) -> bool:
        """True when neither the prediction nor the truth holds the target."""
        return self.predicted == 0 and self.truth == 0


def _check_pair(pred: np.ndarray, truth: np.ndarray) -> None:
    if pred.shape != truth.shape:
        raise ValueError(f"prediction {pred.shape} and truth {truth.shape} differ in shape")
    if pred.dtype != np.uint8 or truth.dtype != np.uint8:
        raise ValueError("prediction and truth must be uint8 label maps")


def target_counts_batch(
    pred: np.ndarray, truth: np.ndarray, target: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Counts for N masks at once: (intersection, predicted, truth, valid), each int64 [N].

    ``pred`` and ``truth`` are uint8 [N, H, W]; truth pixels equal to ``IGNORE`` are left
    out. The comparisons run over a chunk of masks at a time; each mask's four counts are
    ``count_nonzero`` over its boolean rows (a popcount, faster than ``bincount`` here).
    """
    _check_pair(pred, truth)
    if pred.ndim != 3:
        raise ValueError("target_counts_batch expects [N, H, W] label maps")
    n = pred.shape[0]
    per_image = int(np.prod(pred.shape[1:]))
    step = max(1, CHUNK_PIXELS // max(per_image, 1))
    table = np.empty((4, n), dtype=np.int64)
    for start in range(0, n, step):
        stop = min(n, start + step)
        t = truth[start:stop].reshape(stop - start, -1)
        valid = t != IGNORE
        true = t == target
        predicted = pred[start:stop].reshape(stop - start, -1) == target
        predicted &= valid
        both = predicted & true
        for row in range(stop - start):
            table[0, start + row] = np.count_nonzero(both[row])
            table[1, start + row] = np.count_nonzero(predicted[row])
            table[2, start + row] = np.count_nonzero(true[row])
            table[3, start + row] = np.count_nonzero(valid[row])
    return table[0], table[1], table[2], table[3]


def target_counts(pred: np.ndarray, truth: np.ndarray, target: int = 0) -> TargetCounts:
    """Counts of the target in one pair of uint8 [H, W] label maps (see the module doc)."""
    i, p, t, v = target_counts_batch(pred[None], truth[None], target)
    return TargetCounts(int(i[0]), int(p[0]), int(t[0]), int(v[0]))


def dice_iou(
    intersection: np.ndarray, predicted: np.ndarray, truth: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Dice and IoU from count arrays; 1.0 where prediction and truth are both empty."""
    intersection = np.asarray(intersection, dtype=np.float64)
    total = np.asarray(predicted, dtype=np.float64) + np.asarray(truth, dtype=np.float64)
    union = total - intersection
    empty = total == 0
    safe_total = np.where(empty, 1.0, total)
    safe_union = np.where(empty, 1.0, union)
    dice = np.where(empty, 1.0, 2.0 * intersection / safe_total)
    iou = np.where(empty, 1.0, intersection / safe_union)
    return dice, iou


def coverage_bin(truth: np.ndarray, valid: np.ndarray, n_bins: int = N_BINS) -> np.ndarray:
    """Bin index of each image's coverage, ``floor(n_bins·truth/valid)`` in integers.

    Integer arithmetic keeps the edges exact (coverage 0.2 is bin 2, never 1 by rounding);
    coverage 1.0 falls in the last bin; an image with no counted pixel is in bin 0.
    """
    truth = np.asarray(truth, dtype=np.int64)
    valid = np.asarray(valid, dtype=np.int64)
    index = np.where(valid > 0, (truth * n_bins) // np.maximum(valid, 1), 0)
    return np.minimum(index, n_bins - 1)


@dataclass(frozen=True)
class BinStats:
    """Dice and IoU of the images whose coverage lies in [lo, hi) ([lo, hi] for the last)."""

    lo: float
    """Lower coverage edge (fraction of the image)."""
    hi: float
    """Upper coverage edge (fraction of the image)."""
    count: int
    """Images in the bin."""
    mean_dice: float | None
    """Mean Dice of those images; None when the bin is empty."""
    var_dice: float | None
    """Population variance (ddof = 0) of their Dice; None when the bin is empty."""
    mean_iou: float | None
    """Mean IoU of those images; None when the bin is empty."""

    def to_dict(self) -> dict:
        """The JSON form: lo, hi, count, mean_dice, var_dice, mean_iou."""
        return {
            "lo": self.lo,
            "hi": self.hi,
            "count": self.count,
            "mean_dice": self.mean_dice,
            "var_dice": self.var_dice,
            "mean_iou": self.mean_iou,
        }


@dataclass(frozen=True)
class Summary:
    """Scores of one segmenter over a data set."""

    bins: tuple[BinStats, ...]
    """Per coverage bin, lowest first."""
    mean_dice: float | None
    """Mean Dice over all images (None for no image)."""
    mean_dice_coverage_ge_20: float | None
    """Mean Dice over the images whose coverage is at least 0.2 (None if there is none)."""
    mean_iou: float | None
    """Mean IoU over all images (None for no image)."""
    n_images: int
    """Images scored."""
    n_both_empty: int
    """Images where prediction and truth were both empty (scored Dice 1.0)."""


def summarise(
    intersection: np.ndarray,
    predicted: np.ndarray,
    truth: np.ndarray,
    valid: np.ndarray,
    n_bins: int = N_BINS,
) -> Summary:
    """Per-bin count, mean and population variance of Dice, mean IoU, and the overall means."""
    intersection = np.asarray(intersection, dtype=np.int64)
    predicted = np.asarray(predicted, dtype=np.int64)
    truth = np.asarray(truth, dtype=np.int64)
    valid = np.asarray(valid, dtype=np.int64)
    dice, iou = dice_iou(intersection, predicted, truth)
    index = coverage_bin(truth, valid, n_bins)
    count = np.bincount(index, minlength=n_bins)
    dice_sum = np.bincount(index, weights=dice, minlength=n_bins)
    iou_sum = np.bincount(index, weights=iou, minlength=n_bins)
    safe = np.maximum(count, 1)
    mean = dice_sum / safe
    var = np.bincount(index, weights=(dice - mean[index]) ** 2, minlength=n_bins) / safe
    bins = tuple(
        BinStats(
            lo=round(k / n_bins, 10),
            hi=round((k + 1) / n_bins, 10),
            count=int(count[k]),
            mean_dice=float(mean[k]) if count[k] else None,
            var_dice=float(var[k]) if count[k] else None,
            mean_iou=float(iou_sum[k] / count[k]) if count[k] else None,
        )
        for k in range(n_bins)
    )
    at_least_20 = truth * 5 >= valid
    at_least_20 &= valid > 0
    return Summary(
        bins=bins,
        mean_dice=float(dice.mean()) if dice.size else None,
        mean_dice_coverage_ge_20=float(dice[at_least_20].mean()) if at_least_20.any() else None,
        mean_iou=float(iou.mean()) if iou.size else None,
        n_images=int(dice.size),
        n_both_empty=int(np.count_nonzero((predicted == 0) & (truth == 0))),
    )
