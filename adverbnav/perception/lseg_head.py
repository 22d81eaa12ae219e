"""The ``lseg-mini`` ONNX graph cut in two: the image encoder, and the scoring of its pixels.

The exported graph ends in ``Einsum(unit pixel embeddings, unit projected text) x scale ->
Softmax``. The image side costs the same whatever is asked; the text side (a Linear(384->D)
and a normalisation) depends only on the query set. Cut before the pixel normalisation, the
image encoder runs once per frame (its output serves every query set asked of the same frame,
e.g. the look-alike check), the text is projected once per query set (numpy), and what is left
per frame and query set (normalise the pixels, the cosine, the scale and the softmax) is a
small ONNX graph of its own (:class:`Scorer`): one thread, no BLAS threads fighting over two
busy cores, a tenth of what OpenCV's plain matrix product took.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Scorer", "TextHead", "split"]


@dataclass(frozen=True)
class TextHead:
    """The graph's text side and scoring constants."""

    weight: np.ndarray
    """Linear(384 -> D) weight [D, 384]."""
    bias: np.ndarray
    """Linear bias [D]."""
    scale: float
    """The learned logit scale (exp(log_scale), clipped as the graph clips it)."""
    text_eps: float
    """Least norm of a projected text vector (the graph's clip)."""
    pixel_eps: float | None = None
    """Least norm of a pixel embedding (the graph's clip) when the image side ends before the
    normalisation; None when it hands over unit embeddings."""

    def project(self, text: np.ndarray) -> np.ndarray:
        """Unit text embeddings [Q, D] of MiniLM features ``text`` [Q, 384]."""
        projected = np.asarray(text, np.float32) @ self.weight.T + self.bias
        norm = np.maximum(np.linalg.norm(projected, axis=1, keepdims=True), self.text_eps)
        return np.ascontiguousarray(projected / norm, dtype=np.float32)


class Scorer:
    """``scorer(pixels [D, h, w], text_unit [Q, D]) -> probabilities [Q, h, w]``: softmax over
    the queries of scale x cosine, in ONNX Runtime on one thread."""

    def __init__(self, head: TextHead) -> None:
        import onnxruntime as ort

        options = ort.SessionOptions()
        options.intra_op_num_threads = 1
        options.inter_op_num_threads = 1
        options.log_severity_level = 3
        options.add_session_config_entry("session.intra_op.allow_spinning", "0")
        self._session = ort.InferenceSession(
            _scoring_graph(head).SerializeToString(),
            sess_options=options,
            providers=["CPUExecutionProvider"],
        )

    def __call__(self, pixels: np.ndarray, text_unit: np.ndarray) -> np.ndarray:
        d, h, w = pixels.shape
        feed = {"pixels": pixels.reshape(d, h * w), "text": text_unit}
        (probs,) = self._session.run(["probs"], feed)
        return probs.reshape(-1, h, w)


def _scoring_graph(head: TextHead):
    """ONNX model: pixels [D, N], text [Q, D] -> probs [Q, N]."""
    from onnx import TensorProto, helper

    def const(name: str, values, kind=TensorProto.FLOAT, dims=()):
        return helper.make_tensor(name, kind, list(dims), list(values))

    node = helper.make_node
    init = [const("axis0", [0], TensorProto.INT64, [1])]
    nodes = [node("MatMul", ["text", "pixels"], ["dot"])]
    if head.pixel_eps is None:
        init.append(const("scale", [head.scale]))
        nodes.append(node("Mul", ["dot", "scale"], ["logits"]))
    else:
        init += [const("eps", [head.pixel_eps]), const("scale", [head.scale])]
        nodes += [
            node("ReduceSumSquare", ["pixels", "axis0"], ["square"], keepdims=1),
            node("Sqrt", ["square"], ["norm"]),
            node("Max", ["norm", "eps"], ["clipped"]),
            node("Div", ["scale", "clipped"], ["gain"]),
            node("Mul", ["dot", "gain"], ["logits"]),
        ]
    nodes += [
        node("ReduceMax", ["logits", "axis0"], ["peak"], keepdims=1),
        node("Sub", ["logits", "peak"], ["shifted"]),
        node("Exp", ["shifted"], ["exp"]),
        node("ReduceSum", ["exp", "axis0"], ["total"], keepdims=1),
        node("Div", ["exp", "total"], ["probs"]),
    ]
    d = int(head.weight.shape[0])
    inputs = [
        helper.make_tensor_value_info("pixels", TensorProto.FLOAT, [d, "n"]),
        helper.make_tensor_value_info("text", TensorProto.FLOAT, ["q", d]),
    ]
    outputs = [helper.make_tensor_value_info("probs", TensorProto.FLOAT, ["q", "n"])]
    graph = helper.make_graph(nodes, "lseg_mini_scoring", inputs, outputs, init)
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 18)], ir_version=8)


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
    pixel_eps = None
    pixel_div = by_output.get(pixels)
    if pixel_div is not None and pixel_div.op_type == "Div" and _norm_axes(pixel_div, by_output):
        pixel_eps = _clip_min(pixel_div, by_output, constant, default=None)
        if pixel_eps is not None:
            pixels = pixel_div.input[0]  # the raw embeddings: the scorer normalises them
    inferred = onnx.shape_inference.infer_shapes(model)
    image_model = onnx.utils.Extractor(inferred).extract_model(["image"], [pixels])
    for prop in model.metadata_props:
        entry = image_model.metadata_props.add()
        entry.key, entry.value = prop.key, prop.value
    head = TextHead(
        np.asarray(weight, np.float32), np.asarray(bias, np.float32), scale, text_eps, pixel_eps
    )
    return image_model.SerializeToString(), pixels, head


def _clip_min(div, by_output, constant, default: float | None = 1e-12) -> float | None:
    """The least norm the graph allows before the ``div`` node (its divisor's Clip, through an
    Expand); ``default`` when the divisor is no such clipped ReduceL2."""
    for name in div.input[1:]:
        node = by_output.get(name)
        while node is not None and node.op_type in ("Expand",):
            node = by_output.get(node.input[0])
        if node is not None and node.op_type == "Clip" and len(node.input) > 1:
            norm = by_output.get(node.input[0])
            if norm is not None and norm.op_type == "ReduceL2" and norm.input[0] == div.input[0]:
                value = constant(node.input[1])
                if value is not None:
                    return float(value)
    return default


def _norm_axes(div, by_output) -> bool:
    """Whether the ``div`` node's divisor is a norm over the channel axis (1) alone."""
    from onnx import helper

    for name in div.input[1:]:
        node = by_output.get(name)
        while node is not None and node.op_type in ("Expand", "Clip"):
            node = by_output.get(node.input[0])
        if node is not None and node.op_type == "ReduceL2":
            axes = [helper.get_attribute_value(a) for a in node.attribute if a.name == "axes"]
            return bool(axes) and list(axes[0]) == [1]
    return False
