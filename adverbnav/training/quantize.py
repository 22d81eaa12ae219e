"""Int8 ``lseg-mini``: static quantisation of an ``adverbnav train-seg`` export.

ONNX Runtime's static quantiser (QDQ format) gives the image encoder's convolutions int8
weights, one scale per output channel, and uint8 activations whose ranges are calibrated
(min/max) on frames the network sees: the training frames when ``train-seg`` writes the file,
simulator frames for ``adverbnav quantize-seg``. ONNX Runtime runs each
DequantizeLinear -> Conv -> QuantizeLinear as one int8 convolution (VNNI / AMX where the CPU
has them). The first convolution (three input channels: little to gain) and the last (the
pixel-embedding head, whose output is compared by cosine) stay float, and so do the text side
and the scoring, so the file keeps the export's interface (image, text -> probs) and
``lseg-mini`` cuts it as it cuts the float file.

The file records the SHA-256 of the float export it was made from (``FLOAT_SHA256_KEY``);
``lseg-mini`` runs it in the float file's place only while they match.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from adverbnav.errors import ConfigError, ModelError
from adverbnav.eval.results import replace_atomically
from adverbnav.perception.lseg_mini import FLOAT_SHA256_KEY, INPUT_HEIGHT, INPUT_WIDTH, file_sha256

__all__ = [
    "CALIBRATION_FRAMES",
    "calibration_images",
    "load_float_export",
    "pick_frames",
    "quantize_seg",
]

CALIBRATION_FRAMES = 64
"""Frames the activation ranges are calibrated on by default."""

_TEXT_ROWS = 2
"""Query rows fed while calibrating (the text side is not quantised; any values do)."""


def calibration_images(n: int = CALIBRATION_FRAMES, seed: int = 7) -> np.ndarray:
    """uint8 [n, 120, 160, 3] frames of random simulator worlds (8 per world) at the input size."""
    from adverbnav.training.sources import SimFrames

    return SimFrames(frames_per_world=8).frames(n, seed).images


def pick_frames(images: np.ndarray, n: int = CALIBRATION_FRAMES) -> np.ndarray:
    """``n`` frames spread evenly over ``images`` (all of them when there are fewer)."""
    index = np.unique(np.linspace(0, len(images) - 1, min(n, len(images))).round().astype(int))
    return np.ascontiguousarray(images[index])


def load_float_export(path: Path):
    """The ONNX model of a float ``train-seg`` export, or one sentence saying why ``path`` is
    none (missing, unreadable, another model, an int8 file)."""
    import onnx

    path = Path(path)
    if not path.is_file():
        raise ModelError(f"The float weights '{path}' do not exist; give a train-seg export.")
    try:
        model = onnx.load(str(path))
    except Exception as exc:  # onnx raises its own untyped errors
        raise ModelError(f"'{path}' is not a readable ONNX model ({exc}).") from exc
    if {i.name for i in model.graph.input} != {"image", "text"}:
        raise ModelError(f"'{path}' has no inputs image and text: it is no train-seg export.")
    if any(p.key == FLOAT_SHA256_KEY for p in model.metadata_props):
        raise ModelError(f"'{path}' is already int8; give the float export it was made from.")
    return model


def quantize_seg(source: Path, out: Path, images: np.ndarray, command: str = "") -> Path:
    """Write the int8 version of the float export ``source`` to ``out``, its activations
    calibrated on ``images`` (uint8 [N, 120, 160, 3]); ``command`` is stored as how it was made."""
    import onnx

    source, out = Path(source), Path(out)
    images = np.asarray(images)
    if images.ndim != 4 or images.shape[1:] != (INPUT_HEIGHT, INPUT_WIDTH, 3) or not len(images):
        raise ConfigError(
            f"Calibration needs uint8 frames [N, {INPUT_HEIGHT}, {INPUT_WIDTH}, 3], got "
            f"{images.dtype} {images.shape}; give at least one frame."
        )
    if out.resolve() == source.resolve():
        raise ConfigError(
            f"The output '{out}' is the input; name another file, e.g. NAME.int8.onnx."
        )
    model = load_float_export(source)
    meta = {p.key: p.value for p in model.metadata_props}
    convs = [n.name for n in model.graph.node if n.op_type == "Conv"]
    if len(convs) < 3:
        raise ModelError(f"'{source}' has {len(convs)} convolutions: it is no lseg-mini encoder.")
    meta.update(
        {
            FLOAT_SHA256_KEY: file_sha256(source),
            "float_file": source.name,
            "quantized": "int8 weights per channel, uint8 activations (ONNX Runtime static QDQ)",
            "calibration": f"{len(images)} frames, min/max",
            "quantize_command": command,
        }
    )

    def write(temp: Path) -> None:
        _quantize(source, temp, images, exclude=[convs[0], convs[-1]])
        quantised = onnx.load(str(temp))
        del quantised.metadata_props[:]
        for key, value in meta.items():
            entry = quantised.metadata_props.add()
            entry.key, entry.value = key, value
        onnx.save(quantised, str(temp))

    replace_atomically(out, write)
    return out


def _quantize(source: Path, out: Path, images: np.ndarray, exclude: list[str]) -> None:
    from onnxruntime.quantization import (
        CalibrationDataReader,
        CalibrationMethod,
        QuantFormat,
        QuantType,
        quantize_static,
    )

    class Frames(CalibrationDataReader):
        def __init__(self) -> None:
            self._feeds: Iterator[dict[str, np.ndarray]] = iter(
                {"image": frame[None], "text": np.zeros((_TEXT_ROWS, 384), np.float32)}
                for frame in np.ascontiguousarray(images, dtype=np.uint8)
            )

        def get_next(self) -> dict[str, np.ndarray] | None:
            return next(self._feeds, None)

    with _quiet():
        quantize_static(
            str(source),
            str(out),
            Frames(),
            quant_format=QuantFormat.QDQ,
            op_types_to_quantize=["Conv"],
            nodes_to_exclude=exclude,
            per_channel=True,
            activation_type=QuantType.QUInt8,
            weight_type=QuantType.QInt8,
            calibrate_method=CalibrationMethod.MinMax,
        )


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Hold back the quantiser's advice on the root logger (pre-processing: our graph is
    already folded)."""
    previous = logging.root.manager.disable
    logging.disable(logging.WARNING)
    try:
        yield
    finally:
        logging.disable(previous)
