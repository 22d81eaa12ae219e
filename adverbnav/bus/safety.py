"""Safety on the bus: a watchdog on the sensors and a freshness gate on every stream.

- ``Watchdog``: each watched stream must deliver a fresh message at least every
  ``timeout_s`` (wall clock, 0.5 s by default) while the node waits for it; ``silent()``
  names those that did not, and the drive node then commands zero until they are back.
- Odometry is also checked in robot time: a frame whose newest odometry is more than
  ``max_age_s`` older than the frame is not acted on (``Pilot``), the command is zero.
- ``FreshnessGate``: a message whose stamp is not newer than the last accepted one on its
  stream (out of order, or a repeat) or older than ``max_age_s`` behind the newest stamp seen
  on any stream (stale) is dropped, never acted on.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable

__all__ = ["FreshnessGate", "Watchdog"]


class Watchdog:
    """Which of the watched streams have been silent for longer than ``timeout_s``."""

    def __init__(
        self,
        streams: Iterable[str],
        timeout_s: float = 0.5,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.timeout_s = float(timeout_s)
        self._clock = clock
        start = clock()
        self._last = {name: start for name in streams}

    def feed(self, stream: str) -> None:
        """A fresh message arrived on ``stream``."""
        if stream in self._last:
            self._last[stream] = self._clock()

    def silent(self, waiting_since: float | None = None) -> list[str]:
        """Watched streams with no fresh message for more than ``timeout_s``; with
        ``waiting_since`` (a time of ``clock``) only the silence after it counts: a node busy
        computing is not listening, and a lock-step robot waits for it."""
        now = self._clock()
        start = float("-inf") if waiting_since is None else waiting_since
        return [n for n, last in self._last.items() if now - max(last, start) > self.timeout_s]

    def restart(self) -> None:
        """Count every stream as heard from now (after a planned pause)."""
        now = self._clock()
        for name in self._last:
            self._last[name] = now


class FreshnessGate:
    """Accepts a message only when its stamp moves its stream forward and is not stale."""

    def __init__(self, max_age_s: float = 0.5) -> None:
        self.max_age_s = float(max_age_s)
        self._last: dict[str, float] = {}
        self._newest = float("-inf")
        self.dropped: dict[str, int] = {}

    def last(self, stream: str) -> float:
        """Stamp of the last message accepted on ``stream`` (-inf when none)."""
        return self._last.get(stream, float("-inf"))

    def admits(self, stream: str, stamp: float) -> bool:
        """Whether :meth:`accept` would take ``stamp`` now (nothing recorded or counted)."""
        last = self._last.get(stream, float("-inf"))
        return not (stamp <= last or stamp < self._newest - self.max_age_s)

    def accept(self, stream: str, stamp: float) -> bool:
        """True when ``stamp`` (s) is newer than the stream's last and within ``max_age_s`` of
        the newest stamp seen; counts a drop otherwise."""
        if not self.admits(stream, stamp):
            self.dropped[stream] = self.dropped.get(stream, 0) + 1
            return False
        self._last[stream] = stamp
        self._newest = max(self._newest, stamp)
        return True
