"""The same commands in the MuJoCo world: `--world mujoco` on run, study and sim view."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from adverbnav.errors import ConfigError
from adverbnav.sim.worlds import make_sim
from tests.gl import gl  # noqa: F401

SHORT = str(Path(__file__).parent / "data" / "short_road.yaml")


def _cli(*args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "adverbnav", *args], capture_output=True, text=True, timeout=timeout
    )


def test_unknown_world_is_one_sentence_and_exit_2(tmp_path):
    out = _cli("run", "--scenario", SHORT, "--world", "unreal", "--instruction", "drive",
               "--out", str(tmp_path))  # fmt: skip
    assert out.returncode == 2 and "invalid choice: 'unreal'" in out.stderr
    assert "Traceback" not in out.stderr and not list(tmp_path.iterdir())
    with pytest.raises(ConfigError, match="raster, mujoco"):
        make_sim("unreal", SHORT)


@pytest.mark.usefixtures("gl")
def test_sim_view_renders_the_mujoco_world(tmp_path):
    out = _cli("sim", "view", SHORT, "--world", "mujoco", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"short_road_mujoco_{k}.png" for k in ("camera", "labels", "top")]


@pytest.mark.slow
@pytest.mark.usefixtures("gl")
def test_run_in_mujoco_succeeds_and_writes_the_folder(tmp_path):
    out = _cli("run", "--world", "mujoco", "--scenario", SHORT, "--segmenter", "oracle",
               "--instruction", "Drive on the asphalt road and stop at the parked car.",
               "--out", str(tmp_path))  # fmt: skip
    assert out.returncode == 0, out.stdout + out.stderr
    folder = Path(out.stdout.strip().splitlines()[-1].removeprefix("Run folder: "))
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["success"] is True and summary["world"] == "mujoco"
    assert (folder / "video.mp4").stat().st_size > 10_000


@pytest.mark.slow
@pytest.mark.usefixtures("gl")
def test_study_paper2_in_mujoco(tmp_path):
    table = tmp_path / "t.json"
    out = _cli("study", "paper2", "--world", "mujoco", "--seeds", "1", "--seed-start", "1000",
               "--variants", "full", "--segmenter", "oracle", "--json", str(table))  # fmt: skip
    assert out.returncode == 0, out.stdout + out.stderr
    row = json.loads(table.read_text())["full"]
    assert row["runs"] == 1 and row["seeds"] == [1000]
    assert row["success_rate"] == 1.0, row


@pytest.mark.slow
@pytest.mark.usefixtures("gl")
def test_demo_in_mujoco_drives_the_spoken_instruction_and_writes_the_video(tmp_path):
    out = _cli("demo", "--world", "mujoco", "--max-time", "10", "--out", str(tmp_path))
    assert out.returncode == 1, out.stdout + out.stderr  # stopped by --max-time, not failed
    assert "heard:" in out.stdout and "Leg 3: sandy road" in out.stdout
    assert "failed (time limit)" in out.stdout, out.stdout
    folder = Path(out.stdout.strip().splitlines()[-1].removeprefix("Run folder: "))
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["world"] == "mujoco" and summary["scenario"] == "paper_study2"
    assert summary["legs_completed"] >= 1  # the parked car sighted and passed in 3-D
    assert (folder / "video.mp4").stat().st_size > 10_000
