"""The command line, run as a user runs it (a real subprocess)."""

import json
import subprocess
import sys

import pytest


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "adverbnav", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_parse_prints_one_line_of_json():
    out = run("parse", "Drive slowly on the dirt road until you see the red barn")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 1
    assert json.loads(lines[0])["legs"][0] == {
        "terrain": ["dirt road"],
        "avoid": [],
        "speed": 1.5,
        "adverb": "slowly",
        "until": "red barn",
        "turn": None,
    }


def test_parse_text_format_is_a_readback():
    out = run("parse", "--format", "text", "Start briskly on the asphalt road until the parked car")
    assert out.returncode == 0
    assert "Leg 1: asphalt road at 3.0 m/s (briskly) until you see 'parked car'" in out.stdout


def test_parse_stdin_one_plan_per_line_and_error_lines():
    out = run("parse", "-", stdin="drive fast on grass\nhello there\nstop at the water tower\n")
    assert out.returncode == 2  # after every line's result
    assert "1 instruction line failed" in out.stderr
    rows = [json.loads(line) for line in out.stdout.strip().splitlines()]
    assert len(rows) == 3
    assert rows[0]["legs"][0]["terrain"] == ["grass"]
    assert "error" in rows[1]
    assert rows[2]["legs"][-1]["until"] == "water tower"


def test_parse_stdin_all_good_exits_0_and_garbage_never_becomes_a_plan():
    out = run("parse", "-", stdin="drive fast on grass\n")
    assert out.returncode == 0
    out = run("parse", "-", stdin="j k 9 h b f\ndrive at 180 km/h\ngo at -5 m/s\n")
    assert out.returncode == 2
    rows = [json.loads(line) for line in out.stdout.strip().splitlines()]
    assert all("error" in row for row in rows)
    assert "180 km/h" in rows[1]["error"] and "-5 m/s" in rows[2]["error"]


def test_parse_text_shows_warnings_and_strict_refuses_them():
    out = run("parse", "--format", "text", "Maybe drive slowly on the grass")
    assert out.returncode == 0 and "Note: ignored 'maybe'" in out.stdout
    out = run("parse", "--strict", "Maybe drive slowly on the grass")
    assert out.returncode == 2 and "--strict" in out.stderr and "maybe" in out.stderr
    assert run("parse", "--strict", "drive slowly on the grass").returncode == 0


@pytest.mark.parametrize("text", ["", "   "])
def test_empty_instruction_exits_2_with_one_sentence(text):
    out = run("parse", text)
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "empty" in out.stderr
    assert "Traceback" not in out.stderr


def test_bad_config_exits_2(tmp_path):
    bad = tmp_path / "x.toml"
    bad.write_text("speedy = 1\n")
    out = run("parse", "--config", str(bad), "go slowly")
    assert out.returncode == 2 and "speedy" in out.stderr and "Traceback" not in out.stderr


def test_plan_schema_is_json_schema():
    out = run("plan-schema")
    assert out.returncode == 0
    schema = json.loads(out.stdout)
    assert schema["title"] == "Plan" and "legs" in schema["properties"]


def test_unknown_study_variant_exits_2_before_any_run(tmp_path):
    out = run("study", "paper2", "--seeds", "1", "--variants", "full,fast", "--json",
              str(tmp_path / "t.json"))  # fmt: skip
    assert out.returncode == 2
    assert "Unknown study variant 'fast'" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "t.json").exists()


def test_run_confirm_declined_drives_nothing(tmp_path):
    out = run(
        "run", "--scenario", "short_road", "--instruction", "drive slowly on the asphalt road",
        "--confirm", "--out", str(tmp_path), "--no-video", stdin="n\n",
    )  # fmt: skip
    assert out.returncode == 2, out.stderr
    assert "Leg 1: asphalt road at 1.5 m/s" in out.stderr and "not confirmed" in out.stderr
    assert not any(tmp_path.iterdir())


def test_parse_auto_without_a_model_is_the_rules_parser():
    out = run("parse", "--parser", "auto", "Maybe drive slowly on the grass")
    assert out.returncode == 0, out.stderr
    plan = json.loads(out.stdout)
    assert plan["legs"][0]["terrain"] == ["grass"] and plan["warnings"] == ["ignored 'maybe'"]


@pytest.mark.parametrize("spec", ["stop.wav", "x:stop.wav"])
def test_a_bad_say_option_exits_2_before_any_run(tmp_path, spec):
    out = run("run", "--scenario", "short_road", "--instruction", "drive on the road",
              f"--say={spec}", "--out", str(tmp_path))  # fmt: skip
    assert out.returncode == 2 and "TIME:FILE" in out.stderr and "Traceback" not in out.stderr
    assert list(tmp_path.iterdir()) == []
