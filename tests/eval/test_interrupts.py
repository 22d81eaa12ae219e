"""eval-seg stopped by Ctrl-C or killed: no traceback, no orphaned workers, resumable results."""

from __future__ import annotations

import os
import signal

import pytest

from tests.processes import alive, ctrl_c, descendants, finish, start, wait_until

ARGS = ("eval-seg", "--dataset", "sim:200000", "--segmenters", "oracle", "--size", "64x48",
        "--workers", "2", "--out", "scores")  # fmt: skip


def _rows(folder) -> int:
    csv = folder / "scores" / "per_image.csv"
    return len(csv.read_text().splitlines()) if csv.is_file() else 0


def _workers_busy(proc, folder) -> bool:
    return len(descendants(proc.pid)) >= 2 and _rows(folder) > 1


@pytest.mark.slow
def test_ctrl_c_stops_eval_seg_without_tracebacks_and_its_workers_exit(tmp_path):
    proc = start(*ARGS, cwd=tmp_path)
    wait_until(lambda: _workers_busy(proc, tmp_path), "workers scoring", proc)
    workers = descendants(proc.pid)
    ctrl_c(proc)
    code, _, err = finish(proc)
    assert code == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert err.strip().splitlines()[-1] == "adverbnav: interrupted"
    wait_until(lambda: not any(alive(pid) for pid in workers), "the workers to exit")
    assert _rows(tmp_path) > 1  # what was scored is kept for a resume


@pytest.mark.slow
def test_workers_die_when_eval_seg_is_killed(tmp_path):
    proc = start(*ARGS, cwd=tmp_path)
    wait_until(lambda: _workers_busy(proc, tmp_path), "workers scoring", proc)
    workers = descendants(proc.pid)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    wait_until(lambda: not any(alive(pid) for pid in workers), "the orphaned workers to exit")
