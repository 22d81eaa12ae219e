"""Watchdog and freshness gate."""

from __future__ import annotations

from adverbnav.bus.safety import FreshnessGate, Watchdog


class _Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_watchdog_names_silent_streams() -> None:
    clock = _Clock()
    dog = Watchdog(("camera", "odom"), timeout_s=0.5, clock=clock)
    clock.now += 0.4
    dog.feed("camera")
    assert dog.silent() == []
    clock.now += 0.2
    assert dog.silent() == ["odom"]
    clock.now += 0.4
    assert dog.silent() == ["camera", "odom"]
    dog.feed("camera")
    dog.feed("odom")
    assert dog.silent() == []


def test_gate_drops_repeats_out_of_order_and_stale() -> None:
    gate = FreshnessGate(max_age_s=0.5)
    assert gate.accept("camera", 1.0)
    assert not gate.accept("camera", 1.0)  # the same frame sent again
    assert not gate.accept("camera", 0.9)  # out of order
    assert gate.accept("odom", 0.95)
    assert gate.accept("camera", 1.1)
    assert not gate.accept("odom", 0.5)  # stale: 0.6 s behind the newest
    assert gate.dropped == {"camera": 2, "odom": 1}


def test_watchdog_counts_only_the_silence_while_waiting() -> None:
    clock = _Clock()
    dog = Watchdog(("camera",), timeout_s=0.5, clock=clock)
    clock.now += 2.0  # the node was busy computing
    busy_until = clock.now
    assert dog.silent() == ["camera"]
    assert dog.silent(waiting_since=busy_until) == []
    clock.now += 0.6
    assert dog.silent(waiting_since=busy_until) == ["camera"]
    assert FreshnessGate().last("odom") == float("-inf")
