"""`drive`, `sim serve`, `replay`: a user's mistake is one sentence and exit status 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from adverbnav.cli import main


def _error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("adverbnav: error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_replay_of_a_missing_bag(tmp_path: Path, capsys) -> None:
    err = _error(capsys, ["replay", str(tmp_path / "none.mcap"), "--instruction", "drive on the road",
                          "--out", str(tmp_path)])  # fmt: skip
    assert "does not exist" in err


def test_replay_needs_a_plan(tmp_path: Path, capsys) -> None:
    err = _error(capsys, ["replay", str(tmp_path), "--out", str(tmp_path)])
    assert "--plan FILE, --instruction or --audio" in err


def test_bad_topic_and_datum(tmp_path: Path, capsys) -> None:
    err = _error(
        capsys, ["drive", "--plan", "x.json", "--topic", "kamera=/cam", "--out", str(tmp_path)]
    )
    assert "must be NAME=/topic" in err
    err = _error(capsys, ["replay", str(tmp_path), "--plan", "x.json", "--datum", "north"])
    assert "--datum 'north'" in err


def test_missing_plan_file(tmp_path: Path, capsys) -> None:
    err = _error(capsys, ["drive", "--plan", str(tmp_path / "plan.json"), "--out", str(tmp_path)])
    assert "does not exist" in err


def test_no_camera_info_is_one_sentence(tmp_path: Path, capsys, ros_domain: int) -> None:
    plan = tmp_path / "plan.json"
    plan.write_text('{"legs": [{"terrain": ["asphalt road"], "speed": 1.0}]}')
    err = _error(capsys, ["drive", "--plan", str(plan), "--out", str(tmp_path),
                          "--camera-info-timeout", "0.5", "--segmenter", "oracle"])  # fmt: skip
    assert "No CameraInfo on /camera/camera_info" in err
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".partial")]


def test_sim_serve_is_registered(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["sim", "serve", "--help"])
    assert "--scenario" in capsys.readouterr().out
