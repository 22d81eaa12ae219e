"""Segmentation evaluation: Dice / IoU of a target query in 10 bins of true coverage.

    dataset spec --datasets--> samples (image, class ids) --classmap--> truth as query indices
    segmenter spec --harness--> prediction as query indices --metrics--> per-image counts
    per-image counts --metrics.summarise--> per-bin Dice --report--> JSON, table, figure

The names below are loaded on first use, so ``adverbnav`` commands that do not evaluate
start without numpy-heavy imports.
"""

from __future__ import annotations

from adverbnav.lazy import lazy_attributes

__all__ = [
    "EvalResult",
    "EvalSettings",
    "format_table",
    "open_dataset",
    "run_evaluation",
    "summarise",
    "target_counts",
    "target_counts_batch",
    "to_json",
    "write_figure",
    "write_json",
]

_HOMES = {
    "EvalResult": "harness",
    "EvalSettings": "harness",
    "run_evaluation": "harness",
    "open_dataset": "datasets",
    "summarise": "metrics",
    "target_counts": "metrics",
    "target_counts_batch": "metrics",
    "format_table": "report",
    "to_json": "report",
    "write_figure": "report",
    "write_json": "report",
}


__getattr__ = lazy_attributes(
    __name__, {name: f"adverbnav.eval.{home}" for name, home in _HOMES.items()}
)
