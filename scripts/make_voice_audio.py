"""Regenerate the spoken clips of the voice-while-driving tests under tests/data/voice.

espeak-ng reads each phrase in one of several voices; the clip is resampled to 16 kHz mono,
trimmed to 0.1 s of silence before and 0.15 s after the speech, and written as 16-bit PCM WAV.
Only clean speech is stored: tests and benchmarks mix the car's own noise (engine, wind) or
pink noise beneath at run time with ``adverbnav.voice.noise`` (seeded), which keeps the
committed audio small. ``manifest.json`` lists every clip with its text, its set (stop,
resume, amendment, chatter), where the speech ends in the clip, and for amendments what a
careful listener would change in the plan. The chatter holds no safety word but words that
sound near them (shop, top, hold, weight, what).

Needs espeak-ng on the PATH (``apt-get install espeak-ng``); the tests only need the files.

    python scripts/make_voice_audio.py
"""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import soundfile as sf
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


def _say(text: str, voice: str) -> np.ndarray:
    with tempfile.TemporaryDirectory() as tmp:
        wav = Path(tmp) / "clip.wav"
        subprocess.run(["espeak-ng", "-v", voice, "-w", str(wav), text], check=True)
        samples, rate = sf.read(str(wav), dtype="float32")
    g = int(np.gcd(rate, RATE))
    return resample_poly(samples, RATE // g, rate // g).astype(np.float32)


def _trim(samples: np.ndarray) -> tuple[np.ndarray, float]:
    """Cut to 0.1 s before and 0.15 s after the speech; return the clip and where speech ends."""
    env = np.convolve(np.abs(samples), np.ones(160) / 160, mode="same")
    loud = np.flatnonzero(env > 0.02 * env.max())
    first, last = int(loud[0]), int(loud[-1])
    start = max(first - int(0.1 * RATE), 0)
    clip = samples[start : last + int(0.15 * RATE)]
    clip = 0.7 * clip / float(np.max(np.abs(clip)))
    return clip.astype(np.float32), (last - start) / RATE


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.glob("*.wav"):
        old.unlink()
    entries = []
    jobs = (
        [("stop", f"stop_{i:02d}", w, v, None) for i, (w, v) in enumerate(STOPS)]
        + [("resume", f"resume_{i:02d}", w, v, None) for i, (w, v) in enumerate(RESUMES)]
        + [
            ("amendment", f"amend_{i:02d}", t, VOICES[i % len(VOICES)], exp)
            for i, (t, exp) in enumerate(AMENDMENTS)
        ]
        + [
            ("chatter", f"chat_{i:02d}", t, VOICES[(i * 5) % len(VOICES)], None)
            for i, t in enumerate(CHATTER)
        ]
    )
    for kind, name, text, voice, expect in jobs:
        clip, end_s = _trim(_say(text, voice))
        sf.write(str(OUT / f"{name}.wav"), clip, RATE, subtype="PCM_16")
        entry = {
            "file": f"{name}.wav",
            "set": kind,
            "text": text,
            "voice": voice,
            "speech_end_s": round(end_s, 3),
        }
        if expect is not None:
            entry["expect"] = expect
        entries.append(entry)
    (OUT / "manifest.json").write_text(json.dumps({"clips": entries}, indent=1) + "\n")


if __name__ == "__main__":
    main()
