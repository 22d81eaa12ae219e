"""Subcommands of the evaluation area: `eval-seg`."""

from __future__ import annotations

import argparse
import os

from adverbnav.errors import ConfigError
from adverbnav.inputs import (
    MAX_WORKERS,
    check_output_file,
    check_output_folder,
    parse_frame_size,
    seed,
)

__all__ = ["register"]

_EPILOG = """\
datasets: sim:N | mujoco:N | folder:DIR | rugd:DIR | rellis:DIR | goose:DIR
  sim:N,textures=heldout renders with ground textures training never used (or dir:PATH);
  sim:N,views=varied with off-road views and tilted horizons at any height (no positional
  shortcut); options combine: sim:N,textures=heldout,views=varied
segmenters: a registered name (oracle, lseg-mini, clipseg:DIR, ...) or file:DIR, a folder of
  prediction PNGs named like the images whose pixel values index --queries (0 = first)
baselines: oracle:all-but=sky (every non-sky pixel is the target), prior:bottom=0.4 (the
  lower 40 % of the frame is the target)
With --out the per-image results are appended as they finish and a rerun resumes from them.
"""


def register(sub: argparse._SubParsersAction) -> None:
    """Add `eval-seg` to the CLI."""
    p = sub.add_parser(
        "eval-seg",
        help="score segmenters by Dice of a target class in 10 bins of coverage",
        description="Score language-driven segmenters on a labelled data set: Dice and IoU\n"
        "of the target query (the first of --queries), in 10 bins of true-target coverage.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--dataset", required=True, metavar="SPEC", help="the data set to score on")
    p.add_argument(
        "--queries",
        default="road,other",
        help="comma-separated queries, target first; QUERY=CLASS asks with QUERY and scores "
        "against CLASS; 'other' is every pixel no other query names (default: road,other)",
    )
    p.add_argument("--class-map", metavar="FILE", help="YAML: query class -> dataset classes")
    p.add_argument(
        "--segmenters", required=True, metavar="NAME[,NAME...]", help="segmenters to score"
    )
    p.add_argument(
        "--seed", type=seed, default=0, help="seed of sim:N and mujoco:N frames (default 0)"
    )
    p.add_argument("--size", default="320x240", help="WxH of sim:N frames (default 320x240)")
    p.add_argument(
        "--workers",
        type=int,
        help="worker processes (local) or Ray actors; default: all CPUs (1 runs in-process; "
        f"at most {MAX_WORKERS})",
    )
    p.add_argument("--executor", choices=("local", "ray"), default="local",
                   help="local worker processes (default) or a Ray cluster (pip extra 'ray')")  # fmt: skip
    p.add_argument("--json", metavar="FILE", help="write the summary as JSON")
    p.add_argument("--out", metavar="DIR", help="write per-image CSV, summary.json and figure")
    p.set_defaults(func=_eval_seg)


def _eval_seg(args: argparse.Namespace) -> int:
    from adverbnav.eval.harness import EvalSettings, ResultStore, run_evaluation
    from adverbnav.eval.report import format_table, write_figure, write_json

    if args.workers is None:
        workers = 0 if args.executor == "ray" else (os.cpu_count() or 1)
    else:
        workers = args.workers
        if not 0 < workers <= MAX_WORKERS:
            raise ConfigError(f"--workers must be a number from 1 to {MAX_WORKERS}, not {workers}.")
    out = check_output_folder(args.out, "--out") if args.out else None
    json_path = check_output_file(args.json, "--json") if args.json else None
    if out is not None:
        results_csv = out / "per_image.csv"
    elif json_path is not None:
        results_csv = json_path.with_name(json_path.name + ".partial.csv")
    else:
        results_csv = None
    settings = EvalSettings(
        dataset=args.dataset,
        queries=args.queries,
        segmenters=tuple(args.segmenters.split(",")),
        class_map=args.class_map,
        seed=args.seed,
        size=parse_frame_size(args.size),
        workers=workers,
        executor=args.executor,
        results_csv=results_csv,
    )
    result = run_evaluation(settings)
    if result.resumed:
        print(f"resumed {result.resumed} results from {results_csv}")
    print(format_table(result))
    written = []
    if json_path is not None:
        written.append(write_json(result, json_path))
    if out is not None:
        written.append(out / "per_image.csv")
        written.append(write_json(result, out / "summary.json"))
        written.append(write_figure(result, out / "dice_by_coverage.png"))
    elif results_csv is not None:
        ResultStore(results_csv, {}).discard()
    for path in written:
        print(f"wrote {path}")
    return 0
