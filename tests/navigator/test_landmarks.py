"""Placing the landmark that ends a leg: first sighting, refinement, level with the car."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.geometry.camera import Camera
from adverbnav.navigator.landmarks import LandmarkTracker, TrackSettings
from adverbnav.perception.postprocess import PooledResult
from adverbnav.perception.segmenter import create

BLANK = np.zeros((240, 320, 3), np.uint8)
"""The camera frame handed to the tracker where the test gives the pooled map itself."""
FRONT_M = 0.415
"""How far ahead of the rear axle the car's front is (m)."""
SIGHTINGS = TrackSettings().detector.k
"""Frames with a sighting the tracker needs before its landmark fires."""


def landmark_map(camera, distance_m, width_px=14, height_m=1.5, score=0.9, left_m=0.0):
    """A pooled frame (road 0, parked car 1) with the car's blob, ``height_m`` tall, standing
    ``distance_m`` ahead and ``left_m`` to the left, won with pooled score ``score``."""
    class_map = np.zeros((camera.height, camera.width), dtype=np.int16)
    if distance_m is not None:
        u, v = camera.ground_to_pixel(np.array([[distance_m, left_m]]))[0]
        bottom = int(round(v - 0.5))
        top_point = camera.R_cv @ (np.array([distance_m, left_m, height_m]) - camera.position)
        top = max(0, int(round(camera.K[1] @ top_point / top_point[2] + 0.5)))
        left = int(round(u)) - width_px // 2
        class_map[top : bottom + 1, left : left + width_px] = 1
    confidence = np.where(class_map == 1, score, 0.95).astype(np.float32)
    shape = class_map.shape
    return PooledResult(class_map, confidence, np.zeros(shape, bool), np.full(shape, 8, np.int16))


def _tracker(segmenter="oracle", check=False):
    camera = Camera()
    return camera, LandmarkTracker(camera, create(segmenter), FRONT_M, check_lookalikes=check)


def test_a_far_sighting_is_refined_by_near_ones_and_outliers_do_not_move_it():
    camera, tracker = _tracker()
    far = landmark_map(camera, 30.0)
    fired = [tracker.update(BLANK, far, 1, "parked car", 0.0) for _ in range(SIGHTINGS)]
    assert [f is not None for f in fired] == [False] * (SIGHTINGS - 1) + [True]
    assert tracker.remaining(0.0) == pytest.approx(TrackSettings().ahead_max_m)  # capped
    odometer = 8.0  # drove 8 m: the parked car now stands about 6 m ahead, and says so
    for _ in range(4):
        assert tracker.update(BLANK, landmark_map(camera, 6.0), 1, "parked car", odometer) is None
    tracker.update(BLANK, landmark_map(camera, 1.5), 1, "parked car", odometer)  # a stray blob
    assert tracker.remaining(odometer) == pytest.approx(6.0 - FRONT_M, abs=0.6)
    tracker.update(BLANK, landmark_map(camera, None), 1, "parked car", odometer + 6.0)
    assert tracker.remaining(odometer + 6.0) <= 0.0  # level with it: the leg ends
    tracker.reset()
    assert tracker.remaining(odometer) is None


def test_a_roadside_landmark_is_passed_after_its_forward_distance_not_its_range():
    """5 m ahead and 4 m to the right is 6.4 m away but is passed after 5 m."""
    camera, tracker = _tracker()
    beside = landmark_map(camera, 5.0, left_m=-4.0)
    events = [tracker.update(BLANK, beside, 1, "parked car", 0.0) for _ in range(SIGHTINGS)]
    assert events[-1].distance_m == pytest.approx(np.hypot(5.0, 4.0), abs=0.5)
    assert tracker.remaining(0.0) == pytest.approx(5.0 - FRONT_M, abs=0.4)


def test_a_landmark_cut_off_by_the_side_of_the_frame_does_not_move_its_place():
    """Drawing level with a roadside landmark, its base leaves the frame first; the bottom of
    what is left looks far away and must not push the landmark back."""
    camera, tracker = _tracker()
    for _ in range(SIGHTINGS):
        tracker.update(BLANK, landmark_map(camera, 6.0, left_m=-2.0), 1, "parked car", 0.0)
    placed = tracker.placed_at
    cut = landmark_map(camera, 8.5, left_m=-1.0)
    rows, cols = np.nonzero(cut.class_map == 1)
    cut.class_map[rows.min() : rows.max() + 1, cols.min() :] = 1  # it runs out of the frame
    for _ in range(6):
        tracker.update(BLANK, cut, 1, "parked car", 0.0)
    assert tracker.placed_at == pytest.approx(placed, abs=0.3)


def test_a_blue_tent_taken_for_the_parked_car_is_not_sighted():
    """The segmenter gave the tent's pixels to 'parked car' (no tent was asked); asked beside
    the other objects it knows, lseg-mini says tent, so the tracker does not sight it."""
    from tests.perception.test_landmarks import tent_frame

    image, tent = tent_frame()
    pooled = PooledResult(
        tent.astype(np.int16), np.full(tent.shape, 0.9, np.float32), np.zeros(tent.shape, bool),
        np.full(tent.shape, 8, np.int16),
    )  # fmt: skip
    _, tracker = _tracker("lseg-mini", check=True)
    assert all(tracker.update(image, pooled, 1, "parked car", 0.0) is None for _ in range(6))
    assert tracker.placed_at is None
    assert tracker.detector.last_sighting.lead < TrackSettings().detector.min_lead
    # the same blob, with the landmark named as what it is, is sighted
    tracker.reset()
    events = [tracker.update(image, pooled, 1, "blue tent", 0.0) for _ in range(SIGHTINGS)]
    assert events[-1] is not None and tracker.placed_at is not None


def test_a_later_legs_tracker_skips_only_for_a_near_landmark_tall_enough_for_its_distance():
    """A far sculpture-sized blob read 10 m away by its bottom edge, but only 0.4 m tall
    there, skips no leg (seed 2 of the voice study: a rock 25 m away); the same blob 2 m tall
    does, and one 30 m away is beyond the look-ahead range even when tall enough."""
    camera = Camera()
    settings = TrackSettings().look_ahead()
    assert settings.detector.max_distance_m == TrackSettings().look_ahead_m == 15.0

    def fires(distance_m, height_m):
        tracker = LandmarkTracker(
            camera, create("oracle"), FRONT_M, settings, check_lookalikes=False
        )
        blob = landmark_map(camera, distance_m, width_px=20, height_m=height_m)
        return any(
            tracker.update(BLANK, blob, 1, "animal sculpture", 0.0) is not None for _ in range(5)
        )

    assert not fires(10.0, 0.4)
    assert fires(10.0, 2.0)
    assert not fires(30.0, 2.0)
    plain = LandmarkTracker(camera, create("oracle"), FRONT_M, check_lookalikes=False)
    short = landmark_map(camera, 10.0, width_px=20, height_m=0.4)
    assert any(plain.update(BLANK, short, 1, "animal sculpture", 0.0) for _ in range(5))
