"""The one executor: results in order, set-up once per worker, local processes and inline."""

from __future__ import annotations

import os

import pytest

from adverbnav import parallel
from adverbnav.errors import ConfigError

_STATE: dict = {}


def _setup(offset: int) -> None:
    _STATE["offset"] = offset
    _STATE["setups"] = _STATE.get("setups", 0) + 1


def _work(item: int) -> tuple[int, int, int]:
    """(item + the worker's offset, the worker's process id, how often it was set up)."""
    return item + _STATE["offset"], os.getpid(), _STATE["setups"]


def test_inline_runs_setup_once_and_teardown_after_the_last_item():
    _STATE.clear()
    done = []
    closed = []
    results = parallel.run(
        _work, iter(range(5)), setup=_setup, setup_args=(10,),
        teardown=lambda: closed.append(True), on_result=lambda item, r: done.append(item),
    )  # fmt: skip
    assert [r[0] for r in results] == [10, 11, 12, 13, 14]
    assert {r[1] for r in results} == {os.getpid()} and {r[2] for r in results} == {1}
    assert done == [0, 1, 2, 3, 4] and closed == [True]


def test_local_processes_give_results_in_order_and_set_up_each_worker_once():
    seen = []
    results = parallel.run(
        _work, (i for i in range(12)), workers=2, setup=_setup, setup_args=(100,),
        on_result=lambda item, r: seen.append(item),
    )  # fmt: skip
    assert [r[0] for r in results] == [100 + i for i in range(12)]
    assert sorted(seen) == list(range(12))
    pids = {r[1] for r in results}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2
    assert {r[2] for r in results} == {1}  # each worker was set up once


def test_bad_executor_or_worker_count_is_one_sentence():
    with pytest.raises(ConfigError, match="executor 'dask'"):
        parallel.run(_work, [1], executor="dask")
    with pytest.raises(ConfigError, match="--workers"):
        parallel.run(_work, [1], workers=0)
