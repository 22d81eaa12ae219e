"""The stop-word verifier: it keeps spoken safety words and drops words that share their phones."""

import json
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from adverbnav.errors import ConfigError
from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip
from adverbnav.voice.keywords import KeywordSettings
from adverbnav.voice.listener import Listener, ListenerSettings
from adverbnav.voice.noise import car_noise, mix_at_snr, pink_noise
from adverbnav.voice.verifier import CLASSES, N_FRAMES, N_MELS, features, load_verifier

DATA = Path(__file__).parents[1] / "data" / "voice"


def _clip(folder: str, text: str) -> np.ndarray:
    clips = json.loads((DATA / folder / "manifest.json").read_text())["clips"]
    name = next(c["file"] for c in clips if c["text"] == text)
    return sf.read(str(DATA / folder / name), dtype="float32")[0]


def _hits(speech: np.ndarray, verify: bool) -> tuple[list, list]:
    keywords = KeywordSettings(max_other=KeywordSettings.max_other if verify else None)
    listener = Listener(PlanEditor(RulesParser().parse("drive on the asphalt road")),
                        ListenerSettings(whisper=False, keywords=keywords))  # fmt: skip
    schedule = AudioSchedule([SaidClip(1.0, Path("said"), speech)], seed=3, noise_rms=0.005)
    hits = []
    end = 2.0 + speech.size / 16_000
    for i in range(int(round(end / CHUNK_S))):
        hits += listener.feed(schedule.chunk(i * CHUNK_S, (i + 1) * CHUNK_S), (i + 1) * CHUNK_S)
    listener.close()
    return hits, listener.events


def test_a_word_that_only_sounds_like_a_safety_word_is_spotted_but_does_not_brake():
    # "Spot on," under the car's noise: the spotter hears "stop" and the pause after it
    # confirms it; the verifier takes it for another word (unseen9's chatter).
    said = _clip("unseen9", "Spot on, that's exactly the photo I wanted for the report.")
    speech = mix_at_snr(said, car_noise(said.size, np.random.default_rng(0)), 10.0)
    assert [h.word for h in _hits(speech, verify=False)[0]] == ["stop"]
    hits, events = _hits(speech, verify=True)
    assert hits == []
    assert [e.kind for e in events].count("keyword_rejected") == 1


@pytest.mark.parametrize("word", ["stop", "halt", "wait", "whoa"])
def test_a_safety_word_said_alone_still_brakes_with_the_verifier(word):
    # The spotter may name another safety word first ("whoa" for a "wait"); it brakes alike.
    hits, events = _hits(_clip("unseen2", word), verify=True)
    assert len(hits) == 1
    assert "keyword_rejected" not in [e.kind for e in events]


def test_the_verifier_hears_the_word_not_its_loudness():
    said = _clip("unseen3", "stop")
    speech = mix_at_snr(said, pink_noise(said.size, np.random.default_rng(2)), 20.0)
    loud, soft = features(speech), features(0.2 * speech)
    assert loud.shape == (N_MELS * N_FRAMES + 1,)
    np.testing.assert_allclose(loud, soft, atol=1e-3)
    verifier = load_verifier()
    p = verifier.probabilities(speech)
    assert p.shape == (len(CLASSES),) and abs(p.sum() - 1.0) < 1e-6


def test_unreadable_verifier_weights_are_refused_in_one_sentence(tmp_path):
    bad = tmp_path / "weights.npz"
    bad.write_text("not numpy")
    with pytest.raises(ConfigError, match="cannot be read.*train_stop_verifier"):
        load_verifier(bad)
