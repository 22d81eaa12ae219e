"""Subcommands of training: ``train-seg`` (train and export ``lseg-mini``)."""

from __future__ import annotations

import argparse

from adverbnav.errors import ConfigError
from adverbnav.parallel import EXECUTORS

__all__ = ["register"]


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"'{text}' is not WIDTHxHEIGHT, e.g. 320x240") from exc
    return width, height


def _command_line(args: argparse.Namespace) -> list[str]:
    """The command that reproduces this run (stored in the weights' metadata)."""
    line = ["adverbnav", "train-seg", "--out", str(args.out), "--n-images", str(args.n_images),
            "--epochs", str(args.epochs), "--seed", str(args.seed)]  # fmt: skip
    if args.batch_size != 16:
        line += ["--batch-size", str(args.batch_size)]
    if args.threads != 2:
        line += ["--threads", str(args.threads)]
    if tuple(args.size) != (320, 240):
        line += ["--size", f"{args.size[0]}x{args.size[1]}"]
    if args.max_steps is not None:
        line += ["--max-steps", str(args.max_steps)]
    if args.no_bf16:
        line.append("--no-bf16")
    if args.balance:
        line += ["--balance", str(args.balance)]
    if args.terrain_negatives:
        line += ["--terrain-negatives", str(args.terrain_negatives)]
    if args.landmark_negatives:
        line += ["--landmark-negatives", str(args.landmark_negatives)]
    if args.data != "sim":
        line += ["--data", args.data]
    if args.workers != 1:
        line += ["--workers", str(args.workers)]
    if args.executor != "local":
        line += ["--executor", args.executor]
    return line


def _train_seg(args: argparse.Namespace) -> int:
    from pathlib import Path

    from adverbnav.training.train import TrainSettings, train

    if args.workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {args.workers}.")
    if args.max_steps is not None and args.max_steps < 1:
        raise ConfigError(f"--max-steps must be at least 1, got {args.max_steps}.")
    if not 0.0 <= args.balance <= 2.0:
        raise ConfigError(f"--balance must lie between 0 and 2, got {args.balance}.")
    for flag, share in (
        ("--terrain-negatives", args.terrain_negatives),
        ("--landmark-negatives", args.landmark_negatives),
    ):
        if not 0.0 <= share <= 1.0:
            raise ConfigError(f"{flag} must lie between 0 and 1, got {share}.")
    settings = TrainSettings(
        n_images=args.n_images,
        epochs=args.epochs,
        seed=args.seed,
        batch_size=args.batch_size,
        threads=args.threads,
        render_size=args.size,
        max_steps=args.max_steps,
        bf16=not args.no_bf16,
        balance=args.balance,
        terrain_negatives=args.terrain_negatives,
        landmark_negatives=args.landmark_negatives,
        data=args.data,
        render_workers=args.workers,
        executor=args.executor,
    )
    result = train(Path(args.out), settings, command=_command_line(args))
    print(
        f"{result.weights} ({result.parameters} parameters, {result.steps} steps, "
        f"{result.seconds / 60:.1f} min, final loss {result.final_loss:.3f})"
    )
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``train-seg`` to the CLI."""
    cmd = sub.add_parser(
        "train-seg",
        help="train the lseg-mini segmenter (on simulator frames by default) and export it to ONNX",
    )
    cmd.add_argument(
        "--data",
        default="sim",
        help="frames: sim (default), folder:DIR, rugd:DIR, rellis:DIR or goose:DIR",
    )
    cmd.add_argument(
        "--workers", type=int, default=1, help="processes rendering simulator frames (default 1)"
    )
    cmd.add_argument("--executor", choices=EXECUTORS, default="local", help="local or ray")
    cmd.add_argument("--out", required=True, help="the .onnx file to write")
    cmd.add_argument("--n-images", type=int, default=8000, help="frames to train on (default 8000)")
    cmd.add_argument("--epochs", type=int, default=2, help="passes over the frames (default 2)")
    cmd.add_argument("--seed", type=int, default=0, help="seed of worlds, labels and weights")
    cmd.add_argument("--batch-size", type=int, default=16, help="images per step (default 16)")
    cmd.add_argument("--threads", type=int, default=2, help="CPU threads (default 2)")
    cmd.add_argument("--size", type=_size, default=(320, 240), help="render size WxH (320x240)")
    cmd.add_argument("--max-steps", type=int, help="stop after this many steps (quick checks)")
    cmd.add_argument("--no-bf16", action="store_true", help="train in float32 (slower)")
    cmd.add_argument(
        "--balance",
        type=float,
        default=0.0,
        help="class balance: pixel weight = (query's share of the image) ** -B (default 0: off)",
    )
    for kind, what in (("terrain", "terrain material"), ("landmark", "landmark")):
        cmd.add_argument(
            f"--{kind}-negatives",
            type=float,
            default=0.0,
            help=f"share of label sets that also name every {what} not in view (default 0)",
        )
    cmd.set_defaults(func=_train_seg)
