"""`adverbnav ...`: the command line.

Each area of the package owns its subcommands in a small ``commands`` module that exposes
``register(subparsers)``; this file only gathers them, runs the chosen one and turns any
``AdverbnavError`` into one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from collections.abc import Sequence

from adverbnav.errors import AdverbnavError
from adverbnav.inputs import (
    MAX_SEED,
    MAX_WORKERS,
    bounded_float,
    bounded_int,
    check_output_file,
    check_output_folder,
    seed,
)

__all__ = ["main"]

COMMAND_MODULES = (
    "adverbnav.language.commands",
    "adverbnav.eval.commands",
    "adverbnav.training.commands",
    "adverbnav.sim.commands",
)

DEMO_AUDIO = "demo_instruction.wav"


def _instruction_plan(args: argparse.Namespace) -> tuple[str, object]:
    """(what was said, Plan) from --instruction TEXT or --audio FILE."""
    from adverbnav.errors import InstructionError
    from adverbnav.language.commands import open_parser, open_transcriber

    if (args.instruction is None) == (args.audio is None):
        raise InstructionError("Give exactly one of --instruction TEXT or --audio FILE.")
    text = args.instruction
    if args.audio is not None:
        text = open_transcriber(args).transcribe(args.audio).text
        print(f'heard: "{text}"', flush=True)
    if not text or not text.strip():
        raise InstructionError("The instruction is empty; say where and how to drive.")
    parser = open_parser(args)
    try:
        return text, parser.parse(text)
    finally:
        parser.close()


def _drive(args: argparse.Namespace, text: str, plan) -> int:
    from pathlib import Path

    from adverbnav.loop.runner import SETTLE_S, RunConfig, run_closed_loop

    print(f'Instruction: "{text}"')
    print(plan.readback(), flush=True)
    config = RunConfig(
        scenario=args.scenario, seed=args.seed, segmenter=args.segmenter,
        max_time_s=args.max_time, video=not args.no_video, progress=sys.stderr.isatty(),
    )  # fmt: skip
    try:
        result = run_closed_loop(plan, config, Path(args.out))
    except KeyboardInterrupt as stop:
        result = getattr(stop, "result", None)
        if result is None:
            raise
        print("interrupted: the run folder holds what was driven so far")
        print(f"Run folder: {result.folder}", flush=True)
        return 130
    summary = result.summary
    outcome = "success" if summary["success"] else f"failed ({summary['failure_cause']})"
    print(
        f"Result: {outcome} after {summary['time_s']:.1f} s and {summary['distance_m']:.1f} m; "
        f"legs completed: {summary['legs_completed']}/{len(plan.legs)}"
    )
    for leg in summary["per_leg"]:
        top = "-" if leg["max_speed_settled"] is None else f"{leg['max_speed_settled']:.2f}"
        print(
            f"  leg {leg['leg']}: cap {leg['speed_cap']:.2f} m/s, top true speed {top} m/s "
            f"(from {SETTLE_S:.0f} s into the leg), {leg['time_s']:.1f} s"
        )
    step = summary["timings"].get("navigator", {})
    if step:
        print(f"  navigator step: median {step['median_ms']:.1f} ms")
    print(f"Run folder: {result.folder}")
    return 0 if summary["success"] else 1


def _run(args: argparse.Namespace) -> int:
    check_output_folder(args.out, "--out")
    text, plan = _instruction_plan(args)
    return _drive(args, text, plan)


def _demo(args: argparse.Namespace) -> int:
    from importlib.resources import files

    check_output_folder(args.out, "--out")
    args.audio = str(files("adverbnav").joinpath("data", DEMO_AUDIO))
    args.instruction = None
    text, plan = _instruction_plan(args)
    return _drive(args, text, plan)


def _study(args: argparse.Namespace) -> int:
    from pathlib import Path

    from adverbnav.language.factory import ParserSettings, make_parser
    from adverbnav.loop import study

    for option, path in (("--json", args.json), ("--figure", args.figure)):
        if path:
            check_output_file(path, option)
    parser = make_parser(ParserSettings(speed_config=args.config))
    if args.which == "paper2":
        plan = parser.parse(args.instruction or study.PAPER2_INSTRUCTION)
        print(plan.readback(), flush=True)
        done = [0]
        variants = tuple(v.strip() for v in args.variants.split(",") if v.strip())
        for variant in variants:
            study.ablate(plan, variant)  # an unknown variant is one sentence before any run
        total = args.seeds * len(variants)

        def report(summary: dict) -> None:
            done[0] += 1
            outcome = "ok" if summary["success"] else summary["failure_cause"]
            print(
                f"[{done[0]}/{total}] {summary['variant']:<11} seed {summary['seed']}: {outcome}",
                flush=True,
            )

        table = study.paper2(plan, args.seeds, args.seed_start, args.workers, args.executor,
                             args.segmenter, variants, on_done=report)  # fmt: skip
        print(f"\n{'variant':<12}{'success':>9}  failures")
        for variant, row in table.items():
            causes = ", ".join(f"{k}: {v}" for k, v in row["failures"].items()) or "-"
            print(f"{variant:<12}{row['success_rate']:>9.0%}  {causes}")
        if args.figure:
            study.paper2_figure(Path(args.figure), table)
    else:
        plan = parser.parse(args.instruction or study.PAPER1_INSTRUCTION)
        print(plan.readback(), flush=True)
        table = study.paper1(plan, args.hours, args.seed_start, args.segmenter)
        print(json.dumps(table, indent=2))
    if args.json:
        study.write_json(Path(args.json), table)
    return 0


def _plan_schema(args: argparse.Namespace) -> int:
    from adverbnav.plan import Plan

    print(json.dumps(Plan.json_schema(), indent=2))
    return 0


def _drive_options(cmd: argparse.ArgumentParser, scenario: str | None) -> None:
    cmd.add_argument("--segmenter", default="lseg-mini", help="segmenter (default: lseg-mini)")
    cmd.add_argument("--seed", type=seed, default=0, help=f"simulator seed (0 to {MAX_SEED})")
    cmd.add_argument("--out", default="runs", help="folder for run folders (default: runs)")
    cmd.add_argument(
        "--max-time",
        type=bounded_float(0.0, 86400.0, low_open=True),
        default=None,
        help="stop after this many simulated seconds (at most a day)",
    )
    cmd.add_argument("--no-video", action="store_true", help="skip the camera video")
    cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    from adverbnav.language.commands import add_asr_options, add_llm_options

    add_llm_options(cmd)
    add_asr_options(cmd)
    if scenario is not None:
        cmd.set_defaults(scenario=scenario)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="adverbnav",
        description="Steer an off-road robot by voice, with adverbs.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    demo = sub.add_parser(
        "demo", help="the main job: paper_study2 driven by a shipped spoken instruction"
    )
    _drive_options(demo, scenario="paper_study2")
    demo.set_defaults(func=_demo)

    run = sub.add_parser("run", help="drive an instruction in a simulated scenario")
    run.add_argument("--scenario", required=True, help="shipped scenario name or a YAML file")
    run.add_argument("--instruction", help="the instruction as text")
    run.add_argument("--audio", help="the instruction as an audio file")
    _drive_options(run, scenario=None)
    run.set_defaults(func=_run)

    study_cmd = sub.add_parser("study", help="the reference's closed-loop studies")
    study_cmd.add_argument("which", choices=("paper1", "paper2"))
    study_cmd.add_argument(
        "--seeds", type=bounded_int(1, 100_000), default=20, help="seeds per variant (paper2)"
    )
    study_cmd.add_argument(
        "--hours",
        type=bounded_float(0.0, 1000.0, low_open=True),
        default=1.0,
        help="simulated hours (paper1, at most 1000)",
    )
    study_cmd.add_argument("--seed-start", type=seed, default=0)
    study_cmd.add_argument(
        "--workers",
        type=bounded_int(1, MAX_WORKERS),
        default=1,
        help=f"local worker processes (1 to {MAX_WORKERS})",
    )
    study_cmd.add_argument("--executor", choices=("local", "ray"), default="local")
    study_cmd.add_argument("--segmenter", default="lseg-mini")
    study_cmd.add_argument(
        "--variants",
        default="full,no_adverbs,no_terrain",
        help="comma-separated paper2 variants (default: all three)",
    )
    study_cmd.add_argument("--instruction", help="override the study's instruction")
    study_cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    study_cmd.add_argument("--json", help="write the table as JSON")
    study_cmd.add_argument("--figure", help="write the paper2 figure (PNG)")
    study_cmd.set_defaults(func=_study)

    schema = sub.add_parser("plan-schema", help="print the Plan's JSON Schema")
    schema.set_defaults(func=_plan_schema)

    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except AdverbnavError as exc:
        print(f"adverbnav: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("adverbnav: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
