"""Property-based fuzz: whatever a user types or hands over, the CLI exits 0 or 2, never a traceback.

Every command's options get hostile values (negative, NaN, infinite, huge, empty, not numbers,
paths that are files, folders or missing); files (scenarios, speed configs, audio, data sets)
get mutated content. ``adverbnav.cli.main`` runs in-process. Options that start long work
(drive time, frames, training steps, seeds of a study) only ever get tiny or invalid values,
so the whole fuzz stays around a minute.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from adverbnav.cli import build_parser
from tests.cli_runner import run_cli
from tests.fuzzing import (
    FUZZ,
    NUMBER,
    PATH_KIND,
    SIZE,
    SMALL_SIZE,
    TEXT,
    check_exit,
    hostile_path,
    some_options,
)

# ------------------------------------------------------------------------- every command covered

FUZZED = {"parse", "transcribe", "listen", "sim", "eval-seg", "train-seg", "quantize-seg", "soup-seg",
          "run", "demo", "study", "plan-schema", "drive", "replay"}  # fmt: skip


def test_every_command_is_fuzzed():
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    assert set(commands) <= FUZZED, f"add {sorted(set(commands) - FUZZED)} to this fuzz"


# ------------------------------------------------------------------------- quick commands


@FUZZ
@given(st.data())
def test_parse_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        table = {
            "--format": st.sampled_from(["json", "text", "xml", ""]),
            "--config": PATH_KIND.map(lambda k: hostile_path(k, root)),
            "--prompt": st.sampled_from(["paper", "json", "x"]),
            "--parser": st.sampled_from(["rules", "bogus"]),
            "--beam-size": NUMBER,
            "--audio": PATH_KIND.map(lambda k: hostile_path(k, root)),
        }
        text = data.draw(st.one_of(TEXT, st.sampled_from(["go slowly on the dirt road",
                                                          "drive at 1e308 m/s", "go at nan m/s",
                                                          "go at -5 m/s", "   "])))  # fmt: skip
        check_exit(["parse", text, *some_options(data.draw, table)])


@FUZZ
@given(st.data())
def test_transcribe_and_listen_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        check_exit(["transcribe", hostile_path(data.draw(PATH_KIND), root),
                *some_options(data.draw, {"--beam-size": NUMBER, "--no-bias": None})])  # fmt: skip
        # listen only ever gets invalid durations, so it never opens a microphone
        bad = st.sampled_from(["nan", "inf", "-1", "0", "601", "x", ""])
        check_exit(["listen", f"--max-seconds={data.draw(bad)}",
                *some_options(data.draw, {"--silence-seconds": NUMBER, "--beam-size": NUMBER})])  # fmt: skip


@FUZZ
@given(st.data())
def test_sim_view_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        scenario = data.draw(st.one_of(
            st.sampled_from(["short_road", "random", "random:-1", "random:1e9", "random:x",
                             "nonexistent", "", "random:99999999999999999999"]),
            PATH_KIND.map(lambda k: hostile_path(k, root)),
        ))  # fmt: skip
        table = {
            "--seed": NUMBER,
            "--pose": st.one_of(
                st.tuples(NUMBER, NUMBER, NUMBER).map(",".join), TEXT, st.just("10,0,0")
            ),
            "--size": st.one_of(SIZE, SMALL_SIZE),
            "--top-res": st.one_of(NUMBER, st.sampled_from(["0.5", "2", "0.01"])),
            "--out": PATH_KIND.map(lambda k: hostile_path(k, root)),
        }
        argv = some_options(data.draw, table)
        if not any(a.startswith("--size=") for a in argv):
            argv.append("--size=32x24")
        if not any(a.startswith("--top-res=") for a in argv):
            argv.append("--top-res=1")
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'view'}")
        check_exit(["sim", "view", scenario, *argv])


def _many_frames(text: str) -> bool:
    """True when ``--n=text`` would be accepted and render more than two frames."""
    try:
        return int(text.strip()) > 2
    except ValueError:
        return False


@settings(FUZZ, max_examples=10)
@given(st.data())
def test_sim_dataset_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        n = data.draw(st.one_of(NUMBER.filter(lambda v: not _many_frames(v) or int(v) > 10**6),
                                st.sampled_from(["1", "2"])))  # fmt: skip
        table = {"--seed": NUMBER, "--size": st.one_of(SIZE.filter(_tiny_or_bad), SMALL_SIZE)}
        out = hostile_path(data.draw(PATH_KIND), root)
        check_exit(["sim", "dataset", f"--n={n}", f"--out={out}", *some_options(data.draw, table)])


def _tiny_or_bad(size: str) -> bool:
    w, _, h = size.partition("x")
    return not (w.isdigit() and h.isdigit()) or int(w) * int(h) <= 64 * 64 or int(w) > 4096


@FUZZ
@given(st.data())
def test_eval_seg_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        dataset = data.draw(st.one_of(
            st.sampled_from(["sim:1", "sim:2", "sim:0", "sim:-1", "sim:x", "sim:", "bogus",
                             "folder:", "rugd:/nonexistent", "goose:", "rellis:x"]),
            PATH_KIND.map(lambda k: "folder:" + hostile_path(k, root)),
        ))  # fmt: skip
        table = {
            "--queries": st.one_of(TEXT, st.sampled_from(["road,other", "=,", "a=b=c", ",,"])),
            "--class-map": PATH_KIND.map(lambda k: hostile_path(k, root)),
            "--seed": NUMBER,
            "--size": st.one_of(SIZE.filter(_tiny_or_bad), SMALL_SIZE),
            "--workers": st.one_of(NUMBER, st.just("1")),
            "--executor": st.sampled_from(["local", "ray", "x"]),
            "--json": PATH_KIND.map(lambda k: hostile_path(k, root)),
            "--out": PATH_KIND.map(lambda k: hostile_path(k, root)),
        }
        argv = some_options(data.draw, table)
        if not any(a.startswith("--workers=") for a in argv):
            argv.append("--workers=1")
        if not any(a.startswith("--size=") for a in argv):
            argv.append("--size=32x24")
        seg = data.draw(st.sampled_from(["oracle", "", ",", "bogus", "file:/nonexistent"]))
        check_exit(["eval-seg", f"--dataset={dataset}", f"--segmenters={seg}", *argv])


@FUZZ
@given(st.data())
def test_study_options_never_start_a_study(data):
    # Each draw holds at least one invalid value, so no study (minutes of driving) starts.
    bad = st.sampled_from(["-1", "0", "x", "", "nan", "inf", "1e9"])
    which = data.draw(st.sampled_from(["paper1", "paper2", "paper3"]))
    table = {
        "--workers": NUMBER,
        "--seed-start": NUMBER,
        "--variants": st.one_of(TEXT, st.sampled_from([",", "bogus", "full,full"])),
        "--executor": st.sampled_from(["local", "ray", "x"]),
    }
    first = "--hours" if which == "paper1" else "--seeds"
    check_exit(["study", which, f"{first}={data.draw(bad)}", *some_options(data.draw, table)])


def test_plan_schema_prints_json():
    code, out, _ = run_cli(["plan-schema"])
    assert code == 0 and "legs" in json.loads(out)["properties"]


# ------------------------------------------------------------------------- commands that work long


@settings(FUZZ, max_examples=8)
@given(st.data())
def test_run_and_demo_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        command = data.draw(st.sampled_from(["run", "demo"]))
        table = {
            "--seed": NUMBER,
            "--config": PATH_KIND.map(lambda k: hostile_path(k, root)),
            "--segmenter": st.sampled_from(["oracle", "bogus", "", "clipseg:/nonexistent"]),
            "--out": PATH_KIND.map(lambda k: hostile_path(k, root)),
            "--beam-size": NUMBER,
            "--world": st.sampled_from(["raster", "x", ""]),
            "--bag": st.sampled_from(["jpeg", "none", "gif"]),
            "--say": st.one_of(
                st.sampled_from(["x", "1:", ":a.wav", "nan:a.wav", "-1:a.wav", "1e9:a.wav"]),
                PATH_KIND.map(lambda k: "0.1:" + hostile_path(k, root)),
            ),
        }
        max_time = data.draw(st.one_of(st.sampled_from(["nan", "inf", "-1", "0", "x"]),
                                       st.just("0.2")))  # fmt: skip
        argv = [command, f"--max-time={max_time}", "--no-video", *some_options(data.draw, table)]
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'runs'}")
        if command == "run":
            argv.append("--scenario=" + data.draw(st.sampled_from(
                ["short_road", "nonexistent", "", hostile_path(data.draw(PATH_KIND), root)])))  # fmt: skip
            argv.append("--instruction=" + data.draw(st.one_of(
                TEXT, st.just("go slowly on the asphalt road"))))  # fmt: skip
        check_exit(argv, allowed=(0, 1, 2))  # 1: the drive ended without reaching its goal


BUS_TABLE = {
    "--topic": st.one_of(TEXT, st.sampled_from(["cmd_vel=/x", "bogus=/x", "cmd_vel=", "=/x"])),
    "--camera-type": st.sampled_from(["raw", "compressed", "jpeg"]),
    "--datum": st.one_of(TEXT, st.sampled_from(["45.5,-73.6", "nan,0", "91,0", "1,2,3"])),
    "--camera-height": NUMBER,
    "--camera-pitch": NUMBER,
}


@settings(FUZZ, max_examples=10)
@given(st.data())
def test_drive_and_replay_options(data):
    """The ROS 2 commands: hostile options end in one sentence; a valid drive with no robot on
    the bus gives up after its short camera-info wait (exit 2), never hangs."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        table = dict(BUS_TABLE)
        table |= {"--plan": PATH_KIND.map(lambda k: hostile_path(k, root)), "--config": PATH_KIND.map(
            lambda k: hostile_path(k, root)), "--out": PATH_KIND.map(lambda k: hostile_path(k, root))}  # fmt: skip
        argv = some_options(data.draw, table)
        if not any(a.startswith("--plan=") for a in argv):
            argv.append("--instruction=" + data.draw(st.one_of(
                TEXT, st.just("go slowly on the asphalt road"))))  # fmt: skip
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'runs'}")
        if data.draw(st.booleans()):
            # hostile waits, or a short valid one: a long valid wait would only be waited out
            wait = data.draw(st.sampled_from(["nan", "inf", "-1", "0", "x", "", "1e9", "0.3"]))
            check_exit(["drive", "--max-time=1", f"--camera-info-timeout={wait}", *argv])
        else:
            bag = data.draw(PATH_KIND.map(lambda k: hostile_path(k, root)))
            check_exit(["replay", bag, *argv])


@settings(FUZZ, max_examples=6)
@given(st.data())
def test_sim_serve_refuses_bad_options_before_serving(data):
    """`sim serve` waits for commands once it serves, so only refused inputs are fuzzed here (the
    served loop is tested end to end in tests/bus)."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        bad = data.draw(st.sampled_from([
            ["--scenario=nonexistent"], ["--scenario=short_road", "--seed=-1"],
            ["--scenario=short_road", "--max-time=nan"], ["--scenario=short_road", "--seed=nan"],
            ["--scenario=" + hostile_path("file", root)], ["--scenario=short_road", "--command=x"],
            ["--scenario=short_road", "--out=" + hostile_path("under_file", root)],
        ]))  # fmt: skip
        code, _, err = run_cli(["sim", "serve", *bad, *some_options(data.draw, BUS_TABLE)])
        assert code == 2 and err.strip() and "Traceback" not in err, (bad, code, err)


@settings(FUZZ, max_examples=6)
@given(st.data())
def test_train_seg_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        table = {
            "--seed": NUMBER,
            "--threads": st.one_of(NUMBER, st.just("1")),
            "--batch-size": st.one_of(NUMBER, st.just("2")),
            "--balance": NUMBER,
            "--terrain-negatives": NUMBER,
            "--size": st.one_of(SIZE.filter(_tiny_or_bad), st.just("32x24")),
        }
        out = data.draw(st.one_of(PATH_KIND.map(lambda k: hostile_path(k, root)),
                                  st.just(str(root / "w.onnx"))))  # fmt: skip
        steps = data.draw(st.sampled_from(["1", "0", "-1", "x"]))
        check_exit(["train-seg", f"--out={out}", "--n-images=2", "--epochs=1", f"--max-steps={steps}",
                *some_options(data.draw, table)])  # fmt: skip


@settings(FUZZ, max_examples=6)
@given(st.data())
def test_quantize_seg_options(data):
    from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, int8_path

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        shipped = [str(DEFAULT_WEIGHTS), str(int8_path(DEFAULT_WEIGHTS))]
        weights = data.draw(st.one_of(PATH_KIND.map(lambda k: hostile_path(k, root)),
                                      st.sampled_from(shipped)))  # fmt: skip
        out = data.draw(st.one_of(PATH_KIND.map(lambda k: hostile_path(k, root)),
                                  st.just(str(root / "q.int8.onnx"))))  # fmt: skip
        table = {"--frames": st.sampled_from(["1", "0", "-1", "x", "1e9"]), "--seed": NUMBER}
        check_exit(["quantize-seg", weights, out, *some_options(data.draw, table)])
        assert not list(root.glob("*.tmp")) and not list(root.glob(".*.tmp"))


@settings(FUZZ, max_examples=6)
@given(st.data())
def test_soup_seg_options(data):
    from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, int8_path

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        shipped = st.sampled_from([str(DEFAULT_WEIGHTS), str(int8_path(DEFAULT_WEIGHTS))])
        one = st.one_of(PATH_KIND.map(lambda k: hostile_path(k, root)), shipped)
        weights = data.draw(st.lists(one, min_size=1, max_size=3))
        out = data.draw(st.one_of(PATH_KIND.map(lambda k: hostile_path(k, root)),
                                  st.just(str(root / "soup.onnx"))))  # fmt: skip
        table = {"--frames": st.sampled_from(["1", "0", "-1", "x", "1e9"]), "--seed": NUMBER,
                 "--no-int8": None}  # fmt: skip
        check_exit(["soup-seg", out, *weights, *some_options(data.draw, table)])
        assert not list(root.glob("*.tmp")) and not list(root.glob(".*.tmp"))
