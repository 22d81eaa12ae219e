"""The landmark part of the perception benchmark (``perception.py --landmarks``): recall when
driving past landmarks, and false triggers when driving along roads without them.

Imported by ``perception.py`` (run as ``python benchmarks/perception.py``, this folder is on the
import path).
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import NamedTuple

import numpy as np

from adverbnav.perception.landmarks import LandmarkSettings, largest_blob
from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings
from adverbnav.sim.classes import CLASS_IDS, CLASSES, GROUPS, LANDMARKS

__all__ = ["MIN_SCORES", "landmarks"]


def _truth_scores(labels: np.ndarray, queries: list[str]) -> np.ndarray:
    """One-hot scores of the true labels for ``queries`` (``road`` = the road group)."""
    out = np.zeros((len(queries), *labels.shape), np.float32)
    claimed = np.zeros(labels.shape, bool)
    for q, name in enumerate(queries[:-1]):
        ids = [CLASS_IDS[c] for c in GROUPS.get(name, [name])]
        out[q] = np.isin(labels, ids) & ~claimed
        claimed |= out[q] > 0
    out[-1] = ~claimed
    return out


MIN_SCORES = (0.0, 0.55, 0.62, 0.65, 0.75)
"""Landmark score gates compared side by side (0 = off); the detector's default is one."""

DEBOUNCES = ((3, 5), (4, 6), (5, 7), (6, 8))
"""Other debounces (k sightings in the last m frames) compared at the default gate."""

LONGER_AT_LOWER_GATES = ((0.55, 5, 7), (0.58, 5, 7), (0.55, 6, 8), (0.58, 6, 8))
"""Score gate and debounce pairs also compared: a longer debounce quiets the detector and
loses drive-bys, which a lower gate may win back."""

OBSTACLES_ASIDE = ((0.62, 4, 6), (0.66, 4, 6), (0.70, 4, 6), (0.70, 5, 7))
"""Score gate and debounce pairs also compared with the gate's score taken among the queries
that are not the landmark's look-alikes (:func:`_gate_scores`)."""

LEAD_GATES = (0.4, 0.5, 0.6)
"""Least look-alike leads also compared at the default gate and debounce (the detector's
``min_lead``: the share of a blob on which the landmark must beat every look-alike object)."""

LOW_OBJECT_DEBOUNCES = (
    (0.0, 8, 10),
    (3.0, 5, 7),
    (3.0, 6, 8),
    (3.0, 7, 9),
    (3.0, 8, 10),
    (3.0, 7, 10),
)
"""Debounces for low objects (typical height at most this many camera heights: the fallen
tree and the cone from the 0.28 m camera) also compared, every other kind at the default
(the detector's ``low_ratio``, ``low_k`` and ``low_m``; the ``low`` column). A ratio of 0 is
no low objects at all: E, the release before L."""

EARLY_WITHIN_M = 30.0
"""A false trigger is also counted as early when the landmark stands within this distance:
the drive-bys start 30 m before the landmark and credit a fire anywhere on the approach."""

PREVIOUS = (0.62, 4, 6, 0.6, 3.0, 6, 8)
"""Score gate, debounce, extent share (0 = no extent gate), low ratio (0 = no low objects)
and low objects' debounce of the previous release's detector (L), run beside the default."""


class Variant(NamedTuple):
    """One detector run on the shared frames."""

    min_score: float
    typical_height: bool
    lookalike_check: bool
    k: int
    m: int
    min_extent_share: float
    obstacles_aside: bool = False
    """The score gate leaves the landmark's look-alikes among the queries out (the
    ``aside`` column; see :func:`_gate_scores`)."""
    min_lead: float = LandmarkSettings().min_lead
    """Least share of the blob the landmark must win against its look-alikes (``lead``)."""
    low_ratio: float = LandmarkSettings().low_ratio
    """Typical height, in camera heights, up to which an object is low (0: none)."""
    low_k: int = LandmarkSettings().low_k
    """Sightings a low object needs among the last ``low_m`` frames."""
    low_m: int = LandmarkSettings().low_m
    """Length of a low object's window."""


def _resized(mask: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A boolean mask on the grid ``shape`` (nearest neighbour)."""
    import cv2

    if mask.shape == tuple(shape):
        return mask
    size = (shape[1], shape[0])
    return cv2.resize(mask.astype(np.uint8), size, interpolation=cv2.INTER_NEAREST) > 0


def _why_not(sighting, settings, map_size: int) -> str:
    """The first reason the detector's blob in one frame is no sighting (``counts`` if it is)."""
    if sighting is None or sighting.pixels == 0:
        return "no blob"
    if sighting.pixels < settings.pixels_needed(map_size):
        return "small"
    if sighting.score < settings.min_score:
        return "score"
    if sighting.lead < settings.min_lead:
        return "look-alike"
    if sighting.extent < settings.min_extent_share:
        return "extent"
    if sighting.distance_m > settings.max_distance_m:
        return "distance"
    return "counts"


def _largest(mask: np.ndarray) -> np.ndarray | None:
    """The largest 8-connected blob of a boolean mask (None when it is empty)."""
    return largest_blob(np.asarray(mask, np.uint8), 1)


def _blob_share(mask: np.ndarray, truly: np.ndarray) -> float:
    """Share of the largest 8-connected blob of ``mask`` (any grid) that ``truly`` covers."""
    blob = _largest(mask)
    return 0.0 if blob is None else float(truly[_resized(blob, truly.shape)].mean())


def _blob_truth(mask: np.ndarray, labels: np.ndarray) -> Counter:
    """True classes (by name) under the largest 8-connected blob of ``mask``, as pixel counts
    on the label grid: what a false trigger's blob really is."""
    blob = _largest(mask)
    if blob is None:
        return Counter()
    ids, counts = np.unique(labels[_resized(blob, labels.shape)], return_counts=True)
    return Counter({CLASSES[int(i)]: int(c) for i, c in zip(ids, counts, strict=True)})


def _landmark_queries(kind: str, query_set: str) -> tuple[list[str], int]:
    """Queries of one drive and the landmark's index among them.

    ``reference``: road, grass, LANDMARK, other (the reference's kind of label set);
    ``navigator``: what the navigator asks on a leg "drive on the road until the LANDMARK" -
    road, its hazards and obstacles (which claim rocks and cones, as they do when it drives),
    the landmark, other.
    """
    if query_set == "reference":
        return ["road", "grass", kind, "other"], 2
    from adverbnav.navigator import GENERIC_TERRAIN, OTHER, NavigatorSettings

    settings = NavigatorSettings()
    queries = [GENERIC_TERRAIN, *settings.hazards, *settings.obstacles]
    if kind not in queries:
        queries.append(kind)
    return [*queries, OTHER], queries.index(kind)


def _heights(kind: str, variants: list[Variant]) -> list[float | None]:
    """The typical height each detector variant is told for ``kind`` (None where it is not)."""
    from adverbnav.perception.landmarks import typical_height_m

    height = typical_height_m(kind)
    return [height if v.typical_height else None for v in variants]


def _frame_checks(lookalikes, image: np.ndarray, variants: list[Variant]) -> list:
    """Per detector variant, the look-alike check bound to this frame (None where it is off).

    Every variant sees the same class map and so the same blob: the check runs at most once
    per frame."""
    verdicts: list = []

    def check(blob: np.ndarray):
        if not verdicts:
            verdicts.append(lookalikes(image, blob))
        return verdicts[0]

    return [check if v.lookalike_check else None for v in variants]


def _gate_scores(pooled, scores: np.ndarray, index: int, rivals: list[int], variants) -> list:
    """Per detector variant, the scores its gate sees: the pooled confidence, or for a variant
    with ``obstacles_aside`` that confidence with the raw scores of the landmark's look-alikes
    among the queries (``rivals``: a barrier beside a stop sign, a rock beside a sculpture)
    taken out of the whole, so the gate asks landmark or ground, and the look-alike check asks
    which object."""
    aside = None
    if any(v.obstacles_aside for v in variants):
        rest = 1.0 - scores[rivals].sum(axis=0) if rivals else np.ones(scores.shape[1:])
        aside = np.minimum(pooled.confidence / np.maximum(rest, 1e-6), 1.0)
        aside[pooled.class_map != index] = pooled.confidence[pooled.class_map != index]
    return [aside if v.obstacles_aside else pooled.confidence for v in variants]


def _feed(detectors, pooled, index, camera, heights, checks, grounded, gate_scores) -> list:
    """Each detector variant's event (or None) on one frame's pooled class map."""
    return [
        detector.update(
            pooled.class_map, index, camera, gate_scores[g], heights[g], checks[g], grounded
        )
        for g, detector in enumerate(detectors)
    ]


def landmarks(
    weights: Path,
    n_passes: int,
    seed: int,
    drive_minutes: float,
    truth: bool = False,
    query_set: str = "navigator",
) -> dict:
    """Drive past landmarks (recall within 15 m) and along roads (false triggers).

    A trigger on the road drive is false when no landmark of the queried kind stands within
    25 m; it is a phantom when, besides, the kind covers fewer than 30 true pixels of the
    frame (nothing of it in view), and early when one stands within 30 m (where a drive-by
    starts, so a drive-by would count the same fire as a hit). Apart from distance, a trigger
    is on a wrong object when less than half of its blob is truly that landmark (a blue tent
    taken for a parked car), whereas a real landmark farther than 25 m whose blob's bottom
    edge projects too near (a pixel or two near the horizon is many metres) is false but not a
    wrong object.

    The same frames feed one detector per score gate in :data:`MIN_SCORES`, one at the
    default gate that is not told the landmark's typical height (so blobs are placed by their
    bottom edge alone, as before :func:`~adverbnav.perception.landmarks.typical_height_m`),
    one at the default gate without the look-alike check
    (:class:`~adverbnav.perception.lookalike.LookalikeCheck`, as an older release had it), one
    per other debounce in :data:`DEBOUNCES`, one per gate and debounce in
    :data:`LONGER_AT_LOWER_GATES` and in :data:`OBSTACLES_ASIDE`, one per look-alike lead in
    :data:`LEAD_GATES`, one per low objects' debounce in :data:`LOW_OBJECT_DEBOUNCES`, and the
    previous release's detector (:data:`PREVIOUS`: L, 6 of 8 frames for low objects); the
    variants are compared on identical drives, and the headline figures are
    the detector's defaults. For the drive-bys the default misses, it gives per kind why the
    frames within 15 m with the landmark in view do not count (:func:`_why_not`), and per kind
    the mean score of each query over the landmark's true pixels within 15 m (which query
    takes the landmark's score).

    ``truth`` replaces the segmenter by the true labels (and leaves the look-alike check out),
    to check the detector and this benchmark apart from the model. ``query_set``: see
    :func:`_landmark_queries`.
    """
    from dataclasses import replace

    from adverbnav.geometry.camera import Camera
    from adverbnav.perception.landmarks import LandmarkDetector, reaches_ground
    from adverbnav.perception.lookalike import LookalikeCheck
    from adverbnav.perception.postprocess import pool
    from adverbnav.sim.random_world import random_scenario
    from adverbnav.sim.render import Lighting, Renderer
    from adverbnav.sim.world import World

    default = LandmarkSettings()
    checked = not truth
    gate, k, m, e = default.min_score, default.k, default.m, default.min_extent_share
    variants = [Variant(g, True, checked, k, m, e) for g in sorted({*MIN_SCORES, gate})]
    variants.append(Variant(gate, False, checked, k, m, e))
    if checked:
        variants.append(Variant(gate, True, False, k, m, e))
    variants += [Variant(gate, True, checked, *d, e) for d in DEBOUNCES if d != (k, m)]
    variants += [Variant(g, True, checked, *d, e) for g, *d in LONGER_AT_LOWER_GATES]
    variants += [Variant(g, True, checked, *d, e, True) for g, *d in OBSTACLES_ASIDE]
    if checked:
        variants += [Variant(gate, True, True, k, m, e, False, lead) for lead in LEAD_GATES]
    lead = default.min_lead
    low_default = (default.low_ratio, default.low_k, default.low_m)
    variants += [
        Variant(gate, True, checked, k, m, e, False, lead, *low)
        for low in LOW_OBJECT_DEBOUNCES
        if low != low_default
    ]
    p_gate, p_k, p_m, p_extent, *p_low = PREVIOUS
    previous = Variant(p_gate, True, checked, p_k, p_m, p_extent, False, lead, *p_low)
    if previous not in variants:
        variants.append(previous)
    headline = variants.index(Variant(gate, True, checked, k, m, e))
    tuned = ("min_score", "k", "m", "min_extent_share", "min_lead", "low_ratio", "low_k", "low_m")
    settings = [replace(default, **{name: getattr(v, name) for name in tuned}) for v in variants]
    seg = LSegMini(LSegMiniSettings(weights=weights))
    camera = Camera()
    rng = np.random.default_rng(seed)
    dt, speed_mps = 0.1, 2.0
    hits = np.zeros(len(variants), int)
    fired_far = np.zeros(len(variants), int)
    estimates: list[list[tuple[float, float]]] = [[] for _ in variants]
    per_kind: dict[str, list[int]] = {k: [0, 0] for k in LANDMARKS}
    why_missed: dict[str, Counter] = {k: Counter() for k in LANDMARKS}
    stands: dict[str, list[float]] = {"hits": [], "false": []}
    score_sums: dict[str, list] = {}
    tries = 0
    world_seed = seed
    while tries < n_passes:
        world_seed += 1
        world = World(random_scenario(world_seed), max_tiles=400)
        renderer = Renderer(world, camera)
        marks = [o for o in world.objects if o.kind in LANDMARKS]
        for mark in marks[:2]:
            if tries >= n_passes:
                break
            heading = rng.uniform(-math.pi, math.pi)
            lateral = (rng.uniform(2.0, 4.0) + mark.radius) * rng.choice([-1.0, 1.0])
            ux, uy = math.cos(heading), math.sin(heading)
            px, py = mark.x - lateral * uy, mark.y + lateral * ux  # closest point of approach
            queries, index = _landmark_queries(mark.kind, query_set)
            heights = _heights(mark.kind, variants)
            lookalikes = LookalikeCheck(seg, mark.kind)
            rivals = [i for i, q in enumerate(queries) if q in lookalikes.rivals]
            grounded = reaches_ground(mark.kind)
            detectors = [LandmarkDetector(s) for s in settings]
            light = Lighting.sample(rng, 1.0, 2.0, 0.0)
            event_distance: list[float | None] = [None] * len(variants)
            reasons: list[str] = []
            for step in range(int(40.0 / speed_mps / dt)):
                along = -30.0 + step * speed_mps * dt
                x, y = px + along * ux, py + along * uy
                frame = renderer.render(x, y, heading, light, rng=rng)
                scores = (
                    _truth_scores(frame.labels, queries)
                    if truth
                    else seg.segment(frame.image, queries)
                )
                pooled = pool(scores, frame_shape=frame.image.shape[:2])
                checks = _frame_checks(lookalikes, frame.image, variants)
                gates = _gate_scores(pooled, scores, index, rivals, variants)
                events = _feed(detectors, pooled, index, camera, heights, checks, grounded, gates)
                for g, event in enumerate(events):
                    if event is not None and event_distance[g] is None:
                        event_distance[g] = math.hypot(mark.x - x, mark.y - y) - mark.radius
                        estimates[g].append((event_distance[g], event.distance_m))
                        if g == headline:
                            stands["hits"].append(detectors[g].last_sighting.stands)
                truly = frame.labels == CLASS_IDS[mark.kind]
                within = math.hypot(mark.x - x, mark.y - y) - mark.radius
                if within <= default.max_distance_m and int(truly.sum()) >= 30:
                    sighting = detectors[headline].last_sighting
                    reasons.append(_why_not(sighting, default, pooled.class_map.size))
                    on_grid = _resized(truly, scores.shape[1:])
                    if on_grid.any():
                        sums = score_sums.setdefault(
                            mark.kind, [queries, np.zeros(len(queries)), 0]
                        )
                        sums[1] += scores[:, on_grid].mean(axis=1)
                        sums[2] += 1
                if along > 2.0:
                    break
            tries += 1
            per_kind[mark.kind][1] += 1
            for g, distance in enumerate(event_distance):
                if distance is not None:
                    hits[g] += 1
                    fired_far[g] += distance > 15.0
            per_kind[mark.kind][0] += event_distance[headline] is not None
            if event_distance[headline] is None:
                why_missed[mark.kind].update(reasons)
    # false triggers: drive along roads with a query for a landmark kind that is not near
    false = np.zeros(len(variants), int)
    phantom = np.zeros(len(variants), int)
    early = np.zeros(len(variants), int)
    wrong = np.zeros(len(variants), int)
    false_kinds: dict[str, list[int]] = {k: [0, 0] for k in LANDMARKS}
    false_truth: dict[str, Counter] = {}
    false_placed: dict[str, Counter] = {}
    frames_driven = 0
    steps_total = int(drive_minutes * 60 / dt)
    while frames_driven < steps_total:
        world_seed += 1
        world = World(random_scenario(world_seed), max_tiles=400)
        renderer = Renderer(world, camera)
        road = max(world.roads.values(), key=lambda r: r.length)
        light = Lighting.sample(rng, 1.0, 2.0, 0.0)
        kind = str(rng.choice(LANDMARKS))
        detectors = [LandmarkDetector(s) for s in settings]
        queries, index = _landmark_queries(kind, query_set)
        heights = _heights(kind, variants)
        lookalikes = LookalikeCheck(seg, kind)
        rivals = [i for i, q in enumerate(queries) if q in lookalikes.rivals]
        grounded = reaches_ground(kind)
        s = 0.0
        while s < road.length and frames_driven < steps_total:
            x, y, h = road.place(s, 0.0)
            frame = renderer.render(x, y, h, light, rng=rng)
            scores = (
                _truth_scores(frame.labels, queries) if truth else seg.segment(frame.image, queries)
            )
            pooled = pool(scores, frame_shape=frame.image.shape[:2])
            checks = _frame_checks(lookalikes, frame.image, variants)
            gates = _gate_scores(pooled, scores, index, rivals, variants)
            events = _feed(detectors, pooled, index, camera, heights, checks, grounded, gates)
            fired = [g for g, event in enumerate(events) if event is not None]
            if fired:  # every variant sees the same class map, so the same blob
                near = any(o.kind == kind for o in world.objects_near(x, y, 25.0))
                truly = frame.labels == CLASS_IDS[kind]
                is_phantom = not near and int(truly.sum()) < 30
                is_early = not near and any(
                    o.kind == kind for o in world.objects_near(x, y, EARLY_WITHIN_M)
                )
                is_wrong = _blob_share(pooled.class_map == index, truly) < 0.5
                for g in fired:
                    false[g] += not near
                    phantom[g] += is_phantom
                    early[g] += is_early
                    wrong[g] += is_wrong
                if headline in fired and not near:
                    false_kinds[kind][0] += 1
                    under = _blob_truth(pooled.class_map == index, frame.labels)
                    false_truth.setdefault(kind, Counter()).update(under)
                    sighting = detectors[headline].last_sighting
                    placed = sighting.distance_from if sighting is not None else "none"
                    false_placed.setdefault(kind, Counter())[placed] += 1
                    if sighting is not None:
                        stands["false"].append(sighting.stands)
            s += speed_mps * dt
            frames_driven += 1
            false_kinds[kind][1] += 1
    minutes = frames_driven * dt / 60
    table = []
    for g, variant in enumerate(variants):
        pairs = estimates[g]
        table.append(
            {
                **variant._asdict(),
                "recall": float(hits[g] / max(tries, 1)),
                "fired_beyond_15m": int(fired_far[g]),
                "true_distance_at_event_median_m": (
                    float(np.median([t for t, _ in pairs])) if pairs else None
                ),
                "distance_error_median_m": (
                    float(np.median([abs(t - e) for t, e in pairs])) if pairs else None
                ),
                "false_triggers": int(false[g]),
                "false_per_10_min": float(10 * false[g] / max(minutes, 1e-9)),
                "phantom_triggers": int(phantom[g]),
                "phantom_per_10_min": float(10 * phantom[g] / max(minutes, 1e-9)),
                "early_triggers": int(early[g]),
                "wrong_object_triggers": int(wrong[g]),
                "wrong_object_per_10_min": float(10 * wrong[g] / max(minutes, 1e-9)),
            }
        )
    result = {
        "query_set": query_set,
        "queries_example": _landmark_queries("parked car", query_set)[0],
        "passes": tries,
        "minutes_driven": minutes,
        **table[headline],
        "per_kind": {k: {"hits": v[0], "passes": v[1]} for k, v in per_kind.items() if v[1]},
        "false_per_kind": {
            k: {"false_triggers": v[0], "minutes": v[1] * dt / 60}
            for k, v in false_kinds.items()
            if v[1]
        },
        "missed_frames_by_kind": {
            k: {"frames": sum(c.values()), **{r: n / sum(c.values()) for r, n in c.items()}}
            for k, c in why_missed.items()
            if c
        },
        "score_share_by_kind": {
            k: {q: float(v / n) for q, v in zip(qs, total, strict=True)}
            for k, (qs, total, n) in score_sums.items()
        },
        "false_blob_truth_by_kind": {
            k: {name: n / sum(c.values()) for name, n in c.most_common()}
            for k, c in false_truth.items()
            if c
        },
        "false_placed_by_kind": {k: dict(c) for k, c in false_placed.items()},
        "stands_at_fire": {
            "note": "how tall the default's blob stood at firing, in typical heights (None: "
            "not placed by its bottom edge or no height known)",
            **{
                who: [None if math.isnan(x) else round(float(x), 2) for x in values]
                for who, values in stands.items()
            },
        },
        "previous_release": table[variants.index(previous)],
        "by_min_score": table,
    }
    print(
        f"\nlandmarks, {query_set} queries ({', '.join(result['queries_example'])}): "
        f"{tries} drive-bys (recall within 15 m), {minutes:.1f} min of road driving "
        "(false = no such landmark within 25 m; phantom = none in the frame at all; "
        "early = one within 30 m; wrong = the blob is mostly something else)"
    )
    print(f"  {'min_score':>9s} {'aside':>5s} {'height':>6s} {'check':>6s} {'k of m':>6s} "
          f"{'extent':>6s} {'lead':>5s} {'low':>5s} {'recall':>7s} {'>15 m':>6s} "
          f"{'false':>6s} {'/10 min':>8s} "
          f"{'phantom':>8s} {'early':>6s} {'wrong':>6s} {'/10 min':>8s}")  # fmt: skip
    for g, row in enumerate(table):
        mark = "  <- default" if g == headline else ""
        mark = "  <- previous release" if variants[g] == previous else mark
        print(
            f"  {row['min_score']:9.2f} {'yes' if row['obstacles_aside'] else 'no':>5s} "
            f"{'yes' if row['typical_height'] else 'no':>6s} "
            f"{'yes' if row['lookalike_check'] else 'no':>6s} "
            f"{str(row['k']) + '/' + str(row['m']):>6s} {row['min_extent_share']:6.2f} "
            f"{row['min_lead']:5.2f} "
            f"{str(row['low_k']) + '/' + str(row['low_m']) if row['low_ratio'] else '-':>5s} "
            f"{row['recall']:7.3f} {row['fired_beyond_15m']:6d} "
            f"{row['false_triggers']:6d} {row['false_per_10_min']:8.2f} "
            f"{row['phantom_triggers']:8d} {row['early_triggers']:6d} "
            f"{row['wrong_object_triggers']:6d} "
            f"{row['wrong_object_per_10_min']:8.2f}{mark}"
        )
    kinds = []
    for k in LANDMARKS:
        found, driven = result["per_kind"].get(k), result["false_per_kind"].get(k)
        if found or driven:
            kinds.append(
                f"{k} {found['hits'] if found else 0}/{found['passes'] if found else 0}, "
                f"{driven['false_triggers'] if driven else 0} false in "
                f"{driven['minutes'] if driven else 0.0:.1f} min"
            )
    print("  by kind (default): found/drive-bys, false triggers while it was asked for")
    print("    " + "; ".join(kinds))
    print("  missed drive-bys (default): why their frames within 15 m with the landmark in view "
          "do not count")  # fmt: skip
    for k, shares in result["missed_frames_by_kind"].items():
        why = ", ".join(f"{r} {s:.2f}" for r, s in shares.items() if r != "frames")
        print(f"    {k} ({shares['frames']} frames): {why}")
    print("  mean score of each query over the landmark's true pixels within 15 m (top three)")
    for k, shares in result["score_share_by_kind"].items():
        top = sorted(shares.items(), key=lambda item: -item[1])[:3]
        print(f"    {k}: " + ", ".join(f"{q} {s:.2f}" for q, s in top))
    print("  false triggers (default): what their blobs truly are, share of pixels (top three)")
    for k, shares in result["false_blob_truth_by_kind"].items():
        top = list(shares.items())[:3]
        placed = ", ".join(f"{n} by {how}" for how, n in result["false_placed_by_kind"][k].items())
        print(f"    {k}: " + ", ".join(f"{name} {s:.2f}" for name, s in top) + f" ({placed})")
    return result
