"""lseg-mini in ONNX Runtime: agreement with the torch network, the protocol, bad inputs."""

from __future__ import annotations

import numpy as np
import onnx
import pytest
import torch

from adverbnav.errors import ConfigError, ModelError
from adverbnav.perception.lseg_head import split
from adverbnav.perception.lseg_mini import (
    DEFAULT_WEIGHTS,
    INPUT_HEIGHT,
    INPUT_WIDTH,
    LSegMini,
    LSegMiniSettings,
)
from adverbnav.perception.segmenter import Segmenter, create, frame_scores
from adverbnav.training.network import LSegNet, export_onnx


@pytest.fixture(scope="module")
def random_net(tmp_path_factory):
    torch.manual_seed(0)
    net = LSegNet().eval()
    with torch.no_grad():  # make BN statistics non-trivial so folding them is exercised
        for module in net.modules():
            if isinstance(module, torch.nn.BatchNorm2d):
                module.running_mean.uniform_(-0.2, 0.2)
                module.running_var.uniform_(0.5, 1.5)
    path = export_onnx(net, tmp_path_factory.mktemp("w") / "net.onnx", {"note": "test"})
    return net, path


def _image(h=INPUT_HEIGHT, w=INPUT_WIDTH, seed=0):
    return np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)


def test_onnx_matches_the_torch_network(random_net):
    net, path = random_net
    seg = LSegMini(LSegMiniSettings(weights=path, expand_synonyms=False))
    queries = ["asphalt road", "grass", "other"]
    image = _image()
    text = seg.text_features(queries)
    with torch.no_grad():
        logits = net(torch.from_numpy(image).permute(2, 0, 1)[None], torch.from_numpy(text))
        want = torch.softmax(logits, 1)[0].numpy()
    got = seg.segment(image, queries)  # on the network's output grid, half the input's size
    assert got.shape == (3, INPUT_HEIGHT // 2, INPUT_WIDTH // 2) and got.dtype == np.float32
    assert np.abs(got - want).max() < 2e-3
    again = seg.segment(image, ["grass", "other"])  # the same frame: the encoder is not rerun
    assert np.abs(again - want[[1, 2]] / want[[1, 2]].sum(0)).max() < 2e-3
    assert seg.metadata["note"] == "test"


def test_a_wider_network_with_context_blocks_runs_cut_and_matches_torch(tmp_path):
    """Any ``train-seg`` export (here ``--width 1.5 --context 2``) is cut before the pixel
    normalisation and scored by the small graph, with the probabilities of the whole graph."""
    torch.manual_seed(1)
    net = LSegNet(width=1.5, context=2).eval()
    path = export_onnx(net, tmp_path / "wide.onnx")
    _, output, head = split(onnx.load(str(path)))
    assert head.pixel_eps is not None and output != "probs"  # cut before the normalisation
    seg = LSegMini(LSegMiniSettings(weights=path, expand_synonyms=False))
    queries = ["gravel road", "tall grass", "sky", "other"]
    image = _image(seed=3)
    with torch.no_grad():
        text = torch.from_numpy(seg.text_features(queries))
        logits = net(torch.from_numpy(image).permute(2, 0, 1)[None], text)
        want = torch.softmax(logits, 1)[0].numpy()
    got = seg.segment(image, queries)
    assert got.shape == want.shape
    assert np.abs(got - want).max() < 2e-3


def test_segment_follows_the_protocol_at_any_frame_size(random_net):
    _, path = random_net
    seg = create(f"lseg-mini:{path}")
    assert isinstance(seg, Segmenter)
    for h, w in ((240, 320), (97, 131)):
        scores = seg.segment(_image(h, w, seed=h), ["road", "other"])
        assert scores.shape == (2, 60, 80) and scores.dtype == np.float32  # covers the frame
        assert np.allclose(scores.sum(0), 1.0, atol=1e-4)
        assert (scores >= 0).all()
    single = seg.segment(_image(), ["road"])
    assert np.allclose(single, 1.0)
    assert seg.text_features(["road", "other"]) is seg.text_features(["road", "other"])


def test_synonym_expansion_changes_only_lexicon_queries(random_net):
    _, path = random_net
    plain = LSegMini(LSegMiniSettings(weights=path, expand_synonyms=False))
    expanded = LSegMini(LSegMiniSettings(weights=path, expand_synonyms=True))
    q = ["blacktop", "grass"]
    a, b = plain.text_features(q), expanded.text_features(q)
    assert np.allclose(a[1], b[1])
    asphalt = plain.text_features(["asphalt"])[0]
    assert b[0] @ asphalt > a[0] @ asphalt + 0.1
    assert np.linalg.norm(b[0]) == pytest.approx(1.0, abs=1e-5)


def test_bad_inputs_give_clear_errors(random_net, tmp_path):
    _, path = random_net
    seg = LSegMini(LSegMiniSettings(weights=path))
    with pytest.raises(ConfigError, match="uint8"):
        seg.segment(np.zeros((10, 10, 3), np.float32), ["road"])
    with pytest.raises(ConfigError, match="empty"):
        seg.segment(_image(), [])
    with pytest.raises(ConfigError, match="empty"):
        seg.segment(_image(), ["road", "  "])
    with pytest.raises(ModelError, match="train-seg"):
        LSegMini(LSegMiniSettings(weights=tmp_path / "missing.onnx"))
    junk = tmp_path / "junk.onnx"
    junk.write_bytes(b"not an onnx model")
    with pytest.raises(ModelError, match="junk.onnx"):
        LSegMini(LSegMiniSettings(weights=junk))


def test_shipped_weights_segment_a_simulated_road_scene():
    assert DEFAULT_WEIGHTS.is_file()  # they ship in the package
    from adverbnav.sim.classes import GROUPS, class_id
    from adverbnav.sim.dataset import generate_frames

    seg = create("lseg-mini")
    road_ids = [class_id(n) for n in GROUPS["road"]]
    dice = []
    for frame in generate_frames(6, seed=987654, size=(320, 240)):
        truth = np.isin(frame.labels, road_ids)
        if truth.mean() < 0.2:
            continue
        scores = frame_scores(seg.segment(frame.image, ["road", "other"]), *truth.shape)
        pred = scores.argmax(0) == 0
        dice.append(2 * (pred & truth).sum() / (pred.sum() + truth.sum()))
    assert dice and np.mean(dice) > 0.85


def test_shipped_weights_are_small_and_know_every_listed_phrase_without_minilm():
    from adverbnav.perception import synonyms
    from adverbnav.perception.lseg_mini import text_cache_path

    total = DEFAULT_WEIGHTS.stat().st_size + text_cache_path(DEFAULT_WEIGHTS).stat().st_size
    assert total <= 20 * 2**20
    seg = LSegMini()
    assert seg.metadata["command"].startswith(("adverbnav train-seg", "adverbnav soup-seg"))
    phrases = [
        n
        for table in (synonyms.TRAIN_NAMES, synonyms.HELD_OUT_NAMES)
        for names in table.values()
        for n in names
    ]
    seg.text_features([*phrases, *synonyms.OTHER_NAMES])
    assert not seg._encoder.loaded


def test_the_perception_page_names_the_commands_that_made_the_shipped_weights():
    """The shipped file's own command, and for a soup each ingredient's training command."""
    from pathlib import Path

    from adverbnav.perception.lseg_mini import weights_info
    from adverbnav.training.soup import SOUP_COMMANDS_KEY

    meta = weights_info()
    commands = [meta["command"], *meta.get(SOUP_COMMANDS_KEY, "").splitlines()]
    page = (Path(__file__).resolve().parents[2] / "docs" / "perception.md").read_text("utf-8")
    assert commands[0].startswith(("adverbnav train-seg ", "adverbnav soup-seg "))
    assert all(c.startswith("adverbnav train-seg ") for c in commands[1:])
    assert [c for c in commands if f"`{c}`" not in page] == []
