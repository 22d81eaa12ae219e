"""Training ``lseg-mini`` (``training/network.py``) and exporting it to ONNX.

Data: a frame source (``training/sources.py``; by default random simulator worlds). Each
image gets its own label set (``training/labels.py``), every class named by a random
training synonym. Loss: per-pixel cross-entropy over the image's own label set (optionally
class-balanced). Seeded: the same seed, data size and thread count give the same weights.
"""

from __future__ import annotations

import math
import re
import shlex
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch.nn import functional as F

from adverbnav.errors import ConfigError
from adverbnav.perception import synonyms
from adverbnav.perception.lseg_mini import INPUT_HEIGHT, INPUT_WIDTH, text_cache_path
from adverbnav.perception.text_encoder import TextEncoder, save_cache_file
from adverbnav.training.augment import heavy_photometric, mixed_photometric
from adverbnav.training.labels import LabelSetSampler
from adverbnav.training.network import LSegNet, export_onnx
from adverbnav.training.sources import FrameSet, data_parts, open_source

__all__ = [
    "AUGMENTS",
    "TrainResult",
    "TrainSettings",
    "init_path",
    "label_set_loss",
    "native_bf16",
    "read_frames",
    "texture_sources",
    "train",
    "write_text_cache",
]


@dataclass(frozen=True)
class TrainSettings:
    """Settings of one ``adverbnav train-seg`` run."""

    n_images: int = 8000
    """Frames taken from the source for training (each is seen once per epoch)."""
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
    width: float = 1.0
    """Channel multiplier of the image encoder and decoder (1: the shipped network)."""
    context: int = 0
    """Extra dilated context blocks at 1/16 resolution (0: the shipped network)."""
    bf16: bool = True
    """Train under bfloat16 autocast where the CPU computes bfloat16 natively (AMX or
    AVX512-BF16: much faster); elsewhere float32 (``native_bf16``)."""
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
    data: str | tuple[str, ...] = "sim"
    """Frame sources (``training.sources.data_parts``): ``sim``, ``sim:N``, ``mujoco:N`` (the
    MuJoCo world), a labelled data set ``KIND:DIR`` (every image) or ``KIND:DIR@N``; several
    are mixed in those shares."""
    textures: tuple[str, ...] = ("train",)
    """Ground texture families of simulator frames (``sim.textures``: ``train``, ``heldout``,
    ``dir:PATH``); each world takes one at random."""
    views: str = "default"
    """Simulator cameras and poses: ``default`` or ``varied`` (``sim.dataset.VARIED_VIEWS``)."""
    augment: str = "light"
    """Photometric randomisation: ``light`` (gain, contrast, tint), ``heavy``
    (``training.augment``: hue, saturation, exposure, white balance, shadows, haze, blur,
    JPEG, sensor noise) or ``mixed`` (that with narrow colour ranges on a share of the images,
    light on all)."""
    render_workers: int = 1
    """Workers rendering simulator frames (1: one seeded stream; see ``SimFrames``)."""
    executor: str = "local"
    """Where those workers run: ``local`` processes or ``ray``."""
    init: str | None = None
    """Start from these exported weights (``training.warm_start``; ``lseg-mini``: the shipped
    file) instead of random ones; None = from scratch."""
    distill_from: str | None = None
    """Weights (an .onnx file, or ``lseg-mini``) whose per-pixel scores the network is also
    held to (learning without forgetting): what those weights do on the training frames is
    kept where the labels do not say otherwise; None = no teacher."""
    distill_weight: float = 0.0
    """Weight of the teacher's term (mean per-pixel KL divergence from its softmax over the
    image's label set) beside the label loss."""
    int8: bool = True
    """Also write the int8 file (``NAME.int8.onnx``, ``training.quantize``) beside the export,
    calibrated on the training frames; ``lseg-mini`` runs it in the float file's place."""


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
    int8: Path | None = None
    """The int8 file written beside the export (None with ``int8`` off)."""


def _negative_sets(
    frames: FrameSet, settings: TrainSettings
) -> list[tuple[tuple[str, ...], float]]:
    sets = [
        (frames.negatives.get("terrain", ()), settings.terrain_negatives),
        (frames.negatives.get("landmark", ()), settings.landmark_negatives),
    ]
    return [(names, share) for names, share in sets if share > 0.0 and names]


AUGMENTS = ("light", "heavy", "mixed")
"""Photometric randomisation levels."""


def read_frames(
    settings: TrainSettings, log: Callable[[str], None] | None = None
) -> list[FrameSet]:
    """The frames of every ``settings.data`` entry, each part seeded from the seed (the first
    with the seed itself, so one ``sim`` source renders as it always did)."""
    parts = []
    for k, (spec, count) in enumerate(data_parts(settings.data, settings.n_images)):
        source = open_source(
            spec, repeat=count is not None, size=settings.render_size,
            frames_per_world=settings.frames_per_world, workers=settings.render_workers,
            executor=settings.executor, textures=settings.textures, views=settings.views,
        )  # fmt: skip
        if count is None:
            count = len(source.dataset)
        seed = settings.seed if k == 0 else settings.seed + 1000 * k
        if log is not None:
            log(f"reading {count} frames from '{spec}' (seed {seed}) ...")
        parts.append(source.frames(count, seed))
    return parts


def native_bf16(cpuinfo: str | None = None) -> bool:
    """Whether the CPU computes bfloat16 natively (``avx512_bf16`` or ``amx_bf16`` among the
    flags of ``/proc/cpuinfo``, or of ``cpuinfo`` when given). Without it torch emulates
    bfloat16 autocast: a training step took about 20x its float32 time on an AVX2 machine."""
    if cpuinfo is None:
        try:
            cpuinfo = Path("/proc/cpuinfo").read_text()
        except OSError:
            return False
    return re.search(r"\b(avx512_bf16|amx_bf16)\b", cpuinfo) is not None


def _cosine_lr(step: int, total: int, settings: TrainSettings) -> float:
    if step < settings.warmup_steps:
        return settings.lr * (step + 1) / settings.warmup_steps
    progress = (step - settings.warmup_steps) / max(1, total - settings.warmup_steps)
    return settings.lr * (0.02 + 0.98 * 0.5 * (1.0 + math.cos(math.pi * min(1.0, progress))))


def train(
    out: Path,
    settings: TrainSettings | None = None,
    frames: FrameSet | list[FrameSet] | None = None,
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
    if settings.augment not in AUGMENTS:
        raise ConfigError(
            f"Unknown augment '{settings.augment}'; use one of: {', '.join(AUGMENTS)}."
        )
    bf16 = settings.bf16 and native_bf16()
    if settings.bf16 and not bf16:
        log("this CPU has no native bfloat16 (AMX / AVX512-BF16): training in float32")
    if frames is None:
        parts = read_frames(settings, log)
        log(f"read in {time.perf_counter() - start:.0f} s")
    else:
        parts = [frames] if isinstance(frames, FrameSet) else list(frames)
    samplers = [
        LabelSetSampler(
            part.class_names,
            part.groups,
            settings.seed + 1 + 7919 * k,
            negatives=_negative_sets(part, settings),
        )
        for k, part in enumerate(parts)
    ]
    part_of = np.concatenate([np.full(len(p.images), k) for k, p in enumerate(parts)])
    all_images = parts[0].images if len(parts) == 1 else np.concatenate([p.images for p in parts])
    all_labels = parts[0].labels if len(parts) == 1 else np.concatenate([p.labels for p in parts])
    n = len(all_images)
    if n == 0:
        raise ConfigError("The frame sources gave no frames; check --data.")
    vocabulary = sorted({name for sampler in samplers for name in sampler.names})
    encoder = TextEncoder()
    text_table = torch.from_numpy(encoder.encode(vocabulary).copy())
    index_of = {name: i for i, name in enumerate(vocabulary)}

    if not 0.25 <= settings.width <= 4.0 or not 0 <= settings.context <= 4:
        raise ConfigError(
            f"--width must lie in [0.25, 4] and --context in 0..4; got {settings.width}, "
            f"{settings.context}."
        )
    net = LSegNet(settings.embed_dim, width=settings.width, context=settings.context)
    if settings.init is not None:
        from adverbnav.training.warm_start import start_from

        start_from(net, init_path(settings.init), all_images[:64], settings.seed)
        log(f"starting from the weights in {settings.init}")
    net = net.to(memory_format=torch.channels_last)
    teacher = None
    if settings.distill_from is not None and settings.distill_weight > 0:
        from adverbnav.training.warm_start import start_from

        teacher = LSegNet(settings.embed_dim, width=settings.width, context=settings.context)
        start_from(teacher, init_path(settings.distill_from), all_images[:64], settings.seed)
        teacher = teacher.eval().requires_grad_(False).to(memory_format=torch.channels_last)
        log(f"held to the scores of {settings.distill_from} (weight {settings.distill_weight:g})")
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
    images_t = torch.from_numpy(all_images)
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
                labels = all_labels[i][:, ::-1] if flips[j] else all_labels[i]
                names, target = samplers[part_of[i]].sample(labels)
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
            if settings.augment in ("heavy", "mixed"):
                batch = all_images[idx]
                batch = np.where(flips[:, None, None, None], batch[:, :, ::-1], batch)
                heavy = settings.augment == "heavy"
                batch = (heavy_photometric if heavy else mixed_photometric)(batch, order_rng)
                image = torch.from_numpy(batch).permute(0, 3, 1, 2).float()
                if not heavy:
                    image = _photometric(image, order_rng)
            else:
                image = images_t[idx].permute(0, 3, 1, 2).float()
                if flips.any():
                    image[torch.from_numpy(flips)] = image[torch.from_numpy(flips)].flip(-1)
                image = _photometric(image, order_rng)
            image = image.contiguous(memory_format=torch.channels_last)
            for group in optimiser.param_groups:
                group["lr"] = _cosine_lr(step, total, settings)
            with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
                logits = net(image, text_table[used])
            logits = _half_size(logits.float() + mask[:, :, None, None])
            loss = label_set_loss(logits, target_t[:, ::2, ::2], settings)
            if teacher is not None:
                with torch.no_grad(), torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
                    taught = teacher(image, text_table[used])
                taught = _half_size(taught.float() + mask[:, :, None, None])
                loss = loss + settings.distill_weight * distill_loss(logits, taught)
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
        "classes": ",".join(sorted({c for p in parts for c in p.class_names.values()})),
        "data": " ".join(_data_specs(settings.data)),
        "textures": ",".join(settings.textures),
        "texture_sources": texture_sources(settings.textures),
        "views": settings.views,
        "augment": settings.augment,
        "parameters": str(parameters),
        "steps": str(step),
        "train_seconds": f"{seconds:.0f}",
    }
    if settings.init is not None:
        metadata.update(_init_record(init_path(settings.init)))
    if teacher is not None:
        from adverbnav.perception.lseg_mini import file_sha256

        metadata["distill_sha256"] = file_sha256(init_path(settings.distill_from))
    export_onnx(net, out, metadata)
    write_text_cache(out, encoder, vocabulary)
    int8 = None
    if settings.int8:
        from adverbnav.perception.lseg_mini import int8_path
        from adverbnav.training.quantize import pick_frames, quantize_seg

        made_by = f"{shlex.join(command)} (calibrated on its training frames)" if command else ""
        int8 = quantize_seg(out, int8_path(out), pick_frames(all_images), made_by)
        log(f"wrote {int8}")
    seconds = time.perf_counter() - start
    final = float(np.mean(losses[-100:])) if losses else float("nan")
    log(f"wrote {out} after {step} steps in {seconds:.0f} s (loss {final:.3f})")
    return TrainResult(out, step, seconds, final, parameters, losses, int8)


def init_path(init: str) -> Path:
    """The file ``--init`` names: ``lseg-mini`` is the shipped weights."""
    from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS

    return DEFAULT_WEIGHTS if init == "lseg-mini" else Path(init).expanduser()


def _init_record(path: Path) -> dict[str, str]:
    """What a fine-tune started from: the file's digest, and the command and training time
    that made it (so the chain of runs behind the weights can be repeated)."""
    from adverbnav.perception.lseg_mini import file_sha256, weights_info

    info = weights_info(path)
    return {
        "init_sha256": file_sha256(path),
        "init_command": info.get("command", ""),
        "init_train_seconds": info.get("train_seconds", ""),
    }


def _data_specs(data: str | tuple[str, ...]) -> tuple[str, ...]:
    return (data,) if isinstance(data, str) else tuple(data)


def texture_sources(families: Sequence[str]) -> str:
    """Where each texture family's pictures come from, and their licence (for the metadata)."""
    described = {
        "train": "scikit-image photographs (grass, gravel, brick; BSD-3) + procedural noise",
        "heldout": "other crops of scikit-image photographs and the Moon (BSD-3) + noise",
    }
    unique = dict.fromkeys(families)  # a family named twice is a share, not a second source
    return "; ".join(f"{f}: {described.get(f) or _folder_source(f[4:])}" for f in unique)


def _folder_source(folder: str) -> str:
    """A photograph folder's own ``SOURCE.txt`` (source and licence), else a plain note."""
    source = Path(folder) / "SOURCE.txt"
    if source.is_file():
        return source.read_text().strip().splitlines()[0]
    return f"photographs in {Path(folder).name} (their own licence)"


def _half_size(logits: torch.Tensor) -> torch.Tensor:
    """Logits (masked queries at -inf) at half the input size, where the loss is taken."""
    return F.interpolate(
        logits.nan_to_num(neginf=-1e4),
        size=(INPUT_HEIGHT // 2, INPUT_WIDTH // 2),
        mode="bilinear",
        align_corners=False,
    )


def distill_loss(logits: torch.Tensor, taught: torch.Tensor) -> torch.Tensor:
    """Mean per-pixel KL divergence of the network's softmax from the teacher's (both over the
    image's label set; masked queries carry no probability in either)."""
    target = F.softmax(taught, dim=1)
    return F.kl_div(F.log_softmax(logits, dim=1), target, reduction="none").sum(1).mean()


def label_set_loss(
    logits: torch.Tensor, target: torch.Tensor, settings: TrainSettings
) -> torch.Tensor:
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
