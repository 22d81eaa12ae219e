"""Landmark detection on post-processed class maps, with hysteresis (debounce).

A landmark counts as seen in a frame when its query wins a connected blob of at least
``min_pixels`` pixels whose bottom edge (where the object stands on the ground) projects to
within ``max_distance_m`` of the car and, when the scores are given, whose mean score of the
query reaches ``min_score`` (a blob that wins only narrowly is a guess, not a sighting). It
fires when it was seen in ``k`` of the last ``m`` frames, once: it re-arms only after
``rearm_frames`` frames without a sighting (or on ``reset()``), so one landmark gives one event.

A blob can be another object the segmenter takes for the landmark (a blue tent for a parked
car). Given a check (``adverbnav.perception.lookalike.LookalikeCheck``) the detector asks it,
on the frames where a blob would count, for the share of the blob on which the landmark
out-scores the other objects the segmenter knows; the blob counts only when that share reaches
``min_lead``. The blob's top edge is then the top of the part the landmark wins against those
objects and the sky, so that sky taken with a tower does not hide how tall it stands.

A blob whose bottom edge lies on or above the horizon shows no ground contact (a sign whose
thin pole the segmenter misses, a tank on legs). Given the object's typical height
(:func:`typical_height_m` knows common landmark words), its distance then comes from its top
edge instead: the range at which the ray through the top reaches that height. The same
happens when the blob is too short for the distance its bottom edge gives (a far object whose
bottom cell spills below the horizon). A blob so placed must reach down over
``min_extent_share`` of the rows between its top edge and where the object at that distance
meets the ground, unless the object stands on a thin support (:func:`reaches_ground`): a blob
high above the horizon, placed a few metres ahead by its top alone, is otherwise mostly sky,
canopy or roof that the segmenter gives the landmark.

A low object (typical height at most ``low_ratio`` camera heights) rises only a few pixels above
the horizon, where a blob of the ground about it looks the same: it needs ``low_k`` of the last
``low_m`` frames.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, replace
from itertools import islice
from typing import TYPE_CHECKING

import cv2
import numpy as np

from adverbnav.errors import ConfigError
from adverbnav.perception.landmark_words import reaches_ground, typical_height_m

if TYPE_CHECKING:
    from adverbnav.geometry.camera import Camera
    from adverbnav.perception.lookalike import Verdict

__all__ = [
    "LandmarkDetector",
    "LandmarkEvent",
    "LandmarkSettings",
    "Sighting",
    "find_blob",
    "largest_blob",
    "reaches_ground",
    "typical_height_m",
]


@dataclass(frozen=True)
class LandmarkSettings:
    """Thresholds of the landmark detector."""

    min_pixels: int = 30
    """Pixels (of a 320x240 map; scaled with the map's area) a blob needs to count."""
    k: int = 4
    """Frames with a sighting needed among the last ``m`` (4 of 6 with the gate at 0.62 gave a
    fifth fewer false triggers than 3 of 5 at 0.65 on fresh seeds, for 2 drive-bys in 384; see
    ``docs/perception.md``)."""
    m: int = 6
    """Length of the sliding window of frames."""
    low_ratio: float = 3.0
    """An object whose typical height is at most this many camera heights is low (0 = none;
    from the 0.28 m camera the fallen tree and the cone): it rises only a few pixels above the
    horizon, so its blob's shape cannot tell it from the ground about it, and it needs
    ``low_k`` of the last ``low_m`` frames instead. 8 of 10 for low objects gave 11 false
    triggers where 6 of 8 gave 12 and 4 of 6 gave 15 on fresh seeds, for one drive-by in 384;
    see ``docs/perception-real.md``, rules 16 and 17."""
    low_k: int = 8
    """Frames with a sighting needed among the last ``low_m`` for a low object."""
    low_m: int = 10
    """Length of the sliding window for a low object."""
    max_distance_m: float = 15.0
    """Farthest ground distance (m) of the blob's bottom edge that counts as a sighting."""
    rearm_frames: int = 20
    """Frames without a sighting after which the same landmark may fire again."""
    min_score: float = 0.62
    """Least mean score of the query over the blob (checked where ``update`` gets scores)."""
    min_height_share: float = 0.5
    """Share of the landmark's typical height its blob must reach at the distance of its bottom
    edge for that distance to stand (else the top edge places it; see :func:`find_blob`)."""
    min_lead: float = 0.3
    """Least share of the blob's pixels on which the landmark must out-score every look-alike
    object (checked where ``update`` gets a :class:`LookalikeCheck`). Not 0.5: ``lseg-mini``
    gives a blue parked car's pixels to ``blue tent`` as often as not (study 2's car: 0.17-0.6
    over its approach), so only a blob that is mostly another object is turned down."""
    min_extent_share: float = 0.6
    """Least share of the rows from a blob's top edge down to where the object meets the
    ground, at the distance its top gives, that the blob must cover when it is placed by its
    top (0 = off; objects on thin supports are exempt). On fresh seeds it gave a quarter fewer
    false triggers (canopy and roofs placed by their top) for one drive-by in 384; see
    ``docs/perception.md``."""

    def __post_init__(self) -> None:
        if not 1 <= self.k <= self.m:
            raise ConfigError(f"Landmark k={self.k} must lie between 1 and m={self.m}.")
        if not 1 <= self.low_k <= self.low_m:
            raise ConfigError(
                f"Landmark low_k={self.low_k} must lie between 1 and low_m={self.low_m}."
            )
        if self.low_ratio < 0.0:
            raise ConfigError(f"Landmark low_ratio={self.low_ratio} must be 0 (off) or more.")
        if not 0.0 <= self.min_score <= 1.0:
            raise ConfigError(f"Landmark min_score={self.min_score} must lie in [0, 1].")
        if not 0.0 <= self.min_lead <= 1.0:
            raise ConfigError(f"Landmark min_lead={self.min_lead} must lie in [0, 1].")
        if not 0.0 <= self.min_extent_share <= 1.0:
            raise ConfigError(
                f"Landmark min_extent_share={self.min_extent_share} must lie in [0, 1]."
            )
        if not 0.0 <= self.min_height_share <= 1.0:
            raise ConfigError(
                f"Landmark min_height_share={self.min_height_share} must lie in [0, 1]."
            )
        if self.min_pixels < 1 or self.max_distance_m <= 0 or self.rearm_frames < 1:
            raise ConfigError(
                "Landmark min_pixels, max_distance_m and rearm_frames must be positive; got "
                f"{self.min_pixels}, {self.max_distance_m}, {self.rearm_frames}."
            )

    def pixels_needed(self, map_size: int) -> int:
        """``min_pixels`` scaled from a 320x240 map to a map of ``map_size`` pixels."""
        return max(1, round(self.min_pixels * map_size / (320 * 240)))


@dataclass(frozen=True)
class Sighting:
    """The largest blob of a query in one frame."""

    pixels: int
    """Area of the blob (px)."""
    bottom: tuple[float, float]
    """(u, v) pixel at the middle of the blob's bottom edge."""
    ground: tuple[float, float]
    """Vehicle-frame ground point (x forward, y left; m) under the bottom edge; NaN if none."""
    distance_m: float
    """Ground distance from the rear axle to ``ground`` (m); inf when it misses the ground."""
    score: float = math.nan
    """Mean score of the query over the blob; NaN when no scores were given."""
    distance_from: str = "none"
    """``contact`` (the bottom edge meets the ground), ``top`` (the top edge and the object's
    typical height, for a blob above the horizon or too short for its contact distance) or
    ``none`` (no distance)."""
    at_side: bool = False
    """The blob touches the left or right edge of the frame: the object runs out of view there,
    so its lowest visible pixel need not be where it meets the ground (a landmark beside the
    car, whose base has left the frame, looks as far as its upper body)."""
    lead: float = math.nan
    """Share of the blob's pixels on which the landmark out-scores every look-alike object
    (:class:`LookalikeCheck`); NaN when not checked."""
    extent: float = math.nan
    """For a blob placed by its top edge, the share of the rows from that edge down to where
    the object meets the ground that the blob covers; NaN otherwise (or on a thin support)."""
    stands: float = math.nan
    """For a blob placed by its bottom edge, how tall it stands there as a multiple of the
    object's typical height; NaN otherwise (no height known, or its top cut off by the
    frame)."""

    def counts(self, settings: LandmarkSettings, map_size: int) -> bool:
        """Whether this blob is big and sure enough to be a sighting (distance aside)."""
        sure = math.isnan(self.score) or self.score >= settings.min_score
        leads = math.isnan(self.lead) or self.lead >= settings.min_lead
        whole = math.isnan(self.extent) or self.extent >= settings.min_extent_share
        return sure and leads and whole and self.pixels >= settings.pixels_needed(map_size)


@dataclass(frozen=True)
class LandmarkEvent:
    """A landmark that fired."""

    query_index: int
    """Index of the landmark's query in the class map."""
    distance_m: float
    """Ground distance to the landmark's bottom edge in the firing frame (m)."""
    ground: tuple[float, float]
    """Vehicle-frame ground point of the bottom edge (m)."""
    pixels: int
    """Area of the blob in the firing frame (px)."""
    frame: int
    """Index of the firing frame (counted by ``update`` calls since the last reset)."""


def find_blob(
    class_map: np.ndarray,
    query_index: int,
    camera: Camera | None = None,
    scores: np.ndarray | None = None,
    height_m: float | None = None,
    min_height_share: float = 0.5,
    grounded: bool = True,
) -> Sighting:
    """The largest 8-connected blob of ``query_index`` and where its bottom meets the ground.

    ``camera`` is a :class:`adverbnav.geometry.camera.Camera`; pixel coordinates are scaled
    when the class map's size differs from the camera's. Without a camera the distance is inf.
    ``scores`` (the query's score per pixel, shaped like ``class_map``, e.g. the pooled
    confidence) gives the blob's mean score. ``height_m``, the object's typical height, gives
    a distance from the blob's top edge when its bottom edge does not reach the ground, or
    when at the distance of its bottom edge the blob would stand lower than
    ``min_height_share`` of that height (the landmark's output cells are 4 px, and one cell
    spilling below the horizon puts a landmark 25 m away at 8 m: the short blob betrays it).
    A top edge on the first row (cut off by the frame) keeps the bottom edge's distance. A blob
    placed by its top gets its ``extent`` unless ``grounded`` is off (a thin support).
    """
    blob = largest_blob(class_map, query_index)
    return _describe(blob, camera, scores, height_m, min_height_share, grounded=grounded)


def _describe(
    blob: np.ndarray | None,
    camera: Camera | None,
    scores: np.ndarray | None,
    height_m: float | None,
    min_height_share: float,
    top: np.ndarray | None = None,
    grounded: bool = True,
) -> Sighting:
    """The :class:`Sighting` of a blob's mask (None: no blob; see :func:`find_blob`); ``top``,
    a part of the blob, gives its top edge instead."""
    if blob is None:
        return Sighting(0, (math.nan, math.nan), (math.nan, math.nan), math.inf)
    rows, cols = np.nonzero(blob)
    area = int(rows.size)
    score = math.nan
    if scores is not None:
        scores = np.asarray(scores)
        if scores.shape != blob.shape:
            raise ConfigError(
                f"Landmark scores of shape {scores.shape} do not match the class map's {blob.shape}."
            )
        score = float(scores[blob].mean())
    bottom_row = int(rows.max())
    u = float(cols[rows == bottom_row].mean())
    v = float(bottom_row) + 0.5  # the lower edge of the bottom row (pixel centres are integers)
    ground = (math.nan, math.nan)
    distance = math.inf
    source = "none"
    extent = math.nan
    stands = math.nan
    if camera is not None:
        h, w = blob.shape
        sx = camera.width / w
        sy = camera.height / h
        point = camera.pixel_to_ground((u + 0.5) * sx - 0.5, (v + 0.5) * sy - 0.5)[0]
        if np.all(np.isfinite(point)):
            ground = (float(point[0]), float(point[1]))
            distance = float(math.hypot(*ground))
            source = "contact"
        if height_m is not None:
            top_rows, top_cols = (rows, cols) if top is None else np.nonzero(top)
            top_row = int(top_rows.min())
            u_top = float(top_cols[top_rows == top_row].mean())
            # the ray through the upper edge of the top row, in camera pixels
            top_ray = camera.rays((u_top + 0.5) * sx - 0.5, top_row * sy - 0.5)[0]
            too_short = (
                source == "contact"
                and top_row > 0
                and _height_at(camera, top_ray, ground) < min_height_share * height_m
            )
            if source == "none" or too_short:
                ground, distance, source = _placed_by_top(camera, top_ray, height_m)
                if source == "top" and grounded:
                    extent = _extent(camera, ground, top_row, bottom_row, sy, h)
            elif top_row > 0:
                stands = _height_at(camera, top_ray, ground) / height_m
    at_side = bool(cols.min() == 0 or cols.max() == blob.shape[1] - 1)
    return Sighting(
        area, (u, v), ground, distance, score, source, at_side, extent=extent, stands=stands
    )


def largest_blob(class_map: np.ndarray, query_index: int) -> np.ndarray | None:
    """Boolean mask of the largest 8-connected blob of ``query_index``; None when it is absent."""
    mask = (np.asarray(class_map) == query_index).astype(np.uint8)
    if not mask.any():
        return None
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    return labels == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))


def _placed_by_top(
    camera: Camera, top_ray: np.ndarray, height_m: float
) -> tuple[tuple[float, float], float, str]:
    """Ground point, distance and source of an object ``height_m`` tall whose top is on
    ``top_ray``; no distance when the ray never climbs to that height."""
    rise = height_m - float(camera.position[2])
    if top_ray[2] <= 1e-9 or rise <= 0.0:
        return (math.nan, math.nan), math.inf, "none"
    t = rise / float(top_ray[2])
    ground = (
        float(camera.position[0] + t * top_ray[0]),
        float(camera.position[1] + t * top_ray[1]),
    )
    return ground, float(math.hypot(*ground)), "top"


def _extent(
    camera: Camera,
    ground: tuple[float, float],
    top_row: int,
    bottom_row: int,
    row_px: float,
    rows: int,
) -> float:
    """Share of the rows from the upper edge of ``top_row`` down to where ``ground`` appears
    (the frame's lower edge at the most) that the blob, ending with ``bottom_row``, covers."""
    v = float(camera.ground_to_pixel(np.array([ground]))[0, 1])
    contact = rows if not math.isfinite(v) else min((v + 0.5) / row_px, float(rows))
    return float(min(1.0, (bottom_row + 1 - top_row) / max(contact - top_row, 1e-9)))


def _height_at(camera: Camera, ray: np.ndarray, ground: tuple[float, float]) -> float:
    """Height (m) at which ``ray`` passes above the ground point ``ground``."""
    reach = math.hypot(ground[0] - camera.position[0], ground[1] - camera.position[1])
    return float(camera.position[2] + reach * ray[2] / max(math.hypot(ray[0], ray[1]), 1e-9))


class LandmarkDetector:
    """Feeds on one post-processed class map per frame; returns an event when a landmark fires.

    ``update(class_map, query_index, camera, scores, height_m, check) -> LandmarkEvent | None``.
    """

    def __init__(self, settings: LandmarkSettings | None = None) -> None:
        self.settings = settings or LandmarkSettings()
        self.reset()

    def reset(self) -> None:
        """Forget the window and re-arm (e.g. when the plan moves to the next landmark)."""
        self._window: deque[bool] = deque(maxlen=max(self.settings.m, self.settings.low_m))
        self._armed = True
        self._unseen = 0
        self._frame = -1
        self._query: int | None = None
        self.last_sighting: Sighting | None = None

    def update(
        self,
        class_map: np.ndarray,
        query_index: int,
        camera: Camera | None = None,
        scores: np.ndarray | None = None,
        height_m: float | None = None,
        check: Callable[[np.ndarray], Verdict] | None = None,
        grounded: bool = True,
    ) -> LandmarkEvent | None:
        """Add one frame; the event when the landmark fires in it, else None.

        ``scores``: the query's score per pixel (e.g. ``pool(...).confidence``, which inside
        the query's blob is its pooled score); without it the ``min_score`` gate is off.
        ``height_m``: the landmark's typical height (``typical_height_m(query)``), for blobs
        above the horizon or too short for their bottom edge's distance (see
        :func:`find_blob`); without it a blob above the horizon has no distance.
        ``check(blob mask) -> Verdict`` (a :class:`LookalikeCheck` bound to the frame) is asked
        on the frames where the blob would otherwise count; the blob then needs its lead, and its
        top edge is that of the part the landmark owns. Without it there is no such gate.
        ``grounded`` off (``reaches_ground(query)``: a thin support) exempts a blob placed by
        its top from ``min_extent_share``.
        """
        cfg = self.settings
        if self._query is not None and query_index != self._query:
            self.reset()
        self._query = query_index
        self._frame += 1
        class_map = np.asarray(class_map)
        if class_map.ndim != 2:
            raise ConfigError(
                f"LandmarkDetector.update needs a 2-D class map, got shape {class_map.shape}."
            )
        blob = largest_blob(class_map, query_index)
        sighting = _describe(
            blob, camera, scores, height_m, cfg.min_height_share, grounded=grounded
        )
        seen = sighting.counts(cfg, class_map.size) and (
            camera is None or sighting.distance_m <= cfg.max_distance_m
        )
        if seen and check is not None:
            verdict = check(blob)
            if verdict.own is not None and height_m is not None:
                sighting = _describe(
                    blob, camera, scores, height_m, cfg.min_height_share, verdict.own, grounded
                )
            sighting = replace(sighting, lead=float(verdict.lead))
            seen = sighting.counts(cfg, class_map.size) and (
                camera is None or sighting.distance_m <= cfg.max_distance_m
            )
        self.last_sighting = sighting
        self._window.append(seen)
        self._unseen = 0 if seen else self._unseen + 1
        if not self._armed and self._unseen >= cfg.rearm_frames:
            self._armed = True
            self._window.clear()
        low = (
            camera is not None
            and height_m is not None
            and height_m <= cfg.low_ratio * float(camera.position[2])
        )
        k, m = (cfg.low_k, cfg.low_m) if low else (cfg.k, cfg.m)
        if self._armed and seen and sum(islice(reversed(self._window), m)) >= k:
            self._armed = False
            return LandmarkEvent(
                query_index, sighting.distance_m, sighting.ground, sighting.pixels, self._frame
            )
        return None
