"""Frame arrival -> cmd_vel published, over DDS between two processes, beside the in-process step.

    python benchmarks/bus.py [--seconds 10] [--scenario short_road] [--rounds 2] [--json FILE]

Three measurements in the same run, on the same machine, interleaved over ``--rounds``:

- ``in-process``: the navigator's step on the simulator's frames in one process, as
  ``run_closed_loop`` does (same scenario, seed and plan): the peer the bus is compared with;
- ``bus``: ``sim serve`` in a child process, ``drive`` in this one (lock-step, raw
  ``sensor_msgs/Image`` 320x240); per frame, the time from the frame's arrival in the DDS
  listener to ``cmd_vel`` being written, and the navigator step inside it;
- ``echo``: the transport alone: an Image published here, a child answers each one with a
  Twist at once; the round trip (two hops, both ways through serialisation).

Target: frame arrival -> cmd_vel <= 30 ms median on 2 cores. All traffic on 127.0.0.1.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
INSTRUCTION = "Drive on the asphalt road. After the parked car take the sandy road."

ECHO = """
from adverbnav.bus.dds import Node, SENSOR
from adverbnav.bus.types import message
import time, sys
node = Node("echo")
pub = node.publisher("/bench/twist", "geometry_msgs/msg/Twist")
zero = message("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=0.0)
def answer(msg):
    v = message("geometry_msgs/msg/Vector3", x=float(msg.header.stamp.nanosec), y=0.0, z=0.0)
    pub.publish(message("geometry_msgs/msg/Twist", linear=v, angular=zero))
node.subscribe("/bench/image", "sensor_msgs/msg/Image", answer, SENSOR)
sys.stdin.read()
"""


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def in_process(scenario: str, seconds: float) -> dict[str, list[float]]:
    """The navigator stepped in this process on the simulator's frames (the runner's loop)."""
    from adverbnav.language.rules import RulesParser
    from adverbnav.navigator import Navigator
    from adverbnav.perception.segmenter import create
    from adverbnav.sim import Sim

    plan = RulesParser().parse(INSTRUCTION)
    sim = Sim(scenario, seed=0)
    segmenter = create("lseg-mini")
    nav = Navigator(plan, sim.camera, segmenter)
    obs = sim.reset()
    steps: list[float] = []
    try:
        for _ in range(int(round(seconds / 0.1))):
            started = time.perf_counter()
            step = nav.step(obs.image, obs.measurements, obs.t)
            steps.append((time.perf_counter() - started) * 1e3)
            obs, _ = sim.step(step.command.array(), 0.1)
            if sim.done or nav.finished:
                break
    finally:
        segmenter.close()
    return {"step": steps}


def over_bus(scenario: str, seconds: float) -> dict[str, list[float]]:
    from adverbnav.bus.drive import DriveNode, DriveSettings
    from adverbnav.language.rules import RulesParser
    from adverbnav.perception.segmenter import create

    plan = RulesParser().parse(INSTRUCTION)
    with tempfile.TemporaryDirectory() as out:
        serve = subprocess.Popen(
            [sys.executable, "-m", "adverbnav", "sim", "serve", "--scenario", scenario,
             "--max-time", str(seconds), "--out", out],
            env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )  # fmt: skip
        segmenter = create("lseg-mini")
        try:
            node = DriveNode(segmenter, plan, DriveSettings(exit_on_silence_s=2.0))
            node.run(None)
        finally:
            segmenter.close()
            serve.wait(timeout=120)
    rows = node.rows
    return {"arrival_to_cmd": [r[9] for r in rows], "step": [r[8] for r in rows]}


def echo(n: int) -> dict[str, list[float]]:
    from adverbnav.bus import convert
    from adverbnav.bus.dds import SENSOR, Node

    child = subprocess.Popen([sys.executable, "-c", ECHO], env=_env(), stdin=subprocess.PIPE)
    got: dict[int, float] = {}
    cond = threading.Condition()

    def on_twist(msg) -> None:
        with cond:
            got[int(msg.linear.x)] = time.perf_counter()
            cond.notify_all()

    rgb = np.random.default_rng(0).integers(0, 255, (240, 320, 3), dtype=np.uint8)
    trips: list[float] = []
    with Node("bench") as node:
        node.subscribe("/bench/twist", "geometry_msgs/msg/Twist", on_twist)
        pub = node.publisher("/bench/image", "sensor_msgs/msg/Image", SENSOR)
        deadline = time.monotonic() + 60
        while (not got) and time.monotonic() < deadline:  # until the child answers
            pub.publish(convert.image_msg(rgb, 0.5))
            time.sleep(0.1)
        for i in range(1, n + 1):
            sent = time.perf_counter()
            pub.publish(convert.image_msg(rgb, 1.0 + i * 1e-6))
            key = int(round((1.0 + i * 1e-6) * 1e9)) % 1_000_000_000
            with cond:
                cond.wait_for(lambda key=key: key in got, timeout=1.0)
            if key in got:
                trips.append((got[key] - sent) * 1e3)
            time.sleep(0.02)
    child.stdin.close()
    child.wait(timeout=30)
    return {"round_trip": trips}


def _row(name: str, values: list[float]) -> tuple[str, float, float, int]:
    v = np.array(values) if values else np.array([np.nan])
    return name, float(np.median(v)), float(np.percentile(v, 90)), len(values)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--scenario", default="short_road")
    ap.add_argument("--rounds", type=int, default=2, help="in-process / bus runs, interleaved")
    ap.add_argument("--echo", type=int, default=200, help="echo round trips")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    from adverbnav.bus.dds import configure_loopback

    configure_loopback()
    load = [os.getloadavg()[0]]
    inproc: list[float] = []
    bus_arrival: list[float] = []
    bus_step: list[float] = []
    for _ in range(args.rounds):
        inproc += in_process(args.scenario, args.seconds)["step"]
        bus = over_bus(args.scenario, args.seconds)
        bus_arrival += bus["arrival_to_cmd"]
        bus_step += bus["step"]
    trips = echo(args.echo)["round_trip"]
    load.append(os.getloadavg()[0])
    rows = [
        _row("in-process navigator step (peer)", inproc),
        _row("bus: navigator step inside drive", bus_step),
        _row("bus: frame arrival -> cmd_vel published", bus_arrival),
        _row(
            "bus: arrival -> cmd_vel minus step",
            [a - s for a, s in zip(bus_arrival, bus_step, strict=True)],
        ),
        _row("DDS echo: Image out -> Twist back", trips),
    ]
    print(f"{'measurement':<44}{'median ms':>10}{'p90 ms':>9}{'n':>6}")
    for name, med, p90, n in rows:
        print(f"{name:<44}{med:>10.2f}{p90:>9.2f}{n:>6}")
    ratio = rows[2][1] / rows[0][1]
    print(
        f"\nbus arrival -> cmd_vel / in-process step: {ratio:.2f}x; load average {load[0]:.1f} -> {load[1]:.1f}"
    )
    if args.json:
        args.json.write_text(json.dumps({
            "rows": [dict(zip(("name", "median_ms", "p90_ms", "n"), r, strict=True)) for r in rows],
            "ratio_bus_to_in_process": ratio, "load_average": load,
            "seconds": args.seconds, "rounds": args.rounds, "scenario": args.scenario,
        }, indent=2) + "\n")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
