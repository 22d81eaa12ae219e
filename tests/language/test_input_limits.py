"""Audio headers, speed configs and plans a hostile user can give: one sentence, no allocation."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from adverbnav.errors import AudioError, ConfigError, PlanError
from adverbnav.language.adverbs import load_speed_config
from adverbnav.language.speech import load_audio
from adverbnav.plan import Plan
from tests.cli_runner import assert_one_line_error


def _wav(path, rate: int, channels: int = 1, seconds: float = 1.0) -> None:
    samples = (np.sin(np.arange(int(16000 * seconds) * channels) / 5) * 8000).astype("<i2")
    data = samples.tobytes()
    fmt = struct.pack("<IHHIIHH", 16, 1, channels, rate, (rate * 2 * channels) & 0xFFFFFFFF,
                      2 * channels, 16)  # fmt: skip
    riff = b"WAVE" + b"fmt " + fmt + b"data" + struct.pack("<I", len(data)) + data
    path.write_bytes(b"RIFF" + struct.pack("<I", len(riff)) + riff)


@pytest.mark.parametrize(
    ("rate", "channels", "words"),
    [(2**31 - 1, 1, "2147483647 Hz"), (10, 1, "10 Hz"), (16000, 1000, "1000 channels")],
)
def test_a_wav_header_with_absurd_values_is_refused_before_reading(tmp_path, rate, channels, words):
    path = tmp_path / "bad.wav"
    _wav(path, rate, channels, seconds=0.5)
    with pytest.raises(AudioError, match=words):
        load_audio(path)


def test_an_hour_of_audio_is_refused_before_decoding(tmp_path):
    path = tmp_path / "long.wav"
    _wav(path, 16000, seconds=601)
    with pytest.raises(AudioError, match="at most 600 s"):
        load_audio(path)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("speed = 5\n", "'speed'"),
        ("tiers = [1, 2]\n", "'tiers'"),
        ('words = "x"\n', "'words'"),
        ("[words]\nx = 5\n", "unknown tier 5"),
        ("[tiers]\nslow = [1]\n", "tiers.slow"),
    ],
)
def test_config_tables_of_the_wrong_shape_are_one_sentence(tmp_path, text, words):
    path = tmp_path / "speed.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=words.replace("[", r"\[")) as info:
        load_speed_config(path)
    assert "\n" not in str(info.value)


def test_a_yaml_config_syntax_error_is_one_line(tmp_path):
    path = tmp_path / "speed.yaml"
    path.write_text("tiers: [\n")
    with pytest.raises(ConfigError, match="line 2, column 1") as info:
        load_speed_config(path)
    assert "\n" not in str(info.value)


def test_plan_model_validate_raises_plan_error_like_from_dict():
    with pytest.raises(PlanError, match="legs.0.speed"):
        Plan.model_validate({"legs": [{"speed": -1}]})
    with pytest.raises(PlanError, match="legs.0.speed"):
        Plan.model_validate_json('{"legs": [{"speed": -1}]}')
    assert Plan.model_validate({"legs": [{"speed": 1.0}]}).legs[0].speed == 1.0


def test_beam_size_and_listen_durations_are_bounded(tmp_path):
    assert_one_line_error(["listen", "--silence-seconds", "nan"], "--silence-seconds")
    wav = tmp_path / "a.wav"
    _wav(wav, 16000)
    assert_one_line_error(["transcribe", str(wav), "--beam-size", "100000000"], "--beam-size")
