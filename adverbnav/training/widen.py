"""A wider ``lseg-mini`` that starts as a trained narrower one: same function, more channels.

Each convolution block of the wider network takes its first channels from the narrow block
and fills the rest with copies of randomly chosen ones (weights, batch-norm scale, shift and
running statistics). A block that reads a widened tensor splits each old input channel's
weights among that channel and its copies, with random shares that sum to one, so its output
is the narrow block's output exactly (in eval mode) while the copies get different gradients
and grow apart. This is Net2Net's wider operator (Chen, Goodfellow and Shlens, 2016) for the
U-Net's skips and concatenations. It lets ``train-seg --init`` give a bigger network the
shipped weights' knowledge instead of starting from random weights.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from adverbnav.training.network import LSegNet

__all__ = ["widen"]


def _blocks(net: LSegNet) -> list[tuple[str, list[str]]]:
    """Every convolution of ``net`` (module path) with the blocks whose outputs it reads, in
    the order they are concatenated ("image" for the input)."""
    blocks: list[tuple[str, list[str]]] = []
    previous, stage_out = "image", {}
    for stage in ("enc1", "enc2", "enc3", "enc4"):
        for k in range(len(net.get_submodule(stage))):
            path = f"{stage}.{k}.0"
            blocks.append((path, [previous]))
            previous = path
        stage_out[stage] = previous
    blocks.append(("dec3.0", [stage_out["enc4"], stage_out["enc3"]]))
    blocks.append(("dec2.0", ["dec3.0", stage_out["enc2"]]))
    blocks.append(("dec1.0", ["dec2.0", stage_out["enc1"]]))
    blocks.append(("head", ["dec1.0"]))
    return blocks


def _conv_and_norm(net: LSegNet, path: str) -> tuple[nn.Conv2d, nn.BatchNorm2d | None]:
    if path == "head":
        return net.head, None
    parent, index = path.rsplit(".", 1)
    block = net.get_submodule(parent)
    return block[int(index)], block[int(index) + 1]


def widen(narrow: LSegNet, wide: LSegNet, seed: int = 0) -> None:
    """Load ``narrow``'s weights into ``wide`` (the same ``context``, at least as many channels
    in every block) so that ``wide`` computes what ``narrow`` does."""
    rng = np.random.default_rng(seed)
    # Block -> for each of its wide output channels, the narrow channel it copies (its first
    # entries are every narrow channel in order, so its maximum + 1 is the narrow count).
    chosen: dict[str, np.ndarray] = {"image": np.arange(3)}
    blocks = _blocks(narrow)
    if [p for p, _ in blocks] != [p for p, _ in _blocks(wide)]:
        raise ValueError("widen needs two networks with the same number of blocks")
    with torch.no_grad():
        for path, inputs in blocks:
            old_conv, old_norm = _conv_and_norm(narrow, path)
            new_conv, new_norm = _conv_and_norm(wide, path)
            n_old, n_new = old_conv.out_channels, new_conv.out_channels
            if n_new < n_old:
                raise ValueError(f"widen cannot narrow {path} ({n_old} -> {n_new} channels)")
            if path == "head":
                picks = np.arange(n_old)
            else:
                picks = np.concatenate([np.arange(n_old), rng.integers(0, n_old, n_new - n_old)])
            chosen[path] = picks
            columns, shares, offset = [], [], 0
            for source in inputs:
                source_picks = chosen[source]
                n_source = int(source_picks.max()) + 1
                raw = rng.uniform(0.5, 1.5, source_picks.size)
                totals = np.bincount(source_picks, weights=raw, minlength=n_source)
                columns.append(source_picks + offset)
                shares.append(raw / totals[source_picks])
                offset += n_source
            column = torch.from_numpy(np.concatenate(columns))
            share = torch.from_numpy(np.concatenate(shares)).float()
            weight = old_conv.weight[torch.from_numpy(picks)][:, column]
            new_conv.weight.copy_(weight * share.view(1, -1, 1, 1))
            if old_conv.bias is not None:
                new_conv.bias.copy_(old_conv.bias[torch.from_numpy(picks)])
            if old_norm is not None:
                index = torch.from_numpy(picks)
                for name in ("weight", "bias", "running_mean", "running_var"):
                    getattr(new_norm, name).copy_(getattr(old_norm, name)[index])
        wide.text_proj.load_state_dict(narrow.text_proj.state_dict())
        wide.log_scale.copy_(narrow.log_scale)
