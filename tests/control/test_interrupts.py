"""Ctrl-C during a solve is raised after it, never swallowed by CasADi."""

from __future__ import annotations

import os
import signal
import threading

import numpy as np
import pytest

from adverbnav.control import Mhe, Mpc
from adverbnav.messages import Measurement


def _interrupt_soon() -> threading.Timer:
    timer = threading.Timer(0.02, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_in_a_loop_of_mpc_steps_always_interrupts(mpc: Mpc) -> None:
    state = np.array([0.0, 0.0, 0.0, 1.0, 0.0])
    for trial in range(10):
        timer = _interrupt_soon()
        with pytest.raises(KeyboardInterrupt):
            for _ in range(100_000):
                mpc.step(state, np.array([10.0, float(trial % 3)]), 2.0)
        timer.join()


def test_ctrl_c_in_a_loop_of_mhe_steps_always_interrupts(mhe: Mhe) -> None:
    for _ in range(5):
        timer = _interrupt_soon()
        with pytest.raises(KeyboardInterrupt):
            for k in range(100_000):
                t = 0.1 * k
                mhe.step(Measurement(t=t, x=t, y=0.0, yaw=0.0, speed=1.0), np.zeros(2), 0.1)
        timer.join()


def test_workers_that_ignore_ctrl_c_keep_ignoring_it_during_a_solve(mpc: Mpc) -> None:
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        os.kill(os.getpid(), signal.SIGINT)
        solution = mpc.step(np.array([0.0, 0.0, 0.0, 1.0, 0.0]), np.array([10.0, 0.0]), 2.0)
        assert solution.ok
    finally:
        signal.signal(signal.SIGINT, previous)
