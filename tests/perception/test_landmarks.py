"""Landmark detection: blob size, K of M frames, ground distance, one event per landmark."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import Camera
from adverbnav.perception.landmarks import (
    LandmarkDetector,
    LandmarkSettings,
    find_blob,
    typical_height_m,
)

H, W = 240, 320


def _map_with_object(camera: Camera, distance_m: float, width_px: int = 12, height_px: int = 10):
    class_map = np.zeros((H, W), dtype=np.int16)
    u, v = camera.ground_to_pixel(np.array([[distance_m, 0.0]]))[0]
    bottom = int(round(v - 0.5))  # the row whose lower edge is nearest the ground point
    left = int(round(u)) - width_px // 2
    class_map[bottom - height_px + 1 : bottom + 1, left : left + width_px] = 2
    return class_map


def _pixel(camera: Camera, x: float, y: float, z: float) -> tuple[float, float]:
    """Pixel (u, v) of a vehicle-frame point."""
    cam = camera.R_cv @ (np.array([x, y, z]) - camera.position)
    u, v, w = camera.K @ cam
    return u / w, v / w


def _floating_panel(camera: Camera, distance_m: float, top_m: float, bottom_m: float) -> np.ndarray:
    """A class map with an upright panel (a sign without its pole) from ``bottom_m`` to
    ``top_m`` above the ground at ``distance_m`` ahead: its bottom edge lies above the horizon."""
    class_map = np.zeros((H, W), dtype=np.int16)
    u, v_top = _pixel(camera, distance_m, 0.0, top_m)
    _, v_bottom = _pixel(camera, distance_m, 0.0, bottom_m)
    top = int(round(v_top + 0.5))  # the row whose upper edge is nearest the top
    class_map[top : int(round(v_bottom - 0.5)) + 1, int(u) - 5 : int(u) + 5] = 2
    return class_map


def test_typical_heights_take_the_longest_known_phrase():
    assert typical_height_m("the red stop sign") == 2.2
    assert typical_height_m("Fallen tree") == 0.6
    assert typical_height_m("tree") == 6.0
    assert typical_height_m("glowing orb") is None


def test_a_blob_above_the_horizon_is_placed_by_its_top_edge_and_typical_height():
    camera = Camera()
    for distance in (6.0, 12.0):
        panel = _floating_panel(camera, distance, top_m=2.2, bottom_m=1.5)
        blind = find_blob(panel, 2, camera)
        assert blind.distance_m == float("inf") and blind.distance_from == "none"
        sighting = find_blob(panel, 2, camera, height_m=2.2)
        assert sighting.distance_from == "top"
        assert sighting.distance_m == pytest.approx(distance, rel=0.1)
        assert abs(sighting.ground[1]) < 0.3
    near = _floating_panel(camera, 10.0, top_m=2.2, bottom_m=1.5)
    detector = LandmarkDetector(LandmarkSettings(k=1, m=1, min_pixels=30, max_distance_m=15.0))
    assert detector.update(near, 2, camera) is None
    assert detector.update(near, 2, camera, height_m=2.2) is not None


def _upright(camera: Camera, top_at_m: float, height_m: float, bottom_at_m: float) -> np.ndarray:
    """A class map with a blob from the top of an object ``height_m`` tall at ``top_at_m``
    down to the ground row of ``bottom_at_m`` (below the true contact when farther)."""
    class_map = np.zeros((H, W), dtype=np.int16)
    u, v_top = _pixel(camera, top_at_m, 0.0, height_m)
    _, v_bottom = _pixel(camera, bottom_at_m, 0.0, 0.0)
    class_map[int(round(v_top + 0.5)) : int(round(v_bottom - 0.5)) + 1, int(u) - 8 : int(u) + 8] = 2
    return class_map


def test_a_blob_too_short_for_its_contact_distance_is_placed_by_its_top_edge():
    camera = Camera()
    # a car 25 m away whose bottom spills below the horizon down to the ground row of 8.5 m
    spilled = _upright(camera, top_at_m=25.0, height_m=1.5, bottom_at_m=8.5)
    assert find_blob(spilled, 2, camera).distance_m == pytest.approx(8.5, rel=0.1)
    placed = find_blob(spilled, 2, camera, height_m=1.5)
    assert placed.distance_from == "top" and placed.distance_m == pytest.approx(25.0, rel=0.15)
    # a car that does stand 8.5 m away keeps the distance of its bottom edge
    near = _upright(camera, top_at_m=8.5, height_m=1.5, bottom_at_m=8.5)
    kept = find_blob(near, 2, camera, height_m=1.5)
    assert kept.distance_from == "contact" and kept.distance_m == pytest.approx(8.5, rel=0.1)


def test_blob_bottom_edge_projects_to_the_true_ground_distance():
    camera = Camera()
    for distance in (4.0, 8.0, 12.0):
        sighting = find_blob(_map_with_object(camera, distance), 2, camera)
        assert sighting.pixels == 120
        assert sighting.distance_m == pytest.approx(distance, rel=0.08)
        assert abs(sighting.ground[1]) < 0.3


def test_a_blob_running_out_of_the_side_of_the_frame_is_flagged():
    camera = Camera()
    inside = _map_with_object(camera, 8.0)
    assert not find_blob(inside, 2, camera).at_side
    for columns in (slice(0, 20), slice(W - 20, W)):
        cut = np.zeros((H, W), dtype=np.int16)
        cut[60:120, columns] = 2
        assert find_blob(cut, 2, camera).at_side


def test_fires_after_k_of_m_frames_and_only_once():
    camera = Camera()
    detector = LandmarkDetector(LandmarkSettings(k=3, m=5, rearm_frames=4))
    seen = _map_with_object(camera, 9.0)
    empty = np.zeros((H, W), dtype=np.int16)
    sequence = [seen, empty, seen, seen, seen, seen, seen, seen]
    events = [detector.update(m, 2, camera) for m in sequence]
    fired = [i for i, e in enumerate(events) if e is not None]
    assert fired == [3]
    assert events[3].distance_m == pytest.approx(9.0, rel=0.08)
    assert events[3].query_index == 2
    # gone for rearm_frames frames, then seen again: a second landmark of the kind fires
    later = [detector.update(m, 2, camera) for m in [empty] * 4 + [seen] * 3]
    assert [i for i, e in enumerate(later) if e is not None] == [6]


def test_a_flicker_shorter_than_k_frames_does_not_fire():
    camera = Camera()
    detector = LandmarkDetector(LandmarkSettings(k=3, m=5))
    seen = _map_with_object(camera, 9.0)
    empty = np.zeros((H, W), dtype=np.int16)
    events = [detector.update(m, 2, camera) for m in [seen, empty, empty, seen, empty, empty] * 4]
    assert all(e is None for e in events)


def test_small_or_far_blobs_are_not_sightings():
    camera = Camera()
    detector = LandmarkDetector(LandmarkSettings(k=1, m=1, min_pixels=30, max_distance_m=15.0))
    tiny = _map_with_object(camera, 9.0, width_px=4, height_px=4)
    assert detector.update(tiny, 2, camera) is None
    far = _map_with_object(camera, 25.0, width_px=12, height_px=10)
    assert detector.update(far, 2, camera) is None
    assert detector.last_sighting.distance_m > 15.0
    near = _map_with_object(camera, 10.0)
    assert detector.update(near, 2, camera) is not None


def test_a_blob_that_wins_only_narrowly_is_not_a_sighting():
    camera = Camera()
    seen = _map_with_object(camera, 9.0)
    sure = np.where(seen == 2, 0.8, 0.9).astype(np.float32)
    narrow = np.where(seen == 2, 0.5, 0.9).astype(np.float32)
    detector = LandmarkDetector(LandmarkSettings(k=1, m=1, min_score=0.65))
    assert detector.update(seen, 2, camera, narrow) is None
    assert detector.last_sighting.score == pytest.approx(0.5)
    assert detector.update(seen, 2, camera, sure) is not None
    # without scores the gate is off: the class map alone decides
    assert LandmarkDetector(LandmarkSettings(k=1, m=1)).update(seen, 2, camera) is not None
    with pytest.raises(ConfigError, match="scores of shape"):
        detector.update(seen, 2, camera, narrow[:10])


def test_switching_to_another_landmark_query_starts_afresh():
    camera = Camera()
    detector = LandmarkDetector(LandmarkSettings(k=2, m=3))
    seen = _map_with_object(camera, 9.0)
    assert detector.update(seen, 2, camera) is None
    assert detector.update(seen, 2, camera) is not None
    relabelled = np.where(seen == 2, 3, 0).astype(np.int16)
    assert detector.update(relabelled, 3, camera) is None
    assert detector.update(relabelled, 3, camera) is not None


def test_settings_are_checked():
    with pytest.raises(ConfigError):
        LandmarkSettings(k=4, m=3)
    with pytest.raises(ConfigError):
        LandmarkSettings(min_pixels=0)
    with pytest.raises(ConfigError, match="min_score"):
        LandmarkSettings(min_score=1.5)
    with pytest.raises(ConfigError):
        LandmarkDetector().update(np.zeros((2, 3, 4)), 1)
