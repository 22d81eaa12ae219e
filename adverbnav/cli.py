"""`adverbnav ...`: the command line.

Each area of the package owns its subcommands in a small ``commands`` module that exposes
``register(subparsers)``; this file only gathers them, runs the chosen one and turns any
``AdverbnavError`` into one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import signal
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
    run_seconds,
    seed,
)

__all__ = ["main"]

COMMAND_MODULES = (
    "adverbnav.language.commands",
    "adverbnav.eval.commands",
    "adverbnav.training.commands",
    "adverbnav.sim.commands",
    "adverbnav.bus.commands",
)

DEMO_AUDIO = "demo_instruction.wav"

EXAMPLES = {
    "": "adverbnav demo",
    "demo": "adverbnav demo --seed 3 --out runs",
    "run": 'adverbnav run --scenario paper_study2 --instruction "Go slowly on the asphalt road"',
    "study": "adverbnav study paper2 --seeds 4 --workers 2 --json paper2.json",
    "plan-schema": "adverbnav plan-schema > plan.schema.json",
    "parse": 'adverbnav parse --format text "Drive fast on the gravel road until the red barn"',
    "transcribe": "adverbnav transcribe recording.wav",
    "listen": "adverbnav listen --max-seconds 10",
    "eval-seg": "adverbnav eval-seg --dataset sim:100 --segmenters lseg-mini,oracle:all-but=sky",
    "train-seg": "adverbnav train-seg --out my.onnx --n-images 2000 --epochs 1",
    "quantize-seg": "adverbnav quantize-seg my.onnx --frames 64",
    "soup-seg": "adverbnav soup-seg soup.onnx seed1.onnx seed2.onnx seed3.onnx",
    "sim": "adverbnav sim view paper_study2 --out view",
    "sim view": "adverbnav sim view random --seed 7 --pose 20,0,30 --out view",
    "sim dataset": "adverbnav sim dataset --n 200 --seed 1 --out data/sim200",
    "sim serve": "adverbnav sim serve --bus ros2 --scenario short_road --max-time 60 --out runs",
    "drive": 'adverbnav drive --bus ros2 --instruction "Drive slowly on the asphalt road"',
    "replay": 'adverbnav replay runs/short_road-seed0/run.mcap --instruction "Drive on the road"',
}
"""One example per command, shown at the end of its ``--help`` (a test parses each)."""


def _drive(args: argparse.Namespace, text: str, plan) -> int:
    from pathlib import Path

    from adverbnav.loop.runner import SETTLE_S, RunConfig, run_closed_loop
    from adverbnav.voice.options import voice_config, voice_lines

    print(f'Instruction: "{text}"')
    print(plan.readback(), flush=True)
    config = RunConfig(
        scenario=args.scenario, seed=args.seed, segmenter=args.segmenter, world=args.world,
        max_time_s=args.max_time, video=not args.no_video, progress=sys.stderr.isatty(),
        bag=args.bag,
        voice=voice_config(args),
    )  # fmt: skip
    from adverbnav.bus.commands import open_live_view

    live = open_live_view(args)
    try:
        result = run_closed_loop(plan, config, Path(args.out), observers=[live] if live else [])
    except KeyboardInterrupt as stop:
        result = getattr(stop, "result", None)
        if result is None:
            raise
        print("interrupted: the run folder holds what was driven so far")
        print(f"Run folder: {result.folder}", flush=True)
        return 130
    finally:
        if live is not None:
            live.close()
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
    for line in voice_lines(summary.get("voice")):
        print(line)
    step = summary["timings"].get("navigator", {})
    if step:
        print(f"  navigator step: median {step['median_ms']:.1f} ms")
    print(f"Run folder: {result.folder}")
    return 0 if summary["success"] else 1


def _run(args: argparse.Namespace) -> int:
    from adverbnav.language.commands import instruction_plan

    check_output_folder(args.out, "--out")
    text, plan = instruction_plan(args)
    return _drive(args, text, plan)


def _demo(args: argparse.Namespace) -> int:
    from importlib.resources import files

    from adverbnav.language.commands import instruction_plan

    check_output_folder(args.out, "--out")
    args.audio = str(files("adverbnav").joinpath("data", DEMO_AUDIO))
    args.instruction = None
    text, plan = instruction_plan(args)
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
                             args.segmenter, variants, on_done=report, world=args.world)  # fmt: skip
        print(f"\n{'variant':<12}{'success':>9}  failures")
        for variant, row in table.items():
            causes = ", ".join(f"{k}: {v}" for k, v in row["failures"].items()) or "-"
            print(f"{variant:<12}{row['success_rate']:>9.0%}  {causes}")
        if args.figure:
            study.paper2_figure(Path(args.figure), table)
    else:
        plan = parser.parse(args.instruction or study.PAPER1_INSTRUCTION)
        print(plan.readback(), flush=True)
        table = study.paper1(plan, args.hours, args.seed_start, args.segmenter, world=args.world)
        print(json.dumps(table, indent=2))
    if args.json:
        study.write_json(Path(args.json), table)
    return 0


def _plan_schema(args: argparse.Namespace) -> int:
    from adverbnav.plan import Plan

    print(json.dumps(Plan.json_schema(), indent=2))
    return 0


def _world_option(cmd: argparse.ArgumentParser) -> None:
    from adverbnav.sim.worlds import WORLDS

    cmd.add_argument(
        "--world", choices=WORLDS, default="raster",
        help="simulator: raster (fast 2.5-D, default) or mujoco (3-D physics)",
    )  # fmt: skip


def _drive_options(cmd: argparse.ArgumentParser, scenario: str | None) -> None:
    cmd.add_argument("--segmenter", default="lseg-mini", help="segmenter (default: lseg-mini)")
    cmd.add_argument("--seed", type=seed, default=0, help=f"simulator seed (0 to {MAX_SEED})")
    _world_option(cmd)
    cmd.add_argument("--out", default="runs", help="folder for run folders (default: runs)")
    cmd.add_argument(
        "--max-time",
        type=run_seconds,
        help="stop after this many simulated seconds (at most a day)",
    )
    cmd.add_argument("--no-video", action="store_true", help="skip the camera video")
    cmd.add_argument(
        "--confirm", action="store_true", help="read the plan back and ask before driving"
    )
    cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    cmd.add_argument(
        "--say", action="append", default=[], metavar="T:FILE",
        help="feed an audio clip to the listener at simulated time T (repeatable)",
    )  # fmt: skip
    cmd.add_argument("--listen", action="store_true", help="listen to the microphone while driving")
    from adverbnav.bus.commands import add_live_options
    from adverbnav.language.commands import add_asr_options, add_llm_options

    add_live_options(cmd)
    cmd.add_argument("--bag", choices=("jpeg", "png", "none"), default="jpeg",
                     help="camera frames in run.mcap: jpeg (default), png (lossless), none")  # fmt: skip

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
    _world_option(study_cmd)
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
    _add_examples(parser)
    return parser


def command_parsers(
    parser: argparse.ArgumentParser, path: str = ""
) -> list[tuple[str, argparse.ArgumentParser]]:
    """Every (command path, parser) under ``parser``, itself first ("" for the top level)."""
    found = [(path, parser)]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help for choice in action._choices_actions}
            for name, child in action.choices.items():
                if child.description is None:
                    child.description = helps.get(name)
                found += command_parsers(child, f"{path} {name}".strip())
    return found


def _add_examples(parser: argparse.ArgumentParser) -> None:
    """Each command's help ends with its example, after the notes of its own epilog if it has
    one; a command without an example is a bug (tested)."""
    for path, command in command_parsers(parser):
        example = EXAMPLES.get(path)
        if example is not None:
            notes = f"{command.epilog.rstrip()}\n\n" if command.epilog else ""
            command.epilog = f"{notes}example:\n  {example}"
            command.formatter_class = argparse.RawDescriptionHelpFormatter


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


def run() -> None:
    """The program's entry point: exit with ``main``'s code. A Ctrl-C that lands while that code
    is being returned, or during the interpreter's shutdown after it, would end the process by
    SIGINT instead (or print a traceback from a library's exit hook); once the run is over it is
    ignored, so two quick Ctrl-Cs still exit 130 with the folder written or left out whole.
    After an interrupt the process ends without the interpreter's teardown (below)."""
    try:
        code = main()
    except KeyboardInterrupt:
        code = 130
    while True:
        try:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            break
        except KeyboardInterrupt:
            code = 130
    if code == 130:
        # A second Ctrl-C can land in the run's cleanup and leave a native thread (ONNX
        # Runtime's, CasADi's) running; the interpreter's teardown would then abort on it
        # ("terminate called without an active exception"). What the run keeps is on disk
        # by now, so the process ends here, without that teardown.
        with contextlib.suppress(OSError, ValueError):
            sys.stdout.flush()
            sys.stderr.flush()
        os._exit(130)
    sys.exit(code)


if __name__ == "__main__":
    run()
