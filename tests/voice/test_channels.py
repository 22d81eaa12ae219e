"""The keyword channel, the VAD and the audio schedule on real clips (no Whisper)."""

import json
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from adverbnav.errors import AudioError
from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip, parse_say, speech_end
from adverbnav.voice.keywords import KeywordSettings, KeywordSpotter, pause_hiss
from adverbnav.voice.listener import Listener, ListenerSettings
from adverbnav.voice.noise import car_noise, mix_at_snr, pink_noise
from adverbnav.voice.vad import StreamingVad, VadSettings

DATA = Path(__file__).parents[1] / "data" / "voice"
CLIPS = {c["file"]: c for c in json.loads((DATA / "manifest.json").read_text())["clips"]}


def _read(name: str) -> np.ndarray:
    return sf.read(str(DATA / name), dtype="float32")[0]


def _stream(
    clips: list[SaidClip],
    end: float,
    noise_rms: float = 0.005,
    hiss: float | None = KeywordSettings.max_pause_hiss,
    verify: bool = True,
):
    keywords = KeywordSettings(
        max_pause_hiss=hiss, max_other=KeywordSettings.max_other if verify else None
    )
    settings = ListenerSettings(whisper=False, keywords=keywords)
    listener = Listener(PlanEditor(RulesParser().parse("drive on the asphalt road")), settings)
    schedule = AudioSchedule(clips, seed=3, noise_rms=noise_rms)
    hits = []
    for i in range(int(round(end / CHUNK_S))):
        hits += listener.feed(schedule.chunk(i * CHUNK_S, (i + 1) * CHUNK_S), (i + 1) * CHUNK_S)
    listener.close()
    return hits, listener.events


@pytest.mark.parametrize("name", ["stop_00.wav", "stop_01.wav", "stop_02.wav"])
@pytest.mark.parametrize("noisy", [False, True])
def test_a_stop_word_brakes_within_0_3_s_of_its_end_in_stream_time(name, noisy):
    speech = _read(name)
    if noisy:
        speech = mix_at_snr(speech, car_noise(speech.size, np.random.default_rng(1)), 10.0)
    hits, events = _stream([SaidClip(2.0, Path(name), speech)], 4.0)
    end = 2.0 + CLIPS[name]["speech_end_s"]
    assert len(hits) == 1
    assert end - 0.3 < hits[0].t <= end + 0.3
    assert [e.kind for e in events][:3] == ["speech_start", "keyword", "speech_end"]


@pytest.mark.parametrize("name", ["chat_00.wav", "chat_02.wav", "chat_07.wav", "chat_09.wav"])
def test_talk_without_a_safety_word_does_not_stop_the_car(name):
    hits, events = _stream([SaidClip(1.0, Path(name), _read(name))], 6.0)
    assert hits == []
    assert any(e.kind == "speech_start" for e in events)


def test_noise_alone_is_neither_speech_nor_a_stop():
    hits, events = _stream([], 20.0, noise_rms=0.03)
    assert hits == [] and events == []


def test_a_click_the_vad_drops_is_no_stop_even_when_the_spotter_hears_one():
    # The start of a "stop" (80 ms), under the car's noise at 0.6 m/s: the spotter hears "stop"
    # in it, the VAD drops the run as a click (shorter than min_speech_s). A stop there was
    # never sent to Whisper, so nothing released it (voice study, "slower", seed 6).
    click = _read("stop_00.wav")[: int(0.18 * 16_000)]
    schedule = AudioSchedule([SaidClip(1.0, Path("click"), click)], seed=1, noise_rms=0.01)
    listener = Listener(PlanEditor(RulesParser().parse("drive on the asphalt road")),
                        ListenerSettings(whisper=False))  # fmt: skip
    hits, audio = [], []
    for i in range(int(round(4.0 / CHUNK_S))):
        audio.append(schedule.chunk(i * CHUNK_S, (i + 1) * CHUNK_S, 0.6))
        hits += listener.feed(audio[-1], (i + 1) * CHUNK_S)
    listener.close()
    runs = [e.t for e in listener.events if e.kind in ("speech_start", "speech_end")]
    assert len(runs) == 2 and runs[1] - runs[0] < VadSettings().min_speech_s
    spotter = KeywordSpotter()
    i0 = int(round((runs[0] - 0.3) * 16_000))
    assert spotter.start(np.concatenate(audio)[i0 : i0 + 16_000]) == "stop"
    assert hits == []


def test_vad_finds_the_speech_of_a_clip():
    speech = _read("chat_00.wav")
    audio = np.concatenate([np.zeros(16000, np.float32), speech, np.zeros(16000, np.float32)])
    vad = StreamingVad()
    edges = [e for i in range(0, audio.size, 320) for e in vad.feed(audio[i : i + 320])]
    assert [e.kind for e in edges] == ["start", "end"]
    assert abs(edges[0].t - 1.1) < 0.2
    assert abs(edges[1].t - (1.0 + CLIPS["chat_00.wav"]["speech_end_s"])) < 0.3


def test_mix_at_snr_gives_the_ratio_asked_for_and_noise_is_seeded():
    rng = np.random.default_rng(0)
    speech = 0.3 * np.sin(np.linspace(0, 2000, 16000)).astype(np.float32)
    noise = pink_noise(16000, rng)
    mixed = mix_at_snr(speech, noise, 10.0)
    snr = 10 * np.log10(np.mean(speech**2) / np.mean((mixed - speech) ** 2))
    assert snr == pytest.approx(10.0, abs=0.2)
    assert np.array_equal(
        car_noise(800, np.random.default_rng(5)), car_noise(800, np.random.default_rng(5))
    )


def test_the_schedule_puts_a_clip_at_its_time_and_joins_the_noise():
    clip = np.ones(160, np.float32) * 0.5
    schedule = AudioSchedule([SaidClip(0.5, Path("x"), clip)], noise_rms=None)
    audio = np.concatenate([schedule.chunk(i * 0.02, (i + 1) * 0.02) for i in range(50)])
    assert np.flatnonzero(audio)[[0, -1]].tolist() == [8000, 8159]
    noisy = AudioSchedule([], seed=1, noise_rms=0.01)
    whole = np.concatenate([noisy.chunk(i * 0.02, (i + 1) * 0.02) for i in range(100)])
    assert whole.size == 32000 and 0.005 < float(np.std(whole)) < 0.02


def test_parse_say_reads_time_and_file_and_finds_the_end_of_speech():
    clip = parse_say(f"12.5:{DATA / 'stop_00.wav'}")
    assert clip.t == 12.5 and clip.samples.size > 1000
    assert clip.speech_end_s == pytest.approx(CLIPS["stop_00.wav"]["speech_end_s"], abs=0.02)
    assert speech_end(np.zeros(10, np.float32)) == 0.0


@pytest.mark.parametrize("spec", ["stop.wav", "x:stop.wav", "-1:stop.wav", "3:"])
def test_parse_say_refuses_a_bad_option_in_one_sentence(spec):
    with pytest.raises(AudioError, match="TIME:FILE"):
        parse_say(spec)


def test_parse_say_names_a_missing_file(tmp_path):
    with pytest.raises(AudioError, match="does not exist"):
        parse_say(f"1:{tmp_path / 'none.wav'}")


def test_a_word_in_car_noise_is_heard_after_a_minute_of_other_words():
    """Silero's recurrent state, carried over a minute of words and quiet, missed this one."""
    rng = np.random.default_rng(0)
    names = [f"stop_{i:02d}.wav" for i in range(8)]
    clips, t = [], 1.0
    for name in names:
        speech = _read(name)
        for noisy in (False, True):
            audio = mix_at_snr(speech, car_noise(speech.size, rng), 10.0) if noisy else speech
            clips.append(SaidClip(t, Path(name), audio))
            t += 4.0
    schedule = AudioSchedule(clips, seed=0, noise_rms=0.005)
    vad = StreamingVad()
    starts = [
        e.t
        for i in range(int(round(t / CHUNK_S)))
        for e in vad.feed(schedule.chunk(i * CHUNK_S, (i + 1) * CHUNK_S))
        if e.kind == "start"
    ]
    assert any(clips[-1].t - 0.1 < s < clips[-1].t + 0.5 for s in starts)


def test_the_hiss_of_the_next_word_is_no_pause_after_a_spotted_word():
    # unseen4's "The old stove in the cabin ...": "the old" is spotted as "whoa" and the VAD
    # takes the "s" of "stove" for 0.12 s of quiet; without the hiss check the car stopped
    speech = sf.read(str(DATA / "unseen4" / "chat_01.flac"), dtype="float32")[0] * 0.76
    said = [SaidClip(1.0, Path("chat_01.flac"), speech)]
    # (the verifier, which would drop it as well, is off: this is the hiss check alone)
    assert [h.word for h in _stream(said, 6.0, hiss=None, verify=False)[0]] == ["whoa"]
    assert _stream(said, 6.0, verify=False)[0] == []


@pytest.mark.parametrize("name", ["stop_16.wav", "stop_17.wav", "stop_18.wav", "stop_19.wav"])
@pytest.mark.parametrize("noisy", [False, True])
def test_a_whoa_said_alone_passes_the_hiss_check(name, noisy):
    speech = _read(name)
    if noisy:
        speech = mix_at_snr(speech, car_noise(speech.size, np.random.default_rng(2)), 10.0)
    hits, _ = _stream([SaidClip(2.0, Path(name), speech)], 4.0)
    # One brake; its label is the first keyphrase the spotter hears, often "wait" for a "whoa".
    assert len(hits) == 1 and hits[0].word in ("whoa", "wait")
    assert hits[0].t <= 2.0 + CLIPS[name]["speech_end_s"] + 0.3


def test_pause_hiss_is_high_for_a_fricative_and_low_for_quiet():
    rng = np.random.default_rng(0)
    t = np.arange(1600) / 16_000
    vowel = (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32)
    hiss = (0.05 * rng.standard_normal(1920)).astype(np.float32)
    quiet = pink_noise(1920, rng) * 0.005
    assert pause_hiss(vowel + 0.001 * rng.standard_normal(1600), hiss) > 7.0
    assert pause_hiss(vowel + pink_noise(1600, rng) * 0.005, quiet) < 7.0
