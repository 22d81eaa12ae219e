"""Int8 lseg-mini: any train-seg export quantises, runs in the float file's place only while
made from it, stays close to the float model; the shipped pair; the quantize-seg command."""

from __future__ import annotations

import logging

import numpy as np
import pytest
import torch

from adverbnav.errors import ConfigError, ModelError
from adverbnav.perception.lseg_mini import (
    DEFAULT_WEIGHTS,
    FLOAT_SHA256_KEY,
    LSegMini,
    LSegMiniSettings,
    file_sha256,
    int8_path,
)
from adverbnav.perception.segmenter import create, frame_scores
from adverbnav.training.network import LSegNet, export_onnx
from adverbnav.training.quantize import pick_frames, quantize_seg
from adverbnav.training.sources import SimFrames
from tests.cli_runner import assert_one_line_error, run_cli

QUERIES = ["asphalt road", "grass", "sky", "other"]


@pytest.fixture(scope="module")
def frames():
    return SimFrames(frames_per_world=6).frames(12, seed=2468).images


@pytest.fixture(scope="module")
def export(tmp_path_factory, frames):
    """A random ``--width 1 --context 2`` network (the graph of the weights being trained),
    exported, and its int8 file."""
    torch.manual_seed(3)
    net = LSegNet(width=1.0, context=2).eval()
    path = export_onnx(net, tmp_path_factory.mktemp("w") / "net.onnx", {"note": "test"})
    return path, quantize_seg(path, int8_path(path), frames[:8], "test")


def test_the_int8_file_runs_in_the_float_files_place_and_keeps_its_metadata(export, frames):
    path, quantised = export
    assert quantised == path.with_name("net.int8.onnx") and quantised.is_file()
    assert quantised.stat().st_size < 0.5 * path.stat().st_size
    seg = LSegMini(LSegMiniSettings(weights=path, expand_synonyms=False))
    assert seg.precision == "int8" and seg.weights == quantised
    assert seg.metadata["note"] == "test" and seg.metadata[FLOAT_SHA256_KEY] == file_sha256(path)
    assert seg._head is not None  # cut like the float file: image encoder + scorer
    plain = create(f"lseg-mini-float:{path}")
    assert plain.precision == "float" and plain.weights == path
    named = LSegMini(LSegMiniSettings(weights=quantised))  # the int8 file named directly
    assert named.precision == "int8"
    for image in frames[8:]:
        got = seg.segment(image, QUERIES)
        assert got.shape == (4, 60, 80) and np.allclose(got.sum(0), 1.0, atol=1e-4)
        assert np.array_equal(got, named.segment(image, QUERIES))
        want = plain.segment(image, QUERIES)
        assert np.abs(got - want).max() < 0.02
        assert np.mean(got.argmax(0) == want.argmax(0)) > 0.97


def test_an_int8_file_made_from_other_weights_is_not_run(tmp_path, frames, caplog):
    torch.manual_seed(4)
    path = export_onnx(LSegNet().eval(), tmp_path / "seg.onnx")
    quantize_seg(path, int8_path(path), frames[:4])
    torch.manual_seed(5)
    export_onnx(LSegNet().eval(), path)  # new float weights, the int8 file left from the old
    with caplog.at_level(logging.WARNING):
        seg = LSegMini(LSegMiniSettings(weights=path))
    assert seg.precision == "float" and seg.weights == path
    assert "quantize-seg" in caplog.text
    assert LSegMini(LSegMiniSettings(weights=path, int8=False)).precision == "float"


def test_bad_quantisation_inputs(export, frames, tmp_path):
    path, quantised = export
    with pytest.raises(ModelError, match="already int8"):
        quantize_seg(quantised, tmp_path / "again.onnx", frames[:2])
    with pytest.raises(ConfigError, match="uint8 frames"):
        quantize_seg(path, tmp_path / "x.onnx", frames[:2, :60])
    with pytest.raises(ConfigError, match="is the input"):
        quantize_seg(path, path, frames[:2])
    with pytest.raises(ModelError, match="do not exist"):
        quantize_seg(tmp_path / "none.onnx", tmp_path / "x.onnx", frames[:2])
    assert not list(tmp_path.glob("*.tmp"))


def test_pick_frames_spreads_over_the_set():
    images = np.arange(10)[:, None, None, None] * np.ones((1, 120, 160, 3), np.uint8)
    assert pick_frames(images, 4)[:, 0, 0, 0].tolist() == [0, 3, 6, 9]
    assert len(pick_frames(images[:3], 64)) == 3


def test_quantize_seg_command(export, tmp_path):
    path, _ = export
    out = tmp_path / "cli.int8.onnx"
    code, stdout, _ = run_cli(["quantize-seg", str(path), str(out), "--frames", "2", "--seed", "3"])
    assert code == 0 and str(out) in stdout
    seg = LSegMini(LSegMiniSettings(weights=out))
    assert seg.precision == "int8"
    assert seg.metadata["quantize_command"].startswith(
        f"adverbnav quantize-seg {path} {out} --frames 2 --seed 3"
    )
    assert_one_line_error(["quantize-seg", str(tmp_path / "missing.onnx")], "missing.onnx")
    assert_one_line_error(["quantize-seg", str(path), str(tmp_path / "x.pt")], ".onnx")
    assert_one_line_error(["quantize-seg", str(path), "--frames", "0"], "--frames")


def test_the_shipped_int8_file_is_made_from_the_shipped_weights_and_agrees_with_them():
    """Fails when new float weights land without ``adverbnav quantize-seg
    adverbnav/perception/weights/lseg_mini.onnx`` run again (the file would not be used)."""
    from adverbnav.sim.dataset import generate_frames

    seg = create("lseg-mini")
    assert seg.weights == int8_path(DEFAULT_WEIGHTS), "remake the int8 file with quantize-seg"
    assert seg.precision == "int8"
    plain = create("lseg-mini-float")
    agree = []
    for frame in generate_frames(6, seed=97531, size=(320, 240)):
        a = frame_scores(seg.segment(frame.image, QUERIES), *frame.labels.shape).argmax(0)
        b = frame_scores(plain.segment(frame.image, QUERIES), *frame.labels.shape).argmax(0)
        agree.append(np.mean(a == b))
    assert np.mean(agree) > 0.98
