"""The landmark that ends a leg: sighting it, placing it along the road, and the leg-ending rule.

Perception's :class:`~adverbnav.perception.landmarks.LandmarkDetector` (blobs, debounce, the
look-alike check) decides that the landmark is seen; this module turns sightings into a place
along the distance driven (the odometer) and says when the car is level with it.

- The first sighting must pass the look-alike check: asked beside the other objects the
  segmenter knows, the landmark must out-score all of them on ``min_lead`` of its blob.
- Sightings are placed by their bottom edge only (no typical height: a blob above the horizon
  gets no distance, so a far look-alike is never placed a few metres ahead again and again).
  A landmark whose base the segmenter misses is therefore never sighted here.
- Once placed, sightings near enough to trust (``trusted_m``) and not cut off by the side of
  the frame refine the place: it is the median of the last ``sightings`` of them.
- Level means the forward coordinate, not the range: a landmark 5 m ahead and 5 m to the side
  is passed after 5 m.
- While a leg's landmark is unsighted, the later legs' landmarks are watched too
  (:class:`LookAhead`): one of them seen first ends the legs before its own. Since one such
  sighting skips a whole leg, it must be near (``look_ahead_m``) and, given the object's
  typical height, tall enough for that distance: a far rock whose bottom cell spills below
  the horizon reads 10 m by its bottom edge, but stands far too short for it; and a blob
  placed by its top must reach down most of the way to the ground (perception's
  ``min_extent_share``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from adverbnav.geometry.camera import Camera
from adverbnav.perception.landmarks import (
    LandmarkDetector,
    LandmarkEvent,
    LandmarkSettings,
    Sighting,
    find_blob,
    reaches_ground,
    typical_height_m,
)
from adverbnav.perception.lookalike import LookalikeCheck, Verdict
from adverbnav.perception.postprocess import PooledResult
from adverbnav.perception.segmenter import Segmenter

__all__ = ["LandmarkTracker", "LookAhead", "TrackSettings"]


@dataclass(frozen=True)
class TrackSettings:
    """How a leg's landmark is sighted and placed."""

    detector: LandmarkSettings = field(
        default_factory=lambda: LandmarkSettings(min_pixels=60, max_distance_m=60.0)
    )
    """Detection: a blob big enough to be near (its ground distance is a poor guess from a
    camera this low, so the range gate is wide)."""
    ahead_max_m: float = 15.0
    """A sighted landmark is taken to be at most this far ahead (m); later sightings refine it."""
    trusted_m: float = 10.0
    """Sightings this near refine where a sighted landmark stands (m)."""
    sightings: int = 5
    """Latest trusted sightings whose median places a tracked landmark."""
    look_ahead_m: float = 15.0
    """Farthest a later leg's landmark may be sighted to skip the legs before it (m)."""
    typical_heights: bool = False
    """Give the detector the landmark's typical height (the later legs' trackers)."""

    def look_ahead(self) -> TrackSettings:
        """The settings of a later leg's tracker: the range gate at ``look_ahead_m`` and the
        typical height (see the module doc)."""
        detector = replace(self.detector, max_distance_m=self.look_ahead_m)
        return replace(self, detector=detector, typical_heights=True)


class LandmarkTracker:
    """Sights one landmark at a time and keeps where it stands along the odometer (m).

    ``forward_offset_m``: how far ahead of the rear axle the car's front is (distances end
    there). ``check_lookalikes`` off skips the look-alike check (for a segmenter handed the
    true labels, which cannot take one object for another).
    """

    def __init__(
        self,
        camera: Camera,
        segmenter: Segmenter,
        forward_offset_m: float,
        settings: TrackSettings | None = None,
        check_lookalikes: bool = True,
    ) -> None:
        self.camera = camera
        self.segmenter = segmenter
        self.forward_offset_m = forward_offset_m
        self.settings = settings or TrackSettings()
        self.check_lookalikes = check_lookalikes
        self._lookalikes: LookalikeCheck | None = None
        self.reset()

    def reset(self) -> None:
        """Forget the landmark (a new leg, or a new run)."""
        self.detector = LandmarkDetector(self.settings.detector)
        self.placed_at: float | None = None
        """Odometer reading (m) at which the car is level with the landmark; None: unsighted."""
        self._sightings: list[float] = []

    def update(
        self,
        image: np.ndarray,
        pooled: PooledResult,
        query_index: int,
        landmark: str,
        odometer: float,
    ) -> LandmarkEvent | None:
        """Add one frame; the event of the first sighting, else None (later frames refine)."""
        if self.placed_at is not None:
            self._refine(pooled, query_index, odometer)
            return None
        check = None
        if self.check_lookalikes:
            lookalikes = self._lookalike_check(landmark)

            def check(blob: np.ndarray) -> Verdict:
                return lookalikes(image, blob)

        height = typical_height_m(landmark) if self.settings.typical_heights else None
        seen = self.detector.update(
            pooled.class_map,
            query_index,
            self.camera,
            pooled.confidence,
            height,
            check,
            reaches_ground(landmark),
        )
        if seen is not None:
            self.placed_at = odometer + self.ahead(seen)
            self._sightings = []
        return seen

    def remaining(self, odometer: float) -> float | None:
        """Distance (m) still to drive to be level with the landmark; None while unsighted."""
        return None if self.placed_at is None else self.placed_at - odometer

    def ahead(self, seen: Sighting | LandmarkEvent) -> float:
        """How far the car still has to drive to be level with a landmark sighted at ``seen``
        (its bottom edge's vehicle-frame ground point), within [0, ``ahead_max_m``]."""
        forward = seen.ground[0] if math.isfinite(seen.ground[0]) else seen.distance_m
        return float(np.clip(forward - self.forward_offset_m, 0.0, self.settings.ahead_max_m))

    def _refine(self, pooled: PooledResult, query_index: int, odometer: float) -> None:
        """Re-place the landmark from a sighting near enough to trust.

        The score gate guards the first sighting only: near a landmark already sighted, a blob
        of its query is far likelier to be it, and the median handles a stray one.
        """
        s = self.settings
        sighting = find_blob(pooled.class_map, query_index, self.camera)
        if (
            sighting.counts(s.detector, pooled.class_map.size)
            and sighting.distance_m <= s.trusted_m
            and not sighting.at_side
        ):
            self._sightings.append(odometer + self.ahead(sighting))
            self.placed_at = float(np.median(self._sightings[-s.sightings :]))

    def _lookalike_check(self, landmark: str) -> LookalikeCheck:
        if self._lookalikes is None or self._lookalikes.landmark != landmark:
            self._lookalikes = LookalikeCheck(self.segmenter, landmark)
        return self._lookalikes


class LookAhead:
    """Trackers of the later legs' landmarks, watched while the current leg's is unsighted:
    one sighted first means the current leg's landmark was missed (or never there)."""

    def __init__(self, make: Callable[[], LandmarkTracker]) -> None:
        self._make = make
        self.trackers: dict[str, LandmarkTracker] = {}

    def reset(self) -> None:
        """Forget every later landmark (a new run)."""
        self.trackers = {}

    def watch(
        self,
        image: np.ndarray,
        pooled: PooledResult,
        queries: list[str],
        names: list[str],
        odometer: float,
    ) -> tuple[str, LandmarkTracker, LandmarkEvent] | None:
        """Add one frame for each of ``names`` (in order); (name, its tracker, the sighting)
        of the first one sighted, else None."""
        for name in names:
            tracker = self.trackers.get(name)
            if tracker is None:
                tracker = self.trackers[name] = self._make()
            seen = tracker.update(image, pooled, queries.index(name), name, odometer)
            if seen is not None:
                return name, tracker, seen
        return None

    def keep(self, names: list[str]) -> None:
        """Drop the trackers of landmarks no longer ahead."""
        self.trackers = {n: k for n, k in self.trackers.items() if n in names}
