"""Every bus test talks DDS on the loopback only, in a domain of its own."""

from __future__ import annotations

import os

import pytest


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> int:
    """A ROS_DOMAIN_ID no other test process uses at the same time; loopback configuration."""
    from adverbnav.bus.dds import LOOPBACK_URI

    # 1..100: the ports of domains above 101 fall in Linux's ephemeral range (ROS 2's advice)
    domain = 1 + os.getpid() % 100
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    monkeypatch.setenv("CYCLONEDDS_URI", LOOPBACK_URI)
    return domain
