"""The control benchmark runs end to end (short) and do-mpc solves the same problem."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tests.benchmarks import load_benchmark

KEYS = (
    "mpc_median_ms",
    "mpc_p99_ms",
    "failures",
    "cap_violation_mps",
    "dompc_median_ms",
    "mhe_median_ms",
    "theta_error",
)


@pytest.mark.slow
def test_benchmark_writes_every_key_and_matches_dompc(tmp_path: Path, capsys) -> None:
    pytest.importorskip("do_mpc")
    bench = load_benchmark("control")
    out = tmp_path / "control.json"
    assert bench.main(["--steps", "60", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    for key in KEYS:
        assert key in result and result[key] is not None and math.isfinite(result[key]), key
    assert result["failures"] == 0 and result["dompc_failures"] == 0
    # the same problem: do-mpc's inputs agree with ours to solver tolerance
    assert result["dompc_accel_gap_mean"] < 0.05
    assert result["dompc_steer_rate_gap_mean"] < 0.05
    assert result["cap_violation_mps"] <= 0.05
    assert result["cross_track_max_m"] < 0.3
    printed = capsys.readouterr().out
    assert "mpc_median_ms" in printed and "target" in printed
