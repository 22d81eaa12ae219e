"""The ``lseg-mini`` ONNX graph cut in two: the image encoder in ONNX Runtime, the text head here.

The exported graph ends in ``Einsum(unit pixel embeddings, unit projected text) x scale ->
Softmax``. The image side costs the same whatever is asked; the text side (a Linear(384->64),
a normalisation, the cosine and the softmax) is tiny but ONNX Runtime ran it for every frame
with every query set. Cut at the Einsum, the image encoder runs once per frame (and its output
serves every query set asked of the same frame, e.g. the look-alike check), the text is
projected once per query set, and the cosine and softmax are one small matrix product here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TextHead", "split"]


@dataclass(frozen=True)
class TextHead:
    """The graph's text side and scoring: ``probs(pixels, project(text))``."""

    weight: np.ndarray
    """Linear(384 -> D) weight [D, 384]."""
    bias: np.ndarray
    """Linear bias [D]."""
    scale: float
    """The learned logit scale (exp(log_scale), clipped as the graph clips it)."""
    text_eps: float
    """Least norm of a projected text vector (the graph's clip)."""

    def project(self, text: np.ndarray) -> np.ndarray:
        """Unit text embeddings [Q, D] of MiniLM features ``text`` [Q, 384]."""
        projected = np.asarray(text, np.float32) @ self.weight.T + self.bias
        norm = np.maximum(np.linalg.norm(projected, axis=1, keepdims=True), self.text_eps)
        return np.ascontiguousarray(projected / norm, dtype=np.float32)

    def probs(self, pixels: np.ndarray, text_unit: np.ndarray) -> np.ndarray:
        """Softmax over the queries of scale x cosine: [Q, h, w] from unit pixel embeddings
        ``pixels`` [D, h, w] and ``text_unit`` [Q, D]."""
        import cv2

        d, h, w = pixels.shape
        # OpenCV's single-threaded product: BLAS threads fighting over two busy cores took
        # ten times as long for this small [Q, D] x [D, h*w] product
        logits = cv2.gemm(text_unit, pixels.reshape(d, h * w), float(self.scale), None, 0.0)
        logits -= logits.max(axis=0, keepdims=True)
        np.exp(logits, out=logits)
        logits /= logits.sum(axis=0, keepdims=True)
        return logits.reshape(-1, h, w)


def split(model) -> tuple[bytes, str, TextHead] | None:
    """(image-only model bytes, its output name, the text head) of an exported ``lseg-mini``
    ONNX model; None when the graph does not end the way ``adverbnav train-seg`` exports it."""
    import onnx
    from onnx import numpy_helper

    nodes = list(model.graph.node)
    by_output = {out: n for n in nodes for out in n.output}
    inits = {i.name: numpy_helper.to_array(i) for i in model.graph.initializer}

    def constant(name: str) -> np.ndarray | None:
        if name in inits:
            return inits[name]
        node = by_output.get(name)
        if node is None or node.op_type != "Constant":
            return None
        return numpy_helper.to_array(node.attribute[0].t)

    einsum = [n for n in nodes if n.op_type == "Einsum"]
    gemm = [n for n in nodes if n.op_type == "Gemm"]
    exp = [n for n in nodes if n.op_type == "Exp"]
    if len(einsum) != 1 or len(gemm) != 1 or len(exp) != 1:
        return None
    pixels, text_side = einsum[0].input
    weight, bias = constant(gemm[0].input[1]), constant(gemm[0].input[2])
    log_scale = constant(exp[0].input[0])
    text_div = by_output.get(text_side)
    if weight is None or bias is None or log_scale is None or text_div is None:
        return None
    text_eps = _clip_min(text_div, by_output, constant)
    scale = float(np.exp(log_scale))
    for clip in (n for n in nodes if n.op_type == "Clip" and n.input[0] == exp[0].output[0]):
        low = constant(clip.input[1]) if len(clip.input) > 1 and clip.input[1] else None
        high = constant(clip.input[2]) if len(clip.input) > 2 and clip.input[2] else None
        scale = float(
            np.clip(scale, -np.inf if low is None else low, np.inf if high is None else high)
        )
    inferred = onnx.shape_inference.infer_shapes(model)
    image_model = onnx.utils.Extractor(inferred).extract_model(["image"], [pixels])
    for prop in model.metadata_props:
        entry = image_model.metadata_props.add()
        entry.key, entry.value = prop.key, prop.value
    head = TextHead(np.asarray(weight, np.float32), np.asarray(bias, np.float32), scale, text_eps)
    return image_model.SerializeToString(), pixels, head


def _clip_min(div, by_output, constant) -> float:
    """The least norm the graph allows a projected text vector (the Clip before the Div)."""
    for name in div.input[1:]:
        node = by_output.get(name)
        while node is not None and node.op_type in ("Expand",):
            node = by_output.get(node.input[0])
        if node is not None and node.op_type == "Clip" and len(node.input) > 1:
            value = constant(node.input[1])
            if value is not None:
                return float(value)
    return 1e-12
