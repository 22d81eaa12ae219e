"""The closed loop on small scenarios: success, leg switches, failures, run folders."""

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.perception.segmenter import create
from adverbnav.runner import RunConfig, run_closed_loop
from adverbnav.study import ablate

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
    source = Path(__file__).resolve().parents[2] / "adverbnav" / "navigator.py"
    tree = ast.parse(source.read_text())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert not [n for n in names if n.startswith("adverbnav.sim")]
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
    from adverbnav import study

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


BLANK = np.zeros((240, 320, 3), np.uint8)
"""The camera frame handed to ``_check_landmark`` where the test gives the pooled map itself."""


def _landmark_map(camera, distance_m, width_px=14, height_m=1.5, score=0.9, left_m=0.0):
    """A pooled frame (road 0, parked car 1) with the car's blob, ``height_m`` tall, standing
    ``distance_m`` ahead and ``left_m`` to the left, won with pooled score ``score``."""
    from adverbnav.perception.postprocess import PooledResult

    class_map = np.zeros((camera.height, camera.width), dtype=np.int16)
    if distance_m is not None:
        u, v = camera.ground_to_pixel(np.array([[distance_m, left_m]]))[0]
        bottom = int(round(v - 0.5))
        top_point = camera.R_cv @ (np.array([distance_m, left_m, height_m]) - camera.position)
        top = max(0, int(round(camera.K[1] @ top_point / top_point[2] + 0.5)))
        left = int(round(u)) - width_px // 2
        class_map[top : bottom + 1, left : left + width_px] = 1
    confidence = np.where(class_map == 1, score, 0.95).astype(np.float32)
    shape = class_map.shape
    return PooledResult(class_map, confidence, np.zeros(shape, bool), np.full(shape, 8, np.int16))


def _parked_car_navigator():
    """A camera and a navigator at rest on 'road until the parked car, then slowly'."""
    from adverbnav.geometry.camera import Camera
    from adverbnav.navigator import Navigator

    camera = Camera()
    plan = RulesParser().parse("Drive on the road until the parked car, then drive slowly.")
    nav = Navigator(plan, camera, create("oracle"))
    nav.reset(np.zeros(5))
    return camera, nav


def test_a_far_sighting_is_refined_by_near_ones_and_outliers_do_not_move_it():
    camera, nav = _parked_car_navigator()
    queries = ["road", "parked car"]
    events = []
    far = _landmark_map(camera, 30.0)
    for frame in range(3):  # fires after 3 frames; its distance is capped at 15 m
        nav._check_landmark(BLANK, far, queries, 0.1 * frame, events)
    assert [e.kind for e in events] == ["landmark"]
    ahead = nav._landmark_at - nav._odometer
    assert ahead == pytest.approx(nav.settings.landmark_ahead_max_m)
    nav._odometer = 8.0  # drove 8 m: the parked car now stands about 6 m ahead, and says so
    for _ in range(4):
        nav._check_landmark(BLANK, _landmark_map(camera, 6.0), queries, 2.0, events)
    nav._check_landmark(BLANK, _landmark_map(camera, 1.5), queries, 2.1, events)  # one stray blob
    assert nav._landmark_at - nav._odometer == pytest.approx(6.0 - nav._forward_offset(), abs=0.6)
    assert nav.leg_index == 0
    nav._odometer += 6.0
    nav._check_landmark(BLANK, _landmark_map(camera, None), queries, 5.0, events)
    assert nav.leg_index == 1
    assert events[-1].kind == "leg_switch"


def test_a_roadside_landmark_ends_the_leg_when_the_car_is_level_with_it():
    """The leg ends after the forward distance to a landmark beside the road, not its range
    (5 m ahead and 4 m to the right is 6.4 m away but is passed after 5 m)."""
    camera, nav = _parked_car_navigator()
    queries = ["road", "parked car"]
    events = []
    beside = _landmark_map(camera, 5.0, left_m=-4.0)
    for frame in range(3):
        nav._check_landmark(BLANK, beside, queries, 0.1 * frame, events)
    assert [e.kind for e in events] == ["landmark"]
    assert events[0].distance_m == pytest.approx(np.hypot(5.0, 4.0), abs=0.5)
    ahead = nav._landmark_at - nav._odometer
    assert ahead == pytest.approx(5.0 - nav._forward_offset(), abs=0.4)


def test_a_landmark_cut_off_by_the_side_of_the_frame_does_not_move_its_position():
    """Drawing level with a roadside landmark, its base leaves the frame first; the bottom of
    what is left looks far away and must not push the landmark back."""
    camera, nav = _parked_car_navigator()
    queries = ["road", "parked car"]
    events = []
    for frame in range(3):
        nav._check_landmark(
            BLANK, _landmark_map(camera, 6.0, left_m=-2.0), queries, 0.1 * frame, events
        )
    placed = nav._landmark_at
    cut = _landmark_map(camera, 8.5, left_m=-1.0)
    rows, cols = np.nonzero(cut.class_map == 1)
    cut.class_map[rows.min() : rows.max() + 1, cols.min() :] = 1  # it runs out of the frame
    for frame in range(6):
        nav._check_landmark(BLANK, cut, queries, 1.0 + 0.1 * frame, events)
    assert nav._landmark_at == pytest.approx(placed, abs=0.3)


def test_a_blue_tent_taken_for_the_parked_car_does_not_end_the_leg():
    """The segmenter gave the tent's pixels to 'parked car' (no tent was asked); asked beside
    the other objects it knows, lseg-mini says tent, so the navigator does not sight it."""
    from adverbnav.geometry.camera import Camera
    from adverbnav.navigator import Navigator
    from adverbnav.perception.postprocess import PooledResult
    from tests.perception.test_landmarks import _tent_frame

    image, tent = _tent_frame()
    plan = RulesParser().parse("Drive on the road until the parked car, then drive slowly.")
    camera = Camera()
    nav = Navigator(plan, camera, create("lseg-mini"))
    nav.reset(np.zeros(5))
    class_map = tent.astype(np.int16)
    pooled = PooledResult(
        class_map, np.full(tent.shape, 0.9, np.float32), np.zeros(tent.shape, bool),
        np.full(tent.shape, 8, np.int16),
    )  # fmt: skip
    events = []
    for frame in range(6):
        nav._check_landmark(image, pooled, ["road", "parked car"], 0.1 * frame, events)
    assert events == [] and nav._landmark_at is None
    assert nav._detector.last_sighting.lead < nav.settings.landmarks.min_lead
    # the same blob, with the landmark named as what it is, is sighted
    plan = RulesParser().parse("Drive on the road until the blue tent, then drive slowly.")
    nav = Navigator(plan, camera, create("lseg-mini"))
    nav.reset(np.zeros(5))
    for frame in range(3):
        nav._check_landmark(image, pooled, ["road", "blue tent"], 0.1 * frame, events)
    assert [e.kind for e in events] == ["landmark"]
