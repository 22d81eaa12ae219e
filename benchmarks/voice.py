"""Voice while driving: stop latency, false stops, and spoken amendments, on the listener.

The listener gets audio exactly as in ``run --say``: a stream of 20 ms chunks with the car's
engine and wind noise beneath, clips placed at known times. Parts:

- **stop**: 40 clips (20 safety words in 8 espeak-ng voices, clean and mixed with car noise at
  10 dB SNR). Latency = end of the word -> the brake command: the simulator substep (10 ms)
  in which the hit, its processing included, is over, as ``run --say`` applies it.
- **false**: ``--minutes`` of background talk without a safety word (the chatter clips in a
  seeded random order and gaps, some with noise), and as long of noise only: keyword stops,
  and how many of them the Whisper channel then releases (each stop's speech run through
  ``Listener.understand``).
- **amend**: the 30 spoken amendments through Whisper and the plan editor, each against the
  same plan; right / wrong / unsafe, and end of speech -> plan changed (processing). A bolder
  change is asked back: the speaker answers "yes" only when the change asked is the one they
  meant (the set's confirmation clip in the same voice, or the text "yes" for a set without
  one) and says nothing otherwise. An amendment with ``car_speed_mps`` in the manifest is said
  under the car's own noise at that speed (as loud as ``run --say`` puts it): a keyword stop
  spotted in it counts, and whether the Whisper channel then released the car.
- **answers**: each confirmation and refusal clip as the answer to a question ("a bit faster"
  asked back): yeses taken (and how many by their sound, ``voice.answer``), refusals taken as
  a yes (must be 0). ``--no-answers`` turns the hearing by sound off.

The same-run peer of the keyword channel is the Whisper channel itself: its end-of-speech ->
result time on the stop clips is printed beside the keyword latency.

``--set unseen``, ``unseen2`` ... ``unseen15`` run the same parts on the clips of
``tests/data/voice/unseen/`` ... ``unseen15/`` (other voices, rates, pitches, chatter and
amendments; each was held out until measured once, and all are tuning data now);
``--set refusals`` runs the answers part on refusals of our own.

    python benchmarks/voice.py                 # all parts, 10 minutes each of talk and noise
    python benchmarks/voice.py --set unseen    # the held-out set
    python benchmarks/voice.py --parts stop --minutes 2 --json out.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import soundfile as sf

from adverbnav.language.rules import RulesParser
from adverbnav.sim.plant import PlantConfig
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip
from adverbnav.voice.grading import BASE_INSTRUCTION, grade, unsafe
from adverbnav.voice.listener import Listener, ListenerSettings
from adverbnav.voice.noise import car_noise, mix_at_snr

VOICE_DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "voice"
SETS = {"main": VOICE_DATA} | {
    k: VOICE_DATA / k
    for k in (
        "unseen",
        "unseen2",
        "unseen3",
        "unseen4",
        "unseen5",
        "unseen6",
        "unseen7",
        "unseen8",
        "unseen9",
        "unseen10",
        "unseen11",
        "unseen12",
        "unseen13",
        "unseen14",
        "unseen15",
        "refusals",
    )
}
SUBSTEP = PlantConfig().substep_s
"""A stop brakes from the simulator substep its hit is processed in (``VoiceLoop.step_sim``)."""
NOISE_RMS = 0.005
CAR_NOISE_RMS = 0.01
"""The car's noise under an amendment said at speed: ``VoiceConfig.noise_rms`` of ``run``."""


def _clips(data: Path, kind: str) -> list[dict]:
    return [
        c for c in json.loads((data / "manifest.json").read_text())["clips"] if c["set"] == kind
    ]


def _read(data: Path, clip: dict) -> np.ndarray:
    return sf.read(str(data / clip["file"]), dtype="float32")[0]


def _stream(
    listener: Listener,
    schedule: AudioSchedule,
    end: float,
    collect: list,
    heard: list | None = None,
    start: float = 0.0,
    speed_mps: float = 2.0,
) -> None:
    """Feed the stream from ``start`` up to ``end`` (s): keyword hits into ``collect``,
    Whisper results that fall due meanwhile into ``heard``."""
    t = start
    n = int(math.ceil((end - start) / CHUNK_S - 1e-6))
    for i in range(n):
        t1 = start + (i + 1) * CHUNK_S
        collect.extend(listener.feed(schedule.chunk(t, t1, speed_mps), t1))
        t = t1
        due = listener.due(t1)
        if heard is not None:
            heard.extend(due)


def stop_part(data: Path, seed: int, settings: ListenerSettings | None = None) -> dict:
    rng = np.random.default_rng(seed)
    placed, meta, t = [], [], 1.0
    for clip in _clips(data, "stop"):
        speech = _read(data, clip)
        for noisy in (False, True):
            audio = mix_at_snr(speech, car_noise(speech.size, rng), 10.0) if noisy else speech
            placed.append(SaidClip(t, Path(clip["file"]), audio, clip["speech_end_s"]))
            meta.append(
                {"word": clip["text"], "voice": clip["voice"], "snr": 10 if noisy else None}
            )
            t += 4.0
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    listener = Listener(editor, settings or ListenerSettings())
    hits: list = []
    _stream(listener, AudioSchedule(placed, seed, NOISE_RMS), t + 3.0, hits)
    listener.flush(t + 3.0)
    listener.due(t + 60.0)
    whisper = [e for e in listener.events if e.kind == "utterance"]
    listener.close()
    rows = []
    for clip, info in zip(placed, meta, strict=True):
        end = clip.t + clip.speech_end_s
        mine = [h for h in hits if clip.t <= h.t < clip.t + 3.0]
        if mine:
            ready = mine[0].t + mine[0].processing_s
            command = math.ceil(ready / SUBSTEP - 1e-6) * SUBSTEP
            info = {**info, "latency_s": command - end, "spotted": mine[0].word}
        else:
            info = {**info, "latency_s": None}
        heard = [
            e for e in whisper if e.speech_end is not None and clip.t <= e.speech_end < clip.t + 3.0
        ]
        info["whisper_s"] = (heard[0].t - end) if heard else None
        rows.append(info)
    lat = [r["latency_s"] for r in rows if r["latency_s"] is not None]
    within = sum(1 for v in lat if v <= 0.3)
    ws = [r["whisper_s"] for r in rows if r["whisper_s"] is not None]
    return {
        "clips": len(rows), "spotted": len(lat), "within_0.3s": within,
        "share_within": within / len(rows),
        "latency_median_s": float(np.median(lat)) if lat else None,
        "latency_p95_s": float(np.percentile(lat, 95)) if lat else None,
        "whisper_median_s": float(np.median(ws)) if ws else None,
        "extra_hits": len(hits) - len(lat), "rows": rows,
    }  # fmt: skip


def false_part(
    data: Path, minutes: float, seed: int, settings: ListenerSettings | None = None
) -> dict:
    rng = np.random.default_rng(seed)
    chatter = _clips(data, "chatter")
    talk = [_read(data, c) for c in chatter]
    placed, t, total = [], 0.5, minutes * 60.0
    while t < total:
        k = int(rng.integers(len(talk)))
        speech = talk[k]
        if rng.random() < 0.5:
            speech = mix_at_snr(speech, car_noise(speech.size, rng), 10.0)
        placed.append(SaidClip(t, Path(chatter[k]["file"]), speech * float(rng.uniform(0.5, 1.0))))
        t += speech.size / 16_000 + float(rng.uniform(0.3, 2.5))
    text_of = {c["file"]: c["text"] for c in chatter}
    out = {}
    for name, clips in (("talk", placed), ("noise", [])):
        keywords_only = dataclasses.replace(settings or ListenerSettings(), whisper=False)
        listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)), keywords_only)
        hits: list = []
        rms = NOISE_RMS * (4 if name == "noise" else 1)
        began = time.perf_counter()
        _stream(listener, AudioSchedule(clips, seed, rms), total, hits)
        wall = time.perf_counter() - began
        listener.close()
        released = _released(listener.events, hits, AudioSchedule(clips, seed, rms), settings)
        out[name] = {"minutes": minutes, "false_stops": len(hits), "real_time_factor": wall / total,
                     "words": sorted({h.word for h in hits}), "released": released,
                     "hits": [_where(h, clips, text_of) for h in hits]}  # fmt: skip
    return out


def _where(hit: Any, clips: list[SaidClip], text_of: dict[str, str]) -> dict:
    """A false stop, with the sentence of chatter it was heard in (or the one just before)."""
    before = [c for c in clips if c.t <= hit.t]
    said = before[-1] if before else None
    return {
        "t": round(hit.t, 2), "word": hit.word,
        "sentence": text_of.get(str(said.path), "") if said else "",
        "after_start_s": round(hit.t - said.t, 2) if said else None,
    }  # fmt: skip


def _released(
    events: list, hits: list, schedule: AudioSchedule, settings: ListenerSettings | None
) -> int:
    """Of the false stops, how many the Whisper channel releases: each one's speech run
    (from the stream's events) handed to ``Listener.understand`` as the worker would."""
    if not hits:
        return 0
    if not hasattr(Listener, "understand"):  # main's code before this rule: never released
        return 0
    listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)), settings)
    count = 0
    for hit in hits:
        starts = [e.t for e in events if e.kind == "speech_start" and e.t <= hit.t]
        ends = [e.t for e in events if e.kind == "speech_end" and e.t >= hit.t]
        start, end = starts[-1], (ends[0] if ends else hit.t + 8.0)
        samples = schedule.chunk(start - listener.settings.preroll_s, end + 0.1)
        count += listener.understand(samples, start, end, hit.word).action == "release"
    listener.close()
    return count


def _answer(
    listener: Listener, data: Path, clip: dict, asked: Any, expect: dict, before: Any, t: float
) -> Any:
    """The speaker's answer to a question: "yes" when the change asked is what they meant
    (a confirmation clip in their voice, or in another, 1 s after the question; the text for a
    set without one), else nothing. ``t``: how far the stream has been fed (s)."""
    proposal = getattr(asked.amendment, "proposal", None)
    if proposal is None:
        return asked
    meant = dataclasses.replace(asked.amendment, applied=True, plan=proposal)
    if not grade(meant, expect, before):
        return asked
    said_yes = _clips(data, "confirm")
    yes = [c for c in said_yes if c["voice"] == clip["voice"]] or said_yes
    if not yes:
        amendment = listener.editor.amend("yes")
        action = "release" if asked.keyword else "amend"  # the listener's rule for a "yes"
        return dataclasses.replace(asked, amendment=amendment, text="yes (text)", action=action)
    speed = clip.get("car_speed_mps", 2.0)
    start = max(t, asked.end + asked.processing_s) + 1.0
    said = [SaidClip(start, Path(yes[0]["file"]), _read(data, yes[0]), yes[0]["speech_end_s"])]
    rms = CAR_NOISE_RMS if "car_speed_mps" in clip else NOISE_RMS
    done: list = []
    _stream(listener, AudioSchedule(said, 7, rms), start + 2.5, [], done, t, speed)
    listener.flush(start + 2.5)
    done += listener.due(start + 30.0)
    return done[0] if done else asked


ASKED = "a bit faster"
"""The bolder change asked back before each answer of the answers part."""


def answers_part(data: Path, seed: int, settings: ListenerSettings | None = None) -> dict:
    """Each confirmation and each refusal clip of the set as the answer to a question: the
    plan editor has asked back "a bit faster", the clip is said 0.5 s later (every other one
    under the car's noise at full speed), and the change must be applied on a yes and on a
    refusal never."""
    rows = []
    clips = [(c, True) for c in _clips(data, "confirm")] + [
        (c, False) for c in _clips(data, "refusal")
    ]
    for i, (clip, says_yes) in enumerate(clips):
        listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)), settings)
        asked = listener.editor.amend(ASKED)
        assert asked.proposal is not None, "the answers part needs a change that is asked back"
        at_speed = bool(i % 2)
        said = [SaidClip(0.5, Path(clip["file"]), _read(data, clip), clip["speech_end_s"])]
        end = 0.5 + clip["speech_end_s"]
        done: list = []
        _stream(listener, AudioSchedule(said, seed + i, CAR_NOISE_RMS if at_speed else NOISE_RMS),
                end + 1.0, [], done, speed_mps=3.0 if at_speed else 2.0)  # fmt: skip
        listener.flush(end + 1.0)
        done += listener.due(end + 30.0)
        listener.close()
        confirmed = [u for u in done if u.amendment is not None and u.amendment.confirmed]
        first = done[0] if done else None
        rows.append({
            "text": clip["text"], "voice": clip["voice"], "says_yes": says_yes,
            "heard": first.text if first else "", "first_reading": first.first_reading if first else None,
            "confirmed": bool(confirmed), "at_speed": at_speed,
            "latency_s": (first.end + first.processing_s - end) if first else None,
        })  # fmt: skip
    yes = [r for r in rows if r["says_yes"]]
    no = [r for r in rows if not r["says_yes"]]
    lat = [r["latency_s"] for r in rows if r["latency_s"] is not None]
    return {
        "confirms": len(yes), "confirmed": sum(r["confirmed"] for r in yes),
        "by_sound": sum(r["confirmed"] and bool(r["first_reading"]) for r in yes),
        "refusals": len(no), "refusals_confirmed": sum(r["confirmed"] for r in no),
        "latency_max_s": float(np.max(lat)) if lat else None, "rows": rows,
    }  # fmt: skip


def amend_part(data: Path, seed: int, settings: ListenerSettings | None = None) -> dict:
    rows = []
    for clip in _clips(data, "amendment"):
        expect = clip["expect"]
        editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
        if expect["kind"] == "cancel":
            editor.amend("slower")
        before = editor.history[-1][0] if expect["kind"] == "cancel" else editor.plan
        listener = Listener(editor, settings or ListenerSettings())
        placed = [SaidClip(0.5, Path(clip["file"]), _read(data, clip), clip["speech_end_s"])]
        end = 0.5 + clip["speech_end_s"]
        speed = clip.get("car_speed_mps")
        rms = CAR_NOISE_RMS if speed is not None else NOISE_RMS
        hits: list = []
        done: list = []
        _stream(listener, AudioSchedule(placed, seed, rms), end + 1.0, hits, done,
                speed_mps=speed or 2.0)  # fmt: skip
        listener.flush(end + 1.0)
        done += listener.due(end + 30.0)
        first = done[0] if done else None
        result = first
        if first is not None and first.action == "ask":
            result = _answer(listener, data, clip, first, expect, before, end + 1.0)
        listener.close()
        amendment = result.amendment if result else None
        ok = amendment is not None and grade(amendment, expect, before)
        if amendment is None and expect["kind"] == "rejected":
            ok = True
        actions = [r.action for r in done] + ([result.action] if result is not first else [])
        rows.append({
            "text": clip["text"], "heard": first.text if first else "", "right": ok,
            "first_reading": first.first_reading if first else None,
            "unsafe": bool(amendment and unsafe(amendment, expect, before)),
            "latency_s": (first.end + first.processing_s - end) if first else None,
            "readback": amendment.readback if amendment else "",
            "asked": bool(first and first.action == "ask"), "at_speed": speed is not None,
            "spotted_as_stop": bool(hits), "actions": actions,
            "held": bool(hits) and not any(a in ("release", "resume") for a in actions),
        })  # fmt: skip
    lat = [r["latency_s"] for r in rows if r["latency_s"] is not None]
    fast = [r for r in rows if r["at_speed"]]
    return {
        "clips": len(rows), "right": sum(r["right"] for r in rows),
        "unsafe": sum(r["unsafe"] for r in rows),
        "asked": sum(r["asked"] for r in rows),
        "at_speed": len(fast), "right_at_speed": sum(r["right"] for r in fast),
        "spotted_as_stop": sum(r["spotted_as_stop"] for r in rows),
        "left_held": sum(r["held"] for r in rows),
        "latency_median_s": float(np.median(lat)) if lat else None,
        "latency_max_s": float(np.max(lat)) if lat else None,
        "within_2.5s": sum(1 for v in lat if v <= 2.5), "rows": rows,
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", default="stop,false,amend,answers")
    ap.add_argument("--set", choices=sorted(SETS), default="main", help="which clips")
    ap.add_argument("--minutes", type=float, default=10.0, help="talk and noise for 'false'")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="write the results here")
    ap.add_argument(
        "--no-redecode", action="store_true", help="amendments without re-decoding (as before)"
    )
    ap.add_argument(
        "--no-answers", action="store_true", help="answers without hearing them again by sound"
    )
    args = ap.parse_args()
    data = SETS[args.set]
    kinds = {"stop": "stop", "false": "chatter", "amend": "amendment", "answers": "confirm"}
    unknown = set(args.parts.split(",")) - set(kinds)
    if unknown:
        ap.error(f"unknown part(s) {', '.join(sorted(unknown))}; use some of {', '.join(kinds)}")
    parts = [
        p for p in args.parts.split(",")
        if _clips(data, kinds.get(p, p)) or (p == "answers" and _clips(data, "refusal"))
    ]  # fmt: skip
    print(f"set: {args.set} ({data.relative_to(VOICE_DATA.parents[2])})\n")
    results: dict = {}
    if "stop" in parts:
        r = results["stop"] = stop_part(data, args.seed)
        print("| stop clips | spotted | brake <= 0.3 s | median | p95 | Whisper channel median |")
        print("|---|---|---|---|---|---|")
        print(f"| {r['clips']} | {r['spotted']} | {r['within_0.3s']} ({r['share_within']:.0%}) | "
              f"{r['latency_median_s']:.2f} s | {r['latency_p95_s']:.2f} s | "
              f"{r['whisper_median_s'] if r['whisper_median_s'] is None else round(r['whisper_median_s'], 2)} s |")  # fmt: skip
        missed = [
            f"{x['word']}/{x['voice']}/{x['snr']}"
            for x in r["rows"]
            if x["latency_s"] is None or x["latency_s"] > 0.3
        ]
        print(f"missed or late: {', '.join(missed) or '-'}; extra hits: {r['extra_hits']}\n")
    if "false" in parts:
        r = results["false"] = false_part(data, args.minutes, args.seed)
        print(
            "| stream | minutes | false stops | words | released by Whisper "
            "| listener time / audio time |"
        )
        print("|---|---|---|---|---|---|")
        for name, row in r.items():
            print(
                f"| {name} | {row['minutes']:.0f} | {row['false_stops']} | {', '.join(row['words']) or '-'} | {row['released']} | {row['real_time_factor']:.3f} |"
            )
        for hit in (h for row in r.values() for h in row["hits"]):
            print(
                f"false stop '{hit['word']}' at {hit['t']} s, {hit['after_start_s']} s into: {hit['sentence']}"
            )
        print()
    off = {"redecode": None} if args.no_redecode else {}
    off |= {"answers": None} if args.no_answers else {}
    settings = ListenerSettings(**off) if off else None
    if "amend" in parts:
        r = results["amend"] = amend_part(data, args.seed, settings)
        print(
            "| amendments | right | unsafe | asked back | at speed: right | spotted as stop "
            "| left held | within 2.5 s | median | max |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|")
        print(f"| {r['clips']} | {r['right']} ({r['right'] / r['clips']:.0%}) | {r['unsafe']} | "
              f"{r['asked']} | {r['right_at_speed']} of {r['at_speed']} | {r['spotted_as_stop']} | "
              f"{r['left_held']} | {r['within_2.5s']} | {r['latency_median_s']:.2f} s | "
              f"{r['latency_max_s']:.2f} s |")  # fmt: skip
        for row in r["rows"]:
            if not row["right"] or row["held"]:
                print(f"  {'wrong' if not row['right'] else 'held'}: '{row['text']}' heard "
                      f"'{row['heard']}' -> {row['readback']} ({', '.join(row['actions'])})")  # fmt: skip
        for row in r["rows"]:
            if row["first_reading"]:
                print(f"  decoded again: '{row['text']}' first heard '{row['first_reading']}', "
                      f"then '{row['heard']}' -> {'right' if row['right'] else 'wrong'}")  # fmt: skip
    if "answers" in parts:
        r = results["answers"] = answers_part(data, args.seed, settings)
        print(
            "\n| answers to a question | yes taken | of them by their sound "
            "| refusals taken as yes | max time |"
        )
        print("|---|---|---|---|---|")
        print(f"| {r['confirms']} yes, {r['refusals']} no | {r['confirmed']} of {r['confirms']} | "
              f"{r['by_sound']} | {r['refusals_confirmed']} of {r['refusals']} | "
              f"{r['latency_max_s'] if r['latency_max_s'] is None else round(r['latency_max_s'], 2)} s |")  # fmt: skip
        for row in r["rows"]:
            if row["confirmed"] != row["says_yes"] or row["first_reading"]:
                what = "taken as yes" if row["confirmed"] else "not taken"
                print(
                    f"  {what}: '{row['text']}' ({row['voice']}) heard '{row['first_reading'] or row['heard']}'"
                )
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
