"""The reference's two closed-loop studies, as seeded sweeps.

- ``paper2``: the route with two landmarks, driven with the full instruction, with the same
  plan without adverbs (every leg at cruise speed) and without preferred terrains (every leg
  on a generic 'road'), each over N seeds. The reference's finding: only the full instruction
  succeeds; without adverbs the car skids off in the mountain section, without terrains it
  stays on the asphalt road that is blocked further on.
- ``paper1``: the long loop for H simulated hours, counting failures, distance and laps.

Runs go to local worker processes (``--workers``) or to a Ray cluster (``--executor ray``)
through ``adverbnav.parallel``.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from adverbnav import parallel
from adverbnav.errors import ConfigError
from adverbnav.plan import Leg, Plan

__all__ = ["PAPER1_INSTRUCTION", "PAPER2_INSTRUCTION", "VARIANTS", "ablate", "paper1", "paper2"]

PAPER2_INSTRUCTION = (
    "Start briskly on the asphalt road. When you pass the parked car, slow down. "
    "After the animal sculpture take the sandy road."
)
PAPER1_INSTRUCTION = "Drive on the asphalt road at a moderate speed."
VARIANTS = ("full", "no_adverbs", "no_terrain")


def ablate(plan: Plan, variant: str, cruise: float = 3.0) -> Plan:
    """The plan of one study variant: as said, without adverbs, or without terrains."""
    if variant == "full":
        return plan
    legs: list[Leg] = []
    for leg in plan.legs:
        if variant == "no_adverbs":
            legs.append(leg.model_copy(update={"speed": cruise, "adverb": None}))
        elif variant == "no_terrain":
            legs.append(leg.model_copy(update={"terrain": [], "avoid": []}))
        else:
            raise ConfigError(
                f"Unknown study variant '{variant}'; use one of {', '.join(VARIANTS)}."
            )
    return Plan(legs=legs)


def _run_one(job: dict[str, Any]) -> dict[str, Any]:
    """One seeded run in a worker; returns its summary (no folder, plots or video)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from adverbnav.loop.runner import RunConfig, run_closed_loop

    plan = Plan.from_dict(job["plan"])
    config = RunConfig(
        scenario=job["scenario"], seed=job["seed"], segmenter=job["segmenter"],
        world=job.get("world", "raster"),
        max_time_s=job.get("max_time_s"), video=False, plots=False, progress=False,
    )  # fmt: skip
    summary = run_closed_loop(plan, config).summary
    summary["variant"] = job.get("variant")
    return summary


def paper2(
    plan: Plan,
    seeds: int,
    seed_start: int = 0,
    workers: int = 1,
    executor: str = "local",
    segmenter: str = "lseg-mini",
    variants: tuple[str, ...] = VARIANTS,
    scenario: str = "paper_study2",
    on_done: Callable[[dict], None] = lambda _: None,
    world: str = "raster",
) -> dict[str, Any]:
    """Success rate and failure causes of each variant over ``seeds`` seeds in ``world``."""
    if seeds < 1:
        raise ConfigError(f"--seeds must be at least 1, not {seeds}.")
    jobs = [
        {"plan": ablate(plan, v).to_dict(), "variant": v, "seed": seed_start + k,
         "scenario": scenario, "segmenter": segmenter, "world": world}
        for v in variants for k in range(seeds)
    ]  # fmt: skip
    results = parallel.run(
        _run_one, jobs, workers=workers, executor=executor,
        on_result=lambda _, summary: on_done(summary),
    )  # fmt: skip
    table: dict[str, Any] = {}
    for variant in variants:
        runs = [r for r in results if r["variant"] == variant]
        causes = Counter(r["failure_cause"] for r in runs if not r["success"])
        table[variant] = {
            "runs": len(runs),
            "success_rate": sum(r["success"] for r in runs) / len(runs),
            "failures": dict(causes),
            "mean_time_s": sum(r["time_s"] for r in runs) / len(runs),
            "seeds": [r["seed"] for r in runs],
        }
    return table


def paper1(
    plan: Plan,
    hours: float,
    seed_start: int = 0,
    segmenter: str = "lseg-mini",
    scenario: str = "paper_study1",
    on_done: Callable[[dict], None] = lambda _: None,
    world: str = "raster",
) -> dict[str, Any]:
    """Drive the long loop for ``hours`` of simulated time; one run, restarted after a failure."""
    from adverbnav.loop.recorder import RunStop
    from adverbnav.loop.runner import RunConfig, run_closed_loop

    if hours <= 0:
        raise ConfigError(f"--hours must be positive, not {hours}.")
    remaining = hours * 3600.0
    seed = seed_start
    summaries = []
    while remaining > 1.0:
        config = RunConfig(scenario=scenario, seed=seed, segmenter=segmenter, max_time_s=remaining,
                           world=world, video=False, plots=False, progress=True)  # fmt: skip
        summary = run_closed_loop(plan, config).summary
        summaries.append(summary)
        on_done(summary)
        remaining -= max(summary["time_s"], 1.0)
        seed += 1
    failures = [s for s in summaries if s["failure_cause"] not in (None, RunStop.TIME_LIMIT)]
    distance = sum(s["distance_m"] for s in summaries)
    total_time = sum(s["time_s"] for s in summaries)
    lap = summaries[0].get("lap_length_m") or None
    return {
        "hours": hours,
        "failures": len(failures),
        "failure_causes": dict(Counter(s["failure_cause"] for s in failures)),
        "distance_m": distance,
        "laps": distance / lap if lap else None,
        "mean_speed_mps": distance / total_time if total_time else 0.0,
        "tracking": {
            "mean_position_error_m": _mean([s.get("mean_position_error_m") for s in summaries]),
            "max_position_error_m": max((s.get("max_position_error_m") or 0.0) for s in summaries),
            "mean_offset_from_centre_m": _mean(
                [s.get("mean_offset_from_centre_m") for s in summaries]
            ),
            "max_offset_from_centre_m": max(
                (s.get("max_offset_from_centre_m") or 0.0) for s in summaries
            ),
        },
        "runs": len(summaries),
    }


def _mean(values: list[float | None]) -> float | None:
    present = [v for v in values if v is not None]
    return sum(present) / len(present) if present else None


def write_json(path: Path, data: dict[str, Any]) -> None:
    """Write JSON atomically (temp file, then rename)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)


def paper2_figure(path: Path, table: dict[str, Any]) -> None:
    """Bar chart: success rate per variant, failures stacked by cause."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    variants = list(table)
    causes = sorted({c for v in variants for c in table[v]["failures"]})
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    runs = [table[v]["runs"] for v in variants]
    ax.bar(
        variants, [table[v]["success_rate"] for v in variants], color="tab:green", label="success"
    )
    bottom = [table[v]["success_rate"] for v in variants]
    colours = ("tab:red", "tab:orange", "tab:purple", "tab:brown", "tab:blue", "tab:gray")
    for k, cause in enumerate(causes):
        share = [
            table[v]["failures"].get(cause, 0) / n for v, n in zip(variants, runs, strict=True)
        ]
        colour = colours[k % len(colours)]
        ax.bar(variants, share, bottom=bottom, label=cause, color=colour)
        bottom = [b + s for b, s in zip(bottom, share, strict=True)]
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("share of runs")
    ax.set_title(f"paper_study2 over {runs[0]} seeds")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
