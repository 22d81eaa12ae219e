"""Multi-scale pooling on synthetic score maps with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.perception.postprocess import PoolSettings, block_means, pool

H, W = 240, 320


def _scores(truth: np.ndarray, q: int, high: float = 0.9) -> np.ndarray:
    low = (1.0 - high) / (q - 1)
    s = np.full((q, *truth.shape), low, dtype=np.float32)
    for c in range(q):
        s[c][truth == c] = high
    return s


def test_block_means_match_a_direct_average_including_partial_border_cells():
    rng = np.random.default_rng(0)
    s = rng.random((2, 37, 50)).astype(np.float32)
    means = block_means(s, 16)
    assert means.shape == (2, 3, 4)
    assert means[1, 2, 3] == pytest.approx(s[1, 32:37, 48:50].mean(), rel=1e-5)
    assert means[0, 0, 0] == pytest.approx(s[0, :16, :16].mean(), rel=1e-5)


def test_speckle_noise_is_removed():
    rng = np.random.default_rng(1)
    truth = np.zeros((H, W), dtype=int)
    truth[:, 150:] = 1
    truth[:80] = 2
    noisy = truth.copy()
    flip = rng.random((H, W)) < 0.05
    noisy[flip] = rng.integers(0, 3, flip.sum())
    result = pool(_scores(noisy, 3))
    raw_errors = (noisy != truth).mean()
    assert raw_errors > 0.03
    # what is left is the boundary at column 150, which the 4 px cells cannot split
    assert (result.class_map != truth).mean() < 0.008
    assert result.uncertain.mean() < 0.01
    assert not result.uncertain[:, :140].any()


def test_a_genuinely_mixed_region_is_flagged_uncertain():
    rng = np.random.default_rng(2)
    truth = np.zeros((H, W), dtype=int)
    s = _scores(truth, 2)
    mixed = (slice(64, 160), slice(96, 224))
    p = 0.5 + rng.normal(0.0, 0.05, (96, 128))
    s[0][mixed] = p
    s[1][mixed] = 1.0 - p
    result = pool(s)
    assert result.uncertain[mixed].mean() > 0.9
    outside = np.ones((H, W), bool)
    outside[mixed] = False
    assert result.uncertain[outside].mean() < 0.05
    assert (result.class_map[outside] == 0).all()


def test_a_large_region_is_kept_whole_and_decided_at_the_largest_cell():
    truth = np.zeros((H, W), dtype=int)
    truth[:, :160] = 1
    s = _scores(truth, 3, high=0.7)
    result = pool(s)
    assert (result.class_map == truth).all()
    assert (result.kernel[:, 8:152] == 32).all()
    assert result.confidence[0, 0] == pytest.approx(0.7, abs=1e-5)


def test_a_small_concentrated_object_survives_pooling():
    truth = np.zeros((H, W), dtype=int)
    truth[100:112, 48:56] = 2  # a distant landmark: 96 px inside one 32 px cell
    result = pool(_scores(truth, 3))
    assert (result.class_map[100:112, 48:56] == 2).mean() > 0.9
    assert (result.class_map == 2).sum() <= 120


def test_one_query_and_bad_input():
    result = pool(np.ones((1, 10, 12), np.float32))
    assert result.class_map.shape == (10, 12) and (result.class_map == 0).all()
    with pytest.raises(ConfigError):
        pool(np.ones((10, 12), np.float32))
    with pytest.raises(ConfigError):
        PoolSettings(kernels=(4, 16))
    with pytest.raises(ConfigError):
        PoolSettings(margin=1.5)


def test_fast_cell_sums_equal_the_plain_sums():
    """OpenCV's area resampling gives the same cell sums as numpy's, so pooling does not change."""
    from adverbnav.perception import postprocess

    rng = np.random.default_rng(3)
    scores = rng.random((6, 240, 320), dtype=np.float32)
    scores /= scores.sum(axis=0, keepdims=True)
    fast = postprocess._cell_sums(scores, 4)
    assert fast.shape == (6, 60, 80)
    np.testing.assert_allclose(fast, postprocess._aggregate(scores, 4), rtol=1e-6, atol=1e-7)
    odd = scores[:, :237, :301]  # cells that stick out of the image take the plain path
    np.testing.assert_array_equal(postprocess._cell_sums(odd, 4), postprocess._aggregate(odd, 4))


def test_pooling_on_a_coarse_grid_decides_what_pooling_its_pixels_decides():
    """Scores on a segmenter's 80x60 grid pooled with the frame's cell sizes give the class
    map that pooling the same scores spread over the 320x240 frame gives, cell for cell."""
    rng = np.random.default_rng(3)
    coarse = rng.dirichlet(np.full(4, 0.3), size=(60, 80)).transpose(2, 0, 1).astype(np.float32)
    coarse[:, 20:40, 10:50] = np.array([0.9, 0.05, 0.03, 0.02])[:, None, None]  # a region
    fine = np.repeat(np.repeat(coarse, 4, axis=1), 4, axis=2)
    small = pool(coarse, frame_shape=(240, 320))
    big = pool(fine)
    assert small.class_map.shape == (60, 80)
    spread = lambda a: np.repeat(np.repeat(a, 4, axis=0), 4, axis=1)  # noqa: E731
    assert np.array_equal(spread(small.class_map), big.class_map)
    assert np.array_equal(spread(small.uncertain), big.uncertain)
    assert np.allclose(spread(small.confidence), big.confidence, atol=1e-6)
    assert np.array_equal(spread(small.kernel), big.kernel // 4)  # in score cells
    with pytest.raises(ConfigError, match="cover"):
        pool(coarse, frame_shape=(240, 100))


def test_level_sums_built_from_finer_levels_equal_direct_sums():
    """Each cell size summed from the next finer one gives the sums taken over the grid
    directly, also where cells stick out of the grid and where sizes do not nest."""
    from adverbnav.perception import postprocess

    rng = np.random.default_rng(4)
    planes = rng.random((5, 57, 77), dtype=np.float32)
    for factors in ((8, 4, 2, 1), (6, 3, 1), (12, 8, 4, 1)):
        levels = postprocess._level_sums(planes, factors)
        for f, sums in zip(factors, levels, strict=True):
            np.testing.assert_allclose(sums, postprocess._aggregate(planes, f), rtol=2e-6)


def test_equal_top_scores_go_to_the_later_query():
    """A cell whose two best queries tie exactly takes the later one, and is uncertain."""
    s = np.zeros((3, 60, 80), np.float32)
    s[0], s[2] = 0.5, 0.5
    result = pool(s, frame_shape=(240, 320))
    assert (result.class_map == 2).all()
    assert result.uncertain.all()
