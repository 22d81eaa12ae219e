"""Training: label sets, a few real steps on simulator frames, reproducibility, the CLI."""

from __future__ import annotations

import argparse

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.perception import synonyms
from adverbnav.perception.lseg_mini import LSegMini, LSegMiniSettings, text_cache_path
from adverbnav.training import commands
from adverbnav.training.labels import LabelSetSampler
from adverbnav.training.sources import SimFrames, open_source
from adverbnav.training.train import TrainSettings, label_set_loss, train


def _run(argv: list[str]) -> int:
    """Run a training subcommand the way adverbnav's CLI does."""
    parser = argparse.ArgumentParser(prog="adverbnav")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


@pytest.fixture(scope="module")
def frames():
    return SimFrames(frames_per_world=12).frames(12, seed=4242)


def test_rendered_frames_have_the_network_input_size(frames):
    assert frames.images.shape == (12, 120, 160, 3) and frames.images.dtype == np.uint8
    assert frames.labels.shape == (12, 120, 160)
    assert "road" in frames.groups and frames.class_names[0] == "sky"


def test_label_sets_name_shown_classes_with_training_synonyms_only(frames):
    sampler = LabelSetSampler(frames.class_names, frames.groups, seed=0)
    held = {n for names in synonyms.HELD_OUT_NAMES.values() for n in names}
    vocabulary = set(sampler.names)
    pairs = 0
    for _ in range(20):
        for labels in frames.labels:
            queries, target = sampler.sample(labels)
            assert len(set(queries)) == len(queries)
            assert set(queries) <= vocabulary and not set(queries) & held
            assert target.shape == labels.shape
            assert target.min() >= -1 and target.max() < len(queries)
            assert (target >= 0).mean() > 0.95  # only specks below the size floor are unscored
            pairs += len(queries) == 2 and queries[1] in synonyms.OTHER_NAMES
    assert pairs > 0


def test_terrain_negatives_name_every_terrain_material_out_of_view(frames):
    from adverbnav.sim.classes import TERRAIN_MATERIALS

    names_of = {m: set(synonyms.training_names(m)) for m in TERRAIN_MATERIALS}
    always = LabelSetSampler(
        frames.class_names, frames.groups, seed=0, negatives=[(TERRAIN_MATERIALS, 1.0)]
    )
    plain = LabelSetSampler(frames.class_names, frames.groups, seed=0)
    id_of = {name: i for i, name in frames.class_names.items()}
    counts = {"always": 0, "plain": 0}
    for labels in frames.labels:
        shown = {frames.class_names[int(i)] for i in np.unique(labels)}
        out_of_view = [m for m in TERRAIN_MATERIALS if m not in shown]
        for key, sampler in (("always", always), ("plain", plain)):
            queries, target = sampler.sample(labels)
            named = [m for m in out_of_view if names_of[m] & set(queries)]
            counts[key] += len(named)
            if key == "always":
                assert len(named) == len(out_of_view)
                for m in out_of_view:  # a negative never claims a pixel
                    q = queries.index(next(iter(names_of[m] & set(queries))))
                    assert not (target == q).any() and not (labels == id_of[m]).any()
    assert counts["always"] > 3 * counts["plain"]


def test_a_few_training_steps_reduce_nothing_to_nan_and_are_reproducible(frames, tmp_path):
    settings = TrainSettings(n_images=12, epochs=1, batch_size=4, max_steps=3, seed=5)
    quiet = lambda message: None  # noqa: E731
    first = train(tmp_path / "a.onnx", settings, frames=frames, log=quiet)
    second = train(tmp_path / "b.onnx", settings, frames=frames, log=quiet)
    assert first.steps == 3 and np.all(np.isfinite(first.losses))
    assert first.losses == second.losses
    assert 700_000 < first.parameters < 1_000_000
    seg = LSegMini(LSegMiniSettings(weights=first.weights))
    scores = seg.segment(frames.images[0], ["sandy road", "other"])
    assert scores.shape == (2, 60, 80)
    assert "adverbnav.training" not in seg.metadata.get("command", "")


def test_train_seg_command_writes_weights_and_text_cache(tmp_path, capsys):
    out = tmp_path / "w" / "seg.onnx"
    code = _run(
        [
            "train-seg",
            "--out",
            str(out),
            "--n-images",
            "4",
            "--epochs",
            "1",
            "--batch-size",
            "2",
            "--max-steps",
            "2",
            "--seed",
            "1",
        ]
    )
    assert code == 0
    assert out.is_file() and text_cache_path(out).is_file()
    assert str(out) in capsys.readouterr().out
    assert not list(out.parent.glob("*.tmp"))
    seg = LSegMini(LSegMiniSettings(weights=out))
    assert seg.metadata["steps"] == "2"
    assert seg.metadata["command"] == (
        f"adverbnav train-seg --out {out} --n-images 4 --epochs 1 --seed 1 "
        "--batch-size 2 --max-steps 2"
    )


def test_bad_training_arguments(tmp_path):
    with pytest.raises(ConfigError, match="--terrain-negatives"):
        _run(["train-seg", "--out", str(tmp_path / "w.onnx"), "--terrain-negatives", "1.5"])
    with pytest.raises(ConfigError, match=".onnx"):
        _run(["train-seg", "--out", str(tmp_path / "x.pt")])
    with pytest.raises(ConfigError, match="max-steps"):
        _run(["train-seg", "--out", str(tmp_path / "x.onnx"), "--max-steps", "0"])
    with pytest.raises(ConfigError):
        train(tmp_path / "x.onnx", TrainSettings(n_images=0))


def test_balanced_loss_weighs_a_small_class_up_and_off_is_plain_cross_entropy():
    import torch
    from torch.nn import functional as F

    target = torch.zeros(1, 10, 10, dtype=torch.long)
    target[0, :2, :2] = 1  # a 4-pixel landmark among 96 road pixels
    target[0, 9, 9] = -100  # not scored
    logits = torch.zeros(1, 2, 10, 10)
    logits[0, 0] = 3.0  # confident road everywhere: right on the road, wrong on the landmark
    plain = label_set_loss(logits, target, TrainSettings())
    assert plain == pytest.approx(float(F.cross_entropy(logits, target, ignore_index=-100)))
    balanced = label_set_loss(logits, target, TrainSettings(balance=0.5))
    assert balanced > 1.5 * plain  # the missed landmark now weighs as much as it should
    # the unscored pixel never counts, whatever its logits
    logits[0, :, 9, 9] = torch.tensor([-50.0, 50.0])
    assert label_set_loss(logits, target, TrainSettings(balance=0.5)) == pytest.approx(
        float(balanced)
    )


def test_sharded_rendering_does_not_depend_on_the_worker_count():
    two = SimFrames(frames_per_world=2, workers=2).frames(44, seed=3)
    three = SimFrames(frames_per_world=2, workers=3).frames(44, seed=3)
    assert two.images.shape == (44, 120, 160, 3)
    assert np.array_equal(two.images, three.images) and np.array_equal(two.labels, three.labels)
    assert two.negatives["terrain"] and two.negatives["landmark"]


def test_a_folder_data_set_gives_the_frames_it_holds(tmp_path):
    from adverbnav.sim.dataset import export_dataset

    folder = export_dataset(tmp_path / "data", 5, seed=11)
    sim = SimFrames(frames_per_world=48).frames(5, seed=11)
    read = open_source(f"folder:{folder}").frames(5, seed=0)
    assert read.images.shape == sim.images.shape and read.class_names == sim.class_names
    # a seeded order of the same frames: every frame read is one the simulator rendered
    for image, labels in zip(read.images, read.labels, strict=True):
        match = [i for i in range(5) if np.array_equal(labels, sim.labels[i])]
        assert match and np.abs(image.astype(int) - sim.images[match[0]]).max() <= 1
    settings = TrainSettings(
        n_images=4, epochs=1, batch_size=2, max_steps=1, data=f"folder:{folder}"
    )
    result = train(tmp_path / "f.onnx", settings, log=lambda message: None)
    assert result.steps == 1 and np.isfinite(result.final_loss)


def test_an_unknown_frame_source_is_one_sentence(tmp_path):
    from adverbnav.errors import DatasetError

    with pytest.raises(DatasetError, match="sim:N"):
        open_source("sim:40")
    with pytest.raises(DatasetError):
        open_source(f"folder:{tmp_path / 'missing'}")


def test_bf16_autocast_only_where_the_cpu_has_it() -> None:
    from adverbnav.training.train import native_bf16

    assert native_bf16("flags\t: fpu sse2 avx2 avx512f avx512_bf16 amx_tile\n")
    assert native_bf16("flags\t: fpu amx_bf16 amx_tile\n")
    assert not native_bf16("flags\t: fpu sse2 avx2 fma avx512f avx512bw\n")
    assert isinstance(native_bf16(), bool)
