"""The closed loop on small scenarios: success, leg switches, failures, run folders."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop
from adverbnav.loop.study import ablate
from adverbnav.perception.segmenter import create

SHORT = str(Path(__file__).parent / "data" / "short_road.yaml")
FOLDER_FILES = {
    "plan.json",
    "trajectory.csv",
    "events.json",
    "summary.json",
    "topview.png",
    "speed.png",
}


def _config(**kw):
    base = dict(
        scenario=SHORT, seed=1, segmenter="oracle", progress=False, video=False, plots=False
    )
    base.update(kw)
    return RunConfig(**base)


def test_navigator_never_imports_the_simulator():
    package = Path(__file__).resolve().parents[2] / "adverbnav" / "navigator"
    names = []
    for source in [*package.glob("*.py"), package.parent / "messages.py"]:
        tree = ast.parse(source.read_text())
        names += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert "adverbnav.perception.landmarks" in names  # the scan sees the package's imports
    assert not [n for n in names if n.startswith(("adverbnav.sim", "adverbnav.loop"))]
    code = "import sys, adverbnav.navigator; print(any(m.startswith('adverbnav.sim') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.slow
def test_short_scenario_succeeds_and_switches_leg_and_cap(tmp_path):
    plan = RulesParser().parse(
        "Drive quickly on the asphalt road until you pass the parked car, then slow down."
    )
    result = run_closed_loop(plan, _config(plots=True, video=True), tmp_path)
    summary = result.summary
    assert summary["success"], summary
    events = json.loads((result.folder / "events.json").read_text())
    kinds = [e["kind"] for e in events if e["source"] == "navigator"]
    assert "landmark" in kinds and "leg_switch" in kinds
    rows = np.genfromtxt(
        result.folder / "trajectory.csv", delimiter=",", names=True, dtype=None, encoding=None
    )
    leg = rows["leg"]
    assert set(leg) == {0, 1}
    assert rows["leg_speed"][leg == 0].max() == pytest.approx(3.0)
    assert rows["leg_speed"][leg == 1].max() == pytest.approx(1.5)
    late = rows["t"] > rows["t"][leg == 1][0] + 2.0
    assert rows["v"][late & (leg == 1)].max() <= 1.5 + 0.1
    assert {p.name for p in result.folder.iterdir()} >= FOLDER_FILES
    assert any(p.suffix in (".mp4", ".gif") for p in result.folder.iterdir())


@pytest.mark.slow
def test_stop_at_the_last_landmark(tmp_path):
    plan = RulesParser().parse("Drive on the asphalt road and stop at the parked car.")
    summary = run_closed_loop(plan, _config(), None).summary
    assert summary["success"], summary
    assert summary["legs_completed"] == 1
    assert summary["distance_m"] < 35.0


@pytest.mark.slow
def test_lost_terrain_ends_in_a_safe_stop_with_a_complete_folder(tmp_path):
    plan = RulesParser().parse("Drive slowly on the sandy road.")
    result = run_closed_loop(plan, _config(plots=True), tmp_path)
    summary = result.summary
    assert not summary["success"]
    assert summary["failure_cause"] == "preferred terrain lost"
    assert {p.name for p in result.folder.iterdir()} >= FOLDER_FILES


class _InterruptAfter:
    """The oracle, but Ctrl-C arrives after a number of frames (as from a user)."""

    name = "interrupting"

    def __init__(self, frames: int) -> None:
        self.inner = create("oracle")
        self.left = frames

    def provide_truth(self, *truth):
        self.inner.provide_truth(*truth)

    def segment(self, image, queries):
        self.left -= 1
        if self.left < 0:
            raise KeyboardInterrupt
        return self.inner.segment(image, queries)

    def close(self):
        self.inner.close()


def test_interrupt_leaves_a_complete_folder(tmp_path):
    plan = RulesParser().parse("Drive on the asphalt road.")
    with pytest.raises(KeyboardInterrupt) as stop:
        run_closed_loop(plan, _config(plots=True), tmp_path, segmenter=_InterruptAfter(20))
    folder = stop.value.result.folder
    assert {p.name for p in folder.iterdir()} >= FOLDER_FILES
    assert json.loads((folder / "summary.json").read_text())["interrupted"] is True
    assert not list(tmp_path.glob("*.partial"))


def test_ablations_change_only_what_they_name():
    plan = RulesParser().parse(
        "Start briskly on the asphalt road. When you pass the parked car, slow down. "
        "After the animal sculpture take the sandy road."
    )
    assert [leg.speed for leg in ablate(plan, "no_adverbs").legs] == [3.0, 3.0, 3.0]
    assert all(leg.terrain == [] for leg in ablate(plan, "no_terrain").legs)
    assert [leg.until for leg in ablate(plan, "no_terrain").legs] == [
        leg.until for leg in plan.legs
    ]


@pytest.mark.slow
def test_without_adverbs_the_car_skids_off_in_the_mountain_section():
    plan = RulesParser().parse(
        "Start briskly on the asphalt road. When you pass the parked car, slow down. "
        "After the animal sculpture take the sandy road."
    )
    config = _config(scenario="paper_study2", seed=3)
    summary = run_closed_loop(ablate(plan, "no_adverbs"), config).summary
    assert not summary["success"]
    assert summary["failure_cause"] == "skid_off"


@pytest.mark.slow
def test_study_sweep_runs_on_ray(tmp_path):
    from adverbnav.loop import study

    plan = RulesParser().parse("Drive on the asphalt road and stop at the parked car.")
    table = study.paper2(
        plan, seeds=1, executor="ray", segmenter="oracle", variants=("full", "no_adverbs"),
        scenario=SHORT,
    )  # fmt: skip
    assert table["full"]["success_rate"] == 1.0
    assert table["no_adverbs"]["runs"] == 1


@pytest.mark.slow
def test_run_command_prints_the_folder_last(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "adverbnav", "run", "--scenario", SHORT, "--segmenter", "oracle",
         "--instruction", "Drive on the asphalt road and stop at the parked car.",
         "--out", str(tmp_path), "--no-video"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    last = out.stdout.strip().splitlines()[-1]
    assert last.startswith("Run folder: ")
    folder = Path(last.removeprefix("Run folder: "))
    assert json.loads((folder / "summary.json").read_text())["success"] is True


def test_run_command_rejects_a_missing_instruction(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "adverbnav", "run", "--scenario", SHORT, "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2
    assert "--instruction" in out.stderr and "Traceback" not in out.stderr
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_short_scenario_succeeds_with_the_shipped_segmenter(tmp_path):
    plan = RulesParser().parse(
        "Drive quickly on the asphalt road until you pass the parked car, then slow down."
    )
    summary = run_closed_loop(plan, _config(segmenter="lseg-mini"), None).summary
    assert summary["success"], summary
    assert summary["legs_completed"] == 2


class _CheckFails:
    """lseg-mini, except that asking it about look-alike objects raises (a backend that
    breaks on the look-alike check's second call)."""

    name = "check-fails"

    def __init__(self) -> None:
        self.inner = create("lseg-mini")

    def segment(self, image, queries):
        if "blue tent" in queries:
            raise RuntimeError("the backend broke")
        return self.inner.segment(image, queries)

    def close(self):
        self.inner.close()


def test_a_failing_lookalike_check_ends_in_a_safe_stop():
    plan = RulesParser().parse("Drive on the asphalt road until the parked car, then slow down.")
    summary = run_closed_loop(plan, _config(), None, segmenter=_CheckFails()).summary
    assert not summary["success"]
    assert "perception failed: the backend broke" in summary["failure_cause"], summary
    assert summary["legs_completed"] == 0


@pytest.mark.slow
def test_demo_is_the_main_job_end_to_end(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "adverbnav", "demo", "--out", str(tmp_path), "--no-video"],
        capture_output=True, text=True, timeout=900,
    )  # fmt: skip
    assert out.returncode == 0, out.stdout + out.stderr
    assert "heard:" in out.stdout and "Leg 3: sandy road" in out.stdout
    folder = Path(out.stdout.strip().splitlines()[-1].removeprefix("Run folder: "))
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["success"] and summary["legs_completed"] == 3


class _SecondCallFails:
    """The oracle, except that a second ``segment`` call on the same frame raises (what the
    navigator makes at a leg switch, when it asks again with the new leg's queries)."""

    name = "second-call-fails"

    def __init__(self) -> None:
        self.inner = create("oracle")
        self.last = None

    def provide_truth(self, labels, class_names, groups):
        self.inner.provide_truth(labels, class_names, groups)

    def segment(self, image, queries):
        if image is self.last:
            raise RuntimeError("the backend broke on the second call")
        self.last = image
        return self.inner.segment(image, queries)

    def close(self):
        self.inner.close()


def test_a_segmenter_failing_at_the_leg_switch_ends_in_a_safe_stop():
    plan = RulesParser().parse(
        "Drive quickly on the asphalt road until you pass the parked car, then slow down."
    )
    summary = run_closed_loop(plan, _config(), None, segmenter=_SecondCallFails()).summary
    assert not summary["success"]
    assert summary["failure_cause"] == "perception failed: the backend broke on the second call"
    assert summary["legs_completed"] == 1  # it failed on the frame that switched legs
