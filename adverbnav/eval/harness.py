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

import csv
import hashlib
import io
import json
import os
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adverbnav import errors, parallel
from adverbnav.errors import AdverbnavError, ConfigError, DatasetError, ModelError
from adverbnav.eval.classmap import (
    ClassMap,
    LabelMapping,
    build_mapping,
    default_class_map,
    load_class_map,
    parse_queries,
)
from adverbnav.eval.datasets import Sample, open_dataset, read_label_png
from adverbnav.eval.metrics import Summary, TargetCounts, summarise, target_counts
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

"""Where images are evaluated: local worker processes, or a Ray cluster."""

FILE_PREFIX = "file:"
"""Segmenter spec prefix for precomputed prediction PNGs."""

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
class ImageResult:
    """Counts of the target for one (segmenter, image), and the segmenter's time on it."""

    segmenter: str
    """The segmenter spec as given."""
    key: str
    """The image's key in the data set."""
    counts: TargetCounts
    """Pixel counts of the target."""
    ms: float | None
    """Milliseconds the segmenter spent on the image (None for file: predictions)."""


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


class _FileSource:
    """Prediction PNGs made elsewhere: ``DIR/<key>.png`` or ``DIR/<stem>.png``."""

    def __init__(self, spec: str) -> None:
        self.spec = spec
        self.folder = Path(spec[len(FILE_PREFIX) :]).expanduser()

    def predict(
        self, sample: Sample, image: np.ndarray, labels: np.ndarray, mapping: LabelMapping
    ) -> tuple[np.ndarray, float | None]:
        candidates = [self.folder / f"{sample.key}.png", self.folder / f"{sample.stem}.png"]
        path = next((c for c in candidates if c.is_file()), None)
        if path is None:
            raise DatasetError(
                f"No prediction for the image '{sample.key}' in {self.folder}; expected "
                f"{candidates[-1]}."
            )
        pred = read_label_png(path, what="prediction")
        if pred.shape != labels.shape:
            raise DatasetError(
                f"The prediction {path} is {pred.shape[1]}x{pred.shape[0]} but its image is "
                f"{labels.shape[1]}x{labels.shape[0]}; predictions must have the image's size."
            )
        n = len(mapping.queries)
        top = int(pred.max(initial=0))
        if top >= n:
            raise DatasetError(
                f"The prediction {path} holds the value {top}, but there are only {n} queries "
                f"(values 0..{n - 1} index --queries)."
            )
        return pred.astype(np.uint8, copy=False), None

    def close(self) -> None:
        """Nothing to release."""


class _RegistrySource:
    """A segmenter from the registry, built on first use in the process that runs it."""

    def __init__(self, spec: str) -> None:
        self.spec = spec
        self._segmenter = None

    def predict(
        self, sample: Sample, image: np.ndarray, labels: np.ndarray, mapping: LabelMapping
    ) -> tuple[np.ndarray, float | None]:
        from adverbnav.perception.segmenter import TruthAware, create, frame_scores

        if self._segmenter is None:
            self._segmenter = create(self.spec)
        segmenter = self._segmenter
        if isinstance(segmenter, TruthAware):
            segmenter.provide_truth(labels, mapping.class_names, mapping.groups)
        texts = [q.text for q in mapping.queries]
        start = time.perf_counter()
        scores = segmenter.segment(image, texts)
        ms = (time.perf_counter() - start) * 1e3
        scores = np.asarray(scores)
        if scores.ndim == 3 and scores.shape[1:] != labels.shape:
            scores = frame_scores(scores, *labels.shape)
        expected = (len(texts), *labels.shape)
        if scores.shape != expected:
            raise ModelError(
                f"The segmenter '{self.spec}' returned scores of shape {scores.shape} for "
                f"'{sample.key}'; expected {expected} (queries, height, width)."
            )
        return scores.argmax(axis=0).astype(np.uint8), ms

    def close(self) -> None:
        if self._segmenter is not None:
            self._segmenter.close()
            self._segmenter = None


class _Evaluator:
    """Scores chunks of samples for every pending segmenter; one per worker."""

    def __init__(self, mapping: LabelMapping, specs: tuple[str, ...]) -> None:
        self.mapping = mapping
        self.sources = {
            s: (_FileSource(s) if s.startswith(FILE_PREFIX) else _RegistrySource(s)) for s in specs
        }

    def evaluate(self, chunk: list[tuple[Sample, tuple[str, ...]]]) -> list[ImageResult]:
        results = []
        for sample, pending in chunk:
            image, labels = sample.load()
            truth = self.mapping.truth(labels, str(sample.mask_path or sample.key))
            for spec in pending:
                pred, ms = self.sources[spec].predict(sample, image, labels, self.mapping)
                results.append(ImageResult(spec, sample.key, target_counts(pred, truth), ms))
        return results

    def evaluate_safely(self, chunk: list[tuple[Sample, tuple[str, ...]]]) -> tuple:
        """``("ok", results)`` or ``("error", class name, message)``: errors cross processes
        as text, since not every error class can be rebuilt from its pickled arguments."""
        try:
            return ("ok", self.evaluate(chunk))
        except AdverbnavError as exc:
            return ("error", type(exc).__name__, str(exc))

    def close(self) -> None:
        for source in self.sources.values():
            source.close()


def _raise_remote(name: str, message: str) -> None:
    cls = getattr(errors, name, AdverbnavError)
    try:
        error = cls(message)
    except TypeError:
        error = AdverbnavError(message)
    raise error


_WORKER: _Evaluator | None = None


def _init_worker(mapping: LabelMapping, specs: tuple[str, ...]) -> None:
    global _WORKER
    _WORKER = _Evaluator(mapping, specs)


def _close_worker() -> None:
    global _WORKER
    if _WORKER is not None:
        _WORKER.close()
        _WORKER = None


def _run_chunk(chunk: list[tuple[Sample, tuple[str, ...]]]) -> tuple:
    if _WORKER is None:
        raise RuntimeError("worker used before its initializer ran")
    return _WORKER.evaluate_safely(chunk)


# ---------------------------------------------------------------------------------------------
# The results file: per-image counts, appended as they finish.

_COLUMNS = (
    "segmenter", "key", "dice", "iou", "coverage",
    "intersection", "predicted", "truth", "valid", "ms",
)  # fmt: skip


class ResultStore:
    """Per-image results in a CSV, with the run's fingerprint in a JSON file beside it.

    ``open`` reads what an earlier run with the same fingerprint left (dropping a line cut
    short by an interruption) and refuses a file from a different run; ``append`` adds rows
    as they finish; ``finish`` rewrites the file in data set order.
    """

    def __init__(self, path: Path, fingerprint: dict) -> None:
        self.path = path
        self.meta = path.with_name(path.name + ".run.json")
        self.fingerprint = fingerprint

    def open(self) -> dict[tuple[str, str], ImageResult]:
        """Read back the results of an earlier run with the same fingerprint (nothing is
        written until the first result comes in)."""
        if self.meta.is_file():
            try:
                previous = json.loads(self.meta.read_text(encoding="utf-8"))
            except ValueError:
                previous = None
            if previous != self.fingerprint:
                raise ConfigError(
                    f"{self.path} holds results of a different run (another dataset, query set "
                    "or class mapping); choose another output or delete it."
                )
        elif self.path.exists():
            raise ConfigError(
                f"{self.path} exists but was not written by eval-seg (no {self.meta.name}); "
                "choose another output or delete it."
            )
        return self._read() if self.path.exists() else {}

    def _create(self) -> None:
        if not self.meta.is_file():
            _write_atomic(self.meta, json.dumps(self.fingerprint, indent=1) + "\n")
        if not self.path.exists():
            _write_atomic(self.path, ",".join(_COLUMNS) + "\n")

    def _read(self) -> dict[tuple[str, str], ImageResult]:
        raw = self.path.read_bytes()
        if raw and not raw.endswith(b"\n"):
            raw = raw[: raw.rfind(b"\n") + 1]
            with self.path.open("r+b") as handle:
                handle.truncate(len(raw))
        rows = list(csv.reader(io.StringIO(raw.decode("utf-8"))))
        if not rows or tuple(rows[0]) != _COLUMNS:
            raise ConfigError(
                f"{self.path} does not start with the eval-seg columns; delete it to start over."
            )
        done: dict[tuple[str, str], ImageResult] = {}
        for number, row in enumerate(rows[1:], 2):
            try:
                record = dict(zip(_COLUMNS, row, strict=True))
                counts = TargetCounts(
                    int(record["intersection"]), int(record["predicted"]),
                    int(record["truth"]), int(record["valid"]),
                )  # fmt: skip
                ms = float(record["ms"]) if record["ms"] else None
            except ValueError as exc:
                raise ConfigError(
                    f"Line {number} of {self.path} cannot be read ({exc}); delete the file to "
                    "start over."
                ) from exc
            done[(record["segmenter"], record["key"])] = ImageResult(
                record["segmenter"], record["key"], counts, ms
            )
        return done

    def append(self, results: list[ImageResult]) -> None:
        """Add finished rows; each batch goes out in one write of whole lines."""
        if results:
            self._create()
            with self.path.open("a", encoding="utf-8", newline="") as handle:
                handle.write(_rows_text(results))
                handle.flush()

    def finish(self, results: Iterable[ImageResult]) -> None:
        """Rewrite the file, complete, in data set order."""
        self._create()
        _write_atomic(self.path, ",".join(_COLUMNS) + "\n" + _rows_text(list(results)))

    def discard(self) -> None:
        """Remove both files (used when they were only a resume point)."""
        for path in (self.path, self.meta):
            path.unlink(missing_ok=True)


def _rows_text(results: list[ImageResult]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    for r in results:
        c = r.counts
        writer.writerow([
            r.segmenter, r.key, f"{c.dice:.6f}", f"{c.iou:.6f}", f"{c.coverage:.6f}",
            c.intersection, c.predicted, c.truth, c.valid,
            "" if r.ms is None else f"{r.ms:.3f}",
        ])  # fmt: skip
    return buffer.getvalue()


def replace_atomically(path: Path, write: Callable[[Path], object]) -> None:
    """Let ``write(temp)`` make the file beside ``path``, then rename it into place, so a
    reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    temp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(temp)
        os.replace(temp, path)
    finally:
        temp.unlink(missing_ok=True)


def _write_atomic(path: Path, text: str) -> None:
    replace_atomically(path, lambda temp: temp.write_text(text, encoding="utf-8"))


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

        def sink(chunk: list, outcome: tuple) -> None:
            if outcome[0] == "error":
                _raise_remote(outcome[1], outcome[2])
            for result in outcome[1]:
                done[(result.segmenter, result.key)] = result
            if store is not None:
                store.append(outcome[1])
            bar.advance(task, len(chunk))

        parallel.run(
            _run_chunk, chunks, workers=settings.workers, executor=settings.executor,
            setup=_init_worker, setup_args=(mapping, specs), teardown=_close_worker,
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
