"""A wider network started from the shipped weights computes what they compute."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from adverbnav.errors import ConfigError
from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS
from adverbnav.perception.text_encoder import TextEncoder
from adverbnav.training.network import LSegNet
from adverbnav.training.sources import SimFrames
from adverbnav.training.train import TrainSettings, train
from adverbnav.training.warm_start import load_export, start_from
from adverbnav.training.widen import widen


@pytest.fixture(scope="module")
def frames():
    return SimFrames(frames_per_world=8).frames(8, seed=616)


def _logits(net, images, text):
    net.eval()
    with torch.no_grad():
        return net(torch.from_numpy(images.copy()).permute(0, 3, 1, 2), torch.from_numpy(text))


@pytest.mark.parametrize(("width", "context"), [(1.25, 0), (2.0, 1)])
def test_the_widened_network_gives_the_narrow_ones_output(width, context):
    torch.manual_seed(0)
    narrow = LSegNet(context=context)
    for module in narrow.modules():  # trained-looking norms, not the identity of a fresh one
        if isinstance(module, torch.nn.BatchNorm2d):
            module.running_mean.uniform_(-1.0, 1.0)
            module.running_var.uniform_(0.5, 2.0)
            module.weight.data.uniform_(0.5, 1.5)
            module.bias.data.uniform_(-0.5, 0.5)
    wide = LSegNet(width=width, context=context)
    widen(narrow, wide, seed=1)
    images = (np.random.default_rng(0).random((2, 120, 160, 3)) * 255).astype(np.uint8)
    text = np.random.default_rng(1).standard_normal((4, 384)).astype(np.float32)
    want = _logits(narrow, images, text)
    assert torch.abs(_logits(wide, images, text) - want).max() < 1e-4 * want.abs().max()
    assert sum(p.numel() for p in wide.parameters()) > 1.5 * sum(
        p.numel() for p in narrow.parameters()
    )
    copies = wide.enc1[0][0].weight[24:]  # the added channels are copies, their inputs split
    assert copies.abs().sum() > 0


def test_start_from_widens_the_shipped_weights(frames):
    text = TextEncoder().encode(["asphalt road", "grass", "other"]).astype(np.float32)
    shipped = LSegNet()
    load_export(shipped, DEFAULT_WEIGHTS, frames.images)
    wide = LSegNet(width=1.25)
    start_from(wide, DEFAULT_WEIGHTS, frames.images)
    want = torch.softmax(_logits(shipped, frames.images[:2], text), dim=1)
    got = torch.softmax(_logits(wide, frames.images[:2], text), dim=1)
    assert torch.abs(got - want).max() < 1e-3


def test_a_narrower_network_or_other_context_is_one_sentence(frames):
    for net in (LSegNet(width=0.75), LSegNet(context=1)):
        with pytest.raises(ConfigError, match="--context 0 and a --width of at least 1"):
            start_from(net, DEFAULT_WEIGHTS, frames.images)


def test_a_wider_fine_tune_starts_at_the_shipped_loss(frames, tmp_path):
    quiet = lambda message: None  # noqa: E731
    base = dict(n_images=8, epochs=1, batch_size=4, max_steps=2, seed=3, int8=False)
    scratch = train(
        tmp_path / "a.onnx", TrainSettings(**base, width=1.25), frames=frames, log=quiet
    )
    tuned = train(
        tmp_path / "b.onnx",
        TrainSettings(**base, width=1.25, init="lseg-mini", lr=1e-4),
        frames=frames,
        log=quiet,
    )
    assert tuned.losses[0] < 0.5 * scratch.losses[0]
