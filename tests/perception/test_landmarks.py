"""Landmark detection: blob size, K of M frames, ground distance, one event per landmark."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import Camera
from adverbnav.perception.landmarks import (
    LandmarkDetector,
    LandmarkSettings,
    find_blob,
    reaches_ground,
    typical_height_m,
)
from adverbnav.perception.lookalike import (
    LOOKALIKES,
    SKY,
    TALL_GROUND,
    LookalikeCheck,
    Verdict,
    named_object,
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
    assert detector.update(near, 2, camera, height_m=2.2, grounded=False) is not None


def test_objects_on_thin_supports_need_not_reach_the_ground():
    assert not reaches_ground("the red stop sign") and not reaches_ground("water tower")
    assert not reaches_ground("tree")
    assert reaches_ground("fallen tree") and reaches_ground("parked car")
    assert reaches_ground("glowing orb")


def test_a_blob_placed_by_its_top_must_reach_most_of_the_way_to_the_ground():
    camera = Camera()
    # a car's roof alone, 10 m ahead: its top places it there, but the blob ends far above
    # where the car would meet the ground
    roof = _floating_panel(camera, 10.0, top_m=1.5, bottom_m=1.2)
    sighting = find_blob(roof, 2, camera, height_m=1.5)
    assert sighting.distance_from == "top" and sighting.extent < 0.6
    assert np.isnan(find_blob(roof, 2, camera, height_m=1.5, grounded=False).extent)
    settings = LandmarkSettings(k=1, m=1, min_pixels=30, max_distance_m=15.0)
    assert LandmarkDetector(settings).update(roof, 2, camera, height_m=1.5) is None
    off = LandmarkSettings(k=1, m=1, min_pixels=30, max_distance_m=15.0, min_extent_share=0.0)
    with pytest.raises(ConfigError, match="min_extent_share"):
        LandmarkSettings(min_extent_share=-0.1)
    assert LandmarkDetector(off).update(roof, 2, camera, height_m=1.5) is not None
    # the whole car, down to its wheels, is placed by its contact and passes
    whole = _floating_panel(camera, 10.0, top_m=1.5, bottom_m=0.05)
    assert find_blob(whole, 2, camera, height_m=1.5).distance_from == "contact"
    assert LandmarkDetector(settings).update(whole, 2, camera, height_m=1.5) is not None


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
    assert placed.extent == 1.0  # it reaches below where the car meets the ground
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


def test_a_landmark_phrase_names_the_object_it_was_trained_as():
    assert named_object("parked car") == "parked car"
    assert named_object("Tree trunk") == "fallen tree"  # MiniLM alone would say "tree"
    assert named_object("car") == "parked car"
    assert named_object("motorcar") == "parked car"  # the lexicon's rewrite: car


def test_an_unknown_phrase_names_its_nearest_object_only_when_near():
    from adverbnav.perception.text_encoder import TextEncoder

    encoder = TextEncoder()
    assert named_object("sedan", encoder=encoder) == "parked car"
    assert named_object("the statue of a horse", encoder=encoder) == "animal sculpture"
    assert named_object("weather report", encoder=encoder) is None


def test_the_lookalike_objects_are_the_simulator_objects_the_segmenter_was_trained_on():
    from adverbnav.perception.synonyms import TRAIN_NAMES
    from adverbnav.sim.classes import LANDMARKS, OBSTACLES

    assert set(LOOKALIKES) == {*LANDMARKS, *OBSTACLES}
    assert set(LOOKALIKES) <= set(TRAIN_NAMES)


class _ScriptedSegmenter:
    """Scores one query set by a fixed rule: ``blue tent`` wins the left ``tent_share`` of the
    image's columns, the first query (the landmark) the rest; records what it was asked."""

    name = "scripted"

    def __init__(self, tent_share: float) -> None:
        self.tent_share = tent_share
        self.calls: list[tuple[tuple[int, ...], list[str]]] = []

    def segment(self, image, queries):
        self.calls.append((image.shape, list(queries)))
        h, w = image.shape[:2]
        scores = np.full((len(queries), h, w), 0.1 / max(len(queries) - 2, 1), np.float32)
        tent = queries.index("blue tent")
        split = int(round(self.tent_share * w))
        scores[tent, :, :split], scores[0, :, :split] = 0.8, 0.1
        scores[0, :, split:], scores[tent, :, split:] = 0.8, 0.1
        return scores / scores.sum(axis=0, keepdims=True)

    def close(self) -> None:
        pass


def test_the_lookalike_check_measures_where_the_landmark_beats_every_other_object():
    segmenter = _ScriptedSegmenter(tent_share=0.75)
    check = LookalikeCheck(segmenter, "car")
    assert "parked car" not in check.rivals and "blue tent" in check.rivals
    assert len(check.rivals) == len(LOOKALIKES) - 1 + len(TALL_GROUND)
    assert "tall grass" in check.rivals
    image = np.zeros((H, W, 3), np.uint8)
    blob = np.zeros((H, W), bool)
    blob[100:140, :] = True  # every column: the tent wins three quarters of it
    verdict = check(image, blob)
    assert verdict.lead == pytest.approx(0.25, abs=0.01)
    ((shape, queries),) = segmenter.calls
    assert shape[:2] == (H // 2, W // 2) and queries == ["car", *check.rivals, SKY]
    assert verdict.own is not None and verdict.own.shape == blob.shape
    assert not verdict.own[:, : W // 2].any() and verdict.own[100:140, W - 40 :].all()
    blob[:] = False
    blob[100:140, W - 40 :] = True  # only the landmark's columns
    assert check(image, blob).lead == 1.0


def test_a_sighting_says_how_tall_its_blob_stands_in_typical_heights():
    """Bushes and sky taken for a fallen tree (0.6 m) stand 2.5 m tall at the 9 m their
    bottom edge says; the trunk itself about its typical height."""
    camera = Camera()
    height = typical_height_m("fallen tree")
    detector = LandmarkDetector(LandmarkSettings(k=1, m=1, low_ratio=0.0))
    assert detector.update(_standing(camera, 9.0, 2.5), 2, camera, height_m=height)
    assert detector.last_sighting.distance_from == "contact"
    assert detector.last_sighting.stands == pytest.approx(2.5 / height, rel=0.1)
    detector.update(_standing(camera, 9.0, height), 2, camera, height_m=height)
    assert detector.last_sighting.stands == pytest.approx(1.0, rel=0.15)
    detector.update(_standing(camera, 9.0, height), 2, camera)
    assert math.isnan(detector.last_sighting.stands)  # no typical height given


def _standing(camera: Camera, distance_m: float, height_m: float) -> np.ndarray:
    """A class map with an object ``height_m`` tall standing ``distance_m`` ahead."""
    _, v_top = _pixel(camera, distance_m, 0.0, height_m)
    _, v = camera.ground_to_pixel(np.array([[distance_m, 0.0]]))[0]
    return _map_with_object(camera, distance_m, width_px=40, height_px=int(round(v - v_top)))


def frames_to_fire(settings: LandmarkSettings, landmark: str) -> int | None:
    """Frames of one steady sighting after which the landmark fires (None: never in 12)."""
    camera = Camera()
    height = typical_height_m(landmark)
    frame = _standing(camera, 9.0, height)
    detector = LandmarkDetector(settings)
    for n in range(1, 13):
        if detector.update(frame, 2, camera, height_m=height) is not None:
            return n
    return None


def test_a_low_object_needs_the_longer_debounce_and_a_tall_one_does_not():
    low = LandmarkSettings(low_ratio=3.0, low_k=5, low_m=7)
    assert frames_to_fire(low, "fallen tree") == 5  # 0.6 m: 2.1 camera heights
    assert frames_to_fire(low, "orange cone") == 5
    assert frames_to_fire(low, "parked car") == 4  # 1.5 m: the default 4 of 6
    assert frames_to_fire(LandmarkSettings(), "fallen tree") == 8  # the default: 8 of 10
    assert frames_to_fire(LandmarkSettings(low_ratio=0.0), "fallen tree") == 4
    with pytest.raises(ConfigError, match="low_k"):
        LandmarkSettings(low_k=11, low_m=10)
    with pytest.raises(ConfigError, match="low_ratio"):
        LandmarkSettings(low_ratio=-1.0)


def test_a_blob_that_is_mostly_another_object_is_not_a_sighting():
    camera = Camera()
    seen = _map_with_object(camera, 9.0)
    asked: list[int] = []

    def lookalike(lead):
        def check(blob):
            asked.append(int(blob.sum()))
            return Verdict(lead, blob)

        return check

    settings = LandmarkSettings(k=1, m=1, min_lead=0.3)
    detector = LandmarkDetector(settings)
    assert detector.update(seen, 2, camera, check=lookalike(0.1)) is None
    assert detector.last_sighting.lead == pytest.approx(0.1)
    assert asked == [int((seen == 2).sum())]  # asked about the blob itself
    assert LandmarkDetector(settings).update(seen, 2, camera, check=lookalike(0.6)) is not None
    tiny = _map_with_object(camera, 9.0, width_px=3, height_px=3)
    assert LandmarkDetector(settings).update(tiny, 2, camera, check=lookalike(1.0)) is None
    assert len(asked) == 2  # a blob too small to count is never checked
    with pytest.raises(ConfigError, match="min_lead"):
        LandmarkSettings(min_lead=1.5)


def test_a_tower_that_took_the_sky_above_it_is_placed_by_the_part_it_owns():
    """Sky given to a far water tower up to the frame's top hides its top edge, and its bottom
    cell, spilled below the horizon, says 8 m. The part the check says the tower owns (the sky
    given back) stands far too short for 8 m, so its top edge places it, beyond 15 m."""
    camera = Camera()
    height = typical_height_m("water tower")
    tower = _floating_panel(camera, 40.0, 10.0, 0.0)
    rows = np.nonzero(tower.any(axis=1))[0]
    cols = np.nonzero(tower.any(axis=0))[0]
    near_v = int(camera.ground_to_pixel(np.array([[8.0, 0.0]]))[0][1] - 0.5)
    spilled = tower.copy()
    spilled[: rows.min(), cols.min() : cols.max() + 1] = 2  # the sky above it
    spilled[rows.max() : near_v + 1, cols.min() : cols.max() + 1] = 2  # one cell too low
    settings = LandmarkSettings(k=1, m=1)
    alone = LandmarkDetector(settings)
    assert alone.update(spilled, 2, camera, height_m=height) is not None
    assert alone.last_sighting.distance_m < 10.0

    def sky_given_back(blob):
        own = blob.copy()
        own[: rows.min()] = False
        return Verdict(1.0, own)

    checked = LandmarkDetector(settings)
    assert checked.update(spilled, 2, camera, height_m=height, check=sky_given_back) is None
    assert checked.last_sighting.distance_from == "top"
    assert checked.last_sighting.distance_m > settings.max_distance_m
    assert checked.last_sighting.pixels == int((spilled == 2).sum())  # its size is the blob's


def _road_frame(background: str, objects: list[dict]):
    """A rendered frame along an asphalt road through ``background``, 12 m before the objects
    placed at 30 m, and its label map."""
    from adverbnav.sim.render import Renderer
    from adverbnav.sim.world import World, parse_scenario

    scenario = {
        "name": "road_frame",
        "bounds": [-10, -20, 60, 20],
        "background": {"material": background},
        "roads": [{"id": "main", "material": "asphalt road", "width_m": 4.0,
                   "points": [[-5, 0], [55, 0]]}],
        "objects": objects,
        "start": {"along": {"road": "main", "s_m": 5}},
        "goal": {"along": {"road": "main", "s_m": 50}},
    }  # fmt: skip
    frame = Renderer(World(parse_scenario(scenario)), Camera()).render(18.0, 0.0, 0.0)
    return frame.image, frame.labels


def tent_frame():
    """A rendered frame of a blue tent beside a road, 12 m ahead, and the tent's true pixels."""
    from adverbnav.sim.classes import CLASS_IDS

    tent = {"kind": "blue tent", "along": {"road": "main", "s_m": 30, "offset_m": 4.5}}
    image, labels = _road_frame("grass", [tent])
    return image, labels == CLASS_IDS["blue tent"]


def test_lseg_mini_does_not_take_tall_grass_for_a_fallen_tree_but_finds_one_lying_in_it():
    from adverbnav.perception.lseg_mini import LSegMini
    from adverbnav.sim.classes import CLASS_IDS

    segmenter = LSegMini()
    image, labels = _road_frame("tall grass", [])
    grass = labels == CLASS_IDS["tall grass"]  # both sides of the road, up to the horizon
    assert grass.sum() > 500
    assert LookalikeCheck(segmenter, "fallen tree")(image, grass).lead < 0.2
    tree = {"kind": "fallen tree", "along": {"road": "main", "s_m": 30, "offset_m": 4.0}}
    image, labels = _road_frame("tall grass", [tree])
    trunk = labels == CLASS_IDS["fallen tree"]
    assert trunk.sum() > 200
    assert LookalikeCheck(segmenter, "fallen tree")(image, trunk).lead > LandmarkSettings().min_lead


def test_lseg_mini_does_not_take_a_blue_tent_for_a_parked_car_beside_the_other_objects():
    from adverbnav.perception.lseg_mini import LSegMini

    image, tent = tent_frame()
    assert tent.sum() > 500
    segmenter = LSegMini()
    assert LookalikeCheck(segmenter, "parked car")(image, tent).lead < LandmarkSettings().min_lead
    tent_verdict = LookalikeCheck(segmenter, "blue tent")(image, tent)
    assert tent_verdict.lead > 0.9 and tent_verdict.own.sum() > 0.9 * tent.sum()
    sedan = LookalikeCheck(segmenter, "sedan")  # named through the segmenter's own encoder
    assert "parked car" not in sedan.rivals and "blue tent" in sedan.rivals
