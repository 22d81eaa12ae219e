"""Subcommands of training: ``train-seg`` (train and export ``lseg-mini``), ``quantize-seg``
(its int8 file) and ``soup-seg`` (the mean of several exports' weights)."""

from __future__ import annotations

import argparse

from adverbnav.errors import ConfigError
from adverbnav.inputs import MAX_WORKERS, bounded_int, check_output_file, frame_size, seed
from adverbnav.parallel import EXECUTORS

__all__ = ["register"]


MAX_IMAGES = 1_000_000
"""Most frames one training run renders."""

DEFAULT_LR = 2e-3
"""Peak learning rate of ``TrainSettings`` (a fine-tune from ``--init`` wants less)."""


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
    data = args.data or ["sim"]
    if data != ["sim"]:
        for spec in data:
            line += ["--data", spec]
    if args.textures != "train":
        line += ["--textures", args.textures]
    if args.views != "default":
        line += ["--views", args.views]
    if args.augment != "light":
        line += ["--augment", args.augment]
    if args.width != 1.0:
        line += ["--width", str(args.width)]
    if args.context:
        line += ["--context", str(args.context)]
    if args.workers != 1:
        line += ["--workers", str(args.workers)]
    if args.executor != "local":
        line += ["--executor", args.executor]
    if args.init is not None:
        line += ["--init", args.init]
    if args.distill_from is not None:
        line += ["--distill-from", args.distill_from, "--distill-weight", str(args.distill_weight)]
    if args.lr != DEFAULT_LR:
        line += ["--lr", str(args.lr)]
    if args.no_int8:
        line.append("--no-int8")
    return line


def _train_seg(args: argparse.Namespace) -> int:
    from pathlib import Path

    from adverbnav.training.train import TrainSettings, train

    if Path(args.out).suffix.lower() != ".onnx":
        raise ConfigError(f"--out {args.out} must name an .onnx file, e.g. lseg_mini.onnx.")
    check_output_file(args.out, "--out")
    if not 1 <= args.workers <= MAX_WORKERS:
        raise ConfigError(f"--workers must be from 1 to {MAX_WORKERS}, got {args.workers}.")
    if args.max_steps is not None and args.max_steps < 1:
        raise ConfigError(f"--max-steps must be at least 1, got {args.max_steps}.")
    if not 0.0 < args.lr <= 1.0:
        raise ConfigError(f"--lr must lie in (0, 1], got {args.lr}.")
    if not 0.0 <= args.balance <= 2.0:
        raise ConfigError(f"--balance must lie between 0 and 2, got {args.balance}.")
    for flag, share in (
        ("--terrain-negatives", args.terrain_negatives),
        ("--landmark-negatives", args.landmark_negatives),
    ):
        if not 0.0 <= share <= 1.0:
            raise ConfigError(f"{flag} must lie between 0 and 1, got {share}.")
    if not 0.0 <= args.distill_weight <= 100.0:
        raise ConfigError(
            f"--distill-weight must lie between 0 and 100, got {args.distill_weight}."
        )
    if args.distill_from is not None:
        from adverbnav.training.train import init_path

        if not init_path(args.distill_from).is_file():
            raise ConfigError(
                f"The --distill-from weights '{args.distill_from}' do not exist; give a train-seg "
                ".onnx file or lseg-mini."
            )
    from adverbnav.sim.textures import check_family
    from adverbnav.training.sources import data_parts

    textures = tuple(check_family(f.strip()) for f in args.textures.split(",") if f.strip())
    if not textures:
        raise ConfigError("--textures is empty; name a family, e.g. --textures train.")
    data = tuple(args.data or ["sim"])
    data_parts(data, args.n_images)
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
        data=data[0] if len(data) == 1 else data,
        textures=textures,
        views=args.views,
        augment=args.augment,
        width=args.width,
        context=args.context,
        render_workers=args.workers,
        executor=args.executor,
        init=args.init,
        distill_from=args.distill_from,
        distill_weight=args.distill_weight if args.distill_from is not None else 0.0,
        lr=args.lr,
        int8=not args.no_int8,
    )
    result = train(Path(args.out), settings, command=_command_line(args))
    print(
        f"{result.weights} ({result.parameters} parameters, {result.steps} steps, "
        f"{result.seconds / 60:.1f} min, final loss {result.final_loss:.3f})"
    )
    if result.int8 is not None:
        print(f"{result.int8} (int8)")
    return 0


def _quantize_seg(args: argparse.Namespace) -> int:
    import shlex
    from pathlib import Path

    from adverbnav.perception.lseg_mini import int8_path
    from adverbnav.training.quantize import calibration_images, quantize_seg

    source = Path(args.weights).expanduser()
    if not source.is_file():
        raise ConfigError(f"The weights '{source}' do not exist; give a train-seg .onnx file.")
    out = Path(args.out).expanduser() if args.out else int8_path(source)
    if out.suffix.lower() != ".onnx":
        raise ConfigError(f"The output {out} must name an .onnx file, e.g. lseg_mini.int8.onnx.")
    check_output_file(out, "OUT")
    line = ["adverbnav", "quantize-seg", str(args.weights)]
    line += [str(args.out)] if args.out else []
    line += ["--frames", str(args.frames), "--seed", str(args.seed)]
    images = calibration_images(args.frames, args.seed)
    quantize_seg(source, out, images, f"{shlex.join(line)} (simulator frames)")
    print(f"{out} (int8, calibrated on {len(images)} simulator frames)")
    return 0


def _soup_seg(args: argparse.Namespace) -> int:
    import shlex
    from pathlib import Path

    from adverbnav.perception.lseg_mini import int8_path
    from adverbnav.training.quantize import calibration_images, quantize_seg
    from adverbnav.training.soup import average_exports

    out = Path(args.out).expanduser()
    if out.suffix.lower() != ".onnx":
        raise ConfigError(f"The output {out} must name an .onnx file, e.g. soup.onnx.")
    check_output_file(out, "OUT")
    line = shlex.join(["adverbnav", "soup-seg", str(args.out), *map(str, args.weights)])
    if args.no_int8:
        line += " --no-int8"
    average_exports([Path(w).expanduser() for w in args.weights], out, line)
    print(f"{out} (the mean of {len(args.weights)} exports' weights)")
    if not args.no_int8:
        images = calibration_images(args.frames, args.seed)
        quantize_seg(out, int8_path(out), images, f"{line} (simulator frames)")
        print(f"{int8_path(out)} (int8, calibrated on {len(images)} simulator frames)")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``train-seg`` to the CLI."""
    cmd = sub.add_parser(
        "train-seg",
        help="train the lseg-mini segmenter (on simulator frames by default) and export it to ONNX",
    )
    cmd.add_argument(
        "--data",
        action="append",
        metavar="SPEC",
        help="frame source, repeat to mix: sim (--n-images frames, the default), sim:N, "
        "mujoco[:N] (frames of the MuJoCo world), or a labelled data set folder:DIR, rugd:DIR, "
        "rellis:DIR, goose:DIR (every image; KIND:DIR@N for N of them)",
    )
    cmd.add_argument(
        "--textures",
        default="train",
        help="ground texture families of raster sim frames, comma-separated: train (default), "
        "heldout, dir:PATH (photographs in PATH/<material>/)",
    )
    cmd.add_argument(
        "--views",
        choices=("default", "varied"),
        default="default",
        help="simulator cameras: default, or varied (off-road views, tilted horizon at any "
        "height, 0.15-1.7 m cameras, 60-110 deg FOV)",
    )
    cmd.add_argument(
        "--augment",
        choices=("light", "heavy", "mixed"),
        default="light",
        help="photometric randomisation: light (default), heavy (hue, saturation, exposure, "
        "white balance, shadows, haze, blur, JPEG, noise on every image) or mixed (the same "
        "on 40%% of the images, with narrow colour ranges)",
    )
    cmd.add_argument(
        "--workers", type=int, default=1, help="processes rendering simulator frames (default 1)"
    )
    cmd.add_argument("--executor", choices=EXECUTORS, default="local", help="local or ray")
    cmd.add_argument("--out", required=True, help="the .onnx file to write")
    cmd.add_argument(
        "--n-images",
        type=bounded_int(1, MAX_IMAGES),
        default=8000,
        help="frames to train on (default 8000, at most 1e6)",
    )
    cmd.add_argument(
        "--epochs", type=bounded_int(1, 1000), default=2, help="passes over the frames (default 2)"
    )
    cmd.add_argument("--seed", type=seed, default=0, help="seed of worlds, labels and weights")
    cmd.add_argument(
        "--batch-size", type=bounded_int(1, 1024), default=16, help="images per step (default 16)"
    )
    cmd.add_argument(
        "--threads", type=bounded_int(1, 256), default=2, help="CPU threads (default 2)"
    )
    cmd.add_argument(
        "--size",
        type=frame_size,
        default=(320, 240),
        help="render size WxH (320x240, at most 4096 a side)",
    )
    cmd.add_argument("--max-steps", type=int, help="stop after this many steps (quick checks)")
    cmd.add_argument(
        "--no-bf16",
        action="store_true",
        help="train in float32 even where the CPU has native bfloat16 (AMX / AVX512-BF16; "
        "without it float32 is used anyway)",
    )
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
    cmd.add_argument(
        "--width", type=float, default=1.0, help="channel multiplier of the network (default 1)"
    )
    cmd.add_argument(
        "--context", type=int, default=0, help="extra dilated context blocks (default 0)"
    )
    cmd.add_argument(
        "--init",
        metavar="WEIGHTS",
        help="start from these lseg-mini weights (an .onnx file, or lseg-mini for the shipped "
        "ones; the same --context, and the same or a larger --width: a wider network starts "
        "as the same function) instead of random ones",
    )
    cmd.add_argument(
        "--distill-from",
        metavar="WEIGHTS",
        help="also hold the network to the per-pixel scores of these lseg-mini weights (an "
        ".onnx file, or lseg-mini), so a fine-tune keeps what they do where its labels do not "
        "say otherwise (the same --width and --context)",
    )
    cmd.add_argument(
        "--distill-weight",
        type=float,
        default=1.0,
        help="weight of that term beside the label loss (default 1)",
    )
    cmd.add_argument(
        "--lr",
        type=float,
        default=DEFAULT_LR,
        help=f"peak learning rate (default {DEFAULT_LR:g}; e.g. 5e-4 to fine-tune with --init)",
    )
    cmd.add_argument(
        "--no-int8",
        action="store_true",
        help="do not also write NAME.int8.onnx (the int8 file lseg-mini runs in its place)",
    )
    cmd.set_defaults(func=_train_seg)

    quant = sub.add_parser(
        "quantize-seg",
        help="write the int8 file of an lseg-mini export (calibrated on simulator frames)",
    )
    quant.add_argument("weights", help="the float .onnx file written by train-seg")
    quant.add_argument("out", nargs="?", help="the int8 .onnx file (default NAME.int8.onnx)")
    _calibration_options(quant)
    quant.set_defaults(func=_quantize_seg)

    soup = sub.add_parser(
        "soup-seg",
        help="average lseg-mini exports of one network (e.g. a fine-tune's seeds) into one",
    )
    soup.add_argument("out", help="the .onnx file to write (and NAME.int8.onnx beside it)")
    soup.add_argument("weights", nargs="+", help="two or more float .onnx files of train-seg")
    soup.add_argument("--no-int8", action="store_true", help="do not also write NAME.int8.onnx")
    _calibration_options(soup)
    soup.set_defaults(func=_soup_seg)


def _calibration_options(parser: argparse.ArgumentParser) -> None:
    """``--frames`` and ``--seed``: the simulator frames an int8 file is calibrated on."""
    parser.add_argument(
        "--frames",
        type=bounded_int(1, 4096),
        default=64,
        help="simulator frames to calibrate the int8 file on (default 64)",
    )
    parser.add_argument("--seed", type=seed, default=7, help="seed of those frames (default 7)")
