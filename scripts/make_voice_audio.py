"""Regenerate the spoken clips of the voice-while-driving tests under tests/data/voice.

espeak-ng reads each phrase in one of several voices; the clip is resampled to 16 kHz mono,
trimmed to 0.1 s of silence before and 0.15 s after the speech, and written as 16-bit PCM WAV.
Only clean speech is stored: tests and benchmarks mix the car's own noise (engine, wind) or
pink noise beneath at run time with ``adverbnav.voice.noise`` (seeded), which keeps the
committed audio small. ``manifest.json`` lists every clip with its text, its set (stop,
resume, confirm, amendment, chatter), where the speech ends in the clip, and for amendments what a
careful listener would change in the plan. The chatter holds no safety word but words that
sound near them (shop, top, hold, weight, what).

``--set unseen`` writes a second, held-out set to ``tests/data/voice/unseen/`` (FLAC, its own
manifest): other voices, variants, speaking rates and pitches, other chatter and 30 other
amendments. Once measured it became tuning material too.

``--set unseen2`` writes a third held-out set to ``tests/data/voice/unseen2/`` (FLAC): 8 more
voice/variant pairs at rates and pitches used in neither set, the 20 safety words, 6 resume
phrases, 8 spoken confirmations ("yes"), 10 other sentences of chatter and 30 other
amendments. Half of its amendments carry ``"car_speed_mps": 3.0``: the benchmark says them
under the car's own noise at full speed, as ``run --say`` hears them on the move.

``--set unseen3`` writes a fourth held-out set to ``tests/data/voice/unseen3/`` (FLAC), in the
same shape as unseen2: 8 more voice/variant pairs at rates and pitches used in none of the sets
above, other chatter (stomp, fault, vault, whole, woke, wafer, ...) and 30 amendments phrased
as other people say them ("ease off a bit", "stop next to the blue van", "steer clear of the
grass"), every other one under the car's noise at full speed.

``--set unseen4`` writes a fifth held-out set to ``tests/data/voice/unseen4/`` (FLAC), in the
same shape: 8 more voice/variant pairs, rates and pitches, other chatter (stoat, stove, asphalt,
malt, waste, Walter, woollen, wok, ghost, carrots) and 30 other amendments ("too fast, slow
down", "when the road forks, take the left one", "start over: ...", "no, take that back").
``--set unseen5`` writes a sixth held-out set to ``tests/data/voice/unseen5/`` (FLAC), in the
same shape: 8 more voice/variant pairs, other chatter (stopper, hall, gopher, waffles, stoplights,
halibut, weight, golfer, whole, woeful) and 30 other amendments ("step on it a little", "keep off
the sand please", "scratch that").
``--set unseen6`` writes a seventh held-out set to ``tests/data/voice/unseen6/`` (FLAC), in the
same shape, its phrases written blind by a helper that had not seen the parser (chatter: shop,
Hal, salt, gate, Noah, goal, "Carrie, on", eight, ago, stock).
``--set unseen7`` writes an eighth held-out set to ``tests/data/voice/unseen7/`` (FLAC), the same
way (chatter: Gouda, atop, Holt/hauled, weighed, woe, logo, carrion, cargo, continuity, hoe).
``--set unseen8`` writes a ninth held-out set to ``tests/data/voice/unseen8/`` (FLAC), the same
way (chatter: halter, waist, goslings, stomach, woven, Haldane, Gordon, contingency, Wayne,
caravan).
``--set unseen9`` writes a tenth held-out set to ``tests/data/voice/unseen9/`` (FLAC), the same
way (chatter: Walt, stomp, weights, Joe, stoat, malted, Kate, whole, spot, wade).
``--set unseen10`` writes an eleventh held-out set to ``tests/data/voice/unseen10/`` (FLAC), the
same way (chatter: altimeter, "Harry, on", weigh, Stott, whoops, and five lines of plain talk).
``--set unseen11`` writes a twelfth held-out set to ``tests/data/voice/unseen11/`` (FLAC), the
same way (chatter: five lines with words that merely sound near a safety or resume word,
and five lines of plain talk).
``--set unseen12`` writes a thirteenth held-out set to ``tests/data/voice/unseen12/`` (FLAC),
the same way, in 8 voice/variant pairs that the stop-word verifier kept back from training.
``--set unseen13`` writes a fourteenth held-out set to ``tests/data/voice/unseen13/`` (FLAC),
the same way, in 8 more such pairs (two kept back by both verifier members, six by one).
``--set unseen14`` writes a fifteenth held-out set to ``tests/data/voice/unseen14/`` (FLAC),
the same way, in 8 pairs no set used before (the verifier may have heard them in training).
``--set unseen15`` writes a sixteenth held-out set to ``tests/data/voice/unseen15/`` (FLAC),
the same way, with 12 refusals (ways to say no to a question) as well, in 8 pairs no set used
before. ``--set refusals`` writes 36 refusals of our own in voices of the tuned sets to
``tests/data/voice/refusals/``: tuning material for the answers part of the benchmark.
The held-out sets' phrases and voices are in ``voice_held_out.py``.

Needs espeak-ng on the PATH (``apt-get install espeak-ng``); the tests only need the files.

    python scripts/make_voice_audio.py                # the main (tuning) set
    python scripts/make_voice_audio.py --set unseen   # the first held-out set
    python scripts/make_voice_audio.py --set unseen2  # the second held-out set
    python scripts/make_voice_audio.py --set unseen3  # the third held-out set
    python scripts/make_voice_audio.py --set unseen4  # the fourth held-out set
    python scripts/make_voice_audio.py --set unseen5  # the fifth held-out set
    python scripts/make_voice_audio.py --set unseen6  # the sixth held-out set
    python scripts/make_voice_audio.py --set unseen7  # the seventh held-out set
    python scripts/make_voice_audio.py --set unseen8  # the eighth held-out set
    python scripts/make_voice_audio.py --set unseen9  # the ninth held-out set
    python scripts/make_voice_audio.py --set unseen10  # the tenth held-out set
    python scripts/make_voice_audio.py --set unseen11  # the eleventh held-out set
    python scripts/make_voice_audio.py --set unseen12  # the twelfth held-out set
    python scripts/make_voice_audio.py --set unseen13  # the thirteenth held-out set
    python scripts/make_voice_audio.py --set unseen14  # the fourteenth held-out set
    python scripts/make_voice_audio.py --set unseen15  # the fifteenth held-out set
    python scripts/make_voice_audio.py --set refusals  # refusals of our own (tuning)
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import soundfile as sf
import voice_held_out as held
from scipy.signal import resample_poly

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "voice"
RATE = 16_000
VOICES = (
    "en-us",
    "en-gb",
    "en-gb-scotland",
    "en-029",
    "en-us+f3",
    "en-gb-x-rp+f2",
    "en-us-nyc",
    "en-gb-x-gbclan+m3",
)

STOPS = [("stop", v) for v in VOICES] + [
    (w, VOICES[(i * 3 + k) % len(VOICES)])
    for k, w in enumerate(("halt", "wait", "whoa"))
    for i in range(4)
]
CONFIRMS = [("yes", VOICES[0]), ("yes please", VOICES[3]), ("yeah", VOICES[4])]
RESUMES = [
    (w, VOICES[i % len(VOICES)])
    for i, w in enumerate(("carry on", "continue", "go on", "keep going", "carry on", "continue"))
]

# Context of every amendment: "Drive on the asphalt road at 3 m/s until you see the parked car,
# then take the gravel road." The robot is on leg 1 (asphalt, 3.0 m/s).
AMENDMENTS = [
    ("slower", {"kind": "speed", "speed_max": 2.9}),
    ("slow down", {"kind": "speed", "speed_max": 2.9}),
    ("a bit slower", {"kind": "speed", "speed_max": 2.9}),
    ("much slower please", {"kind": "speed", "speed_max": 2.0}),
    ("half speed", {"kind": "speed", "speed": 1.5}),
    ("go slowly", {"kind": "speed", "speed": 1.5}),
    ("drive very slowly now", {"kind": "speed", "speed": 0.75}),
    ("a bit faster", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("faster", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("speed up a little", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go at two metres per second", {"kind": "speed", "speed": 2.0}),
    ("take the gravel road", {"kind": "terrain", "terrain": "gravel road"}),
    ("take the dirt road instead", {"kind": "terrain", "terrain": "dirt road"}),
    ("no, go back to the asphalt road", {"kind": "terrain", "terrain": "asphalt road"}),
    ("drive on the grass", {"kind": "terrain", "terrain": "grass"}),
    ("get off the grass", {"kind": "terrain", "avoid": "grass"}),
    ("stay off the sand", {"kind": "terrain", "avoid": "sand"}),
    ("keep away from the mud", {"kind": "terrain", "avoid": "mud"}),
    ("stop at the blue tent", {"kind": "landmark", "stop_at": "blue tent"}),
    ("stop when you see the red barn", {"kind": "landmark", "stop_at": "red barn"}),
    (
        "take the left road at the fork",
        {"kind": "landmark", "then_terrain": "road", "turn": "left", "at": "fork"},
    ),
    (
        "after the bridge take the sandy road",
        {"kind": "landmark", "then_terrain": "sandy road", "at": "bridge"},
    ),
    (
        "drive slowly on the dirt road until you see the water tower",
        {"kind": "instruction", "terrain": "dirt road", "speed": 1.5, "stop_at": "water tower"},
    ),
    (
        "new plan: take the sandy road and stop at the statue",
        {"kind": "instruction", "terrain": "sandy road", "stop_at": "statue"},
    ),
    (
        "follow the concrete path slowly until the gate",
        {"kind": "instruction", "terrain": "concrete path", "speed": 1.5, "stop_at": "gate"},
    ),
    ("cancel that", {"kind": "cancel"}),
    ("never mind", {"kind": "cancel"}),
    ("the weather is lovely today", {"kind": "rejected"}),
    ("faster, no, slower", {"kind": "rejected"}),
    ("hmm, maybe over there", {"kind": "rejected"}),
]

CHATTER = [
    "I think we should buy some bread at the shop on the way home.",
    "The top of the hill has a lovely view over the valley.",
    "Hold the camera a little higher so the picture is not blurry.",
    "What time does the train leave on Sunday morning?",
    "The weight of the box was more than twenty kilos.",
    "My brother spotted a deer near the old farm last week.",
    "Shall we have soup or salad for lunch today?",
    "The stock market was quiet all afternoon.",
    "She told me the story about the dog and the postman.",
    "Look at those clouds, it might rain later in the evening.",
    "The battery should last for about three hours of driving.",
    "We watched a film about whales in the ocean.",
]


# The held-out set: (voice+variant, words per minute, pitch 0-99), none of them in VOICES.
UNSEEN_VOICES = (
    ("en-gb-x-rp", 160, 45),
    ("en-gb-x-gbcwmd", 175, 50),
    ("en-us+m4", 200, 40),
    ("en-gb+f4", 150, 65),
    ("en-029+Andy", 185, 50),
    ("en-us+klatt", 170, 55),
    ("en-gb-scotland+f1", 190, 70),
    ("en-us-nyc+m2", 140, 35),
)
UNSEEN_STOPS = [("stop", i) for i in range(8)] + [
    (w, (i * 3 + k + 1) % 8) for k, w in enumerate(("halt", "wait", "whoa")) for i in range(4)
]
UNSEEN_RESUMES = [
    (w, (i + 3) % 8)
    for i, w in enumerate(("carry on", "continue", "go on", "keep going", "go ahead", "resume"))
]
UNSEEN_AMENDMENTS = [
    ("go slower", {"kind": "speed", "speed_max": 2.9}),
    ("slow down a bit", {"kind": "speed", "speed_max": 2.9}),
    ("a little slower please", {"kind": "speed", "speed_max": 2.9}),
    ("drive at half speed", {"kind": "speed", "speed": 1.5}),
    ("go very slowly", {"kind": "speed", "speed": 0.75}),
    ("slowly now", {"kind": "speed", "speed": 1.5}),
    ("go at one metre per second", {"kind": "speed", "speed": 1.0}),
    ("a little faster", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("speed up", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("go quicker", {"kind": "speed", "speed_min": 3.1, "speed_max": 4.0}),
    ("take the sandy road", {"kind": "terrain", "terrain": "sandy road"}),
    ("switch to the gravel road", {"kind": "terrain", "terrain": "gravel road"}),
    ("drive on the dirt road", {"kind": "terrain", "terrain": "dirt road"}),
    ("use the concrete path", {"kind": "terrain", "terrain": "concrete path"}),
    ("stay off the grass", {"kind": "terrain", "avoid": "grass"}),
    ("keep off the mud", {"kind": "terrain", "avoid": "mud"}),
    ("avoid the gravel", {"kind": "terrain", "avoid": "gravel"}),
    ("stop at the yellow flag", {"kind": "landmark", "stop_at": "yellow flag"}),
    ("stop when you reach the old bridge", {"kind": "landmark", "stop_at": "old bridge"}),
    ("park by the green car", {"kind": "landmark", "stop_at": "green car"}),
    (
        "take the right road at the fork",
        {"kind": "landmark", "then_terrain": "road", "turn": "right", "at": "fork"},
    ),
    (
        "after the statue take the dirt road",
        {"kind": "landmark", "then_terrain": "dirt road", "at": "statue"},
    ),
    (
        "at the gate take the gravel road",
        {"kind": "landmark", "then_terrain": "gravel road", "at": "gate"},
    ),
    (
        "new plan: follow the sandy road until the blue tent",
        {"kind": "instruction", "terrain": "sandy road", "stop_at": "blue tent"},
    ),
    (
        "drive slowly on the grass until you see the tree",
        {"kind": "instruction", "terrain": "grass", "speed": 1.5, "stop_at": "tree"},
    ),
    (
        "take the asphalt road quickly until the water tower",
        {"kind": "instruction", "terrain": "asphalt road", "speed": 3.0, "stop_at": "water tower"},
    ),
    ("undo that", {"kind": "cancel"}),
    ("scratch that", {"kind": "cancel"}),
    ("I wonder what is for dinner", {"kind": "rejected"}),
    ("slower, no, faster", {"kind": "rejected"}),
]
UNSEEN_CHATTER = [
    "The stopwatch on the shelf needs a new battery.",
    "We ate salted fish at the little harbour cafe.",
    "Whoever left the gate open should close it again.",
    "The waiter brought the water in a tall glass.",
    "He spotted the hotel on top of the hill.",
    "My sister lost a lot of weight over the summer.",
    "The horse wore a leather halter at the show.",
    "Hold on to your hat when the wind picks up.",
    "It was late in the afternoon when the post arrived.",
    "What a lovely shade of blue for the kitchen walls.",
]


def _say(text: str, voice: str, wpm: int = 175, pitch: int = 50) -> np.ndarray:
    with tempfile.TemporaryDirectory() as tmp:
        wav = Path(tmp) / "clip.wav"
        cmd = ["espeak-ng", "-v", voice, "-s", str(wpm), "-p", str(pitch), "-w", str(wav), text]
        subprocess.run(cmd, check=True)
        samples, rate = sf.read(str(wav), dtype="float32")
    g = int(np.gcd(rate, RATE))
    return resample_poly(samples, RATE // g, rate // g).astype(np.float32)


def speech_bounds(samples: np.ndarray) -> tuple[int, int]:
    """The first and last sample louder (10 ms envelope) than 2 % of the loudest."""
    env = np.convolve(np.abs(samples), np.ones(160) / 160, mode="same")
    loud = np.flatnonzero(env > 0.02 * env.max())
    return int(loud[0]), int(loud[-1])


def _trim(samples: np.ndarray) -> tuple[np.ndarray, float]:
    """Cut to 0.1 s before and 0.15 s after the speech; return the clip and where speech ends."""
    first, last = speech_bounds(samples)
    start = max(first - int(0.1 * RATE), 0)
    clip = samples[start : last + int(0.15 * RATE)]
    clip = 0.7 * clip / float(np.max(np.abs(clip)))
    return clip.astype(np.float32), (last - start) / RATE


def _write(out: Path, jobs: list, suffix: str) -> None:
    """Speak every job into ``out`` and write its manifest."""
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob(f"*{suffix}"):
        old.unlink()
    entries = []
    for kind, name, text, (voice, wpm, pitch), expect, *extra in jobs:
        clip, end_s = _trim(_say(text, voice, wpm, pitch))
        sf.write(str(out / f"{name}{suffix}"), clip, RATE, subtype="PCM_16")
        entry = {
            "file": f"{name}{suffix}",
            "set": kind,
            "text": text,
            "voice": voice if (wpm, pitch) == (175, 50) else f"{voice} s{wpm} p{pitch}",
            "speech_end_s": round(end_s, 3),
        }
        if expect is not None:
            entry["expect"] = expect
        entry.update(extra[0] if extra else {})
        entries.append(entry)
    (out / "manifest.json").write_text(json.dumps({"clips": entries}, indent=1) + "\n")


def _main_jobs() -> list:
    def v(name: str) -> tuple[str, int, int]:
        return (name, 175, 50)

    return (
        [("stop", f"stop_{i:02d}", w, v(x), None) for i, (w, x) in enumerate(STOPS)]
        + [("resume", f"resume_{i:02d}", w, v(x), None) for i, (w, x) in enumerate(RESUMES)]
        + [("confirm", f"confirm_{i:02d}", w, v(x), None) for i, (w, x) in enumerate(CONFIRMS)]
        + [
            ("amendment", f"amend_{i:02d}", t, v(VOICES[i % len(VOICES)]), exp)
            for i, (t, exp) in enumerate(AMENDMENTS)
        ]
        + [
            ("chatter", f"chat_{i:02d}", t, v(VOICES[(i * 5) % len(VOICES)]), None)
            for i, t in enumerate(CHATTER)
        ]
    )


def _unseen_jobs() -> list:
    voices = UNSEEN_VOICES
    return (
        [("stop", f"stop_{i:02d}", w, voices[k], None) for i, (w, k) in enumerate(UNSEEN_STOPS)]
        + [
            ("resume", f"resume_{i:02d}", w, voices[k], None)
            for i, (w, k) in enumerate(UNSEEN_RESUMES)
        ]
        + [
            ("amendment", f"amend_{i:02d}", t, voices[(i * 3) % 8], exp)
            for i, (t, exp) in enumerate(UNSEEN_AMENDMENTS)
        ]
        + [
            ("chatter", f"chat_{i:02d}", t, voices[(i * 5 + 2) % 8], None)
            for i, t in enumerate(UNSEEN_CHATTER)
        ]
    )


REFUSALS = (
    "No.", "Nope.", "No, not that.", "No thanks.", "Negative.", "Don't do that.",
    "No, that's wrong.", "No, keep it as it is.", "Not that one.", "No, I said slower.",
    "Absolutely not.", "No way.", "That's not what I said.", "Cancel that.", "Nope, wrong road.",
    "I don't think so.", "No, leave it.", "Nah.",
)  # fmt: skip
"""Ways to say no to a question (``--set refusals``, tuning material for the answers part)."""


def _refusal_jobs() -> list:
    """Each refusal in two voices of the tuned sets (the main set's and the first held-out's)."""
    voices = [(v, 175, 50) for v in VOICES] + list(UNSEEN_VOICES)
    return [
        ("refusal", f"refuse_{i:02d}_{k}", w, voices[(3 * i + 5 * k) % len(voices)], None)
        for i, w in enumerate(REFUSALS)
        for k in range(2)
    ]


CAR_SPEED = 3.0
"""Every other amendment of a held-out set is said under the car's noise at this speed (m/s)."""


def _held_out_jobs(
    voices: tuple, stops: list, resumes: list, confirms: list, amendments: list, chatter: list,
    amend_voice: tuple[int, int], chat_voice: tuple[int, int], refusals: list = (),
) -> list:  # fmt: skip
    """The jobs of a held-out set in unseen2's shape. Stops and resumes name their voice;
    confirmation i and refusal i take voice i (mod 8); amendment i takes voice (a * i + b) % 8
    for ``amend_voice`` (a, b), and every other one is said under the car's noise; chatter
    likewise."""

    def pick(rule: tuple[int, int], i: int) -> tuple:
        return voices[(rule[0] * i + rule[1]) % len(voices)]

    return (
        [("stop", f"stop_{i:02d}", w, voices[k], None) for i, (w, k) in enumerate(stops)]
        + [("resume", f"resume_{i:02d}", w, voices[k], None) for i, (w, k) in enumerate(resumes)]
        + [("confirm", f"confirm_{i:02d}", w, voices[i], None) for i, w in enumerate(confirms)]
        + [
            (
                "amendment",
                f"amend_{i:02d}",
                t,
                pick(amend_voice, i),
                exp,
                {"car_speed_mps": CAR_SPEED} if i % 2 else {},
            )
            for i, (t, exp) in enumerate(amendments)
        ]  # fmt: skip
        + [
            ("chatter", f"chat_{i:02d}", t, pick(chat_voice, i), None)
            for i, t in enumerate(chatter)
        ]
        + [
            ("refusal", f"refuse_{i:02d}", w, voices[i % len(voices)], None)
            for i, w in enumerate(refusals)
        ]
    )


HELD_OUT = {
    "unseen2": ((5, 1), (3, 4)),
    "unseen3": ((3, 2), (5, 1)),
    "unseen4": ((7, 3), (1, 6)),
    "unseen5": ((3, 5), (7, 2)),
    "unseen6": ((5, 3), (3, 6)),
    "unseen7": ((7, 5), (1, 4)),
    "unseen8": ((3, 7), (5, 5)),
    "unseen9": ((5, 7), (3, 2)),
    "unseen10": ((7, 1), (5, 3)),
    "unseen11": ((3, 1), (7, 5)),
    "unseen12": ((5, 5), (7, 3)),
    "unseen13": ((7, 7), (1, 2)),
    "unseen14": ((3, 3), (5, 6)),
    "unseen15": ((5, 3), (7, 6)),
}
"""Held-out set -> its (amendment, chatter) voice rules for ``_held_out_jobs``."""


def _held_out_set(name: str) -> list:
    """The jobs of held-out set ``name``, from its tables in ``voice_held_out``."""
    tables = ("VOICES", "STOPS", "RESUMES", "CONFIRMS", "AMENDMENTS", "CHATTER")
    amend_voice, chat_voice = HELD_OUT[name]
    return _held_out_jobs(
        *(getattr(held, f"{name.upper()}_{t}") for t in tables),
        amend_voice=amend_voice,
        chat_voice=chat_voice,
        refusals=getattr(held, f"{name.upper()}_REFUSALS", ()),
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--set", choices=("main", "unseen", "refusals", *HELD_OUT), default="main")
    args = ap.parse_args()
    if args.set == "main":
        _write(OUT, _main_jobs(), ".wav")
    elif args.set == "unseen":
        _write(OUT / "unseen", _unseen_jobs(), ".flac")
    elif args.set == "refusals":
        _write(OUT / "refusals", _refusal_jobs(), ".flac")
    else:
        _write(OUT / args.set, _held_out_set(args.set), ".flac")


if __name__ == "__main__":
    main()
