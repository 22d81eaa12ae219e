"""``soup-seg``: the mean of several exports' weights is one export that runs like any other."""

from __future__ import annotations

import numpy as np
import onnx
import pytest
import torch
from onnx import numpy_helper

from adverbnav.errors import ConfigError, ModelError
from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings, file_sha256, int8_path
from adverbnav.training.network import LSegNet, export_onnx
from adverbnav.training.soup import SOUP_COMMANDS_KEY, SOUP_KEY, average_exports
from tests.cli_runner import assert_one_line_error, run_cli

QUERIES = ["asphalt road", "grass", "other"]


def _export(folder, name: str, seed: int, context: int = 0):
    torch.manual_seed(seed)
    net = LSegNet(context=context).eval()
    settings = {"seed": seed, "width": 1.0, "context": context}
    meta = {"settings": str(settings), "note": name, "command": f"train {name}"}
    return export_onnx(net, folder / name, meta)


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("soup")
    return [_export(folder, f"s{seed}.onnx", seed) for seed in (1, 2, 3)]


def _weights(path) -> dict[str, np.ndarray]:
    return {t.name: numpy_helper.to_array(t) for t in onnx.load(str(path)).graph.initializer}


def test_the_soup_is_the_mean_of_every_weight_and_says_what_it_is_made_of(exports, tmp_path):
    out = average_exports(exports, tmp_path / "soup.onnx", "made here")
    soup, parts = _weights(out), [_weights(p) for p in exports]
    assert soup.keys() == parts[0].keys()
    moved = 0
    for name, value in soup.items():
        want = np.mean([p[name] for p in parts], axis=0)
        np.testing.assert_allclose(value, want, rtol=1e-6, atol=1e-7)
        moved += not np.allclose(value, parts[0][name])
    assert moved > 10  # the convolutions' weights are not the first export's
    meta = {p.key: p.value for p in onnx.load(str(out)).metadata_props}
    assert meta[SOUP_KEY].split(",") == [file_sha256(p) for p in exports]
    assert meta["soup_seeds"] == "1,2,3" and meta["command"] == "made here"
    assert meta["note"] == "s1.onnx"
    assert meta[SOUP_COMMANDS_KEY].splitlines() == [f"train {p.name}" for p in exports]


def test_a_soup_of_one_export_with_itself_segments_as_it_does(exports, tmp_path):
    out = average_exports([exports[0], exports[0]], tmp_path / "same.onnx")
    image = np.random.default_rng(4).integers(0, 256, (120, 160, 3), dtype=np.uint8)
    run = lambda w: LSegMini(LSegMiniSettings(weights=w, int8=False)).segment(image, QUERIES)  # noqa: E731
    np.testing.assert_allclose(run(out), run(exports[0]), atol=1e-5)
    assert (
        np.abs(run(average_exports(exports, tmp_path / "mix.onnx")) - run(exports[0])).max() > 1e-3
    )


def test_only_exports_of_one_network_mix(exports, tmp_path):
    other = _export(tmp_path, "context.onnx", 5, context=2)
    with pytest.raises(ModelError, match="not the same graph"):
        average_exports([exports[0], other], tmp_path / "bad.onnx")
    with pytest.raises(ConfigError, match="at least two"):
        average_exports(exports[:1], tmp_path / "one.onnx")
    with pytest.raises(ConfigError, match="one of the inputs"):
        average_exports(exports, exports[1])
    assert not (tmp_path / "bad.onnx").exists()


def test_the_command_writes_the_soup_and_its_int8_file(exports, tmp_path):
    out = tmp_path / "w.onnx"
    code, stdout, err = run_cli(["soup-seg", str(out), *map(str, exports), "--frames", "2"])
    assert code == 0, err
    assert "mean of 3 exports" in stdout and int8_path(out).is_file()
    seg = LSegMini(LSegMiniSettings(weights=out))
    assert seg.precision == "int8" and seg.weights == int8_path(out)
    meta = {p.key: p.value for p in onnx.load(str(out)).metadata_props}
    assert meta["command"].startswith(f"adverbnav soup-seg {out} ")


def test_bad_soup_inputs_are_one_sentence(exports, tmp_path):
    out = str(tmp_path / "w.onnx")
    assert_one_line_error(["soup-seg", out, str(exports[0])], "at least two")
    assert_one_line_error(["soup-seg", out, str(exports[0]), str(tmp_path / "no.onnx")], "no.onnx")
    assert_one_line_error(["soup-seg", str(tmp_path / "w.pt"), *map(str, exports)], ".onnx")
    int8 = run_cli(["quantize-seg", str(exports[0]), str(tmp_path / "q.onnx"), "--frames", "2"])
    assert int8[0] == 0
    assert_one_line_error(["soup-seg", out, str(exports[1]), str(tmp_path / "q.onnx")], "int8")
    assert not (tmp_path / "w.onnx").exists()
