"""The evaluation harness: run segmenters over a data set and score the target query.

For each image, every segmenter spec gives a label map of query indices: a registered
segmenter (``oracle``, ``lseg-mini``, ``clipseg:DIR`` ...) is asked with the query texts and
its scores [Q, H, W] are reduced by argmax; ``file:DIR`` reads a prediction PNG made
elsewhere (pixel value = query index, 0 = the first query). The truth is the image's class
ids mapped to query indices (``classmap``); the metrics count the target.

Images are evaluated in chunks by worker processes (spawn-safe; in this process for one
worker) or by Ray workers (``executor="ray"``), through ``adverbnav.parallel``. Each finished image's counts are appended to a
CSV, so an interrupted run picks up where it stopped: a rerun with the same data set, queries
and class mapping skips every (segmenter, image) already there.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adverbnav import parallel
from adverbnav.errors import ConfigError
from adverbnav.eval.classmap import (
    ClassMap,
    LabelMapping,
    build_mapping,
    default_class_map,
    load_class_map,
    parse_queries,
)
from adverbnav.eval.datasets import Sample, open_dataset
from adverbnav.eval.metrics import Summary, summarise
from adverbnav.eval.results import ImageResult, ResultStore, replace_atomically
from adverbnav.eval.workers import FILE_PREFIX, ChunkOutcome, close_worker, init_worker, run_chunk
from adverbnav.parallel import EXECUTORS
from adverbnav.progress import progress_bar

__all__ = [
    "EXECUTORS",
    "EvalResult",
    "EvalSettings",
    "ImageResult",
    "ResultStore",
    "SegmenterResult",
    "parse_segmenters",
    "replace_atomically",
    "run_evaluation",
]

_CHUNK = 4
"""Images per task handed to a worker."""


@dataclass(frozen=True, kw_only=True)
class EvalSettings:
    """What to evaluate and how to run it."""

    dataset: str
    """Dataset spec: sim:N, folder:DIR, rugd:DIR, rellis:DIR or goose:DIR."""
    queries: str = "road,other"
    """Comma-separated queries, target first; QUERY=CLASS scores free text against CLASS."""
    segmenters: tuple[str, ...]
    """Segmenter specs from the registry, or file:DIR for prediction PNGs."""
    class_map: str | None = None
    """YAML class map (query class -> dataset classes); None for the reader's default."""
    seed: int = 0
    """Seed of the frames that sim:N renders."""
    size: tuple[int, int] = (320, 240)
    """Width and height (pixels) of the frames that sim:N renders."""
    workers: int = 1
    """Worker processes (local) or actors (ray); 1 runs in this process for local."""
    executor: str = "local"
    """'local' (worker processes) or 'ray' (a Ray cluster, or a local Ray instance)."""
    results_csv: Path | None = None
    """Per-image results, appended as they finish and read back to resume; None keeps them
    in memory only."""
    progress: bool = True
    """Show a progress bar on stderr when it is a terminal."""


@dataclass(frozen=True)
class SegmenterResult:
    """Scores of one segmenter over the data set."""

    spec: str
    """The segmenter spec as given."""
    summary: Summary
    """Per-bin and overall Dice and IoU."""
    ms_per_image: float | None
    """Mean milliseconds per image (None for file: predictions, which ran elsewhere)."""


@dataclass(frozen=True)
class EvalResult:
    """Everything one evaluation produced."""

    dataset: str
    """Dataset spec as given."""
    queries: tuple[tuple[str, str], ...]
    """(query text, scored class) pairs, target first."""
    class_map: str
    """Where the class mapping came from."""
    n_images: int
    """Images in the data set (each scored by every segmenter)."""
    segmenters: dict[str, SegmenterResult]
    """Per segmenter spec, in the order given."""
    images: tuple[ImageResult, ...] = field(repr=False)
    """Per (segmenter, image), segmenters in the order given, images in data set order."""
    resumed: int = 0
    """Results read back from an earlier, interrupted run instead of computed again."""

    @property
    def target(self) -> str:
        """The text of the target query."""
        return self.queries[0][0]


def parse_segmenters(spec: str | Iterable[str]) -> tuple[str, ...]:
    """Split ``"oracle,file:preds"`` into specs; checks names against the registry."""
    from adverbnav.perception.segmenter import available

    parts = spec.split(",") if isinstance(spec, str) else list(spec)
    specs = tuple(p.strip() for p in parts if p.strip())
    if not specs:
        raise ConfigError("--segmenters is empty; name at least one, e.g. 'oracle'.")
    names = available()
    for item in specs:
        if specs.count(item) > 1:
            raise ConfigError(f"The segmenter '{item}' is listed twice in --segmenters.")
        if item.startswith(FILE_PREFIX):
            folder = Path(item[len(FILE_PREFIX) :]).expanduser()
            if not folder.is_dir():
                raise ConfigError(
                    f"The prediction folder {folder} of '{item}' does not exist; check the path."
                )
        elif item.partition(":")[0] not in names:
            raise ConfigError(
                f"Unknown segmenter '{item}'; choose one of: {', '.join(names)}, or file:DIR."
            )
    return specs


# ---------------------------------------------------------------------------------------------
# Running.


def _fingerprint(settings: EvalSettings, mapping: LabelMapping) -> dict:
    lut = hashlib.sha256(mapping.lut.tobytes() + mapping.known.tobytes()).hexdigest()[:16]
    print_ = {
        "dataset": settings.dataset,
        "queries": [[q.text, q.cls] for q in mapping.queries],
        "mapping": lut,
    }
    if settings.dataset.strip().lower().startswith(("sim:", "mujoco:")):
        print_["seed"] = settings.seed
        print_["size"] = list(settings.size)
    return print_


def _chunks(
    samples: Iterable[Sample], specs: tuple[str, ...], done: set[tuple[str, str]], size: int
) -> Iterator[list[tuple[Sample, tuple[str, ...]]]]:
    chunk: list[tuple[Sample, tuple[str, ...]]] = []
    for sample in samples:
        pending = tuple(s for s in specs if (s, sample.key) not in done)
        if not pending:
            continue
        chunk.append((sample, pending))
        if len(chunk) == size:
            yield chunk
            chunk = []
    if chunk:
        yield chunk


def resolve_class_map(path: str | None, kind: str) -> ClassMap:
    """The class map from ``path``, or the reader's shipped default."""
    return load_class_map(path) if path else default_class_map(kind)


def run_evaluation(settings: EvalSettings) -> EvalResult:
    """Evaluate every segmenter on the data set (resuming from ``results_csv``) and score it."""
    if settings.executor not in EXECUTORS:
        raise ConfigError(
            f"Unknown executor '{settings.executor}'; use one of: {', '.join(EXECUTORS)}."
        )
    if settings.workers < 0 or (settings.workers == 0 and settings.executor == "local"):
        raise ConfigError(f"--workers must be a positive number, not {settings.workers}.")
    specs = parse_segmenters(settings.segmenters)
    queries = parse_queries(settings.queries)
    dataset = open_dataset(settings.dataset, seed=settings.seed, size=settings.size)
    class_map = resolve_class_map(settings.class_map, dataset.kind)
    mapping = build_mapping(queries, dataset, class_map)

    store = None
    done: dict[tuple[str, str], ImageResult] = {}
    if settings.results_csv is not None:
        store = ResultStore(Path(settings.results_csv), _fingerprint(settings, mapping))
        done = store.open()
    resumed = sum(1 for spec, _ in done if spec in specs)
    keys: list[str] = []

    def samples() -> Iterator[Sample]:
        for sample in dataset:
            keys.append(sample.key)
            yield sample

    chunks = _chunks(samples(), specs, set(done), _CHUNK)
    with progress_bar(settings.progress) as bar:
        task = bar.add_task("eval-seg", total=len(dataset))
        bar.update(task, completed=min(len(dataset), resumed // len(specs)))

        def sink(chunk: list, outcome: ChunkOutcome) -> None:
            outcome.raise_error()
            for result in outcome.results:
                done[(result.segmenter, result.key)] = result
            if store is not None:
                store.append(outcome.results)
            bar.advance(task, len(chunk))

        parallel.run(
            run_chunk, chunks, workers=settings.workers, executor=settings.executor,
            setup=init_worker, setup_args=(mapping, specs), teardown=close_worker,
            on_result=sink,
        )  # fmt: skip

    images = tuple(done[(spec, key)] for spec in specs for key in keys)
    if store is not None:
        rows = [r for r in done.values() if r.segmenter not in specs]
        store.finish([*images, *rows])
    per_spec = {spec: [r for r in images if r.segmenter == spec] for spec in specs}
    results = {}
    for spec, rows in per_spec.items():
        arrays = np.array(
            [
                (r.counts.intersection, r.counts.predicted, r.counts.truth, r.counts.valid)
                for r in rows
            ],
            dtype=np.int64,
        ).reshape(-1, 4)
        times = [r.ms for r in rows if r.ms is not None]
        results[spec] = SegmenterResult(
            spec=spec,
            summary=summarise(*arrays.T),
            ms_per_image=float(np.mean(times)) if times and len(times) == len(rows) else None,
        )
    return EvalResult(
        dataset=settings.dataset,
        queries=tuple((q.text, q.cls) for q in queries),
        class_map=class_map.source,
        n_images=len(keys),
        segmenters=results,
        images=images,
        resumed=min(resumed, len(images)),
    )
