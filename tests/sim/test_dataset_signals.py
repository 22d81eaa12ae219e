"""sim dataset stopped by Ctrl-C or killed: nothing half-written stays behind."""

from __future__ import annotations

import os
import signal
import stat

import pytest

from adverbnav.cli import main
from tests.processes import ctrl_c, finish, start, wait_until

ARGS = ("sim", "dataset", "--n", "100000", "--size", "32x24", "--out", "ds")


def _temps(folder):
    return [p for p in folder.iterdir() if p.name.startswith(".ds.")]


def _writing(folder) -> bool:
    return any((t / "images").is_dir() and any((t / "images").iterdir()) for t in _temps(folder))


@pytest.mark.slow
def test_ctrl_c_leaves_no_folder_and_no_temp_folder(tmp_path):
    proc = start(*ARGS, cwd=tmp_path)
    wait_until(lambda: _writing(tmp_path), "frames being written", proc)
    ctrl_c(proc)
    code, _, err = finish(proc)
    assert code == 130, err
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_killed_export_leaves_a_temp_folder_the_next_export_removes(tmp_path, monkeypatch):
    proc = start(*ARGS, cwd=tmp_path)
    wait_until(lambda: _writing(tmp_path), "frames being written", proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert _temps(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["sim", "dataset", "--n", "2", "--size", "32x24", "--out", "ds"]) == 0
    assert _temps(tmp_path) == []
    assert len(list((tmp_path / "ds" / "images").iterdir())) == 2


def test_an_exported_folder_gets_the_modes_of_the_umask(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    old = os.umask(0o022)
    try:
        assert main(["sim", "dataset", "--n", "1", "--size", "32x24", "--out", "ds"]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "ds").stat().st_mode) == 0o755
