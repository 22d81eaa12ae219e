"""The listener's command-line options: ``--say`` / ``--listen`` and the ASR model."""

import argparse
from pathlib import Path

import pytest

from adverbnav.errors import ConfigError
from adverbnav.voice.options import voice_config

CLIP = Path(__file__).parents[1] / "data" / "voice" / "stop_00.wav"


def test_the_asr_model_given_is_the_listeners_too():
    args = argparse.Namespace(say=[f"2:{CLIP}"], listen=False, asr_model="models/base.en")
    config = voice_config(args)
    assert config.settings.asr.model == "models/base.en"
    assert config.settings.asr.beam_size == 1  # the listener's own decoding stays


def test_without_one_the_listener_keeps_the_bundled_model():
    config = voice_config(argparse.Namespace(say=[f"2:{CLIP}"], listen=False, asr_model=None))
    assert config.settings.asr.model is None


def test_no_voice_option_is_no_listener_and_both_are_one_sentence():
    assert voice_config(argparse.Namespace(say=[], listen=False)) is None
    with pytest.raises(ConfigError, match="either --say clips or --listen"):
        voice_config(argparse.Namespace(say=[f"2:{CLIP}"], listen=True))
