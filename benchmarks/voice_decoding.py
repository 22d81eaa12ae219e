"""Whisper decoding options on the plan channel, measured on the speech runs the listener sends.

Each amendment clip of a set is streamed as in ``benchmarks/voice.py`` (the car's noise at
speed where the manifest says so), the keyword channel and the VAD cut its speech runs, and
the first run (pre-roll included, as the listener hands it over) is transcribed once per
option, with the plan channel's prompt. Each text goes through ``reread`` and the plan editor
and is graded against the manifest; a change asked back is taken as confirmed by the text
"yes" when it is the one meant. Decode time is the sum over the runs, per option; the options
take turns on each run, so a change of load falls on all of them alike (the shipped option is
the same-run peer).

    python benchmarks/voice_decoding.py --sets main,unseen,unseen2,unseen3
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from faster_whisper import WhisperModel
from voice import CAR_NOISE_RMS, NOISE_RMS, SETS, _clips, _read, _stream

from adverbnav.language.rules import RulesParser
from adverbnav.language.speech import bundled_model_path
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import AudioSchedule, SaidClip
from adverbnav.voice.grading import BASE_INSTRUCTION, grade, unsafe
from adverbnav.voice.listener import AMEND_PROMPT, Listener, ListenerSettings
from adverbnav.voice.reread import reread

HOTWORDS = "slower faster half speed gravel road dirt road sandy road concrete path grass fork"
OPTIONS: dict[str, dict] = {
    "greedy, VAD on (shipped)": {},
    "beam 5": {"beam_size": 5},
    "VAD off": {"vad_filter": False},
    "no_speech_threshold 0.3": {"no_speech_threshold": 0.3},
    "no_speech_threshold 0.9": {"no_speech_threshold": 0.9},
    "hotwords": {"hotwords": HOTWORDS},
}
"""Option name -> keyword arguments of ``WhisperModel.transcribe`` over the shipped ones."""
SHIPPED = {
    "language": "en", "beam_size": 1, "vad_filter": True, "initial_prompt": AMEND_PROMPT,
    "condition_on_previous_text": False,
}  # fmt: skip


def speech_runs(data: Path, seed: int = 0) -> list[tuple[dict, np.ndarray]]:
    """Each amendment clip with the audio of the first speech run the listener would send."""
    return [(clip, first_run(data, clip, seed)) for clip in _clips(data, "amendment")]


def first_run(data: Path, clip: dict, seed: int = 0) -> np.ndarray:
    """The first speech run the listener sends for ``clip`` (pre-roll included), said at
    0.5 s over the car's noise at ``car_speed_mps`` when the clip has one; empty when the VAD
    hears no speech."""
    preroll = ListenerSettings().preroll_s
    speed = clip.get("car_speed_mps")
    placed = [SaidClip(0.5, Path(clip["file"]), _read(data, clip), clip["speech_end_s"])]
    schedule = AudioSchedule(placed, seed, CAR_NOISE_RMS if speed else NOISE_RMS)
    settings = dataclasses.replace(ListenerSettings(), whisper=False)
    listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)), settings)
    end = 0.5 + clip["speech_end_s"] + 1.0
    _stream(listener, schedule, end, [], speed_mps=speed or 2.0)
    listener.flush(end)
    listener.close()
    starts = [e.t for e in listener.events if e.kind == "speech_start"]
    ends = [e.t for e in listener.events if e.kind == "speech_end"]
    if not starts:
        return np.zeros(0, np.float32)
    replay = AudioSchedule(placed, seed, CAR_NOISE_RMS if speed else NOISE_RMS)
    return replay.chunk(starts[0] - preroll, ends[0] + 0.1, speed or 2.0)


def graded(clip: dict, text: str) -> tuple[bool, bool]:
    """Right and unsafe, for ``text`` heard as this amendment (a "yes" where it was asked)."""
    expect = clip["expect"]
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    if expect["kind"] == "cancel":
        editor.amend("slower")
    before = editor.history[-1][0] if expect["kind"] == "cancel" else editor.plan
    if not text.strip():
        return expect["kind"] == "rejected", False
    amendment = editor.amend(reread(text))
    if amendment.proposal is not None:
        meant = dataclasses.replace(amendment, applied=True, plan=amendment.proposal)
        if grade(meant, expect, before):
            amendment = editor.amend("yes")
    return grade(amendment, expect, before), unsafe(amendment, expect, before)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", default="main,unseen,unseen2,unseen3")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    model = WhisperModel(str(bundled_model_path()), device="cpu", compute_type="int8")
    results: dict = {}
    for name in args.sets.split(","):
        runs = speech_runs(SETS[name])
        row = results[name] = {o: {"right": 0, "unsafe": 0, "decode_s": 0.0, "heard": []}
                               for o in OPTIONS}  # fmt: skip
        for clip, samples in runs:  # every option on a run in turn: the same load for each
            for option, extra in OPTIONS.items():
                began = time.perf_counter()
                text = ""
                if samples.size:
                    segments, _ = model.transcribe(samples, **(SHIPPED | extra))
                    text = " ".join(s.text.strip() for s in segments).strip()
                cell = row[option]
                cell["decode_s"] += time.perf_counter() - began
                ok, risky = graded(clip, text)
                cell["right"] += ok
                cell["unsafe"] += risky
                cell["heard"].append(text)
        for option, cell in row.items():
            print(f"| {name} | {option} | {cell['right']} of {len(runs)} | {cell['unsafe']} | "
                  f"{cell['decode_s']:.1f} s |")  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
