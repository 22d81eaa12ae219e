"""What a worker does: turn a chunk of samples into per-image counts for every pending segmenter.

A segmenter spec is a registered segmenter (built on first use in the process that runs it) or
``file:DIR`` (prediction PNGs made elsewhere). Errors cross processes as text in a
:class:`ChunkOutcome`, since not every error class can be rebuilt from its pickled arguments.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adverbnav import errors
from adverbnav.errors import AdverbnavError, DatasetError, ModelError
from adverbnav.eval.classmap import LabelMapping
from adverbnav.eval.datasets import Sample, read_label_png
from adverbnav.eval.metrics import target_counts
from adverbnav.eval.results import ImageResult

__all__ = [
    "FILE_PREFIX",
    "ChunkOutcome",
    "Evaluator",
    "close_worker",
    "init_worker",
    "raise_remote",
    "run_chunk",
]

FILE_PREFIX = "file:"
"""Segmenter spec prefix for precomputed prediction PNGs."""


@dataclass(frozen=True)
class ChunkOutcome:
    """A chunk's results, or the error that stopped it (its class name and message)."""

    results: list[ImageResult]
    error_class: str | None = None
    error_message: str = ""

    def raise_error(self) -> None:
        """Raise the error of a failed chunk again, as its own class where it can be rebuilt."""
        if self.error_class is not None:
            raise_remote(self.error_class, self.error_message)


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


class Evaluator:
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

    def evaluate_safely(self, chunk: list[tuple[Sample, tuple[str, ...]]]) -> ChunkOutcome:
        """The chunk's results, or the error that stopped it as text."""
        try:
            return ChunkOutcome(self.evaluate(chunk))
        except AdverbnavError as exc:
            return ChunkOutcome([], type(exc).__name__, str(exc))

    def close(self) -> None:
        for source in self.sources.values():
            source.close()


def raise_remote(name: str, message: str) -> None:
    """Raise the ``adverbnav.errors`` class ``name`` (or AdverbnavError) with ``message``."""
    cls = getattr(errors, name, AdverbnavError)
    try:
        error = cls(message)
    except TypeError:
        error = AdverbnavError(message)
    raise error


_WORKER: Evaluator | None = None


def init_worker(mapping: LabelMapping, specs: tuple[str, ...]) -> None:
    """Set up this process's evaluator (a worker's initializer)."""
    global _WORKER
    _WORKER = Evaluator(mapping, specs)


def close_worker() -> None:
    """Release this process's evaluator and its segmenters."""
    global _WORKER
    if _WORKER is not None:
        _WORKER.close()
        _WORKER = None


def run_chunk(chunk: list[tuple[Sample, tuple[str, ...]]]) -> ChunkOutcome:
    """Evaluate one chunk in the worker set up by :func:`init_worker`."""
    if _WORKER is None:
        raise RuntimeError("worker used before its initializer ran")
    return _WORKER.evaluate_safely(chunk)
