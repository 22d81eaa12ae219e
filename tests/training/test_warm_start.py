"""``--init``: training starts from an exported lseg-mini file, where that file ended."""

from __future__ import annotations

import numpy as np
import onnxruntime as ort
import pytest
import torch

from adverbnav.errors import ConfigError
from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, file_sha256, weights_info
from adverbnav.perception.text_encoder import TextEncoder
from adverbnav.training import commands
from adverbnav.training.network import LSegNet
from adverbnav.training.sources import SimFrames
from adverbnav.training.train import TrainSettings, distill_loss, train
from adverbnav.training.warm_start import load_export


@pytest.fixture(scope="module")
def frames():
    return SimFrames(frames_per_world=8).frames(8, seed=515)


def _onnx_probs(path, image, text):
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    return session.run(None, {"image": image[None], "text": text})[0][0]


def _torch_probs(net, image, text, train_mode):
    net.train(train_mode)
    with torch.no_grad():
        logits = net(
            torch.from_numpy(image[None].copy()).permute(0, 3, 1, 2), torch.from_numpy(text)
        )
    return torch.softmax(logits, dim=1)[0].numpy()


def test_the_loaded_shipped_weights_give_the_shipped_output(frames):
    text = TextEncoder().encode(["asphalt road", "grass", "other"]).astype(np.float32)
    net = LSegNet()
    fresh = _torch_probs(net, frames.images[0], text, train_mode=False)
    load_export(net, DEFAULT_WEIGHTS, frames.images)
    want = _onnx_probs(DEFAULT_WEIGHTS, frames.images[1], text)
    assert np.abs(fresh - want).max() > 0.1
    assert np.abs(_torch_probs(net, frames.images[1], text, False) - want).max() < 1e-3
    # In training mode the norms use the batch's statistics, close to the measured ones.
    drift = np.abs(_torch_probs(net, frames.images[1], text, True) - want).mean()
    assert drift < 0.05


def test_a_network_of_another_shape_is_one_sentence(frames):
    with pytest.raises(ConfigError, match="--width and --context"):
        load_export(LSegNet(context=1), DEFAULT_WEIGHTS, frames.images)
    with pytest.raises(ConfigError, match="does not exist"):
        load_export(LSegNet(), DEFAULT_WEIGHTS.with_name("none.onnx"), frames.images)


def test_fine_tuning_from_the_shipped_weights_starts_at_their_loss(frames, tmp_path):
    quiet = lambda message: None  # noqa: E731
    base = dict(n_images=8, epochs=1, batch_size=4, max_steps=2, seed=3, int8=False)
    scratch = train(tmp_path / "a.onnx", TrainSettings(**base), frames=frames, log=quiet)
    tuned = train(
        tmp_path / "b.onnx",
        TrainSettings(**base, init="lseg-mini", lr=1e-4),
        frames=frames,
        log=quiet,
    )
    assert tuned.losses[0] < 0.5 * scratch.losses[0]
    made = weights_info(tuned.weights)
    assert made["init_sha256"] == file_sha256(DEFAULT_WEIGHTS)
    assert made["init_command"] == weights_info(DEFAULT_WEIGHTS)["command"]


def test_the_command_records_init_and_lr(tmp_path):
    import argparse

    parser = argparse.ArgumentParser(prog="adverbnav")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(
        ["train-seg", "--out", "w.onnx", "--init", "lseg-mini", "--lr", "0.0005"]
    )
    line = commands._command_line(args)
    assert line[-4:] == ["--init", "lseg-mini", "--lr", "0.0005"]
    assert TrainSettings().lr == commands.DEFAULT_LR
    bad = parser.parse_args(["train-seg", "--out", str(tmp_path / "w.onnx"), "--lr", "0"])
    with pytest.raises(ConfigError, match="--lr"):
        bad.func(bad)


def test_the_teacher_term_is_zero_on_its_own_scores_and_grows_away_from_them():
    taught = torch.randn(2, 3, 6, 8)
    taught[:, 2] = -1e4  # a query masked out of the label set carries no probability
    assert float(distill_loss(taught, taught)) == pytest.approx(0.0, abs=1e-6)
    near = float(distill_loss(taught + 0.1 * torch.randn_like(taught), taught))
    far = float(distill_loss(torch.randn(2, 3, 6, 8), taught))
    assert 0.0 < near < far


def test_a_fine_tune_held_to_its_start_stays_closer_to_it(frames, tmp_path):
    quiet = lambda message: None  # noqa: E731
    base = dict(n_images=8, epochs=1, batch_size=4, max_steps=4, seed=3, int8=False)
    base |= dict(init="lseg-mini", lr=2e-3)
    free = train(tmp_path / "free.onnx", TrainSettings(**base), frames=frames, log=quiet)
    held = train(
        tmp_path / "held.onnx",
        TrainSettings(**base, distill_from="lseg-mini", distill_weight=20.0),
        frames=frames,
        log=quiet,
    )
    text = TextEncoder().encode(["asphalt road", "grass", "parked car", "other"])
    text = text.astype(np.float32)
    start = _onnx_probs(DEFAULT_WEIGHTS, frames.images[5], text)
    moved = {
        name: np.abs(_onnx_probs(r.weights, frames.images[5], text) - start).mean()
        for name, r in (("free", free), ("held", held))
    }
    assert moved["held"] < moved["free"], moved
    assert weights_info(held.weights)["distill_sha256"] == file_sha256(DEFAULT_WEIGHTS)
    assert "distill_sha256" not in weights_info(free.weights)


def test_the_command_records_the_teacher_and_a_missing_one_is_one_sentence(tmp_path):
    import argparse

    parser = argparse.ArgumentParser(prog="adverbnav")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["train-seg", "--out", "w.onnx", "--distill-from", "lseg-mini"])
    assert commands._command_line(args)[-4:] == [
        "--distill-from", "lseg-mini", "--distill-weight", "1.0",
    ]  # fmt: skip
    out = str(tmp_path / "w.onnx")
    bad = parser.parse_args(["train-seg", "--out", out, "--distill-from", "none.onnx"])
    with pytest.raises(ConfigError, match="--distill-from weights 'none.onnx' do not exist"):
        bad.func(bad)
