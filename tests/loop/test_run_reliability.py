"""Run folders: one run per folder however many runs finish at once; Ctrl-C and kills."""

from __future__ import annotations

import json
import os
import re
import signal
import threading

import pytest

from adverbnav.record.folder import publish
from tests.processes import Terminal, ctrl_c, finish, start, wait_until

DRIVE = ("run", "--scenario", "short_road", "--segmenter", "oracle", "--no-video",
         "--out", "runs")  # fmt: skip


def test_runs_finishing_at_once_under_one_name_get_one_folder_each(tmp_path):
    partials = []
    for i in range(8):
        partial = tmp_path / f"same.{i}.partial"
        partial.mkdir()
        (partial / "summary.json").write_text(json.dumps({"run": i}))
        partials.append(partial)
    finals: list = [None] * 8
    barrier = threading.Barrier(8)

    def publish_one(i: int) -> None:
        barrier.wait()
        finals[i] = publish(partials[i], tmp_path, "same")

    threads = [threading.Thread(target=publish_one, args=(i,)) for i in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(set(finals)) == 8
    for i, final in enumerate(finals):
        assert json.loads((final / "summary.json").read_text()) == {"run": i}
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f.name for f in finals)


def _folders(root):
    runs = root / "runs"
    return sorted(p for p in runs.iterdir()) if runs.is_dir() else []


def _valid(folder) -> bool:
    names = {p.name for p in folder.iterdir()}
    return {"plan.json", "trajectory.csv", "events.json", "summary.json"} <= names


@pytest.mark.slow
def test_two_runs_into_one_out_at_once_never_mix(tmp_path):
    speeds = ("slowly", "briskly")
    procs = [
        start(
            *DRIVE,
            "--max-time",
            "1",
            "--instruction",
            f"drive {s} on the asphalt road",
            cwd=tmp_path,
        )  # fmt: skip
        for s in speeds
    ]
    for proc in procs:
        code, out, err = finish(proc)
        assert code in (0, 1), err
    folders = _folders(tmp_path)
    assert len(folders) == 2 and all(_valid(f) for f in folders)
    caps = set()
    for folder in folders:
        plan = json.loads((folder / "plan.json").read_text())
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["per_leg"][0]["speed_cap"] == plan["legs"][0]["speed"]
        caps.add(plan["legs"][0]["speed"])
    assert caps == {1.5, 3.0}


def _driving(terminal: Terminal) -> bool:
    return re.search(r"short_road.*\d+/\d+", terminal.read()) is not None


@pytest.mark.slow
def test_ctrl_c_during_a_run_exits_130_with_a_valid_folder_that_says_interrupted(tmp_path):
    terminal = Terminal()
    proc = start(*DRIVE, "--instruction", "drive on the asphalt road", cwd=tmp_path,
                 stderr=terminal.slave)  # fmt: skip
    try:
        wait_until(lambda: _driving(terminal), "the drive to start", proc)
        ctrl_c(proc)
        code, out, _ = finish(proc)
        err = terminal.read()
    finally:
        terminal.close()
    assert code == 130, err
    assert "Traceback" not in err
    folders = _folders(tmp_path)
    assert len(folders) == 1 and _valid(folders[0]), folders
    summary = json.loads((folders[0] / "summary.json").read_text())
    assert summary["interrupted"] is True and summary["failure_cause"] == "interrupted"
    assert f"Run folder: runs/{folders[0].name}" in out


@pytest.mark.slow
def test_a_second_ctrl_c_leaves_a_valid_folder_or_nothing(tmp_path):
    terminal = Terminal()
    proc = start(*DRIVE, "--instruction", "drive on the asphalt road", cwd=tmp_path,
                 stderr=terminal.slave)  # fmt: skip
    try:
        wait_until(lambda: _driving(terminal), "the drive to start", proc)
        ctrl_c(proc)
        wait_until(lambda: bool(_folders(tmp_path)), "the run folder to be started", proc)
        ctrl_c(proc)
        code, _, _ = finish(proc)
        err = terminal.read()
    finally:
        terminal.close()
    assert code == 130, err
    assert "Traceback" not in err
    for folder in _folders(tmp_path):
        assert not folder.name.endswith(".partial"), folder
        assert _valid(folder)


@pytest.mark.slow
def test_a_killed_run_leaves_no_folder_that_looks_complete(tmp_path):
    terminal = Terminal()
    proc = start(*DRIVE, "--instruction", "drive on the asphalt road", cwd=tmp_path,
                 stderr=terminal.slave)  # fmt: skip
    try:
        wait_until(lambda: _driving(terminal), "the drive to start", proc)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        terminal.close()
    assert all(f.name.endswith(".partial") for f in _folders(tmp_path))
