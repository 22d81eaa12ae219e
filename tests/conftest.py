"""Suite-wide setup."""

from __future__ import annotations

import signal

import pytest


def pytest_configure(config: pytest.Config) -> None:
    """Give Ctrl-C its default handler when the suite was started with SIGINT ignored.

    A shell starts background jobs (``cmd &``, ``nohup``) with SIGINT ignored, and every child
    inherits that; the tests that send Ctrl-C to a loop or to a ``run``/``drive`` process then
    wait forever. The handler set here is reset to the default in the processes tests start.
    """
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
