"""Training ``lseg-mini`` on simulator frames, and exporting it to ONNX.

Network (LSeg's design at robot scale): a small U-Net (3x3 conv + BN + ReLU, down to 1/16,
one dilated block, decoder back to 1/2 with skips, 1x1 head) gives L2-normalised 64-d pixel
embeddings of a 160x120 input at 80x60 (small landmarks and thin borders keep a few cells);
a learned Linear(384->64) maps frozen MiniLM sentence embeddings into that space;
logits = learned scale x cosine(pixel, text).

Data: frames of random simulator worlds (``adverbnav.sim.dataset.generate_frames``). Each
image gets its own label set: a random subset of the classes it shows (the road surfaces
sometimes merged into ``road``), the rest of its pixels named by an ``other`` query, sometimes
a few classes it does not show (with ``--terrain-negatives`` / ``--landmark-negatives``, in a
share of images every terrain material / landmark it does not show); every class is named by a random synonym from
:data:`adverbnav.perception.synonyms.TRAIN_NAMES`. Loss: per-pixel cross-entropy over the
image's own label set. Held-out synonyms are never used. Seeded: the same seed, data size and
thread count give the same weights.
"""

from __future__ import annotations

import math
import os
import shlex
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from adverbnav.errors import ConfigError, DatasetError
from adverbnav.perception import synonyms
from adverbnav.perception.lseg_mini import INPUT_HEIGHT, INPUT_WIDTH, text_cache_path
from adverbnav.perception.text_encoder import EMBED_DIM, TextEncoder, save_cache_file

__all__ = [
    "FrameSet",
    "LSegNet",
    "LabelSetSampler",
    "TrainResult",
    "TrainSettings",
    "export_onnx",
    "render_frames",
    "train",
    "write_text_cache",
]

MEAN = (0.485, 0.456, 0.406)
STD = (0.229, 0.224, 0.225)


@dataclass(frozen=True)
class TrainSettings:
    """Settings of one ``adverbnav train-seg`` run."""

    n_images: int = 8000
    """Simulator frames rendered for training (each is seen once per epoch)."""
    epochs: int = 2
    """Passes over the rendered frames."""
    seed: int = 0
    """Seed of the worlds, the label sets, the initial weights and the batch order."""
    batch_size: int = 16
    """Images per optimisation step."""
    lr: float = 2e-3
    """Peak AdamW learning rate (cosine decay after a linear warm-up)."""
    weight_decay: float = 1e-4
    """AdamW weight decay."""
    warmup_steps: int = 100
    """Steps of linear learning-rate warm-up."""
    threads: int = 2
    """CPU threads torch uses (results are reproducible for a fixed value)."""
    render_size: tuple[int, int] = (320, 240)
    """Width, height in pixels of the rendered frames (resized to 160x120 for the network)."""
    frames_per_world: int = 48
    """Frames taken in one random world (building a world costs more than a frame)."""
    embed_dim: int = 64
    """Width of the joint pixel/text embedding."""
    bf16: bool = True
    """Train under bfloat16 autocast (much faster on CPUs with AMX / AVX512-BF16)."""
    max_steps: int | None = None
    """Stop after this many steps (for quick checks); None = all epochs."""
    balance: float = 0.0
    """Pixel weights (share of the image's scored pixels its query covers) ** -balance, so a
    small landmark or a strip of water is not drowned by the road and the sky; 0 = plain
    per-pixel cross-entropy."""
    max_weight: float = 10.0
    """Largest pixel weight relative to the batch mean (with ``balance`` > 0)."""
    terrain_negatives: float = 0.0
    """Share of images whose label set also names every terrain material they do not show,
    as the navigator's and the benchmark's many-terrain queries do; without them mud rarely
    meets the query ``dirt road`` unless both are in view, and the two stay confused."""
    landmark_negatives: float = 0.0
    """Share of images whose label set also names every landmark they do not show, so a blue
    tent learns to be ``other`` when only ``parked car`` is asked for."""


@dataclass(frozen=True)
class TrainResult:
    """What a training run produced."""

    weights: Path
    """The ONNX file written."""
    steps: int
    """Optimisation steps taken."""
    seconds: float
    """Wall-clock seconds of the whole run (rendering + training + export)."""
    final_loss: float
    """Mean loss over the last 100 steps."""
    parameters: int
    """Trainable parameters of the network."""
    losses: list[float] = field(default_factory=list)
    """Loss of every step."""


def _conv(cin: int, cout: int, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    )


class LSegNet(nn.Module):
    """Image -> unit pixel embeddings at 1/2 resolution; text -> the same space; a scale."""

    def __init__(self, embed_dim: int = 64, text_dim: int = EMBED_DIM) -> None:
        super().__init__()
        self.enc1 = nn.Sequential(_conv(3, 24, 2), _conv(24, 24))
        self.enc2 = nn.Sequential(_conv(24, 48, 2), _conv(48, 48))
        self.enc3 = nn.Sequential(_conv(48, 96, 2), _conv(96, 96))
        self.enc4 = nn.Sequential(_conv(96, 160, 2), _conv(160, 160, dilation=2))
        self.dec3 = _conv(160 + 96, 96)
        self.dec2 = _conv(96 + 48, 64)
        self.dec1 = _conv(64 + 24, 32)
        self.head = nn.Conv2d(32, embed_dim, 1)
        self.text_proj = nn.Linear(text_dim, embed_dim)
        self.log_scale = nn.Parameter(torch.tensor(math.log(10.0)))
        self.register_buffer("mean", torch.tensor(MEAN).view(1, 3, 1, 1) * 255.0)
        self.register_buffer("std", torch.tensor(STD).view(1, 3, 1, 1) * 255.0)

    def pixel_embeddings(self, image: torch.Tensor) -> torch.Tensor:
        """uint8/float [B, 3, H, W] in 0..255 -> unit embeddings [B, D, H/2, W/2]."""
        x = (image.float() - self.mean) / self.std
        e1 = self.enc1(x)
        e2 = self.enc2(e1)
        e3 = self.enc3(e2)
        e4 = self.enc4(e3)
        d3 = F.interpolate(e4, size=e3.shape[-2:], mode="bilinear", align_corners=False)
        d3 = self.dec3(torch.cat([d3, e3], dim=1))
        d2 = F.interpolate(d3, size=e2.shape[-2:], mode="bilinear", align_corners=False)
        d2 = self.dec2(torch.cat([d2, e2], dim=1))
        d1 = F.interpolate(d2, size=e1.shape[-2:], mode="bilinear", align_corners=False)
        d1 = self.dec1(torch.cat([d1, e1], dim=1))
        return F.normalize(self.head(d1).float(), dim=1)

    def text_embeddings(self, text: torch.Tensor) -> torch.Tensor:
        """MiniLM embeddings [Q, 384] -> unit joint-space embeddings [Q, D]."""
        return F.normalize(self.text_proj(text.float()), dim=-1)

    def scale(self) -> torch.Tensor:
        """The logit scale (inverse temperature), kept in [1, 100]."""
        return self.log_scale.exp().clamp(1.0, 100.0)

    def forward(self, image: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
        """Logits [B, Q, H/2, W/2] of every pixel against every text row."""
        pixels = self.pixel_embeddings(image)
        texts = self.text_embeddings(text)
        return self.scale() * torch.einsum("bdhw,qd->bqhw", pixels, texts)


class _OnnxWrapper(nn.Module):
    """The exported graph: uint8 image [1, H, W, 3] RGB + text [Q, 384] -> probs [1, Q, h, w]."""

    def __init__(self, net: LSegNet) -> None:
        super().__init__()
        self.net = net

    def forward(self, image: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
        logits = self.net(image.permute(0, 3, 1, 2), text)
        return torch.softmax(logits, dim=1)


def export_onnx(net: LSegNet, path: Path, metadata: dict[str, str] | None = None) -> Path:
    """Write ``net`` as the ONNX file ``lseg-mini`` runs (atomically: temp file, rename)."""
    import warnings

    import onnx

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    wrapper = _OnnxWrapper(net).eval()
    image = torch.zeros(1, INPUT_HEIGHT, INPUT_WIDTH, 3, dtype=torch.uint8)
    text = torch.zeros(3, EMBED_DIM)
    fd, tmp = tempfile.mkstemp(prefix=path.stem, suffix=".onnx.tmp", dir=path.parent)
    os.close(fd)
    try:
        with warnings.catch_warnings(), torch.no_grad():
            warnings.simplefilter("ignore")
            torch.onnx.export(
                wrapper,
                (image, text),
                tmp,
                input_names=["image", "text"],
                output_names=["probs"],
                dynamic_axes={"text": {0: "queries"}, "probs": {1: "queries"}},
                opset_version=17,
                dynamo=False,
            )
        model = onnx.load(tmp)
        meta = {"input_height": str(INPUT_HEIGHT), "input_width": str(INPUT_WIDTH)}
        meta.update(metadata or {})
        for key, value in meta.items():
            entry = model.metadata_props.add()
            entry.key, entry.value = key, value
        onnx.save(model, tmp)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; weights are package data
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


@dataclass
class FrameSet:
    """Rendered training frames at the network's input size."""

    images: np.ndarray
    """uint8 [N, 120, 160, 3] RGB."""
    labels: np.ndarray
    """uint8 [N, 120, 160] class ids."""
    class_names: dict[int, str]
    """Class id -> class name."""
    groups: dict[str, list[str]]
    """Group name -> member class names (e.g. ``road``)."""


def _sim_tables() -> tuple[dict[int, str], dict[str, list[str]]]:
    try:
        from adverbnav.sim import dataset
    except ModuleNotFoundError as exc:
        raise DatasetError(
            "Training needs the simulator's frame generator (adverbnav.sim.dataset), "
            f"which cannot be imported ({exc})."
        ) from exc
    classes = dataset.CLASSES
    if isinstance(classes, dict):
        table = {int(k): str(v) for k, v in classes.items()}
    else:
        table = dict(enumerate(str(c) for c in classes))
    groups = {str(k): [str(m) for m in v] for k, v in dict(dataset.GROUPS).items()}
    return table, groups


def _negative_sets(settings: TrainSettings) -> list[tuple[tuple[str, ...], float]]:
    from adverbnav.sim.classes import LANDMARKS, TERRAIN_MATERIALS

    sets = [
        (TERRAIN_MATERIALS, settings.terrain_negatives),
        (LANDMARKS, settings.landmark_negatives),
    ]
    return [(names, share) for names, share in sets if share > 0.0]


def render_frames(
    n: int,
    seed: int,
    size: tuple[int, int] = (320, 240),
    frames_per_world: int = 48,
    progress: Callable[[int], None] | None = None,
) -> FrameSet:
    """Render ``n`` simulator frames of ``size`` and shrink them to the network input size."""
    import cv2

    from adverbnav.sim.dataset import DatasetConfig, generate_frames

    names, groups = _sim_tables()
    images = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH, 3), dtype=np.uint8)
    labels = np.empty((n, INPUT_HEIGHT, INPUT_WIDTH), dtype=np.uint8)
    count = 0
    config = DatasetConfig(frames_per_world=frames_per_world)
    for i, frame in enumerate(generate_frames(n, seed, size, config)):
        image = np.asarray(frame.image)
        label = np.asarray(frame.labels)
        images[i] = cv2.resize(image, (INPUT_WIDTH, INPUT_HEIGHT), interpolation=cv2.INTER_AREA)
        labels[i] = cv2.resize(label, (INPUT_WIDTH, INPUT_HEIGHT), interpolation=cv2.INTER_NEAREST)
        count = i + 1
        if progress is not None:
            progress(count)
    if count != n:
        raise DatasetError(f"The simulator yielded {count} frames instead of {n}.")
    return FrameSet(images, labels, names, groups)


class LabelSetSampler:
    """Draws each image's label set and the per-pixel targets over it.

    Returns, per image, the names of its queries and a target map of indices into them
    (-1 where a pixel is not scored). The vocabulary of every name it can draw is ``names``.
    """

    MIN_FRACTION = 0.002
    """A class counts as shown when it covers at least this fraction of the image."""

    def __init__(
        self,
        class_names: dict[int, str],
        groups: dict[str, list[str]],
        seed: int,
        negatives: Sequence[tuple[Sequence[str], float]] = (),
    ) -> None:
        self.class_names = dict(class_names)
        self.negatives = [
            ([n for n in names if n in self.class_names.values()], share)
            for names, share in negatives
        ]
        """(classes, share): in ``share`` of label sets every one of these classes that the
        image does not show is named too."""
        self.groups = {
            g: [m for m in members if m in self.class_names.values()]
            for g, members in groups.items()
        }
        self.groups = {g: m for g, m in self.groups.items() if m}
        self.rng = np.random.default_rng(seed)
        self._id_of = {name: i for i, name in self.class_names.items()}
        self._group_of = {m: g for g, members in self.groups.items() for m in members}
        self._lookup = np.zeros(256, dtype=np.int64)

    @property
    def names(self) -> list[str]:
        """Every phrase the sampler can put in a label set (sorted)."""
        out: set[str] = set(synonyms.OTHER_NAMES)
        for name in list(self.class_names.values()) + list(self.groups):
            out.update(synonyms.training_names(name))
        return sorted(out)

    def _name(self, concept: str, used: set[str]) -> str:
        options = [n for n in synonyms.training_names(concept) if n not in used]
        name = options[int(self.rng.integers(len(options)))] if options else concept
        used.add(name)
        return name

    def sample(self, labels: np.ndarray) -> tuple[list[str], np.ndarray]:
        """Label set and target map (int64, same shape as ``labels``) for one image."""
        rng = self.rng
        counts = np.bincount(labels.ravel(), minlength=256)
        shown = [
            i
            for i in np.flatnonzero(counts >= self.MIN_FRACTION * labels.size)
            if int(i) in self.class_names
        ]
        shown_names = [self.class_names[int(i)] for i in shown]
        # concepts: a class, or a group standing for its shown members
        concepts: dict[str, list[int]] = {}
        merged = {g for g in self.groups if rng.random() < 0.4}
        for i, name in zip(shown, shown_names, strict=True):
            group = self._group_of.get(name)
            key = group if group in merged else name
            concepts.setdefault(key, []).append(int(i))
        keys = sorted(concepts)
        if "road" in concepts and rng.random() < 0.3:
            named = ["road"]  # the reference's query pair: road vs other
        else:
            keep = 0.8 if rng.random() < 0.5 else 0.5
            named = [k for k in keys if rng.random() < keep]
            if not named and keys:
                named = [keys[int(rng.integers(len(keys)))]]
        rest = [k for k in keys if k not in named]
        used: set[str] = set()
        queries: list[str] = []
        lookup = self._lookup
        lookup[:] = -1
        for k in named:
            for class_id in concepts[k]:
                lookup[class_id] = len(queries)
            queries.append(self._name(k, used))
        if rest or rng.random() < 0.5:
            for k in rest:
                for class_id in concepts[k]:
                    lookup[class_id] = len(queries)
            queries.append(self._name("other", used))
        # distractors: classes not shown whose meaning does not overlap a shown class
        blocked = set(shown_names) | set(concepts) | {self._group_of.get(n) for n in shown_names}
        absent = sorted(
            {c for c in self.class_names.values() if c not in blocked}
            | {g for g in self.groups if g not in blocked}
        )
        absent = [a for a in absent if not any(m in blocked for m in self.groups.get(a, []))]
        distractors: list[str] = []
        chosen = False
        for names, share in self.negatives:
            if share > 0.0 and rng.random() < share:
                chosen = True
                distractors += [a for a in absent if a in names]
        if not chosen:
            n_distract = int(rng.integers(0, 3)) if absent else 0
            distractors = [str(k) for k in rng.permutation(absent)[:n_distract]]
        for k in distractors:
            queries.append(self._name(k, used))
        target = lookup[labels]
        return queries, target


def _cosine_lr(step: int, total: int, settings: TrainSettings) -> float:
    if step < settings.warmup_steps:
        return settings.lr * (step + 1) / settings.warmup_steps
    progress = (step - settings.warmup_steps) / max(1, total - settings.warmup_steps)
    return settings.lr * (0.02 + 0.98 * 0.5 * (1.0 + math.cos(math.pi * min(1.0, progress))))


def train(
    out: Path,
    settings: TrainSettings | None = None,
    frames: FrameSet | None = None,
    log: Callable[[str], None] | None = None,
    command: Sequence[str] | None = None,
) -> TrainResult:
    """Train ``lseg-mini`` and write its ONNX file (and text cache) to ``out``."""
    settings = settings or TrainSettings()
    if settings.n_images < 1 or settings.epochs < 1 or settings.batch_size < 1:
        raise ConfigError(
            "--n-images, --epochs and --batch-size must be at least 1; "
            f"got {settings.n_images}, {settings.epochs}, {settings.batch_size}."
        )
    out = Path(out)
    if out.suffix != ".onnx":
        raise ConfigError(f"The output '{out}' must end in .onnx; name it e.g. lseg_mini.onnx.")
    log = log or (lambda message: print(message, file=sys.stderr, flush=True))
    start = time.perf_counter()
    torch.set_num_threads(settings.threads)
    torch.manual_seed(settings.seed)
    if frames is None:
        log(f"rendering {settings.n_images} frames (seed {settings.seed}) ...")
        frames = render_frames(
            settings.n_images, settings.seed, settings.render_size, settings.frames_per_world
        )
        log(f"rendered in {time.perf_counter() - start:.0f} s")
    n = len(frames.images)
    sampler = LabelSetSampler(
        frames.class_names,
        frames.groups,
        settings.seed + 1,
        negatives=_negative_sets(settings),
    )
    vocabulary = sampler.names
    encoder = TextEncoder()
    text_table = torch.from_numpy(encoder.encode(vocabulary).copy())
    index_of = {name: i for i, name in enumerate(vocabulary)}

    net = LSegNet(settings.embed_dim)
    net = net.to(memory_format=torch.channels_last)
    parameters = sum(p.numel() for p in net.parameters() if p.requires_grad)
    decay = [p for p in net.parameters() if p.ndim > 1]
    no_decay = [p for p in net.parameters() if p.ndim <= 1]
    optimiser = torch.optim.AdamW(
        [
            {"params": decay, "weight_decay": settings.weight_decay},
            {"params": no_decay, "weight_decay": 0.0},
        ],
        lr=settings.lr,
    )
    steps_per_epoch = max(1, n // settings.batch_size)
    total = steps_per_epoch * settings.epochs
    if settings.max_steps is not None:
        total = min(total, settings.max_steps)
    order_rng = np.random.default_rng(settings.seed + 2)
    images_t = torch.from_numpy(frames.images)
    losses: list[float] = []
    step = 0
    net.train()
    last_log = time.perf_counter()
    for _epoch in range(settings.epochs):
        order = order_rng.permutation(n)
        for b in range(steps_per_epoch):
            if step >= total:
                break
            idx = order[b * settings.batch_size : (b + 1) * settings.batch_size]
            flips = order_rng.random(len(idx)) < 0.5
            batch_names: list[list[str]] = []
            targets = []
            for j, i in enumerate(idx):
                labels = frames.labels[i][:, ::-1] if flips[j] else frames.labels[i]
                names, target = sampler.sample(labels)
                batch_names.append(names)
                targets.append(target)
            used = sorted({index_of[name] for names in batch_names for name in names})
            column = {v: c for c, v in enumerate(used)}
            mask = torch.full((len(idx), len(used)), float("-inf"))
            target_t = torch.empty(len(idx), INPUT_HEIGHT, INPUT_WIDTH, dtype=torch.long)
            for j, (names, target) in enumerate(zip(batch_names, targets, strict=True)):
                cols = np.array([column[index_of[name]] for name in names])
                mask[j, cols] = 0.0
                mapped = np.where(target >= 0, cols[np.maximum(target, 0)], -100)
                target_t[j] = torch.from_numpy(mapped)
            image = images_t[idx].permute(0, 3, 1, 2).float()
            if flips.any():
                image[torch.from_numpy(flips)] = image[torch.from_numpy(flips)].flip(-1)
            image = _photometric(image, order_rng).contiguous(memory_format=torch.channels_last)
            for group in optimiser.param_groups:
                group["lr"] = _cosine_lr(step, total, settings)
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=settings.bf16):
                logits = net(image, text_table[used])
            logits = logits.float() + mask[:, :, None, None]
            logits = F.interpolate(
                logits.nan_to_num(neginf=-1e4),
                size=(INPUT_HEIGHT // 2, INPUT_WIDTH // 2),
                mode="bilinear",
                align_corners=False,
            )
            loss = _loss(logits, target_t[:, ::2, ::2], settings)
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            optimiser.step()
            losses.append(float(loss.detach()))
            step += 1
            if time.perf_counter() - last_log > 30 or step == total:
                last_log = time.perf_counter()
                recent = np.mean(losses[-100:])
                log(f"step {step}/{total} loss {recent:.3f} ({time.perf_counter() - start:.0f} s)")
    net.eval()
    seconds = time.perf_counter() - start
    metadata = {
        "command": shlex.join(command) if command else "",
        "settings": repr(asdict(settings)),
        "classes": ",".join(frames.class_names[i] for i in sorted(frames.class_names)),
        "parameters": str(parameters),
        "steps": str(step),
        "train_seconds": f"{seconds:.0f}",
    }
    export_onnx(net, out, metadata)
    write_text_cache(out, encoder, vocabulary)
    seconds = time.perf_counter() - start
    final = float(np.mean(losses[-100:])) if losses else float("nan")
    log(f"wrote {out} after {step} steps in {seconds:.0f} s (loss {final:.3f})")
    return TrainResult(out, step, seconds, final, parameters, losses)


def _loss(logits: torch.Tensor, target: torch.Tensor, settings: TrainSettings) -> torch.Tensor:
    """Per-pixel cross-entropy over each image's label set, optionally class-balanced."""
    if settings.balance <= 0.0:
        return F.cross_entropy(logits, target, ignore_index=-100)
    per_pixel = F.cross_entropy(logits, target, ignore_index=-100, reduction="none")
    scored = target >= 0
    b, q = logits.shape[:2]
    index = torch.where(scored, target, q) + (q + 1) * torch.arange(b)[:, None, None]
    counts = torch.bincount(index.ravel(), minlength=b * (q + 1)).view(b, q + 1).float()
    share = counts / counts[:, :q].sum(dim=1, keepdim=True).clamp(min=1.0)
    weight = share.clamp(min=1e-6).pow(-settings.balance).view(-1)[index] * scored
    weight = weight / weight[scored].mean().clamp(min=1e-12)
    weight = weight.clamp(max=settings.max_weight)
    return (per_pixel * weight).sum() / weight.sum().clamp(min=1e-12)


def write_text_cache(weights: Path, encoder: TextEncoder, vocabulary: Sequence[str]) -> Path:
    """Write the MiniLM embeddings of every phrase the tables list (and their lexicon
    rewrites) beside ``weights``, so known phrases never need MiniLM at run time."""
    phrases = set(vocabulary) | set(synonyms.OTHER_NAMES)
    for table in (synonyms.TRAIN_NAMES, synonyms.HELD_OUT_NAMES):
        for concept, names in table.items():
            phrases.update(names)
            phrases.add(concept)
    phrases |= set(synonyms.LEXICON)
    phrases |= {rewrite for p in list(phrases) for rewrite in synonyms.expansions(p)}
    encoder.encode(sorted(phrases))
    path = text_cache_path(weights)
    save_cache_file(path, encoder.phrase_cache())
    return path


def _photometric(image: torch.Tensor, rng: np.random.Generator) -> torch.Tensor:
    """Random brightness, contrast and per-channel gain (the camera's exposure and white balance)."""
    b = image.shape[0]
    gain = torch.from_numpy(rng.uniform(0.75, 1.25, (b, 1, 1, 1)).astype(np.float32))
    tint = torch.from_numpy(rng.uniform(0.92, 1.08, (b, 3, 1, 1)).astype(np.float32))
    contrast = torch.from_numpy(rng.uniform(0.8, 1.2, (b, 1, 1, 1)).astype(np.float32))
    mean = image.mean(dim=(1, 2, 3), keepdim=True)
    out = ((image - mean) * contrast + mean) * gain * tint
    return out.clamp(0.0, 255.0)
