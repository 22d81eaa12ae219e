"""Property-based fuzz of the files a user hands over: scenarios, speed configs, audio and data
sets with mutated content give exit 0 or 2 and one sentence, never a traceback."""

from __future__ import annotations

import json
import struct
import tempfile
from pathlib import Path

import cv2
import numpy as np
import yaml
from hypothesis import given
from hypothesis import strategies as st

from adverbnav.errors import AdverbnavError
from adverbnav.eval.datasets import open_dataset
from adverbnav.language.adverbs import load_speed_config
from adverbnav.language.speech import load_audio
from adverbnav.sim.world import SCENARIO_DIR, load_scenario
from tests.fuzzing import (
    FUZZ,
    TEXT,
    check_exit,
)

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
        check_exit(["sim", "view", str(path), "--size=32x24", "--top-res=1", f"--out={tmp}/v"])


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
        check_exit(["parse", "go slowly on the dirt road", f"--config={path}"])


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
        check_exit(["eval-seg", f"--dataset=folder:{root}", "--segmenters=oracle", "--workers=1",
                "--queries=c0,other"])  # fmt: skip
