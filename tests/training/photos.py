"""A noise image written where an importer expects a texture file (the importer tests)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image


def write_photo(path: Path, size: tuple[int, int] = (600, 300), seed: int = 0) -> None:
    """An RGB image of ``size`` (width, height) at ``path``, its folders made."""
    path.parent.mkdir(parents=True, exist_ok=True)
    pixels = np.random.default_rng(seed).integers(0, 255, (size[1], size[0], 3), dtype=np.uint8)
    Image.fromarray(pixels).save(path)


def assert_material_table(materials: dict[str, tuple[str, ...]]) -> None:
    """An importer's table names only materials the simulator knows, and no file name twice
    (each becomes one PNG of the family, named by its stem)."""
    from adverbnav.sim.classes import TERRAIN_MATERIALS

    assert set(materials) <= set(TERRAIN_MATERIALS)
    names = [n.rsplit("/", 1)[-1].rsplit(".", 1)[0] for files in materials.values() for n in files]
    assert len(names) == len(set(names))


def assert_refused_without(main, tmp_path: Path, capsys, marker: str, hint: str) -> None:
    """An importer given a folder without ``marker``, or with an empty one, says so in one
    sentence naming ``hint`` and writes nothing."""
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert hint in err and err.count("\n") == 1
    (tmp_path / marker).mkdir(parents=True)
    assert main([str(tmp_path), str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def assert_written_family(out: Path, scaled: Path, source: str, materials: set[str]) -> None:
    """A sorted family in ``out``: ``scaled`` (from a 1024 px input) is 512 px on its long side,
    ``SOURCE.txt`` names ``source``, and the simulator draws exactly ``materials`` from it."""
    from adverbnav.sim.photo_textures import photo_library

    with Image.open(scaled) as img:
        assert max(img.size) == 512
    assert source in (out / "SOURCE.txt").read_text()
    tiles = photo_library(str(out)).world_textures(np.random.default_rng(1), 0.08)
    assert set(tiles) == materials
