"""Property-based fuzz: whatever a user types or hands over, the CLI exits 0 or 2, never a traceback.

Every command's options get hostile values (negative, NaN, infinite, huge, empty, not numbers,
paths that are files, folders or missing); files (scenarios, speed configs, audio, data sets)
get mutated content. ``adverbnav.cli.main`` runs in-process. Options that start long work
(drive time, frames, training steps, seeds of a study) only ever get tiny or invalid values,
so the whole fuzz stays around a minute.
"""

from __future__ import annotations

import json
import os
import struct
import tempfile
from pathlib import Path

import cv2
import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from adverbnav.cli import build_parser
from adverbnav.errors import AdverbnavError
from adverbnav.eval.datasets import open_dataset
from adverbnav.language.adverbs import load_speed_config
from adverbnav.language.speech import load_audio
from adverbnav.sim.world import SCENARIO_DIR, load_scenario
from tests.cli_runner import run_cli

FUZZ = settings(
    max_examples=25,
    deadline=None,
    database=None,
    # the same examples on every run, so CI is repeatable; ADVERBNAV_FUZZ_RANDOM=1 explores anew
    derandomize=not os.environ.get("ADVERBNAV_FUZZ_RANDOM"),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

TEXT = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=12
)
NUMBER = st.one_of(
    st.sampled_from(["-1", "0", "nan", "inf", "-inf", "1e308", "1e-308", "-0", "1_0", "0x10",
                     "99999999999999999999", "", " ", "1,5", "½", "٣"]),
    st.integers(-(2**70), 2**70).map(str),
    st.floats().map(repr),
    TEXT,
)  # fmt: skip
SIZE = st.one_of(
    st.sampled_from(["0x0", "7x7", "8x8", "100000x100000", "4097x8", "x", "32x", "-8x8", ""]),
    st.tuples(st.integers(-5, 70000), st.integers(-5, 70000)).map(lambda t: f"{t[0]}x{t[1]}"),
    TEXT,
)
SMALL_SIZE = st.sampled_from(["32x24", "16x12"])


def _path(kind: str, root: Path) -> str:
    """A path of a given hostile kind inside ``root`` (made on demand)."""
    (root / "afile").write_text("x")
    (root / "adir").mkdir(exist_ok=True)
    return {
        "missing": str(root / "missing" / "deeper"),
        "file": str(root / "afile"),
        "under_file": str(root / "afile" / "x.json"),
        "dir": str(root / "adir"),
        "fresh": str(root / "fresh"),
        "proc": "/proc/adverbnav-fuzz/x",
    }[kind]


PATH_KIND = st.sampled_from(["missing", "file", "under_file", "dir", "fresh", "proc"])


def _check(argv: list[str], allowed: tuple[int, ...] = (0, 2)) -> None:
    code, _, err = run_cli(argv)
    assert code in allowed, (argv, code, err)
    assert "Traceback" not in err, (argv, err)
    if code == 2:
        assert err.strip(), argv


def _options(draw, table: dict) -> list[str]:
    """Some of the options in ``table`` (name -> strategy of values, None for a flag)."""
    argv: list[str] = []
    for name in draw(st.lists(st.sampled_from(sorted(table)), unique=True, max_size=len(table))):
        value = table[name]
        if value is None:
            argv.append(name)
        else:
            argv.append(f"{name}={draw(value)}")
    return argv


# ------------------------------------------------------------------------- every command covered

FUZZED = {"parse", "transcribe", "listen", "sim", "eval-seg", "train-seg", "run", "demo", "study",
          "plan-schema", "drive", "replay"}  # fmt: skip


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
            "--config": PATH_KIND.map(lambda k: _path(k, root)),
            "--prompt": st.sampled_from(["paper", "json", "x"]),
            "--parser": st.sampled_from(["rules", "bogus"]),
            "--beam-size": NUMBER,
            "--audio": PATH_KIND.map(lambda k: _path(k, root)),
        }
        text = data.draw(st.one_of(TEXT, st.sampled_from(["go slowly on the dirt road",
                                                          "drive at 1e308 m/s", "go at nan m/s",
                                                          "go at -5 m/s", "   "])))  # fmt: skip
        _check(["parse", text, *_options(data.draw, table)])


@FUZZ
@given(st.data())
def test_transcribe_and_listen_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        _check(["transcribe", _path(data.draw(PATH_KIND), root),
                *_options(data.draw, {"--beam-size": NUMBER, "--no-bias": None})])  # fmt: skip
        # listen only ever gets invalid durations, so it never opens a microphone
        bad = st.sampled_from(["nan", "inf", "-1", "0", "601", "x", ""])
        _check(["listen", f"--max-seconds={data.draw(bad)}",
                *_options(data.draw, {"--silence-seconds": NUMBER, "--beam-size": NUMBER})])  # fmt: skip


@FUZZ
@given(st.data())
def test_sim_view_options(data):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        scenario = data.draw(st.one_of(
            st.sampled_from(["short_road", "random", "random:-1", "random:1e9", "random:x",
                             "nonexistent", "", "random:99999999999999999999"]),
            PATH_KIND.map(lambda k: _path(k, root)),
        ))  # fmt: skip
        table = {
            "--seed": NUMBER,
            "--pose": st.one_of(
                st.tuples(NUMBER, NUMBER, NUMBER).map(",".join), TEXT, st.just("10,0,0")
            ),
            "--size": st.one_of(SIZE, SMALL_SIZE),
            "--top-res": st.one_of(NUMBER, st.sampled_from(["0.5", "2", "0.01"])),
            "--out": PATH_KIND.map(lambda k: _path(k, root)),
        }
        argv = _options(data.draw, table)
        if not any(a.startswith("--size=") for a in argv):
            argv.append("--size=32x24")
        if not any(a.startswith("--top-res=") for a in argv):
            argv.append("--top-res=1")
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'view'}")
        _check(["sim", "view", scenario, *argv])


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
        out = _path(data.draw(PATH_KIND), root)
        _check(["sim", "dataset", f"--n={n}", f"--out={out}", *_options(data.draw, table)])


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
            PATH_KIND.map(lambda k: "folder:" + _path(k, root)),
        ))  # fmt: skip
        table = {
            "--queries": st.one_of(TEXT, st.sampled_from(["road,other", "=,", "a=b=c", ",,"])),
            "--class-map": PATH_KIND.map(lambda k: _path(k, root)),
            "--seed": NUMBER,
            "--size": st.one_of(SIZE.filter(_tiny_or_bad), SMALL_SIZE),
            "--workers": st.one_of(NUMBER, st.just("1")),
            "--executor": st.sampled_from(["local", "ray", "x"]),
            "--json": PATH_KIND.map(lambda k: _path(k, root)),
            "--out": PATH_KIND.map(lambda k: _path(k, root)),
        }
        argv = _options(data.draw, table)
        if not any(a.startswith("--workers=") for a in argv):
            argv.append("--workers=1")
        if not any(a.startswith("--size=") for a in argv):
            argv.append("--size=32x24")
        seg = data.draw(st.sampled_from(["oracle", "", ",", "bogus", "file:/nonexistent"]))
        _check(["eval-seg", f"--dataset={dataset}", f"--segmenters={seg}", *argv])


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
    _check(["study", which, f"{first}={data.draw(bad)}", *_options(data.draw, table)])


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
            "--config": PATH_KIND.map(lambda k: _path(k, root)),
            "--segmenter": st.sampled_from(["oracle", "bogus", "", "clipseg:/nonexistent"]),
            "--out": PATH_KIND.map(lambda k: _path(k, root)),
            "--beam-size": NUMBER,
            "--world": st.sampled_from(["raster", "x", ""]),
            "--bag": st.sampled_from(["jpeg", "none", "gif"]),
            "--say": st.one_of(
                st.sampled_from(["x", "1:", ":a.wav", "nan:a.wav", "-1:a.wav", "1e9:a.wav"]),
                PATH_KIND.map(lambda k: "0.1:" + _path(k, root)),
            ),
        }
        max_time = data.draw(st.one_of(st.sampled_from(["nan", "inf", "-1", "0", "x"]),
                                       st.just("0.2")))  # fmt: skip
        argv = [command, f"--max-time={max_time}", "--no-video", *_options(data.draw, table)]
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'runs'}")
        if command == "run":
            argv.append("--scenario=" + data.draw(st.sampled_from(
                ["short_road", "nonexistent", "", _path(data.draw(PATH_KIND), root)])))  # fmt: skip
            argv.append("--instruction=" + data.draw(st.one_of(
                TEXT, st.just("go slowly on the asphalt road"))))  # fmt: skip
        _check(argv, allowed=(0, 1, 2))  # 1: the drive ended without reaching its goal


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
        table |= {"--plan": PATH_KIND.map(lambda k: _path(k, root)), "--config": PATH_KIND.map(
            lambda k: _path(k, root)), "--out": PATH_KIND.map(lambda k: _path(k, root))}  # fmt: skip
        argv = _options(data.draw, table)
        if not any(a.startswith("--plan=") for a in argv):
            argv.append("--instruction=" + data.draw(st.one_of(
                TEXT, st.just("go slowly on the asphalt road"))))  # fmt: skip
        if not any(a.startswith("--out=") for a in argv):
            argv.append(f"--out={root / 'runs'}")
        if data.draw(st.booleans()):
            # hostile waits, or a short valid one: a long valid wait would only be waited out
            wait = data.draw(st.sampled_from(["nan", "inf", "-1", "0", "x", "", "1e9", "0.3"]))
            _check(["drive", "--max-time=1", f"--camera-info-timeout={wait}", *argv])
        else:
            bag = data.draw(PATH_KIND.map(lambda k: _path(k, root)))
            _check(["replay", bag, *argv])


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
            ["--scenario=" + _path("file", root)], ["--scenario=short_road", "--command=x"],
            ["--scenario=short_road", "--out=" + _path("under_file", root)],
        ]))  # fmt: skip
        code, _, err = run_cli(["sim", "serve", *bad, *_options(data.draw, BUS_TABLE)])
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
        out = data.draw(st.one_of(PATH_KIND.map(lambda k: _path(k, root)),
                                  st.just(str(root / "w.onnx"))))  # fmt: skip
        steps = data.draw(st.sampled_from(["1", "0", "-1", "x"]))
        _check(["train-seg", f"--out={out}", "--n-images=2", "--epochs=1", f"--max-steps={steps}",
                *_options(data.draw, table)])  # fmt: skip


# ------------------------------------------------------------------------- files

HOSTILE = st.one_of(
    st.sampled_from([float("nan"), float("inf"), -1, 0, 1e9, 1e308, -1e308, 2**64, "x", "", None,
                     [], {}, True, [1], {"a": 1}]),
    st.integers(-(2**40), 2**40),
    st.floats(),
    TEXT,
)  # fmt: skip
SHORT_ROAD = yaml.safe_load((SCENARIO_DIR / "short_road.yaml").read_text())


def _mutate(draw, value):
    """Replace some leaves of a YAML tree by hostile values."""
    if isinstance(value, dict):
        return {k: (draw(HOSTILE) if draw(st.integers(0, 9)) == 0 else _mutate(draw, v))
                for k, v in value.items()}  # fmt: skip
    if isinstance(value, list):
        return [draw(HOSTILE) if draw(st.integers(0, 9)) == 0 else _mutate(draw, v) for v in value]
    return draw(HOSTILE) if draw(st.integers(0, 3)) == 0 else value


@FUZZ
@given(st.data())
def test_scenario_files(data):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scenario.yaml"
        if data.draw(st.booleans()):
            path.write_text(yaml.safe_dump(_mutate(data.draw, SHORT_ROAD)), encoding="utf-8")
        else:
            path.write_bytes(data.draw(st.binary(max_size=200)))
        try:
            load_scenario(path)
        except AdverbnavError as exc:
            assert "\n" not in str(exc)
        _check(["sim", "view", str(path), "--size=32x24", "--top-res=1", f"--out={tmp}/v"])


CONFIG_KEYS = st.sampled_from(["cruise", "tiers", "words", "speed", "slow", "very_fast", "x", ""])


@FUZZ
@given(
    st.dictionaries(  # tables nested three deep (st.recursive warns on lazy strategies)
        CONFIG_KEYS,
        st.one_of(
            HOSTILE,
            st.dictionaries(
                CONFIG_KEYS,
                st.one_of(HOSTILE, st.dictionaries(CONFIG_KEYS, HOSTILE, max_size=3)),
                max_size=3,
            ),
        ),
        max_size=4,
    ),
    st.sampled_from([".toml", ".yaml"]),
    st.binary(max_size=60),
)
def test_speed_config_files(tree, suffix, garbage):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"speed{suffix}"
        text = _toml(tree) if suffix == ".toml" else yaml.safe_dump(tree)
        for content in (text.encode("utf-8", "surrogatepass"), garbage):
            path.write_bytes(content)
            try:
                load_speed_config(path)
            except AdverbnavError as exc:
                assert "\n" not in str(exc)
        _check(["parse", "go slowly on the dirt road", f"--config={path}"])


def _toml(tree: dict, prefix: str = "") -> str:
    """A small TOML writer (the standard library only reads TOML)."""
    flat, tables = [], []
    for key, value in tree.items():
        name = json.dumps(str(key))
        if isinstance(value, dict):
            tables.append(_toml(value, f"{prefix}{name}."))
        elif value is None:
            continue
        else:
            text = json.dumps(value) if not isinstance(value, float) else repr(value)
            flat.append(f"{name} = {text.replace('Infinity', 'inf').replace('NaN', 'nan')}")
    head = f"[{prefix[:-1]}]\n" if prefix and flat else ""
    return head + "\n".join(flat) + "\n" + "".join(tables)


@FUZZ
@given(
    rate=st.one_of(st.integers(0, 2**32 - 1), st.sampled_from([16000, 44100, 2**31 - 1, 1])),
    channels=st.integers(0, 2**16 - 1),
    bits=st.sampled_from([0, 8, 16, 24, 32, 7, 64]),
    fmt=st.sampled_from([1, 3, 0, 2, 0xFFFE]),
    data_len=st.one_of(st.integers(0, 2**32 - 1), st.just(None)),
    body=st.binary(max_size=4000),
    raw=st.booleans(),
)
def test_audio_files(rate, channels, bits, fmt, data_len, body, raw):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "a.wav"
        if raw:
            path.write_bytes(body)
        else:
            block = max(1, channels * bits // 8) & 0xFFFF
            header = struct.pack("<IHHIIHH", 16, fmt, channels, rate,
                                 (rate * block) & 0xFFFFFFFF, block, bits)  # fmt: skip
            size = len(body) if data_len is None else data_len
            riff = b"WAVEfmt " + header + b"data" + struct.pack("<I", size) + body
            path.write_bytes(b"RIFF" + struct.pack("<I", len(riff) & 0xFFFFFFFF) + riff)
        try:
            load_audio(path)
        except AdverbnavError as exc:
            assert "\n" not in str(exc)


@FUZZ
@given(
    ids=st.lists(st.one_of(st.integers(-5, 70000), st.sampled_from([10**12, -(10**12)]), HOSTILE),
                 min_size=1, max_size=4),
    mask=st.sampled_from(["png8", "png16", "jpeg", "garbage", "rgb", "empty", "huge_header"]),
    values=st.integers(0, 65535),
    classes_text=st.one_of(st.none(), st.binary(max_size=80)),
)  # fmt: skip
def test_dataset_folders(ids, mask, values, classes_text):
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        (root / "images").mkdir()
        (root / "masks").mkdir()
        cv2.imwrite(str(root / "images" / "a.png"), np.zeros((12, 16, 3), np.uint8))
        target = root / "masks" / "a.png"
        labels = np.full((12, 16), values, np.uint16)
        if mask == "png8":
            cv2.imwrite(str(target), (labels % 256).astype(np.uint8))
        elif mask == "png16":
            cv2.imwrite(str(target), labels)
        elif mask == "jpeg":
            target.write_bytes(cv2.imencode(".jpg", (labels % 256).astype(np.uint8))[1].tobytes())
        elif mask == "rgb":
            cv2.imwrite(
                str(target), np.random.default_rng(0).integers(0, 255, (12, 16, 3), np.uint8)
            )
        elif mask == "huge_header":
            cv2.imwrite(str(target), labels.astype(np.uint8))
            data = bytearray(target.read_bytes())
            data[16:24] = (60000).to_bytes(4, "big") * 2
            target.write_bytes(bytes(data))
        else:
            target.write_bytes(b"" if mask == "empty" else b"\x89PNG garbage")
        if classes_text is None:
            classes = [{"id": i, "name": f"c{n}"} for n, i in enumerate(ids)]
            (root / "classes.json").write_text(json.dumps({"classes": classes}, default=str))
        else:
            (root / "classes.json").write_bytes(classes_text)
        try:
            for sample in open_dataset(f"folder:{root}"):
                sample.load()
        except AdverbnavError as exc:
            assert "\n" not in str(exc)
        _check(["eval-seg", f"--dataset=folder:{root}", "--segmenters=oracle", "--workers=1",
                "--queries=c0,other"])  # fmt: skip
