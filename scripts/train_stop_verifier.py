"""Train the stop-word verifier (``adverbnav/voice/verifier.py``) on espeak-ng speech.

Positives: "stop", "halt", "wait" and "whoa", alone, doubled or with a short tail ("stop
now"). Negatives: words whose phones lie within two edits of a safety word's (cmudict, as
pocketsphinx ships it; homophones such as "weight" left out, since nothing can tell them
apart), other short words, and two-word beginnings of talk. Every voice/variant pair that a
measurement set under ``tests/data/voice`` uses is left out of training, so each set stays a
check on voices the verifier never heard. Each clip is heard twice, in the car's noise or in
pink noise or clean, at a random level and with the cut points of the listener's speech runs
jittered. Writes ``adverbnav/voice/stop_verifier.npz`` and prints held-out accuracy (on voice
pairs kept back from training).

Needs espeak-ng on the PATH (``apt-get install espeak-ng``); about three minutes on 2 cores.

    python scripts/train_stop_verifier.py
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_voice_audio as audio  # noqa: E402
import voice_held_out as held  # noqa: E402

from adverbnav.voice.noise import car_noise, mix_at_snr, pink_noise  # noqa: E402
from adverbnav.voice.verifier import CLASSES, WEIGHTS, StopVerifier, features  # noqa: E402

RATE = audio.RATE
KEYWORDS = {"stop": "S T AA P", "halt": "HH AO L T", "wait": "W EY T", "whoa": "W OW"}
TAILS = ("now", "it", "please", "there", "up", "right now")
BASES = ("en", "en-us", "en-gb-x-rp", "en-029", "en-gb-scotland", "en-us-nyc",
         "en-gb-x-gbclan", "en-gb-x-gbcwmd")  # fmt: skip


def _used_voices() -> set[str]:
    """Every voice (``base+variant``) that a measurement set speaks with."""
    jobs = audio._main_jobs() + audio._unseen_jobs()
    for name in audio.HELD_OUT:
        jobs += audio._held_out_set(name)
    used = {job[3][0] for job in jobs}
    used |= {v for v, *_ in getattr(held, "UNSEEN_VOICES", ())}
    return used


def _variants() -> list[str]:
    listing = subprocess.run(
        ["espeak-ng", "--voices=variant"], check=True, capture_output=True, text=True
    ).stdout.splitlines()[1:]
    names = [line.split()[-1].split("/")[-1] for line in listing if "/" in line]
    return sorted(n for n in names if not n.startswith("whisper"))


def _dictionary() -> dict[str, str]:
    import pocketsphinx

    path = Path(pocketsphinx.__file__).parent / "model" / "en-us" / "cmudict-en-us.dict"
    words: dict[str, str] = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        word, _, phones = line.partition(" ")
        if word.isalpha() and word.islower() and word not in words:
            words[word] = phones.strip()
    return words


def _edits(a: list[str], b: list[str]) -> int:
    row = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        prev, row[0] = row[0], i
        for j, y in enumerate(b, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (x != y))
    return row[-1]


def _negative_texts(
    rng: np.random.Generator, n_near: int, n_other: int, n_pairs: int, nearest_times: int
) -> list:
    """Other words: ``n_near`` within two phone edits of a safety word (every one a single
    edit away ``nearest_times`` over, each in its own voice), ``n_other`` further words and
    ``n_pairs`` two-word beginnings."""
    words = _dictionary()
    keyword_phones = [p.split() for p in KEYWORDS.values()]
    near, other, nearest = [], [], []
    for word, phones in words.items():
        ph = phones.split()
        if len(ph) > 7 or len(word) < 2:
            continue
        distance = min(_edits(ph, k) for k in keyword_phones)
        if distance == 0:
            continue  # a homophone ("weight", "woe")
        (near if distance <= 2 else other).append(word)
        if distance == 1:
            nearest.append(word)
    pairs = [f"{a}, {b}" if rng.random() < 0.5 else f"{a} {b}"
             for a, b in zip(rng.choice(other, n_pairs), rng.choice(other, n_pairs), strict=True)]  # fmt: skip
    return (
        list(rng.choice(near, min(n_near, len(near)), replace=False))
        + list(rng.choice(other, n_other, replace=False))
        + pairs
        + nearest * max(nearest_times - 1, 0)
    )


def _prefix_texts(rng: np.random.Generator, n: int) -> list:
    """``n`` beginnings of talk whose first word begins like a safety word and goes on ("woken
    up", "way too much", "won't be", "stopping by"): the held-out sets' false stops were such
    words at the start of a sentence. The safety words' first phones (all of "whoa", the first
    two of "wait", the first three of "stop" and "halt") begin each; homophones are left out."""
    words = _dictionary()
    keyword_phones = [p.split() for p in KEYWORDS.values()]
    starts = [k[: max(2, len(k) - 1)] for k in keyword_phones]
    firsts = sorted(
        word
        for word, phones in words.items()
        if (ph := phones.split())
        and any(len(ph) > len(s) and ph[: len(s)] == s for s in starts)
        and min(_edits(ph, k) for k in keyword_phones) > 0
    )
    after = [w for w in words if 2 <= len(w) <= 8]
    out = []
    for first in map(str, rng.choice(firsts, n)):
        roll = rng.random()
        tail = rng.choice(after)
        out.append(first if roll < 0.3 else f"{first}, {tail}" if roll < 0.5 else f"{first} {tail}")
    return out


def _positive_texts(rng: np.random.Generator, each: int) -> list[tuple[str, str]]:
    out = []
    for word in KEYWORDS:
        for _ in range(each):
            roll = rng.random()
            if roll < 0.1:
                text = f"{word}, {word}"
            elif roll < 0.2:
                text = f"{word} {rng.choice(TAILS)}"
            else:
                text = word
            out.append((word, text))
    return out


def _heard(samples: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The word as the listener hands it over: noise, level, jittered cut points."""
    first, last = audio.speech_bounds(samples)
    pad = np.zeros(int(0.3 * RATE), np.float32)
    padded = np.concatenate([pad, samples, pad])
    first, last = first + pad.size, last + pad.size
    kind = rng.integers(3)
    snr = float(rng.uniform(5.0, 30.0))
    if kind == 0:
        noise = car_noise(padded.size, rng, float(rng.uniform(0.0, 4.0)))
        padded = mix_at_snr(padded, noise, snr)
    elif kind == 1:
        padded = mix_at_snr(padded, pink_noise(padded.size, rng), snr)
    padded = padded * float(rng.uniform(0.2, 1.0))
    start = max(first - int(rng.uniform(-0.03, 0.3) * RATE), 0)
    end = min(last + int(rng.uniform(-0.04, 0.08) * RATE), padded.size)
    return padded[start:end]


def _dataset(texts: list, voices: list[str], rng: np.random.Generator, repeats: int):
    xs, ys = [], []
    for label, text in texts:
        voice = voices[int(rng.integers(len(voices)))]
        wpm, pitch = int(rng.integers(130, 211)), int(rng.integers(25, 81))
        spoken = audio._say(text, voice, wpm, pitch)
        if spoken.size == 0 or np.max(np.abs(spoken)) == 0:
            continue
        spoken = (0.7 * spoken / np.max(np.abs(spoken))).astype(np.float32)
        for _ in range(repeats):
            xs.append(features(_heard(spoken, rng)))
            ys.append(CLASSES.index(label))
    return np.stack(xs), np.array(ys)


def _train(x: np.ndarray, y: np.ndarray, seed: int, epochs: int, hidden: int) -> dict:
    import torch

    torch.manual_seed(seed)
    mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-3
    xt = torch.tensor((x - mean) / scale, dtype=torch.float32)
    yt = torch.tensor(y)
    counts = np.bincount(y, minlength=len(CLASSES)).astype(np.float64)
    weight = torch.tensor(
        counts.sum() / (len(CLASSES) * np.maximum(counts, 1)), dtype=torch.float32
    )
    model = torch.nn.Sequential(
        torch.nn.Dropout(0.1),
        torch.nn.Linear(x.shape[1], hidden),
        torch.nn.ReLU(),
        torch.nn.Dropout(0.3),
        torch.nn.Linear(hidden, len(CLASSES)),
    )
    optimiser = torch.optim.AdamW(model.parameters(), lr=1e-3, weight_decay=1e-2)
    loss_fn = torch.nn.CrossEntropyLoss(weight=weight)
    generator = torch.Generator().manual_seed(seed)
    for _ in range(epochs):
        model.train()
        for batch in torch.randperm(len(yt), generator=generator).split(128):
            optimiser.zero_grad()
            loss_fn(model(xt[batch]), yt[batch]).backward()
            optimiser.step()
    model.eval()
    first, second = model[1], model[4]
    return {
        "mean": mean.astype(np.float32), "scale": scale.astype(np.float32),
        "w1": first.weight.detach().numpy().T.copy(), "b1": first.bias.detach().numpy().copy(),
        "w2": second.weight.detach().numpy().T.copy(), "b2": second.bias.detach().numpy().copy(),
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--positives", type=int, default=1200, help="clips per safety word")
    ap.add_argument("--near", type=int, default=3000, help="words near a safety word")
    ap.add_argument("--other", type=int, default=1500, help="other words")
    ap.add_argument("--pairs", type=int, default=1000, help="two-word beginnings")
    ap.add_argument("--prefix", type=int, default=0,
                    help="beginnings of talk whose first word begins like a safety word")  # fmt: skip
    ap.add_argument("--nearest-times", type=int, default=1,
                    help="how often each word a single phone edit away is said")  # fmt: skip
    ap.add_argument("--epochs", type=int, default=40)
    ap.add_argument("--hidden", type=int, default=256)
    ap.add_argument("--out", type=Path, default=WEIGHTS)
    ap.add_argument("--add-to", type=Path, help="add this classifier to a saved verifier")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    used = _used_voices()
    voices = [f"{b}+{v}" for b in BASES for v in _variants() if f"{b}+{v}" not in used]
    rng.shuffle(voices)
    kept_back, train_voices = voices[: len(voices) // 10], voices[len(voices) // 10 :]
    texts = _positive_texts(rng, args.positives) + [
        ("other", t)
        for t in _negative_texts(rng, args.near, args.other, args.pairs, args.nearest_times)
    ]
    texts += [("other", t) for t in _prefix_texts(rng, args.prefix)] if args.prefix else []
    order = rng.permutation(len(texts))
    split = len(texts) // 10
    test_texts = [texts[i] for i in order[:split]]
    train_texts = [texts[i] for i in order[split:]]
    print(f"{len(train_voices)} training voices ({len(used)} used by measurement sets left out)")
    x, y = _dataset(train_texts, train_voices, rng, repeats=2)
    xv, yv = _dataset(test_texts, kept_back, rng, repeats=1)
    weights = _train(x, y, args.seed, args.epochs, args.hidden)
    one = StopVerifier(**{k: v[None] for k, v in weights.items()})
    predicted = np.argmax(one.classify(xv), axis=1)
    print("| class | held-out clips | right |")
    print("|---|---|---|")
    for k, name in enumerate(CLASSES):
        mine = yv == k
        print(f"| {name} | {int(mine.sum())} | {float((predicted[mine] == k).mean()):.3f} |")
    members = {k: v[None] for k, v in weights.items()}
    if args.add_to is not None:
        with np.load(args.add_to) as old:
            members = {
                k: np.concatenate([old[k], v.astype(old[k].dtype)]) for k, v in members.items()
            }
    out = args.add_to or args.out
    np.savez_compressed(out, **{k: v.astype(np.float16) for k, v in members.items()})
    print(f"wrote {out} ({len(members['b1'])} member(s))")


if __name__ == "__main__":
    main()
