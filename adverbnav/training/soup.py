"""A weight soup: the element-wise mean of several ``train-seg`` exports of one network.

Fine-tunes that start from the same weights (``--init``) and differ only in their training
seed stay close enough together that the mean of their weights is a network of its own, and
one that no longer depends on which seed was drawn (a uniform "model soup"). The exports'
graphs must be the same but for their weights (nodes and constants alike): every float
initializer is averaged, and the rest, the metadata of the first export included, is kept. The
soup's metadata records the SHA-256 of each ingredient (``SOUP_KEY``), the command that made
each (``SOUP_COMMANDS_KEY``, so the soup can be made again from scratch) and its own command.
Batch norms are folded into the convolutions of an export, so the mean is taken over the
folded weights: for fine-tunes this near each other the difference is second order.
"""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from adverbnav.errors import ConfigError, ModelError
from adverbnav.eval.results import replace_atomically
from adverbnav.perception.lseg_mini import file_sha256, recorded_settings, text_cache_path
from adverbnav.training.quantize import load_float_export

__all__ = ["SOUP_COMMANDS_KEY", "SOUP_KEY", "average_exports"]

SOUP_KEY = "soup_sha256"
"""Metadata key of a soup: the SHA-256 of each export averaged, comma-separated."""

SOUP_COMMANDS_KEY = "soup_commands"
"""Metadata key of a soup: the command that made each export averaged, one per line."""

_SHAPE_KEYS = ("input_height", "input_width", "classes", "parameters")
"""Metadata every ingredient must share (the same network, trained on the same classes)."""


def average_exports(sources: Sequence[Path], out: Path, command: str = "") -> Path:
    """Write to ``out`` the export whose float weights are the mean of ``sources``' weights;
    the text cache of the first source is copied beside it. ``command`` is stored as how it
    was made. Returns ``out``."""
    import onnx
    from onnx import numpy_helper

    sources = [Path(s) for s in sources]
    out = Path(out)
    if len(sources) < 2:
        raise ConfigError("A soup needs at least two train-seg exports to average; give more.")
    if out.resolve() in {s.resolve() for s in sources}:
        raise ConfigError(f"The output '{out}' is one of the inputs; name another file.")
    models = [load_float_export(s) for s in sources]
    first, metas = models[0], [_meta(m) for m in models]
    for source, model, meta in zip(sources[1:], models[1:], metas[1:], strict=True):
        _check_same_network(sources[0], first, metas[0], source, model, meta)
    soup = onnx.ModelProto()
    soup.CopyFrom(first)
    for index, tensor in enumerate(soup.graph.initializer):
        arrays = [numpy_helper.to_array(m.graph.initializer[index]) for m in models]
        if not np.issubdtype(arrays[0].dtype, np.floating):
            continue
        mean = np.mean(np.stack([a.astype(np.float64) for a in arrays]), axis=0)
        tensor.CopyFrom(numpy_helper.from_array(mean.astype(arrays[0].dtype), tensor.name))
    meta = dict(metas[0])
    meta.update(
        {
            SOUP_KEY: ",".join(file_sha256(s) for s in sources),
            "soup_of": ",".join(s.name for s in sources),
            "soup_seeds": ",".join(_seed(m) for m in metas),
            SOUP_COMMANDS_KEY: "\n".join(m.get("command", "?") for m in metas),
            "command": command or meta.get("command", ""),
        }
    )
    del soup.metadata_props[:]
    for key, value in meta.items():
        entry = soup.metadata_props.add()
        entry.key, entry.value = key, value
    replace_atomically(out, lambda temp: onnx.save(soup, str(temp)))
    cache = text_cache_path(sources[0])
    if cache.is_file():
        replace_atomically(text_cache_path(out), lambda temp: shutil.copyfile(cache, temp))
    return out


def _meta(model) -> dict[str, str]:
    return {p.key: p.value for p in model.metadata_props}


def _seed(meta: dict[str, str]) -> str:
    """The training seed an export's settings record ('?' when they do not say)."""
    return str(recorded_settings(meta).get("seed", "?"))


def _check_same_network(path_a: Path, a, meta_a: dict, path_b: Path, b, meta_b: dict) -> None:
    """Raise unless ``b`` is the same network as ``a`` with other weights."""
    for key in _SHAPE_KEYS:
        if meta_a.get(key) != meta_b.get(key):
            raise ModelError(
                f"'{path_b}' differs from '{path_a}' in its {key} ({meta_b.get(key)!r} against "
                f"{meta_a.get(key)!r}): only exports of one network can be averaged."
            )
    shapes_a = [(t.name, tuple(t.dims), t.data_type) for t in a.graph.initializer]
    shapes_b = [(t.name, tuple(t.dims), t.data_type) for t in b.graph.initializer]
    graph_a = [n.SerializeToString() for n in a.graph.node]
    graph_b = [n.SerializeToString() for n in b.graph.node]
    if shapes_a != shapes_b or graph_a != graph_b:
        raise ModelError(
            f"'{path_b}' and '{path_a}' are not the same graph: only exports of one network "
            "(the same --width and --context) can be averaged."
        )
