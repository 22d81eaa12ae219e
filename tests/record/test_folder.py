"""Run folders of `drive`, `replay` and `sim serve`: never shared, never overwritten."""

from __future__ import annotations

from adverbnav.record.folder import new_run_folder


def test_two_folders_of_one_name_in_one_second_stay_apart(tmp_path):
    first, second = new_run_folder(tmp_path, "drive"), new_run_folder(tmp_path, "drive")
    assert first.partial != second.partial
    (first.partial / "summary.json").write_text("1")
    (second.partial / "summary.json").write_text("2")
    finals = {first.finish(), second.finish()}
    assert len(finals) == 2
    assert sorted(p.joinpath("summary.json").read_text() for p in finals) == ["1", "2"]
    assert not list(tmp_path.glob("*.partial"))


def test_a_discarded_folder_leaves_nothing(tmp_path):
    folder = new_run_folder(tmp_path, "replay-x")
    folder.discard()
    assert list(tmp_path.iterdir()) == []
    assert new_run_folder(None, "x") is None
