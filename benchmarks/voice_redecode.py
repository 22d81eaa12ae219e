"""Parse-guided re-decoding, measured: a failed first reading decoded again in other ways.

For each amendment clip of the tuning sets (said as ``benchmarks/voice.py``'s amend part says
it: over the quiet background, or under the car's noise at ``car_speed_mps``) and each chatter
clip (every other one under the car's noise at 3 m/s), the first speech run the listener
sends (``voice_decoding.first_run``) is read as the plan channel reads it (greedy, the
amendment prompt). When the plan editor rejects that reading for what it heard
(``redecode.worth_redecoding``), every candidate reading below decodes the run again; a
strategy takes the first of its texts that the editor would act on (``redecode.acceptable``).
Graded as ``voice_decoding.graded`` does (a change asked back is answered by the text "yes"
when it is the one meant). Columns: right of the amendments, unsafe (faster than asked or
onto what was to be avoided), chatter acted on (applied or asked back), and the extra decode
time per failed first reading (mean and max; only those pay it). The oracle is right when
any text of any reading is. Results are cached per run in ``--cache``, so a run stopped by
the deadline goes on where it stopped.

    python benchmarks/voice_redecode.py --sets unseen4,unseen3,unseen2,unseen,main \\
        --cache /tmp/redecode.json
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from voice import SETS, _clips, _read
from voice_decoding import first_run, graded

from adverbnav.errors import AudioError
from adverbnav.language.rules import RulesParser
from adverbnav.language.speech import shared_transcriber
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.grading import BASE_INSTRUCTION
from adverbnav.voice.listener import ListenerSettings
from adverbnav.voice.redecode import (
    OTHER_PROMPT,
    Reading,
    acceptable,
    choose,
    readings_of,
    worth_redecoding,
)
from adverbnav.voice.reread import reread

CANDIDATES: tuple[Reading, ...] = (
    Reading("n best, amendment prompt"),
    Reading("n best, no prompt", prompt=""),
    Reading("n best, other phrases prompt", prompt=OTHER_PROMPT),
    Reading("greedy, denoised", n=1, audio="denoised"),
)
"""Every reading measured; a strategy is one of them, or a cascade of them in turn. (A
louder copy of the run, ``redecode.louder``, was measured on unseen4 and half of unseen3 and
fixed nothing the others did not: left out to save time.)"""
NBEST = {r.name: r.n > 1 for r in CANDIDATES}
TWO = [("n best, amendment prompt", None), ("n best, no prompt", None)]
SHOWN = "the two n best in turn, 2 agreeing, at most 9 words (shipped)"
"""The strategy whose changes are listed one by one (the one built into the listener)."""
STRATEGIES: dict[str, tuple] = {
    "beam 5 top 1, amendment prompt": ([("n best, amendment prompt", 1)], None),
    "n best (5), amendment prompt": ([("n best, amendment prompt", None)], None),
    "beam 5 top 1, no prompt": ([("n best, no prompt", 1)], None),
    "n best (5), no prompt": ([("n best, no prompt", None)], None),
    "n best (5), other phrases prompt": ([("n best, other phrases prompt", None)], None),
    "greedy, denoised": ([("greedy, denoised", None)], None),
    "n best amendment prompt, then n best no prompt": (TWO, None),
    "all four in turn": ([(r.name, None) for r in CANDIDATES], None),
    "the two n best in turn, 2 hypotheses agreeing": (TWO, 2, None),
    "the two n best in turn, 3 hypotheses agreeing": (TWO, 3, None),
    "all four in turn, 2 hypotheses agreeing": ([(r.name, None) for r in CANDIDATES], 2, None),
    "the two n best in turn, 2 agreeing, at most 9 words (shipped)": (TWO, 2, 9),
}  # fmt: skip
"""Strategy -> the readings it tries in turn, each with how many of its texts (None: all),
how many hypotheses must agree on a change (``redecode.choose``; None: the first text the
editor would act on is taken), and the longest alternative taken (words; None: any)."""


def _editor(expect: dict) -> PlanEditor:
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    if expect["kind"] == "cancel":
        editor.amend("slower")
    return editor


def judge(clip: dict, text: str) -> dict:
    """What the editor makes of ``text`` heard as this clip: acted on, right, unsafe."""
    amendment = _editor(clip["expect"]).amend(reread(text)) if text.strip() else None
    right, risky = graded(clip, text)
    return {
        "text": text,
        "acted": bool(amendment and (amendment.applied or amendment.proposal is not None)),
        "acceptable": bool(amendment and acceptable(amendment)),
        "redecode": bool(amendment is None or worth_redecoding(amendment)),
        "right": right, "unsafe": risky,
    }  # fmt: skip


def measure(data: Path, clip: dict, transcriber, quick: bool = False) -> dict:
    samples = first_run(data, clip)
    began = time.perf_counter()
    try:
        text = transcriber.transcribe(samples, "heard while driving").text if samples.size else ""
    except AudioError:
        text = ""
    row = {"first": judge(clip, text), "first_s": time.perf_counter() - began, "readings": {}}
    if not row["first"]["redecode"] or not samples.size:
        return row
    began = time.perf_counter()
    transcriber.encoded(samples)  # the n-best readings share one encoding of the run
    row["encode_s"] = time.perf_counter() - began
    for reading in CANDIDATES[:2] if quick else CANDIDATES:
        began = time.perf_counter()
        texts = readings_of(transcriber, samples, reading)
        row["readings"][reading.name] = {
            "s": time.perf_counter() - began, "texts": [judge(clip, t) for t in texts]}  # fmt: skip
    return row


def outcome(row: dict, strategy: tuple) -> tuple[dict | None, float]:
    """The reading a strategy ends with, and the extra decode seconds it spent (None when
    a reading of the strategy was not measured on this run)."""
    plan, agree, longest = (*strategy, None)[:3]
    if not row["readings"]:
        return row["first"], 0.0
    if any(name not in row["readings"] for name, _ in plan):
        return None, 0.0
    extra, encoded, texts = 0.0, False, []
    for name, count in plan:
        reading = row["readings"][name]
        if NBEST[name] and not encoded:  # the first n-best reading pays the encoding
            extra, encoded = extra + row.get("encode_s", 0.0), True
        extra += reading["s"]
        texts += reading["texts"][:count]
        if agree is None:
            for t in reading["texts"][:count]:
                if t["acceptable"]:
                    return t, extra
            continue
        chosen = choose([t["text"] for t in texts], _editor(row["expect"]), agree, longest)
        if chosen is not None:
            return next(t for t in texts if t["text"] == chosen), extra
    return row["first"], extra


def table(rows: dict) -> None:
    amend = [r for r in rows.values() if r["kind"] == "amendment"]
    chat = [r for r in rows.values() if r["kind"] == "chatter"]
    failed = [r for r in amend + chat if r["readings"]]
    print(f"{len(amend)} amendment runs, {len(chat)} chatter runs; "
          f"{len(failed)} first readings rejected for their hearing "
          f"({sum(1 for r in amend if r['readings'])} amendments, "
          f"{sum(1 for r in chat if r['readings'])} chatter); first reading mean "
          f"{sum(r['first_s'] for r in amend + chat) / max(len(amend + chat), 1):.2f} s\n")  # fmt: skip
    print("| strategy | right of amendments | unsafe | chatter acted on | extra s per failed "
          "first reading, mean / max | extra / first reading's time |")  # fmt: skip
    print("|---|---|---|---|---|---|")
    plans = {"first reading only (as before)": ([], None)} | STRATEGIES
    for name, plan in plans.items():
        got = [(r, o, e) for r in amend + chat for o, e in [outcome(r, plan)] if o is not None]
        extras = [e for r, _, e in got if r["readings"]]
        a = [(r, o) for r, o, _ in got if r["kind"] == "amendment"]
        c = [o for r, o, _ in got if r["kind"] == "chatter"]
        mean = sum(extras) / len(extras) if extras else 0.0
        ratio = [e / r["first_s"] for r, _, e in got if r["readings"]]
        print(f"| {name} | {sum(o['right'] for _, o in a)} of {len(a)} | "
              f"{sum(o['unsafe'] for _, o in a)} | {sum(o['acted'] for o in c)} of {len(c)} | "
              f"{mean:.2f} / {max(extras, default=0.0):.2f} | "
              f"{sum(ratio) / len(ratio) if ratio else 0.0:.2f}x |")  # fmt: skip
    oracle = sum(
        r["first"]["right"] or any(t["right"] for x in r["readings"].values() for t in x["texts"])
        for r in amend
    )
    print(f"| oracle (any text of any reading right) | {oracle} of {len(amend)} | - | - | - |")
    by_set: dict[str, list] = {}
    for r in amend:
        by_set.setdefault(r["set"], []).append(r)
    print("\nper set, right of amendments (first reading -> n best amendment prompt -> the two "
          "n best in turn -> shipped (2 agreeing, <= 9 words) -> all four -> oracle):")  # fmt: skip
    for name, rs in by_set.items():
        cells = [sum((outcome(r, p)[0] or {"right": math.nan})["right"] for r in rs) for p in (
            ([], None), STRATEGIES["n best (5), amendment prompt"],
            STRATEGIES["n best amendment prompt, then n best no prompt"], STRATEGIES[SHOWN],
            STRATEGIES["all four in turn"])]  # fmt: skip
        best = sum(r["first"]["right"] or any(t["right"] for x in r["readings"].values()
                                              for t in x["texts"]) for r in rs)  # fmt: skip
        print(f"  {name}: {' -> '.join(map(str, cells))} -> {best} of {len(rs)}")
    print(f"\nwhat {SHOWN!r} changes:")
    for key, r in rows.items():
        got, _ = outcome(r, STRATEGIES[SHOWN])
        if got is not None and got is not r["first"]:
            print(
                f"  {key} ({r['kind']}{', at speed' if r['at_speed'] else ''}) "
                f"'{r['said']}': '{r['first']['text']}' -> '{got['text']}' "
                f"{'right' if got['right'] else 'WRONG'}{' UNSAFE' if got['unsafe'] else ''}"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", default="unseen4,unseen3,unseen2,unseen,main")
    ap.add_argument("--cache", help="keep the results per run in this JSON file (resumed)")
    ap.add_argument("--chatter", action=argparse.BooleanOptionalAction, default=True)
    ap.add_argument("--quick", action="store_true", help="only the two n-best readings")
    args = ap.parse_args()
    if "unseen6" in args.sets.split(","):
        raise SystemExit("unseen6 is the held-out set; it is not measured here.")
    cache = Path(args.cache) if args.cache else None
    rows: dict = json.loads(cache.read_text()) if cache and cache.exists() else {}
    settings = ListenerSettings()
    transcriber = shared_transcriber(settings.asr)
    transcriber.prompt = settings.prompt
    for name in args.sets.split(","):
        data = SETS[name]
        clips = [("amendment", c) for c in _clips(data, "amendment")]
        if args.chatter:
            for i, c in enumerate(_clips(data, "chatter")):
                said = {**c, "expect": {"kind": "rejected"}}
                said.setdefault("speech_end_s", _read(data, c).size / 16_000)
                clips.append(("chatter", said | ({"car_speed_mps": 3.0} if i % 2 else {})))
        for kind, clip in clips:
            key = f"{name}/{clip['file']}"
            if key in rows:
                continue
            rows[key] = {"set": name, "kind": kind, "said": clip["text"], "expect": clip["expect"],
                         "at_speed": "car_speed_mps" in clip,
                         **measure(data, clip, transcriber, args.quick)}  # fmt: skip
            if cache is not None:
                cache.write_text(json.dumps(rows, indent=1) + "\n")
    for key, row in rows.items():  # runs cached before the expectation was kept with them
        if "expect" not in row:
            said = {c["file"]: c for c in _clips(SETS[row["set"]], "amendment")}
            row["expect"] = said.get(key.split("/", 1)[1], {}).get("expect", {"kind": "rejected"})
    table({k: r for k, r in rows.items() if r["set"] in args.sets.split(",")})


if __name__ == "__main__":
    main()
