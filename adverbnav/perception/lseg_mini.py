"""``lseg-mini``: our LSeg-style language-driven segmenter, run in ONNX Runtime.

LSeg (Li et al., ICLR 2022) embeds every pixel in the space of a frozen text encoder and
scores a pixel against each query by cosine similarity, so the label set is free text chosen
at run time. Ours keeps that design at robot scale: the frozen text encoder is
all-MiniLM-L6-v2 (:mod:`adverbnav.perception.text_encoder`), the image side is a small U-Net
giving 64-d unit pixel embeddings at 1/2 of a 160x120 internal input, and a learned
Linear(384->64) maps text into that space; logits = learned scale x cosine.

The trained network (image encoder, text projection and scale; built and trained in
:mod:`adverbnav.training`) is one ONNX file: inputs ``image`` (uint8 [1, 120, 160, 3]
RGB) and ``text`` (float32 [Q, 384] MiniLM embeddings), output ``probs`` (float32
[1, Q, 60, 80], softmax over Q). It runs cut in two (``lseg_head.py``): the image encoder in
ONNX Runtime once per frame, the text projection in numpy once per query set, and the cosine
and softmax in a small ONNX graph of their own per frame and query set. The scores come back
on the network's 80x60 output grid, which covers the frame (the Segmenter contract): every
consumer that needs pixels scales them, none pays for upsampling eight score planes.

Int8: beside an export ``NAME.onnx`` may lie ``NAME.int8.onnx`` (``adverbnav quantize-seg``,
written by ``train-seg`` too): the same graph with the image encoder's convolutions in int8,
about twice as fast on CPUs with VNNI. It records the SHA-256 of the float file it was made
from and runs in its place only while the two match; ``lseg-mini-float`` (or ``int8=False``)
runs the float file.
"""

from __future__ import annotations

import hashlib
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from adverbnav.errors import ConfigError, ModelError
from adverbnav.perception.segmenter import register

if TYPE_CHECKING:
    from adverbnav.perception.text_encoder import TextEncoder

__all__ = [
    "DEFAULT_WEIGHTS",
    "FLOAT_SHA256_KEY",
    "INPUT_HEIGHT",
    "INPUT_WIDTH",
    "LSegMini",
    "LSegMiniSettings",
    "file_sha256",
    "int8_path",
    "recorded_settings",
    "text_cache_path",
]

_log = logging.getLogger(__name__)

WEIGHTS_DIR = Path(__file__).resolve().parent / "weights"
DEFAULT_WEIGHTS = WEIGHTS_DIR / "lseg_mini.onnx"
"""The weights shipped in the package (made by ``adverbnav train-seg``; see the README)."""

INPUT_WIDTH = 160
"""Internal input width in pixels (frames are resized to this)."""
INPUT_HEIGHT = 120
"""Internal input height in pixels."""


FLOAT_SHA256_KEY = "float_sha256"
"""Metadata key of an int8 file: the SHA-256 of the float export it was made from."""


def text_cache_path(weights: Path) -> Path:
    """The phrase -> MiniLM embedding cache that lives beside a weights file (an int8 file
    shares its float export's)."""
    weights = Path(weights)
    return weights.with_name(weights.stem.removesuffix(".int8") + ".text.json")


def int8_path(weights: Path) -> Path:
    """Where the int8 file made from the float export ``weights`` lies (``NAME.int8.onnx``)."""
    weights = Path(weights)
    return weights.with_name(weights.stem + ".int8.onnx")


def file_sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass(frozen=True)
class LSegMiniSettings:
    """How ``lseg-mini`` runs."""

    weights: Path = DEFAULT_WEIGHTS
    """The ONNX file written by ``adverbnav train-seg``."""
    threads: int = 2
    """ONNX Runtime intra-op threads (CPU cores used per frame)."""
    spin: bool = False
    """Let ONNX Runtime's worker threads spin-wait for work instead of sleeping. Off: on cores
    shared with other work a spinning thread takes the CPU from everything else (on the busy
    2-core machine the whole closed-loop step took twice as long with it on)."""
    expand_synonyms: bool = True
    """Blend each query's embedding with the names it expands to in the shipped lexicon
    (:mod:`adverbnav.perception.synonyms`), to get past words MiniLM does not relate."""
    int8: bool = True
    """Run ``int8_path(weights)`` instead of ``weights`` when it was made from these very
    weights (its recorded SHA-256 matches); off, or with no such file, the float file runs.
    A ``weights`` file that is itself int8 runs as it is."""


class LSegMini:
    """Free-text queries -> per-pixel probabilities, with the shipped ONNX weights.

    ``segment(image HxWx3 uint8 RGB, queries) -> float32 [Q, 60, 80]`` summing to 1 over Q.
    A query set's text embeddings are computed once and kept.
    """

    name = "lseg-mini"

    def __init__(self, settings: LSegMiniSettings | None = None) -> None:
        self.settings = settings or LSegMiniSettings()
        weights = Path(self.settings.weights)
        if not weights.is_file():
            raise ModelError(
                f"The lseg-mini weights '{weights}' do not exist; train them with "
                "'adverbnav train-seg --out FILE' or pass an existing .onnx file."
            )
        try:
            import onnxruntime as ort
        except ModuleNotFoundError as exc:
            raise ModelError(
                "lseg-mini needs onnxruntime; install it with: pip install onnxruntime."
            ) from exc
        options = ort.SessionOptions()
        options.intra_op_num_threads = max(1, int(self.settings.threads))
        options.inter_op_num_threads = 1
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        options.log_severity_level = 3
        if not self.settings.spin:
            options.add_session_config_entry("session.intra_op.allow_spinning", "0")
        try:
            import onnx

            from adverbnav.perception.lseg_head import Scorer, split

            model = onnx.load(str(weights))
            weights, model = self._pick(weights, model)
            names = {i.name for i in model.graph.input}
            parts = split(model) if names == {"image", "text"} else None
            source = str(weights) if parts is None else parts[0]
            self._session = ort.InferenceSession(
                source, sess_options=options, providers=["CPUExecutionProvider"]
            )
            self._scorer = None if parts is None else Scorer(parts[2])
        except Exception as exc:  # onnx and onnxruntime raise their own untyped errors
            raise ModelError(
                f"The lseg-mini weights '{weights}' are not a readable ONNX model ({exc}); "
                "retrain them with 'adverbnav train-seg'."
            ) from exc
        if names != {"image", "text"}:
            raise ModelError(
                f"The ONNX file '{weights}' has inputs {sorted(names)}, not ['image', 'text']; "
                "it was not written by 'adverbnav train-seg'."
            )
        self._output, self._head = ("probs", None) if parts is None else parts[1:]
        self._frame: tuple[np.ndarray, np.ndarray] | None = None
        self._units: dict[tuple[str, ...], np.ndarray] = {}
        meta = _metadata(model)
        self.metadata: dict[str, str] = dict(meta)
        self.weights = weights
        """The file that runs (the int8 one when it was picked)."""
        self.precision = "int8" if FLOAT_SHA256_KEY in meta else "float"
        """``int8`` or ``float``: the image encoder's arithmetic."""
        self._input_hw = (
            int(meta.get("input_height", INPUT_HEIGHT)),
            int(meta.get("input_width", INPUT_WIDTH)),
        )
        from adverbnav.perception.text_encoder import TextEncoder, load_cache_file

        cache_file = text_cache_path(weights)
        cache = load_cache_file(cache_file) if cache_file.is_file() else {}
        self._encoder = TextEncoder(cache=cache)
        self._text: dict[tuple[str, ...], np.ndarray] = {}

    def _pick(self, weights: Path, model):
        """(file, model) to run: the int8 file beside ``weights`` when the settings ask for it
        and it was made from this very file, else ``weights`` itself."""
        import onnx

        if not self.settings.int8 or _metadata(model).get(FLOAT_SHA256_KEY):
            return weights, model
        candidate = int8_path(weights)
        if not candidate.is_file():
            return weights, model
        quantised = onnx.load(str(candidate))
        if _metadata(quantised).get(FLOAT_SHA256_KEY) != file_sha256(weights):
            _log.warning(
                "%s was not made from %s (they differ since); running the float model. "
                "Remake it with 'adverbnav quantize-seg %s %s'.",
                candidate, weights, weights, candidate,
            )  # fmt: skip
            return weights, model
        return candidate, quantised

    @property
    def text_encoder(self) -> TextEncoder:
        """The MiniLM encoder (with the weights' phrase cache) the queries are embedded with;
        others comparing phrases share it rather than load MiniLM again."""
        return self._encoder

    def text_features(self, queries: list[str]) -> np.ndarray:
        """MiniLM embeddings [Q, 384] fed to the network for ``queries`` (cached per set)."""
        key = tuple(queries)
        features = self._text.get(key)
        if features is not None:
            return features
        if not queries:
            raise ConfigError("The query list is empty; give at least one text query.")
        if any(not q.strip() for q in queries):
            raise ConfigError(f"The queries {queries!r} hold an empty one; remove it.")
        direct = self._encoder.encode(queries)
        if self.settings.expand_synonyms:
            from adverbnav.perception.synonyms import expansions

            rows = []
            for query, row in zip(queries, direct, strict=True):
                names = expansions(query)
                if names:
                    blended = row + self._encoder.encode(names).mean(axis=0)
                    row = blended / max(float(np.linalg.norm(blended)), 1e-9)
                rows.append(row)
            direct = np.stack(rows)
        features = np.ascontiguousarray(direct, dtype=np.float32)
        self._text[key] = features
        return features

    def segment(self, image: np.ndarray, queries: list[str]) -> np.ndarray:
        """Probabilities float32 [Q, 60, 80] of each query (sum 1 over Q) on the network's
        output grid, which covers the frame."""
        import cv2

        image = np.asarray(image)
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ConfigError(
                f"lseg-mini takes an HxWx3 uint8 RGB image, not {image.dtype} {image.shape}; "
                "convert the frame first."
            )
        text = self.text_features(list(queries))
        height, width = image.shape[:2]
        in_h, in_w = self._input_hw
        small = (
            image
            if (height, width) == (in_h, in_w)
            else cv2.resize(image, (in_w, in_h), interpolation=cv2.INTER_AREA)
        )
        if self._head is None:
            (probs,) = self._session.run(
                ["probs"], {"image": np.ascontiguousarray(small)[None], "text": text}
            )
            return np.ascontiguousarray(probs[0], dtype=np.float32)
        key = tuple(queries)
        unit = self._units.get(key)
        if unit is None:
            unit = self._units[key] = self._head.project(text)
        return self._scorer(self._pixels(small), unit)

    def _pixels(self, small: np.ndarray) -> np.ndarray:
        """Unit pixel embeddings [D, h, w] of an input-sized frame; the last frame's are kept,
        so a second query set on the same frame costs no second pass of the image encoder."""
        if self._frame is not None and np.array_equal(self._frame[0], small):
            return self._frame[1]
        frame = np.ascontiguousarray(small)
        (pixels,) = self._session.run([self._output], {"image": frame[None]})
        self._frame = (frame.copy(), np.ascontiguousarray(pixels[0], dtype=np.float32))
        return self._frame[1]

    def close(self) -> None:
        """Release the ONNX session."""
        self._session = None


def _metadata(model) -> dict[str, str]:
    """An ONNX model's metadata as a dict."""
    return {p.key: p.value for p in model.metadata_props}


def weights_info(weights: Path = DEFAULT_WEIGHTS) -> dict[str, str]:
    """The metadata stored in a weights file (training command, seed, classes...)."""
    import onnx

    model = onnx.load(str(weights), load_external_data=False)
    return _metadata(model)


def recorded_settings(meta: dict[str, str]) -> dict:
    """The training settings a weights file's metadata records (``settings``, as
    ``weights_info`` gives it); {} when there are none or they cannot be read."""
    import ast

    try:
        settings = ast.literal_eval(meta.get("settings", "{}"))
    except (ValueError, SyntaxError):
        return {}
    return settings if isinstance(settings, dict) else {}


def _factory(argument: str | None, int8: bool = True) -> LSegMini:
    weights = Path(os.path.expanduser(argument)) if argument else DEFAULT_WEIGHTS
    return LSegMini(LSegMiniSettings(weights=weights, int8=int8))


register("lseg-mini", _factory)
register("lseg-mini-float", lambda argument: _factory(argument, int8=False))
