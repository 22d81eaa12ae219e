"""Start training from an exported ``lseg-mini`` file instead of random weights (``--init``).

The ONNX export folds each batch norm into the convolution before it, so the file holds one
weight and one bias per 3x3 convolution. Loading puts the folded weight back into the
convolution and turns its batch norm into the identity plus the folded bias: with running
statistics measured on real frames and the matching scale and shift, the norm gives the same
output in eval mode exactly and nearly the same in training mode, where it normalises by the
batch's statistics. The loaded network therefore starts where the exported one ended.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import nn

from adverbnav.errors import ConfigError
from adverbnav.training.network import LSegNet

__all__ = ["export_shape", "load_export", "start_from"]

_DIRECT = ("head.weight", "head.bias", "text_proj.weight", "text_proj.bias", "log_scale")
"""Parameters the export keeps under their own names (prefixed ``net.``)."""


def _folded_convs(model, arrays: dict[str, np.ndarray]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Module path of each folded 3x3 convolution -> (weight, bias), from the graph's node names
    (``/net/enc1/enc1.0/enc1.0.0/Conv`` is ``enc1.0.0``)."""
    convs = {}
    for node in model.graph.node:
        if node.op_type != "Conv" or node.input[1].startswith("net."):
            continue
        path = node.name.strip("/").split("/")[-2]
        convs[path] = (arrays[node.input[1]], arrays[node.input[2]])
    return convs


def _norm_after(net: LSegNet, conv_path: str) -> tuple[nn.Conv2d, nn.BatchNorm2d]:
    """The convolution at ``conv_path`` and the batch norm that follows it in its block."""
    parent_path, index = conv_path.rsplit(".", 1)
    block = net.get_submodule(parent_path)
    conv, norm = block[int(index)], block[int(index) + 1]
    if not isinstance(conv, nn.Conv2d) or not isinstance(norm, nn.BatchNorm2d):
        raise KeyError(conv_path)
    return conv, norm


def load_export(net: LSegNet, path: Path, images: np.ndarray) -> None:
    """Load the exported weights at ``path`` into ``net`` (same width and context), measuring
    the batch-norm statistics on ``images`` (uint8 [N, H, W, 3], the network's input size)."""
    import onnx
    from onnx import numpy_helper

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"--init {path} does not exist; give an lseg-mini .onnx file.")
    try:
        model = onnx.load(str(path))
    except Exception as error:
        raise ConfigError(f"--init {path} is not an ONNX file ({error}).") from None
    arrays = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    convs = _folded_convs(model, arrays)
    state = {}
    misfit = ConfigError(
        f"--init {path} does not fit this network; give the --width and --context it was "
        "trained with (its metadata 'settings' lists them)."
    )
    try:
        for name in _DIRECT:
            state[name] = torch.from_numpy(arrays[f"net.{name}"].copy())
        pairs = {p: _norm_after(net, p) for p in convs}
    except (KeyError, AttributeError, IndexError, TypeError):
        raise misfit from None
    expected = sum(isinstance(m, nn.BatchNorm2d) for m in net.modules())
    if len(pairs) != expected:
        raise misfit
    with torch.no_grad():
        for name, value in state.items():
            target = net.get_parameter(name)
            if target.shape != value.shape:
                raise misfit
            target.copy_(value)
        for conv_path, (weight, bias) in convs.items():
            conv, norm = pairs[conv_path]
            if tuple(conv.weight.shape) != weight.shape:
                raise misfit
            conv.weight.copy_(torch.from_numpy(weight.copy()))
            norm.running_mean.zero_()
            norm.running_var.fill_(1.0 - norm.eps)
            norm.weight.fill_(1.0)
            norm.bias.copy_(torch.from_numpy(bias.copy()))
    _measure_norms(net, [norm for _, norm in pairs.values()], images)


def _measure_norms(net: LSegNet, norms: list[nn.BatchNorm2d], images: np.ndarray) -> None:
    """Give every norm running statistics (mean m, variance v) of its input on ``images`` and
    scale sqrt(v + eps), shift m + folded bias: the identity plus the bias in eval mode."""
    sums = {id(n): [0.0, 0.0, 0] for n in norms}

    def record(module, inputs, _output):
        x = inputs[0].double()
        entry = sums[id(module)]
        entry[0] = entry[0] + x.sum(dim=(0, 2, 3))
        entry[1] = entry[1] + (x * x).sum(dim=(0, 2, 3))
        entry[2] += x.numel() // x.shape[1]

    hooks = [n.register_forward_hook(record) for n in norms]
    was_training = net.training
    net.eval()
    try:
        with torch.no_grad():
            batch = torch.from_numpy(np.ascontiguousarray(images)).permute(0, 3, 1, 2)
            for start in range(0, len(batch), 16):
                net.pixel_embeddings(batch[start : start + 16].float())
    finally:
        for hook in hooks:
            hook.remove()
        net.train(was_training)
    with torch.no_grad():
        for norm in norms:
            total, squares, count = sums[id(norm)]
            mean = total / count
            var = (squares / count - mean * mean).clamp(min=0.0)
            norm.running_mean.copy_(mean.float())
            norm.running_var.copy_(var.float())
            norm.bias.add_(mean.float())
            norm.weight.copy_((var + norm.eps).sqrt().float())


def export_shape(path: Path) -> tuple[float, int]:
    """The ``--width`` and ``--context`` an exported file was trained with (its metadata)."""
    from adverbnav.perception.lseg_mini import recorded_settings, weights_info

    settings = recorded_settings(weights_info(Path(path)))
    return float(settings.get("width", 1.0)), int(settings.get("context", 0))


def start_from(net: LSegNet, path: Path, images: np.ndarray, seed: int = 0) -> None:
    """``load_export``, and when ``net`` is wider than the export, load it into a network of
    the export's width first and widen that (``training.widen``) into ``net``."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"--init {path} does not exist; give an lseg-mini .onnx file.")
    width, context = export_shape(path)
    if (width, context) == (net.width, net.context):
        load_export(net, path, images)
        return
    if context != net.context or width > net.width:
        raise ConfigError(
            f"--init {path} was trained with --width {width:g} --context {context}; give "
            f"--context {context} and a --width of at least {width:g}."
        )
    from adverbnav.training.widen import widen

    narrow = LSegNet(net.head.out_channels, width=width, context=context)
    load_export(narrow, path, images)
    widen(narrow, net, seed)
